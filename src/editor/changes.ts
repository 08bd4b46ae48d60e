/**
 * How much of the running character an edit invalidates, cheapest first:
 *  - `params`: these rigs' parameters (or group overrides for them) changed: the engine takes
 *    them in place on the next frame (SecondaryMotion.setParameters);
 *  - `rigs`: rigs, tags, groups, forces or emitters changed: rebuild the rig system only;
 *  - `layers`: these layers' meshes and weights must be recomputed (in the worker);
 *  - `display`: layer visibility, opacity, blend or order: the stage only.
 *
 * An edit carries its kind from the command (`EDIT` below, passed to the store's `apply` as
 * `change`), so the session need not look for it. `changes(prev, next)` finds it by comparing
 * two documents; the session falls back to it only where no command said what changed (opening
 * a document, an edit made without a kind).
 */
import type { CharacterDocument, LayerDef } from '../core/format/types';
import { layerJob } from '../core/sim/prepare';

export interface ChangeSet {
  display: boolean;
  /** Rigs whose parameters changed ("*": every rig). */
  params: string[];
  rigs: boolean;
  /** Layers whose geometry (mesh + weights) must be rebuilt. */
  layers: string[];
  /** The assembled character (tree, handles) differs: a new Simulation is needed. */
  structure: boolean;
}

/** Every rig, in `ChangeSet.params`. */
export const ALL_RIGS = '*';

const NOTHING: ChangeSet = { display: false, params: [], rigs: false, layers: [], structure: false };

/** The kinds of edit a command knows it makes (the store records them with the edit). */
export const EDIT = {
  /** Parameters of these rigs (`ALL_RIGS` for a group override that applies to every rig). */
  params: (rigs: readonly string[]): ChangeSet => ({ ...NOTHING, params: [...rigs] }),
  /** Rig structure: rigs, tags, groups' handles, forces, emitters, simulation settings. */
  rigs: (): ChangeSet => ({ ...NOTHING, rigs: true }),
  /** Handles or artwork of these layers: their geometry, and so the assembled character. */
  layers: (layers: readonly string[]): ChangeSet => ({ ...NOTHING, rigs: true, structure: true, layers: [...layers] }),
  /** The character's tree, size or swap sets, with no layer's geometry known to change. */
  structure: (): ChangeSet => ({ ...NOTHING, rigs: true, structure: true }),
  /** What the stage draws only (visibility, opacity, blend, order, names, background). */
  display: (): ChangeSet => ({ ...NOTHING, display: true }),
  /** Nothing the running character or the stage depends on. */
  none: (): ChangeSet => ({ ...NOTHING }),
  /**
   * Handles added, moved or deleted: the layers they are on (as in `doc` before the edit for a
   * deletion or a move), and `layers` besides (for an addition). A layer's geometry depends on its
   * own handles only (an attachment is a vertex of the child's mesh, not of its parent's).
   */
  handles: (doc: CharacterDocument, ids: readonly string[], layers: readonly string[] = []): ChangeSet => {
    const on = new Set(layers);
    for (const h of doc.handles) if (ids.includes(h.id)) on.add(h.layer);
    return EDIT.layers([...on]);
  },
};

function union(a: readonly string[], b: readonly string[]): string[] {
  return a.includes(ALL_RIGS) || b.includes(ALL_RIGS) ? [ALL_RIGS] : [...new Set([...a, ...b])];
}

/** Two edits in a row (or an undo step that spans several): everything either invalidates. */
export function mergeChanges(a: ChangeSet, b: ChangeSet): ChangeSet {
  return { display: a.display || b.display, params: union(a.params, b.params), rigs: a.rigs || b.rigs, layers: [...new Set([...a.layers, ...b.layers])], structure: a.structure || b.structure };
}

/** Whether `outer` invalidates at least what `inner` does (a declared kind covers the real one). */
export function covers(outer: ChangeSet, inner: ChangeSet): boolean {
  if (inner.display && !outer.display) return false;
  if (inner.rigs && !outer.rigs) return false;
  if (inner.structure && !outer.structure) return false;
  if (inner.layers.some((l) => !outer.layers.includes(l))) return false;
  // Parameters are covered by a rig rebuild too.
  return outer.rigs || outer.params.includes(ALL_RIGS) || inner.params.every((r) => outer.params.includes(r));
}

