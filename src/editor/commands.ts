/**
 * Editor commands: pure functions from one character document to the next. Documents are never
 * mutated, so the undo history can keep every version by reference and an undo restores the
 * exact document. Each command keeps the document valid (docs/character-format.md) where the
 * edit allows; a rig being built (a collision rig with one handle so far) is the one documented
 * exception, and the editor disables such a rig for the engine until it is complete
 * (warnings.ts).
 */
import { FORMAT_ID, FORMAT_VERSION, type CharacterDocument, type EmitterDef, type ForcesDef, type HandleDef, type HandleGroupDef, type LayerDef, type ResponseTag, type RigDef, type RigParams } from '../core/format/types';
import { rigHandleIds } from '../core/format/rigHandles';

export type Doc = CharacterDocument;

/** First free id `${prefix}-${n}` among every id in the document (layers, handles, rigs, groups, emitters). */
export function freshId(doc: Doc, prefix: string, taken: Set<string> = allIds(doc)): string {
  const clean = prefix.replace(/[^A-Za-z0-9_-]+/g, '-').replace(/^-+|-+$/g, '') || 'item';
  for (let n = 1; ; n++) {
    const id = `${clean}-${n}`;
    if (!taken.has(id)) return id;
  }
}

export function allIds(doc: Doc): Set<string> {
  return new Set<string>([...doc.layers.map((l) => l.id), ...doc.handles.map((h) => h.id), ...doc.rigs.map((r) => r.id), ...doc.groups.map((g) => g.id), ...doc.emitters.map((e) => e.id)]);
}

export function emptyDocument(name: string, size: [number, number], layers: LayerDef[]): Doc {
  return {
    format: FORMAT_ID,
    version: FORMAT_VERSION,
    name,
    size,
    layers,
    handles: [],
    rigs: [],
    groups: [],
    forces: {},
    emitters: [],
    simulation: { fps: 24, substeps: 4, seed: 1, backend: 'planck' },
  };
}

export function setName(doc: Doc, name: string): Doc {
  return { ...doc, name };
}

export function setBackground(doc: Doc, background: string | null): Doc {
  const { background: _old, ...rest } = doc;
  return background ? { ...rest, background } : rest;
}

// ---------------------------------------------------------------------------------------------
// Layers

export type LayerPatch = Partial<Pick<LayerDef, 'name' | 'visible' | 'opacity' | 'blend' | 'mesh' | 'x' | 'y'>>;

export function setLayer(doc: Doc, id: string, patch: LayerPatch): Doc {
  return { ...doc, layers: doc.layers.map((l) => (l.id === id ? { ...l, ...patch } : l)) };
}

/** Layers in draw order, bottom first (ties by array order, as the stage draws them). */
export function drawOrder(doc: Doc): LayerDef[] {
  return [...doc.layers].sort((a, b) => a.order - b.order || doc.layers.indexOf(a) - doc.layers.indexOf(b));
}

/** Moves a layer one step up (towards the viewer) or down in draw order; orders are renumbered 0..n-1. */
export function moveLayer(doc: Doc, id: string, direction: 'up' | 'down'): Doc {
  const order = drawOrder(doc);
  const i = order.findIndex((l) => l.id === id);
  const j = direction === 'up' ? i + 1 : i - 1;
  if (i < 0 || j < 0 || j >= order.length) return doc;
  [order[i], order[j]] = [order[j], order[i]];
  const rank = new Map(order.map((l, k) => [l.id, k]));
  return { ...doc, layers: doc.layers.map((l) => (l.order === rank.get(l.id) ? l : { ...l, order: rank.get(l.id)! })) };
}

/** True when making `parent` the parent of `id` would close a loop. */
export function wouldCycle(doc: Doc, id: string, parent: string | null): boolean {
  let cur = parent;
  const byId = new Map(doc.layers.map((l) => [l.id, l]));
  const seen = new Set<string>();
  while (cur !== null) {
    if (cur === id || seen.has(cur)) return true;
    seen.add(cur);
    cur = byId.get(cur)?.parent ?? null;
  }
  return false;
}

