/**
 * Editor commands for triggers (docs/swaps.md): pure functions from one document to the next,
 * like commands.ts. A trigger either shows one alternative of a layer's swap set or toggles a
 * layer's visibility; its key is unique in the document.
 */
import type { CharacterDocument, TriggerDef } from '../core/format/types';
import { freshId } from './commands';

export type TriggerTarget = { action: 'swap'; alternative: string } | { action: 'toggle' };

/** Adds a trigger on `layer`; refuses (throws, with what to do) a key that already fires another trigger. */
export function addTrigger(doc: CharacterDocument, layer: string, target: TriggerTarget, mode: TriggerDef['mode'], key: string | null): CharacterDocument {
  const l = doc.layers.find((x) => x.id === layer);
  if (!l) throw new Error(`no layer "${layer}"`);
  if (target.action === 'swap' && !l.alternatives?.some((a) => a.id === target.alternative)) throw new Error(`layer "${l.name ?? l.id}" has no alternative "${target.alternative}"`);
  const k = key?.trim() || null;
  const clash = k ? doc.triggers?.find((t) => t.key?.toLowerCase() === k.toLowerCase()) : undefined;
  if (clash) throw new Error(`the key "${k}" already fires the trigger "${clash.name ?? clash.id}"; choose another key or delete that trigger`);
  const taken = new Set((doc.triggers ?? []).map((t) => t.id));
  const label = target.action === 'swap' ? (l.alternatives!.find((a) => a.id === target.alternative)!.name ?? target.alternative) : `toggle ${l.name ?? l.id}`;
  const t: TriggerDef = {
    id: freshId(doc, target.action === 'swap' ? `${layer}-${target.alternative}` : `${layer}-toggle`, taken),
    name: label,
    mode,
    action: target.action,
    layer,
    ...(target.action === 'swap' ? { alternative: target.alternative } : {}),
    ...(k ? { key: k } : {}),
  };
  return { ...doc, triggers: [...(doc.triggers ?? []), t] };
}

export function removeTrigger(doc: CharacterDocument, id: string): CharacterDocument {
  if (!doc.triggers?.some((t) => t.id === id)) return doc;
  const triggers = doc.triggers.filter((t) => t.id !== id);
  const { triggers: _old, ...rest } = doc;
  return triggers.length ? { ...rest, triggers } : rest;
}
