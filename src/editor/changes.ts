/**
 * How much of the running character an edit invalidates, cheapest first:
 *  - `params`: only rig parameters changed: `RigSystem.updateRigs` on the next frame;
 *  - `rigs`: rigs, tags, groups, forces or emitters changed: rebuild the rig system only;
 *  - `layers`: these layers' meshes and weights must be recomputed (in the worker);
 *  - `display`: layer visibility, opacity, blend or order: the stage only.
 */
import type { CharacterDocument, LayerDef } from '../core/format/types';
import { layerJob } from '../core/sim/prepare';

export interface ChangeSet {
  display: boolean;
  params: boolean;
  rigs: boolean;
  /** Layers whose geometry (mesh + weights) must be rebuilt. */
  layers: string[];
  /** The assembled character (tree, handles) differs: a new Simulation is needed. */
  structure: boolean;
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

export function changes(prev: CharacterDocument | null, next: CharacterDocument): ChangeSet {
  if (!prev) return { display: true, params: true, rigs: true, layers: next.layers.map((l) => l.id), structure: true };
  const prevKeys = new Map(prev.layers.map((l) => [l.id, layerKey(prev, l)]));
  const layers = next.layers.filter((l) => prevKeys.get(l.id) !== layerKey(next, l)).map((l) => l.id);
  const structure = layers.length > 0 || structureKey(prev) !== structureKey(next);
  const rigs = structure || rigStructureKey(prev) !== rigStructureKey(next);
  const params = JSON.stringify(prev.rigs.map((r) => r.params)) !== JSON.stringify(next.rigs.map((r) => r.params));
  return { display: displayKey(prev) !== displayKey(next), params, rigs, layers, structure };
}