/** Everything a layer's geometry depends on: its image and its job (handles, mesh options). */
export function layerKey(doc: CharacterDocument, layer: LayerDef): string {
  return `${layer.image}\n${JSON.stringify(layerJob(doc, layer))}`;
}

function structureKey(doc: CharacterDocument): string {
  return JSON.stringify([doc.size, doc.simulation.fps, doc.layers.map((l) => [l.id, l.parent]), doc.handles.map((h) => [h.id, h.kind, h.layer, h.x, h.y, h.attach ?? null]), doc.layers.map((l) => l.alternatives ?? null), doc.triggers ?? null]);
}

function rigStructureKey(doc: CharacterDocument): string {
  return JSON.stringify([
    doc.rigs.map((r) => ({ ...r, params: null })),
    doc.handles.map((h) => h.tags ?? null),
    doc.groups,
    doc.forces,
    doc.emitters,
    doc.simulation,
  ]);
}

function displayKey(doc: CharacterDocument): string {
  return JSON.stringify([doc.background ?? null, doc.layers.map((l) => [l.id, l.visible ?? true, l.opacity ?? 1, l.blend ?? 'normal', l.order, l.name ?? null])]);
}

/** The fallback: what changed from `prev` to `next`, found by comparing them. */
export function changes(prev: CharacterDocument | null, next: CharacterDocument): ChangeSet {
  if (!prev) return { display: true, params: [ALL_RIGS], rigs: true, layers: next.layers.map((l) => l.id), structure: true };
  const prevKeys = new Map(prev.layers.map((l) => [l.id, layerKey(prev, l)]));
  const layers = next.layers.filter((l) => prevKeys.get(l.id) !== layerKey(next, l)).map((l) => l.id);
  const structure = layers.length > 0 || structureKey(prev) !== structureKey(next);
  const rigs = structure || rigStructureKey(prev) !== rigStructureKey(next);
  const before = new Map(prev.rigs.map((r) => [r.id, JSON.stringify(r.params)]));
  const params = next.rigs.filter((r) => before.get(r.id) !== JSON.stringify(r.params)).map((r) => r.id);
  return { display: displayKey(prev) !== displayKey(next), params, rigs, layers, structure };
}

/** One document change as the store reports it (store.ts, `lastEdit`). */
export interface Edit {
  from: CharacterDocument | null;
  to: CharacterDocument;
  change: ChangeSet | null;
}

/**
 * The edits reported since the running character last caught up, so a follower (the session)
 * can say what changed from the document it runs to a newer one without comparing them.
 */
export class EditLog {
  private edits: Edit[] = [];

  constructor(private readonly limit = 1000) {}

  /** An edit that made `doc`; one without a known kind (or of another document) is not kept. */
  record(doc: CharacterDocument, edit: Edit | null | undefined): void {
    if (!edit || edit.to !== doc || !edit.from || !edit.change) return;
    this.edits.push(edit);
    if (this.edits.length > this.limit) this.edits.shift();
  }

  /**
   * What changed from `from` to `to`: the reported edits that lead there, merged, and how many
   * of the kept edits that used (for `consume`); null where they do not lead there (a document
   * opened whole, an edit without a kind, more edits than kept): compare the documents then.
   */
  between(from: CharacterDocument | null, to: CharacterDocument): { change: ChangeSet; used: number } | null {
    if (from === to) return { change: EDIT.none(), used: 0 };
    let at = from;
    let change: ChangeSet | null = null;
    for (let i = 0; at && i < this.edits.length; i++) {
      const e = this.edits[i];
      if (e.from !== at) continue;
      change = change ? mergeChanges(change, e.change!) : e.change!;
      at = e.to;
      if (at === to) return { change, used: i + 1 };
    }
    return null;
  }

  /** The follower caught up with the edit `used` edits in: forget those. */
  consume(used: number): void {
    this.edits = this.edits.slice(used);
  }

  clear(): void {
    this.edits = [];
  }

  get size(): number {
    return this.edits.length;
  }
}