/**
 * Re-parents a layer. A layer that becomes top-level loses its attachment handle (the stage
 * holds top-level layers; attachments tie a child to its parent), and rigs stop using it.
 */
export function setParent(doc: Doc, id: string, parent: string | null): Doc {
  if (wouldCycle(doc, id, parent)) throw new Error(`layer "${id}" cannot hang from "${parent}": that would make a loop`);
  let next: Doc = { ...doc, layers: doc.layers.map((l) => (l.id === id ? { ...l, parent } : l)) };
  if (parent === null) {
    const att = next.handles.filter((h) => h.layer === id && h.kind === 'attachment').map((h) => h.id);
    if (att.length) next = deleteHandles(next, att);
  }
  return next;
}

// ---------------------------------------------------------------------------------------------
// Handles

export function addHandle(doc: Doc, handle: HandleDef): Doc {
  if (doc.handles.some((h) => h.id === handle.id)) throw new Error(`a handle "${handle.id}" already exists`);
  if (!doc.layers.some((l) => l.id === handle.layer)) throw new Error(`no layer "${handle.layer}"`);
  return { ...doc, handles: [...doc.handles, handle] };
}

export function moveHandle(doc: Doc, id: string, x: number, y: number): Doc {
  return { ...doc, handles: doc.handles.map((h) => (h.id === id ? { ...h, x, y } : h)) };
}

export function moveHandles(doc: Doc, moves: Record<string, [number, number]>): Doc {
  return { ...doc, handles: doc.handles.map((h) => (moves[h.id] ? { ...h, x: moves[h.id][0], y: moves[h.id][1] } : h)) };
}

export function renameHandle(doc: Doc, id: string, name: string): Doc {
  return { ...doc, handles: doc.handles.map((h) => (h.id === id ? { ...h, name } : h)) };
}

/** Deletes handles and every reference to them (rig origins and chains, groups). */
export function deleteHandles(doc: Doc, ids: readonly string[]): Doc {
  const gone = new Set(ids);
  if (![...gone].some((id) => doc.handles.some((h) => h.id === id))) return doc;
  const rigs = doc.rigs.map((r): RigDef => {
    const handles = r.handles.filter((h) => !gone.has(h));
    if (r.type === 'follow') return { ...r, origin: r.origin && gone.has(r.origin) ? null : r.origin, handles };
    return { ...r, origins: r.origins.filter((h) => !gone.has(h)), handles };
  });
  const groups = doc.groups.map((g) => ({ ...g, handles: g.handles.filter((h) => !gone.has(h)) }));
  return { ...doc, handles: doc.handles.filter((h) => !gone.has(h.id)), rigs, groups };
}

/**
 * Sets a child layer's attachment point (one per layer): moves and retypes the existing one, or
 * adds one. Top-level layers hang from the stage and cannot have one.
 */
export function setAttachment(doc: Doc, layerId: string, x: number, y: number, attach: 'hinge' | 'weld', newId?: string): Doc {
  const layer = doc.layers.find((l) => l.id === layerId);
  if (!layer) throw new Error(`no layer "${layerId}"`);
  if (layer.parent === null) throw new Error(`"${layer.name ?? layer.id}" is a top-level layer: it hangs from the stage. Give it a parent layer first, then set its ${attach}.`);
  const existing = doc.handles.find((h) => h.layer === layerId && h.kind === 'attachment');
  if (existing) return { ...doc, handles: doc.handles.map((h) => (h === existing ? { ...h, x, y, attach } : h)) };
  return addHandle(doc, { id: newId ?? freshId(doc, `${layerId}-${attach}`), kind: 'attachment', layer: layerId, x, y, attach });
}

export function setAttachType(doc: Doc, handleId: string, attach: 'hinge' | 'weld'): Doc {
  return { ...doc, handles: doc.handles.map((h) => (h.id === handleId && h.kind === 'attachment' ? { ...h, attach } : h)) };
}

function withTag(h: HandleDef, tag: ResponseTag): HandleDef {
  return h.tags?.includes(tag) ? h : { ...h, tags: [...(h.tags ?? []), tag] };
}

