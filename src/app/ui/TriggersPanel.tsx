/**
 * Swap sets and triggers in the editor (docs/swaps.md). Rig mode: the selected layer's
 * alternatives and its triggers, and a form to add one (what it does, its key, momentary or
 * latched). Perform mode: one on-screen button per trigger (touch; the keys work too), pressed
 * while held.
 */
import { useEffect, useReducer, useState } from 'react';
import { useEditor } from '../../editor/store';
import { EDIT } from '../../editor/changes';
import { addTrigger, removeTrigger } from '../../editor/triggers';
import type { TriggerDef } from '../../core/format/types';
import { useView } from '../runtime';
import type { Player } from '../player';
import { Section } from './controls';

const describeKey = (t: TriggerDef) => (t.key ? (t.key === ' ' ? 'Space' : t.key.length === 1 ? t.key.toUpperCase() : t.key) : 'button');

export function SwapSetPanel() {
  const doc = useEditor((s) => s.doc);
  const sel = useEditor((s) => s.selection);
  const apply = useEditor((s) => s.apply);
  const [target, setTarget] = useState('');
  const [key, setKey] = useState('');
  const [mode, setMode] = useState<TriggerDef['mode']>('momentary');
  const layer = doc?.layers.find((l) => l.id === sel.layer) ?? null;
  if (!doc || !layer) return null;
  const alternatives = layer.alternatives ?? [];
  const triggers = (doc.triggers ?? []).filter((t) => t.layer === layer.id);
  const chosen = target || (alternatives[0] ? `swap:${alternatives[0].id}` : 'toggle');
  const add = () => {
    const t = chosen === 'toggle' ? ({ action: 'toggle' } as const) : ({ action: 'swap', alternative: chosen.slice(5) } as const);
    if (apply('add trigger', (d) => addTrigger(d, layer.id, t, mode, key || null), { change: EDIT.structure() })) setKey('');
  };
  return (
    <Section title="Swap set and triggers">
      <div aria-label={`Alternatives of ${layer.name ?? layer.id}`}>
        {alternatives.length === 0 ? (
          <p className="hint">No alternatives: this layer always shows its own image (a PSD group named “[swap] …” makes a swap set).</p>
        ) : (
          <ul className="alternatives">
            <li>{layer.name ?? layer.id} (its own image)</li>
            {alternatives.map((a) => (
              <li key={a.id}>{a.name ?? a.id}</li>
            ))}
          </ul>
        )}
      </div>
      {triggers.length > 0 && (
        <ul className="triggers" aria-label="Triggers of this layer">
          {triggers.map((t) => (
            <li key={t.id}>
              <kbd>{describeKey(t)}</kbd> {t.action === 'swap' ? `shows ${alternatives.find((a) => a.id === t.alternative)?.name ?? t.alternative}` : 'toggles the layer'} ({t.mode})
              <button type="button" onClick={() => apply('delete trigger', (d) => removeTrigger(d, t.id), { change: EDIT.structure() })} aria-label={`Delete trigger ${t.name ?? t.id}`}>
                ✕
              </button>
            </li>
          ))}
        </ul>
      )}
      <div className="row trigger-form">
        <select aria-label="Trigger action" value={chosen} onChange={(e) => setTarget(e.target.value)}>
          {alternatives.map((a) => (
            <option key={a.id} value={`swap:${a.id}`}>
              Show {a.name ?? a.id}
            </option>
          ))}
          <option value="toggle">Toggle visibility</option>
        </select>
        <input
          aria-label="Trigger key"
          placeholder="key"
          value={key === ' ' ? 'Space' : key}
          readOnly
          size={6}
          title="Click, then press the key that fires it (Backspace clears: on-screen button only)"
          onKeyDown={(e) => {
            e.preventDefault();
            e.stopPropagation();
            setKey(e.key === 'Backspace' || e.key === 'Delete' ? '' : e.key);
          }}
        />
        <select aria-label="Trigger mode" value={mode} onChange={(e) => setMode(e.target.value as TriggerDef['mode'])}>
          <option value="momentary">while held</option>
          <option value="latched">latched</option>
        </select>
        <button type="button" onClick={add}>
          Add trigger
        </button>
      </div>
    </Section>
  );
}

/** Perform mode: a button per trigger over the stage (pressed while the pointer is down on it). */
export function TriggerButtons({ player }: { player: Player | null }) {
  const doc = useEditor((s) => s.doc);
  useView((s) => s.session.version);
  const [, redraw] = useReducer((n: number) => n + 1, 0);
  const swaps = player?.swaps ?? null;
  useEffect(() => {
    if (!swaps) return;
    swaps.listeners.add(redraw);
    return () => void swaps.listeners.delete(redraw);
  }, [swaps]);
  const triggers = doc?.triggers ?? [];
  if (!player || !swaps || triggers.length === 0) return null;
  return (
    <div className="trigger-buttons" role="group" aria-label="Triggers">
      {triggers.map((t) => {
        const up = () => player.trigger(t.id, 'up');
        return (
          <button
            key={t.id}
            type="button"
            aria-pressed={swaps.isActive(t.id)}
            title={`${t.name ?? t.id}: ${t.mode === 'latched' ? 'press to switch on or off' : 'while held'}${t.key ? ` (key ${describeKey(t)})` : ''}`}
            onPointerDown={(e) => {
              e.currentTarget.setPointerCapture?.(e.pointerId);
              player.trigger(t.id, 'down');
            }}
            onPointerUp={up}
            onPointerCancel={up}
            onLostPointerCapture={up}
          >
            {t.name ?? t.id}
            {t.key && <kbd>{describeKey(t)}</kbd>}
          </button>
        );
      })}
    </div>
  );
}

/** Perform mode keys: a trigger's key presses it (key repeat ignored) and lets it go. True when the key was a trigger's. */
export function triggerKey(player: Player | null | undefined, e: KeyboardEvent, edge: 'down' | 'up'): boolean {
  const t = player?.swaps.forKey(e.key);
  if (!player || !t) return false;
  e.preventDefault();
  player.trigger(t.id, edge);
  return true;
}
