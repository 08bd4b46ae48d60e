/**
 * What keeps a rig from doing anything, said in the words of the rigging tools (the study: every
 * participant forgot an origin at least once). The engine's `rigWarnings` plus what the editor
 * allows mid-way: a collision rig with too few boundary handles so far. `engineDocument`
 * switches those rigs off for the simulation, so an unfinished rig never breaks the live stage.
 */
import type { CharacterDocument, RigDef } from '../core/format/types';
import { rigHandleIds } from '../core/format/rigHandles';
import { rigWarnings } from '../core/rigs/index';

export interface EditorWarning {
  rig: string;
  message: string;
  /** Where to draw the marker on the canvas (the rig's handles' centre), if it has any. */
  at: [number, number] | null;
  /** The rig cannot run at all until this is fixed (true for every warning today). */
  blocking: boolean;
}

function centre(doc: CharacterDocument, ids: string[]): [number, number] | null {
  const hs = ids.map((id) => doc.handles.find((h) => h.id === id)).filter((h) => !!h);
  if (hs.length === 0) return null;
  return [hs.reduce((s, h) => s + h.x, 0) / hs.length, hs.reduce((s, h) => s + h.y, 0) / hs.length];
}

export function editorWarnings(doc: CharacterDocument): EditorWarning[] {
  const out: EditorWarning[] = [];
  for (const w of rigWarnings(doc)) {
    const rig = doc.rigs.find((r) => r.id === w.rig)!;
    out.push({ rig: w.rig, message: w.message, at: centre(doc, rigHandleIds(rig)), blocking: true });
  }
  return out;
}

/** The document the engine runs: rigs that cannot run yet are left out (and their group overrides). */
export function engineDocument(doc: CharacterDocument): CharacterDocument {
  const blocked = new Set(editorWarnings(doc).filter((w) => w.blocking).map((w) => w.rig));
  if (blocked.size === 0) return doc;
  return {
    ...doc,
    rigs: doc.rigs.filter((r) => !blocked.has(r.id)),
    groups: doc.groups.map((g) => ({ ...g, overrides: Object.fromEntries(Object.entries(g.overrides).filter(([k]) => !blocked.has(k))) })),
  };
}

export function rigLabel(r: RigDef): string {
  return r.name ?? r.id;
}