// ---------------------------------------------------------------------------------------------
// Rigs

export type RigKind = 'follow' | 'rest-lattice' | 'rest-rope' | 'collision-open' | 'collision-closed';

export const RIG_TAG: Record<RigDef['type'], ResponseTag> = { follow: 'trailing', rest: 'rest', collision: 'collision' };

export function rigKindOf(r: RigDef): RigKind {
  if (r.type === 'follow') return 'follow';
  if (r.type === 'rest') return r.structure === 'rope' ? 'rest-rope' : 'rest-lattice';
  return r.closed ? 'collision-closed' : 'collision-open';
}

export function newRig(doc: Doc, kind: RigKind, name?: string, id?: string): RigDef {
  const base = { id: id ?? freshId(doc, kind), params: {} as RigParams, ...(name ? { name } : {}) };
  switch (kind) {
    case 'follow':
      return { ...base, type: 'follow', origin: null, handles: [] };
    case 'rest-lattice':
      return { ...base, type: 'rest', structure: 'lattice', origins: [], handles: [] };
    case 'rest-rope':
      return { ...base, type: 'rest', structure: 'rope', origins: [], handles: [] };
    case 'collision-open':
      return { ...base, type: 'collision', closed: false, origins: [], handles: [] };
    case 'collision-closed':
      return { ...base, type: 'collision', closed: true, origins: [], handles: [] };
  }
}

export function addRig(doc: Doc, rig: RigDef): Doc {
  if (doc.rigs.some((r) => r.id === rig.id)) throw new Error(`a rig "${rig.id}" already exists`);
  return { ...doc, rigs: [...doc.rigs, rig] };
}

function mapRig(doc: Doc, id: string, f: (r: RigDef) => RigDef): Doc {
  if (!doc.rigs.some((r) => r.id === id)) throw new Error(`no rig "${id}"`);
  return { ...doc, rigs: doc.rigs.map((r) => (r.id === id ? f(r) : r)) };
}

/** Sets (a number, or null for ∞ return duration) or clears (undefined) rig parameters. */
export function setRigParams(doc: Doc, id: string, patch: Partial<Record<keyof RigParams, number | null | undefined>>): Doc {
  return mapRig(doc, id, (r) => ({ ...r, params: mergeParams(r.params, patch) }));
}

function mergeParams(params: RigParams, patch: Partial<Record<keyof RigParams, number | null | undefined>>): RigParams {
  const out: Record<string, number | null> = { ...(params as Record<string, number | null>) };
  for (const [k, v] of Object.entries(patch)) {
    if (v === undefined) delete out[k];
    else if (v === null && k !== 'followReturnDuration') delete out[k];
    else out[k] = v;
  }
  return out as RigParams;
}

export function renameRig(doc: Doc, id: string, name: string): Doc {
  return mapRig(doc, id, (r) => ({ ...r, name }));
}

export function setRigEnabled(doc: Doc, id: string, enabled: boolean): Doc {
  return mapRig(doc, id, (r) => {
    const { enabled: _e, ...rest } = r;
    return (enabled ? rest : { ...rest, enabled: false }) as RigDef;
  });
}

/** Switches lattice/rope or open/closed. */
export function setRigKind(doc: Doc, id: string, kind: RigKind): Doc {
  return mapRig(doc, id, (r) => {
    if (r.type === 'rest' && (kind === 'rest-lattice' || kind === 'rest-rope')) return { ...r, structure: kind === 'rest-rope' ? 'rope' : 'lattice' };
    if (r.type === 'collision' && (kind === 'collision-open' || kind === 'collision-closed')) return { ...r, closed: kind === 'collision-closed' };
    throw new Error(`a ${r.type} rig cannot become ${kind}`);
  });
}

/**
 * Adds a handle to a rig: as its origin (follow: replaces the origin; rest and collision: one
 * more origin) or as the next response in the chain (click order is chain order). A response
 * gets the rig's tag.
 */
