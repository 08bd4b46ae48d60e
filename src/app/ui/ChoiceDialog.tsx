/**
 * A question with a few answers (e.g. what to do with very large artwork). `ask()` shows it and
 * resolves with the chosen value, or null when dismissed (✕, Escape, a click outside).
 */
import { create } from 'zustand';

export interface Choice {
  value: string;
  label: string;
  detail?: string;
}

interface Question {
  title: string;
  text: string;
  choices: Choice[];
  answer: (value: string | null) => void;
}

const useQuestion = create<{ q: Question | null }>(() => ({ q: null }));

export function ask(title: string, text: string, choices: Choice[]): Promise<string | null> {
  useQuestion.getState().q?.answer(null);
  return new Promise((resolve) => {
    const answer = (v: string | null) => {
      useQuestion.setState({ q: null });
      resolve(v);
    };
    useQuestion.setState({ q: { title, text, choices, answer } });
  });
}

/** Closes an open question as dismissed; true when there was one (Escape). */
export function dismissQuestion(): boolean {
  const q = useQuestion.getState().q;
  q?.answer(null);
  return !!q;
}

export function ChoiceDialog() {
  const q = useQuestion((s) => s.q);
  if (!q) return null;
  return (
    <div className="dialog-backdrop" onClick={() => q.answer(null)}>
      <div className="dialog choice" role="dialog" aria-modal="true" aria-label={q.title} onClick={(e) => e.stopPropagation()}>
        <div className="section-head">
          <h2>{q.title}</h2>
          <button type="button" onClick={() => q.answer(null)} aria-label="Close">
            ✕
          </button>
        </div>
        <p>{q.text}</p>
        <div className="choices">
          {q.choices.map((c, i) => (
            <button key={c.value} type="button" onClick={() => q.answer(c.value)} autoFocus={i === 0}>
              <b>{c.label}</b>
              {c.detail && <span className="hint">{c.detail}</span>}
            </button>
          ))}
        </div>
      </div>
    </div>
  );
}
