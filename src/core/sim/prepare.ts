/**
 * From document to running character, the parts that are expensive and cached: per layer, a
 * mesh from its artwork (handles become vertices) and bounded biharmonic weights for its handles.
 *
 * A layer's deforming handles ("deformers") are, in this order:
 *   primary:   its attachment (or an implicit weld when a child layer has none), then its control
 *              handles, in document order;
 *   secondary: its origin and response handles, in document order.
 *
 * Two weight sets per layer: `full` over all deformers (the deformation that is drawn) and
 * `primary` over the primary deformers alone (the deformation the primary motion alone would
 * give, which places rest-pose references and origins: the paper's "where the response handles
 * would be given the overall deformation induced by the set of control handles"). Origins take
 * their pose from the primary deformation and then pin their region of the drawn deformation to
 * it ("origin handles specify regions that should move only based on the primary motion").
 *
 * `layerJob` (cheap, deterministic) describes the work; `runLayerJob` (build.ts) does it (in a Web
 * Worker in the browser, inline in Node); `assembleCharacter` puts the results together.
 */
import type { CharacterDocument, HandleDef, LayerDef } from '../format/types';
import type { AlphaMask, TriMesh } from '../geometry/types';
import type { WeightMatrix } from '../weights/types';
import type { LayerMeshStats } from '../geometry/layerMesh';
import { bindPoint, type PointBinding } from '../deform/binding';
import { hashStrings, hashBytes } from '../util/hash';

/**
 * Default target edge length (px) of a layer's mesh: fine where handles bend the layer, coarse
 * where it only moves rigidly (one deformer or none), since there density buys nothing.
 */
export const DEFAULT_MESH_SPACING = 12;
export const RIGID_MESH_SPACING = 40;
/** Bump when the mesher or the weights change, so cached geometry is not reused. */
export const GEOMETRY_VERSION = 2;

export interface LayerJob {
  layerId: string;
  originX: number;
  originY: number;
  spacing: number;
  dilate?: number;
  alphaThreshold?: number;
  /** Every handle on the layer, in document order. */
  handleIds: string[];
  points: [number, number][];
  /** Indices into `points`: the primary deformers (attachment first, then controls). */
  primary: number[];
  /** Indices into `points`: the origin and response handles (document order). */
  secondary: number[];
  /** A child layer without an attachment handle gets a weld at the vertex nearest its centroid. */
  implicitWeld: boolean;
}

export interface LayerGeometry {
  layerId: string;
  mesh: TriMesh;
  uv: Float32Array;
  /** Mesh vertex of each handle of the job, same order as `job.handleIds`. */
  pointVertex: Int32Array;
  /** Rest positions of the deformers (primary then secondary), x,y interleaved. */
  deformerRest: Float64Array;
  /** Number of primary deformers, the implicit weld included. */
  primaryCount: number;
  /** Weights over all deformers; null when the layer has none (it stays at rest). */
  full: WeightMatrix | null;
  /** Weights over primary deformers; null when there are none. Same object as `full` when there are no secondary deformers. */
  primary: WeightMatrix | null;
  stats: LayerMeshStats;
  seconds: number;
}

/**
 * The mesh spacing a layer is prepared with: its own `mesh.spacing`, else the default for how it
 * deforms (DEFAULT_MESH_SPACING with two or more deformers, RIGID_MESH_SPACING otherwise).
 */
export function meshSpacing(doc: CharacterDocument, layer: LayerDef): number {
  return layerJob(doc, layer).spacing;
}

function handlesOn(doc: CharacterDocument, layerId: string): HandleDef[] {
  return doc.handles.filter((h) => h.layer === layerId);
}

export function layerJob(doc: CharacterDocument, layer: LayerDef): LayerJob {
  const hs = handlesOn(doc, layer.id);
  const primary: number[] = [];
  const attachment = hs.findIndex((h) => h.kind === 'attachment');
  if (attachment >= 0) primary.push(attachment);
  hs.forEach((h, i) => h.kind === 'control' && primary.push(i));
  const secondary: number[] = [];
  hs.forEach((h, i) => (h.kind === 'response' || h.kind === 'origin') && secondary.push(i));
  const implicitWeld = layer.parent !== null && attachment < 0;
  const deformers = primary.length + secondary.length + (implicitWeld ? 1 : 0);
  return {
    layerId: layer.id,
    originX: layer.x,
    originY: layer.y,
    spacing: layer.mesh?.spacing ?? (deformers >= 2 ? DEFAULT_MESH_SPACING : RIGID_MESH_SPACING),
    ...(layer.mesh?.dilate !== undefined ? { dilate: layer.mesh.dilate } : {}),
    ...(layer.mesh?.alphaThreshold !== undefined ? { alphaThreshold: layer.mesh.alphaThreshold } : {}),
    handleIds: hs.map((h) => h.id),
    points: hs.map((h) => [h.x, h.y]),
    primary,
    secondary,
    implicitWeld,
  };
}

