/** Small labelled controls for the panels: every control has an accessible name and says what its ends mean. */
import { useId, type ReactNode } from 'react';

export function ParamSlider(props: {
  label: string;
  min: number;
  max: number;
  step?: number;
  value: number;
  /** What the ends mean, e.g. "0 tight – 100 loose". */
  ends: [string, string];
  help: string;
  unit?: string;
  /** An override or default indicator next to the value. */
  badge?: ReactNode;
  disabled?: boolean;
  onChange: (v: number) => void;
  onCommit: () => void;
}) {
  const id = useId();
  const { label, min, max, step = 1, value, ends, help } = props;
  return (
    <div className="param">
      <div className="param-head">
        <label htmlFor={id} title={help}>
          {label}
        </label>
        <input
          type="number"
          className="param-number"
          aria-label={`${label} value`}
          min={min}
          max={max}
          step={step}
          value={Number.isFinite(value) ? Math.round(value * 100) / 100 : ''}
          disabled={props.disabled}
          onChange={(e) => {
            const v = Number(e.target.value);
            if (e.target.value !== '' && Number.isFinite(v)) props.onChange(Math.min(max, Math.max(min, v)));
          }}
          onBlur={props.onCommit}
        />
        {props.unit && <span className="unit">{props.unit}</span>}
        {props.badge}
      </div>
      <input
        id={id}
        type="range"
        min={min}
        max={max}
        step={step}
        value={value}
        disabled={props.disabled}
        aria-describedby={`${id}-cap`}
        title={help}
        onChange={(e) => props.onChange(Number(e.target.value))}
        onPointerUp={props.onCommit}
        onKeyUp={props.onCommit}
        onBlur={props.onCommit}
      />
      <div className="param-ends" id={`${id}-cap`} aria-label={`${label}: ${ends[0]} to ${ends[1]}. ${help}`}>
        <span>{ends[0]}</span>
        <span className="param-help">{help}</span>
        <span>{ends[1]}</span>
      </div>
    </div>
  );
}

export function Section(props: { title: string; children: ReactNode; actions?: ReactNode; id?: string }) {
  return (
    <section className="section" aria-label={props.title} id={props.id}>
      <div className="section-head">
        <h2>{props.title}</h2>
        {props.actions}
      </div>
      {props.children}
    </section>
  );
}

export const deg = (rad: number) => Math.round((rad * 180) / Math.PI);
export const rad = (d: number) => Math.round(((d * Math.PI) / 180) * 10000) / 10000;
