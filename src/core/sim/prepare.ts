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
import { ValidationError } from '../format/check';
import { LIMITS, layerVertexEstimate, quote } from '../format/limits';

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

/** The artwork part of a geometry cache key (every key of that artwork starts with it and "/"). */
export function artworkKey(mask: AlphaMask): string {
  return hashStrings([hashBytes(mask.data), `${mask.width}x${mask.height}`]);
}

/** Cache key of a layer's geometry: `<artworkKey>/<hash of the version and everything in the job>`. */
export function layerJobKey(job: LayerJob, mask: AlphaMask): string {
  return `${artworkKey(mask)}/${hashStrings([`v${GEOMETRY_VERSION}`, JSON.stringify(job)])}`;
}

/**
 * A problem found while preparing a layer (its image, its mesh, its handles). `field` is the
 * layer's field at fault (`image`, `mesh.spacing`), `handleId` a handle at fault; `prepareRefusal`
 * turns it into a refusal with the JSON path, like the validator's.
 */
export class LayerPrepareError extends Error {
  constructor(readonly layerId: string, readonly detail: string, readonly where: { field?: string; handleId?: string } = {}) {
    super(`layer "${layerId}": ${detail}`);
    this.name = 'LayerPrepareError';
  }
}

/** Preparation stopped on request (the app's Cancel, or a time budget). */
export class PrepareCancelled extends Error {
  constructor(reason = 'preparation was cancelled') {
    super(reason);
    this.name = 'PrepareCancelled';
  }
}

/** Checked between the steps of a layer's preparation; set `aborted` to stop it. */
export interface PrepareSignal {
  aborted: boolean;
  reason?: string;
}

export function throwIfAborted(signal: PrepareSignal | undefined): void {
  if (signal?.aborted) throw new PrepareCancelled(signal.reason);
}

/** The JSON path of what a preparation problem is about. */
export function preparePath(doc: CharacterDocument, e: LayerPrepareError): string {
  if (e.where.handleId !== undefined) {
    const h = doc.handles.findIndex((x) => x.id === e.where.handleId);
    if (h >= 0) return `handles[${h}]`;
  }
  const i = doc.layers.findIndex((l) => l.id === e.layerId);
  const base = i >= 0 ? `layers[${i}]` : 'layers';
  return e.where.field ? `${base}.${e.where.field}` : base;
}

/** Preparation problems as a refusal of the document, each with its JSON path. */
export function prepareRefusal(doc: CharacterDocument, errors: LayerPrepareError[]): ValidationError {
  return new ValidationError('Character document', errors.map((e) => ({ path: preparePath(doc, e), message: `layer ${quote(e.layerId)}: ${e.detail}` })));
}

/** Width and height from a PNG's header (IHDR), without decoding it; throws for what is not a PNG. */
export function pngSize(bytes: Uint8Array): { width: number; height: number } {
  const sig = [137, 80, 78, 71, 13, 10, 26, 10];
  if (bytes.length < 8 || sig.some((b, i) => bytes[i] !== b)) throw new Error('not a PNG file');
  if (bytes.length < 24 || String.fromCharCode(bytes[12], bytes[13], bytes[14], bytes[15]) !== 'IHDR') throw new Error('corrupt PNG (no header chunk)');
  const u32 = (o: number) => ((bytes[o] << 24) >>> 0) + (bytes[o + 1] << 16) + (bytes[o + 2] << 8) + bytes[o + 3];
  const width = u32(16), height = u32(20);
  if (width === 0 || height === 0) throw new Error(`corrupt PNG (size ${width}×${height})`);
  return { width, height };
}

/** Why an image of this size is refused (LIMITS.imageSide, LIMITS.imagePixels), or null. */
export function imageBudgetProblem(width: number, height: number): string | null {
  if (width <= LIMITS.imageSide && height <= LIMITS.imageSide && width * height <= LIMITS.imagePixels) return null;
  return `the image is ${width}×${height} px; at most ${LIMITS.imageSide} px a side and ${LIMITS.imagePixels / (1024 * 1024)} M pixels`;
}