/** Cache key of a layer's geometry: the artwork's bytes and everything in the job. */
export function layerJobKey(job: LayerJob, mask: AlphaMask): string {
  return hashStrings([`v${GEOMETRY_VERSION}`, hashBytes(mask.data), `${mask.width}x${mask.height}`, JSON.stringify(job)]);
}

export class LayerPrepareError extends Error {
  constructor(readonly layerId: string, message: string) {
    super(`layer "${layerId}": ${message}`);
    this.name = 'LayerPrepareError';
  }
}

/** A layer ready to deform: its geometry plus the bindings it needs at run time. */
export interface PreparedLayer {
  def: LayerDef;
  depth: number;
  geometry: LayerGeometry;
  /** Document handle index of each deformer (-1 for the implicit weld). */
  deformerHandles: Int32Array;
  /** Document handle indices of all handles on the layer, and their mesh vertices. */
  handleIndices: Int32Array;
  handleVertices: Int32Array;
  /** The attachment (real or implicit) bound to the parent's mesh, or null for the root. */
  parentBinding: PointBinding | null;
  /** Rest position of the attachment point. */
  attachRest: [number, number] | null;
  attachType: 'hinge' | 'weld' | null;
  parentIndex: number;
}

export interface PreparedCharacter {
  doc: CharacterDocument;
  /** Parents before children. */
  layers: PreparedLayer[];
  layerIndex: Map<string, number>;
  handleIndex: Map<string, number>;
  /** For each document handle: its prepared layer index and its mesh vertex. */
  handleLayer: Int32Array;
  handleVertex: Int32Array;
}

/** Layers ordered parents first (stable by document order within a depth). */
export function treeOrder(doc: CharacterDocument): { layer: LayerDef; depth: number }[] {
  const byParent = new Map<string | null, LayerDef[]>();
  for (const l of doc.layers) {
    const list = byParent.get(l.parent) ?? [];
    list.push(l);
    byParent.set(l.parent, list);
  }
  const out: { layer: LayerDef; depth: number }[] = [];
  const visit = (parent: string | null, depth: number) => {
    for (const l of byParent.get(parent) ?? []) {
      out.push({ layer: l, depth });
      visit(l.id, depth + 1);
    }
  };
  visit(null, 0);
  return out;
}

export function assembleCharacter(doc: CharacterDocument, geometries: Map<string, LayerGeometry>): PreparedCharacter {
  const order = treeOrder(doc);
  const layerIndex = new Map<string, number>();
  order.forEach((o, i) => layerIndex.set(o.layer.id, i));
  const handleIndex = new Map(doc.handles.map((h, i) => [h.id, i]));
  const handleLayer = new Int32Array(doc.handles.length).fill(-1);
  const handleVertex = new Int32Array(doc.handles.length).fill(-1);
  const layers: PreparedLayer[] = order.map(({ layer, depth }, li) => {
    const g = geometries.get(layer.id);
    if (!g) throw new LayerPrepareError(layer.id, 'no geometry was prepared');
    const job = layerJob(doc, layer);
    const handleIndices = Int32Array.from(job.handleIds, (id) => handleIndex.get(id)!);
    handleIndices.forEach((hi, k) => {
      handleLayer[hi] = li;
      handleVertex[hi] = g.pointVertex[k];
    });
    const deformerHandles = Int32Array.from([
      ...(job.implicitWeld ? [-1] : []),
      ...[...job.primary, ...job.secondary].map((k) => handleIndices[k]),
    ]);
    let attachRest: [number, number] | null = null;
    let attachType: 'hinge' | 'weld' | null = null;
    if (layer.parent !== null) {
      const a = job.primary.length > 0 && doc.handles[handleIndices[job.primary[0]]].kind === 'attachment' ? doc.handles[handleIndices[job.primary[0]]] : null;
      attachRest = a ? [a.x, a.y] : [g.deformerRest[0], g.deformerRest[1]];
      attachType = a ? (a.attach ?? 'weld') : 'weld';
    }
    return {
      def: layer,
      depth,
      geometry: g,
      deformerHandles,
      handleIndices,
      handleVertices: Int32Array.from(job.handleIds, (_, k) => g.pointVertex[k]),
      parentBinding: null,
      attachRest,
      attachType,
      parentIndex: layer.parent === null ? -1 : layerIndex.get(layer.parent)!,
    };
  });
  for (const l of layers) {
    if (l.parentIndex >= 0 && l.attachRest) {
      l.parentBinding = bindPoint(layers[l.parentIndex].geometry.mesh, l.attachRest[0], l.attachRest[1]);
    }
  }
  return { doc, layers, layerIndex, handleIndex, handleLayer, handleVertex };
}