export function addToRig(doc: Doc, rigId: string, handleId: string, asOrigin: boolean): Doc {
  const h = doc.handles.find((x) => x.id === handleId);
  if (!h) throw new Error(`no handle "${handleId}"`);
  const rig = doc.rigs.find((r) => r.id === rigId);
  if (!rig) throw new Error(`no rig "${rigId}"`);
  if (asOrigin) {
    if (h.kind === 'response') throw new Error(`"${h.name ?? h.id}" is a response handle; an origin must be an origin, control or attachment handle`);
    return mapRig(doc, rigId, (r) => (r.type === 'follow' ? { ...r, origin: handleId } : r.origins.includes(handleId) ? r : { ...r, origins: [...r.origins, handleId] }));
  }
  if (h.kind !== 'response') throw new Error(`"${h.name ?? h.id}" is ${h.kind === 'attachment' ? 'an' : 'a'} ${h.kind} handle; only response handles can be moved by a rig (shift-click to use it as the origin)`);
  if (rig.handles.includes(handleId)) return doc;
  const tag = RIG_TAG[rig.type];
  const next = { ...doc, handles: doc.handles.map((x) => (x.id === handleId ? withTag(x, tag) : x)) };
  return mapRig(next, rigId, (r) => ({ ...r, handles: [...r.handles, handleId] }));
}

export function removeFromRig(doc: Doc, rigId: string, handleId: string): Doc {
  return mapRig(doc, rigId, (r) => (r.type === 'follow' ? { ...r, origin: r.origin === handleId ? null : r.origin, handles: r.handles.filter((x) => x !== handleId) } : { ...r, origins: r.origins.filter((x) => x !== handleId), handles: r.handles.filter((x) => x !== handleId) }));
}

/** Adds a new response handle (or origin handle) on a layer and puts it into a rig. */
export function addRigHandle(doc: Doc, rigId: string, layer: string, x: number, y: number, asOrigin: boolean, id?: string): { doc: Doc; id: string } {
  const rig = doc.rigs.find((r) => r.id === rigId);
  if (!rig) throw new Error(`no rig "${rigId}"`);
  const hid = id ?? freshId(doc, asOrigin ? `${rigId}-origin` : `${rigId}-${RIG_TAG[rig.type]}`);
  const handle: HandleDef = asOrigin ? { id: hid, kind: 'origin', layer, x, y } : { id: hid, kind: 'response', layer, x, y, tags: [RIG_TAG[rig.type]] };
  return { doc: addToRig(addHandle(doc, handle), rigId, hid, asOrigin), id: hid };
}

/**
 * Deletes a rig, its group overrides, and (withHandles) the response and origin handles that no
 * other rig uses.
 */
export function deleteRig(doc: Doc, id: string, withHandles = false): Doc {
  const rig = doc.rigs.find((r) => r.id === id);
  if (!rig) return doc;
  const rigs = doc.rigs.filter((r) => r.id !== id);
  const groups = doc.groups.map((g) => {
    if (!(id in g.overrides)) return g;
    const { [id]: _gone, ...overrides } = g.overrides;
    return { ...g, overrides };
  });
  let next: Doc = { ...doc, rigs, groups };
  if (withHandles) {
    const used = new Set(rigs.flatMap(rigHandleIds));
    const own = rigHandleIds(rig);
    const kinds = new Map(doc.handles.map((h) => [h.id, h.kind]));
    next = deleteHandles(next, own.filter((h) => !used.has(h) && (kinds.get(h) === 'response' || kinds.get(h) === 'origin')));
  }
  // Responses keep only the tags of rigs that still use them.
  const tagsInUse = new Map<string, Set<ResponseTag>>();
  for (const r of next.rigs) for (const h of r.handles) (tagsInUse.get(h) ?? tagsInUse.set(h, new Set()).get(h)!).add(RIG_TAG[r.type]);
  const tag = RIG_TAG[rig.type];
  return {
    ...next,
    handles: next.handles.map((h) => (h.kind === 'response' && rig.handles.includes(h.id) && h.tags?.includes(tag) && !tagsInUse.get(h.id)?.has(tag) ? { ...h, tags: h.tags.filter((t) => t !== tag) } : h)),
  };
}