/**
 * Budgets checked before any meshing or solving (docs/character-format.md, "Limits"): each image's
 * sides and pixel count, and the mesh vertices the layers ask for (image area over the spacing;
 * a spacing the document sets explicitly must stay within the per-layer budget, a default one is
 * coarsened by the mesher). `sizes` has each layer's image size, from `pngSize`.
 */
export function checkPrepareBudget(doc: CharacterDocument, sizes: Map<string, { width: number; height: number }>): LayerPrepareError[] {
  const out: LayerPrepareError[] = [];
  let total = 0;
  let pixels = 0;
  for (const layer of doc.layers) {
    const size = sizes.get(layer.id);
    if (!size) continue;
    const { width, height } = size;
    const tooBig = imageBudgetProblem(width, height);
    if (tooBig) {
      out.push(new LayerPrepareError(layer.id, tooBig, { field: 'image' }));
      continue;
    }
    const before = pixels;
    pixels += width * height;
    if (pixels > LIMITS.characterPixels && before <= LIMITS.characterPixels) {
      out.push(new LayerPrepareError(layer.id, `the layer images up to this one hold ${(pixels / 1048576).toFixed(1)} M pixels; at most ${LIMITS.characterPixels / 1048576} M in all`, { field: 'image' }));
    }
    const job = layerJob(doc, layer);
    // A spacing coarser than half the layer's smaller side gives no mesh worth having, and the
    // mesher retries (dilating) for a long time to find one.
    const coarsest = Math.max(2, Math.floor(Math.min(width, height) / 2));
    if (layer.mesh?.spacing !== undefined && job.spacing > coarsest) {
      out.push(new LayerPrepareError(layer.id, `a mesh spacing of ${job.spacing} px is coarser than the ${width}×${height} px image allows; at most ${coarsest} px (half its smaller side)`, { field: 'mesh.spacing' }));
      continue;
    }
    const estimate = layerVertexEstimate(width, height, job.spacing, job.dilate ?? 0);
    if (layer.mesh?.spacing !== undefined && estimate > LIMITS.layerVertices) {
      let s = Math.ceil(job.spacing);
      while (layerVertexEstimate(width, height, s, job.dilate ?? 0) > LIMITS.layerVertices) s++;
      out.push(new LayerPrepareError(layer.id, `a mesh spacing of ${job.spacing} px on a ${width}×${height} px image asks for up to ${estimate} vertices; at most ${LIMITS.layerVertices} per layer (use a spacing of ${s} px or more)`, { field: 'mesh.spacing' }));
      continue;
    }
    total += Math.min(estimate, LIMITS.layerVertices);
  }
  if (out.length === 0 && total > LIMITS.totalVertices && doc.layers.length > 0) {
    out.push(new LayerPrepareError(doc.layers[doc.layers.length - 1].id, `the layers ask for up to ${total} mesh vertices in all; at most ${LIMITS.totalVertices} per character (use fewer or smaller layers, or a coarser mesh spacing)`));
  }
  return out;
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

/**
 * Layers ordered parents first: depth-first, children in document order (an explicit stack, no
 * recursion, so a deep chain of layers cannot overflow the call stack).
 */
export function treeOrder(doc: CharacterDocument): { layer: LayerDef; depth: number }[] {
  const byParent = new Map<string | null, LayerDef[]>();
  for (const l of doc.layers) {
    const list = byParent.get(l.parent) ?? [];
    list.push(l);
    byParent.set(l.parent, list);
  }
  const out: { layer: LayerDef; depth: number }[] = [];
  const stack: { layer: LayerDef; depth: number }[] = [];
  const pushChildren = (parent: string | null, depth: number) => {
    const children = byParent.get(parent) ?? [];
    for (let i = children.length - 1; i >= 0; i--) stack.push({ layer: children[i], depth });
  };
  pushChildren(null, 0);
  while (stack.length > 0) {
    const top = stack.pop()!;
    out.push(top);
    pushChildren(top.layer.id, top.depth + 1);
  }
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

