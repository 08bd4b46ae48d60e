/**
 * Doing a layer's job (prepare.ts): mesh the artwork with the handles as vertices, then bounded
 * biharmonic weights for its deformers. Pure computation; runs in the prepare worker or in Node.
 */
import type { CharacterDocument } from '../format/types';
import type { AlphaMask, TriMesh } from '../geometry/types';
import type { WeightMatrix } from '../weights/types';
import { buildLayerMesh } from '../geometry/layerMesh';
import { computeBBW } from '../weights/bbw';
import { assembleCharacter, layerJob, layerJobKey, LayerPrepareError, PrepareCancelled, prepareRefusal, throwIfAborted, type LayerGeometry, type LayerJob, type PrepareSignal, type PreparedCharacter } from './prepare';

function nearestVertex(mesh: TriMesh, x: number, y: number): number {
  let best = 0, bd = Infinity;
  const V = mesh.vertices;
  for (let v = 0; v < V.length / 2; v++) {
    const d = (V[2 * v] - x) ** 2 + (V[2 * v + 1] - y) ** 2;
    if (d < bd) { bd = d; best = v; }
  }
  return best;
}

function meshCentroid(mesh: TriMesh): [number, number] {
  const V = mesh.vertices;
  let x = 0, y = 0;
  const n = V.length / 2;
  for (let v = 0; v < n; v++) { x += V[2 * v]; y += V[2 * v + 1]; }
  return [x / n, y / n];
}

function ones(vertexCount: number): WeightMatrix {
  return { vertexCount, handleCount: 1, weights: new Float32Array(vertexCount).fill(1) };
}

function weightsFor(mesh: TriMesh, vertices: number[], progress?: (f: number) => void, signal?: PrepareSignal): WeightMatrix | null {
  const n = mesh.vertices.length / 2;
  if (vertices.length === 0) return null;
  if (vertices.length === 1) return ones(n);
  const r = computeBBW(mesh, vertices, {
    onProgress: (d, t) => {
      throwIfAborted(signal);
      progress?.(d / t);
    },
  });
  return { vertexCount: r.vertexCount, handleCount: r.handleCount, weights: r.weights };
}

/** `signal` is checked between steps and after each handle's weights: setting it stops the job (PrepareCancelled). */
export function runLayerJob(mask: AlphaMask, job: LayerJob, onProgress?: (fraction: number) => void, signal?: PrepareSignal): LayerGeometry {
  const t0 = typeof performance !== 'undefined' ? performance.now() : Date.now();
  throwIfAborted(signal);
  let built;
  try {
    built = buildLayerMesh(mask, {
      originX: job.originX,
      originY: job.originY,
      spacing: job.spacing,
      ...(job.dilate !== undefined ? { dilate: job.dilate } : {}),
      ...(job.alphaThreshold !== undefined ? { alphaThreshold: job.alphaThreshold } : {}),
      points: job.points,
    });
  } catch (e) {
    throw new LayerPrepareError(job.layerId, (e as Error).message);
  }
  const { mesh, uv, pointVertex, stats } = built;
  const deformerVertex: number[] = [];
  const deformerRest: number[] = [];
  const labels: string[] = [];
  if (job.implicitWeld) {
    const [cx, cy] = meshCentroid(mesh);
    const v = nearestVertex(mesh, cx, cy);
    deformerVertex.push(v);
    deformerRest.push(mesh.vertices[2 * v], mesh.vertices[2 * v + 1]);
    labels.push('the implicit weld at the layer centre');
  }
  for (const i of [...job.primary, ...job.secondary]) {
    const v = pointVertex[i];
    const clash = deformerVertex.indexOf(v);
    if (clash >= 0) {
      throw new LayerPrepareError(job.layerId, `handle "${job.handleIds[i]}" falls on the same mesh vertex as ${labels[clash]}; move them apart or use a denser mesh`, { handleId: job.handleIds[i] });
    }
    deformerVertex.push(v);
    deformerRest.push(job.points[i][0], job.points[i][1]);
    labels.push(`handle "${job.handleIds[i]}"`);
  }
  const primaryCount = job.primary.length + (job.implicitWeld ? 1 : 0);
  const hasSecondary = job.secondary.length > 0;
  const split = hasSecondary && primaryCount >= 2;
  throwIfAborted(signal);
  const full = weightsFor(mesh, deformerVertex, onProgress ? (f) => onProgress(split ? f / 2 : f) : undefined, signal);
  const primary = !hasSecondary ? full : weightsFor(mesh, deformerVertex.slice(0, primaryCount), onProgress ? (f) => onProgress(0.5 + f / 2) : undefined, signal);
  onProgress?.(1);
  const t1 = typeof performance !== 'undefined' ? performance.now() : Date.now();
  return {
    layerId: job.layerId,
    mesh,
    uv,
    pointVertex,
    deformerRest: new Float64Array(deformerRest),
    primaryCount,
    full,
    primary,
    stats,
    seconds: (t1 - t0) / 1000,
  };
}

/**
 * Convenience for Node and tests: prepares every layer inline. A layer that cannot be prepared
 * refuses the document with a ValidationError naming its JSON path (prepareRefusal). `cache`
 * (keyed by layerJobKey) reuses geometry of layers whose artwork and job did not change.
 */
export function prepareCharacter(doc: CharacterDocument, masks: Map<string, AlphaMask>, signal?: PrepareSignal, cache?: Map<string, LayerGeometry>): PreparedCharacter {
  const geometries = new Map<string, LayerGeometry>();
  let current = doc.layers[0]?.id ?? '';
  try {
    for (const layer of doc.layers) {
      current = layer.id;
      const mask = masks.get(layer.id);
      if (!mask) throw new LayerPrepareError(layer.id, `no image was loaded for ${JSON.stringify(layer.image.slice(0, 60))}`, { field: 'image' });
      const job = layerJob(doc, layer);
      const key = cache ? layerJobKey(job, mask) : '';
      const geometry = cache?.get(key) ?? runLayerJob(mask, job, undefined, signal);
      cache?.set(key, geometry);
      geometries.set(layer.id, geometry);
    }
    return assembleCharacter(doc, geometries);
  } catch (e) {
    if (e instanceof LayerPrepareError) throw prepareRefusal(doc, [e]);
    // Stopped (a time budget, a cancel): say at which layer.
    if (e instanceof PrepareCancelled) throw prepareRefusal(doc, [new LayerPrepareError(current, `${e.message} while preparing this layer`)]);
    throw e;
  }
}