/** Auto-fill: new response handles at the given points (Poisson-disk placement), appended to a rig. */
export function fillRig(doc: Doc, rigId: string, layer: string, points: readonly [number, number][]): Doc {
  let next = doc;
  for (const [x, y] of points) next = addRigHandle(next, rigId, layer, Math.round(x * 10) / 10, Math.round(y * 10) / 10, false).doc;
  return next;
}

// ---------------------------------------------------------------------------------------------
// Groups

export function addGroup(doc: Doc, handles: readonly string[], name?: string, id?: string): { doc: Doc; id: string } {
  const gid = id ?? freshId(doc, 'group');
  const group: HandleGroupDef = { id: gid, handles: [...handles], overrides: {}, ...(name ? { name } : {}) };
  return { doc: { ...doc, groups: [...doc.groups, group] }, id: gid };
}

function mapGroup(doc: Doc, id: string, f: (g: HandleGroupDef) => HandleGroupDef): Doc {
  if (!doc.groups.some((g) => g.id === id)) throw new Error(`no group "${id}"`);
  return { ...doc, groups: doc.groups.map((g) => (g.id === id ? f(g) : g)) };
}

export function renameGroup(doc: Doc, id: string, name: string): Doc {
  return mapGroup(doc, id, (g) => ({ ...g, name }));
}

export function setGroupHandles(doc: Doc, id: string, handles: readonly string[]): Doc {
  return mapGroup(doc, id, (g) => ({ ...g, handles: [...handles] }));
}

/** Sets or clears (undefined) override values for one rig (or "*" for every rig) of a group. */
export function setGroupOverride(doc: Doc, id: string, rig: string, patch: Partial<Record<keyof RigParams, number | null | undefined>>): Doc {
  return mapGroup(doc, id, (g) => {
    const params = mergeParams(g.overrides[rig] ?? {}, patch);
    const overrides = { ...g.overrides };
    if (Object.keys(params).length === 0) delete overrides[rig];
    else overrides[rig] = params;
    return { ...g, overrides };
  });
}

export function deleteGroup(doc: Doc, id: string): Doc {
  return { ...doc, groups: doc.groups.filter((g) => g.id !== id) };
}

// ---------------------------------------------------------------------------------------------
// Forces and emitters

export function setGravity(doc: Doc, gravity: ForcesDef['gravity'] | null): Doc {
  const { gravity: _g, ...rest } = doc.forces;
  return { ...doc, forces: gravity ? { ...rest, gravity } : rest };
}

export function setWind(doc: Doc, wind: ForcesDef['wind'] | null): Doc {
  const { wind: _w, ...rest } = doc.forces;
  return { ...doc, forces: wind ? { ...rest, wind } : rest };
}

export function addEmitter(doc: Doc, emitter: Omit<EmitterDef, 'id'> & { id?: string }): { doc: Doc; id: string } {
  const id = emitter.id ?? freshId(doc, 'emitter');
  return { doc: { ...doc, emitters: [...doc.emitters, { ...emitter, id }] }, id };
}

export function updateEmitter(doc: Doc, id: string, patch: Partial<Omit<EmitterDef, 'id'>>): Doc {
  if (!doc.emitters.some((e) => e.id === id)) throw new Error(`no emitter "${id}"`);
  return {
    ...doc,
    emitters: doc.emitters.map((e) => {
      if (e.id !== id) return e;
      const out: Partial<EmitterDef> = { ...e, ...patch };
      for (const k of Object.keys(patch) as (keyof typeof patch)[]) if (patch[k] === undefined) delete out[k];
      return { ...out, id: e.id } as EmitterDef;
    }),
  };
}

export function deleteEmitter(doc: Doc, id: string): Doc {
  return { ...doc, emitters: doc.emitters.filter((e) => e.id !== id) };
}

export function setSimulation(doc: Doc, patch: Partial<Doc['simulation']>): Doc {
  return { ...doc, simulation: { ...doc.simulation, ...patch } };
}
