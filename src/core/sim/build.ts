/**
 * Doing a layer's job (prepare.ts): mesh the artwork with the handles as vertices, then bounded
 * biharmonic weights for its deformers. Pure computation; runs in the prepare worker or in Node.
 */
import type { CharacterDocument } from '../format/types';
import type { AlphaMask, TriMesh } from '../geometry/types';
import type { WeightMatrix } from '../weights/types';
import { buildLayerMesh } from '../geometry/layerMesh';
import { computeBBW } from '../weights/bbw';
import { layerJobKey, LayerPrepareError, PrepareCancelled, throwIfAborted, type LayerGeometry, type LayerJob, type PrepareSignal, type PreparedCharacter } from './prepare';
import { prepareLayers, runSync, type CheckedImage, type GeometrySource } from './load';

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
 * A layer's geometry computed here and now (Node and tests; the browser's comes from the prepare
 * worker): `cache` (keyed by layerJobKey) reuses geometry of layers whose artwork and job did not
 * change; `signal` stops it, which refuses the document naming the layer it stopped at.
 */
export function inlineGeometry(signal?: PrepareSignal, cache?: Map<string, LayerGeometry>): GeometrySource<unknown, AlphaMask> {
  return (layer, job, _image, mask) => {
    const key = cache ? layerJobKey(job, mask) : '';
    const hit = cache?.get(key);
    if (hit) return { geometry: hit, cached: true };
    let geometry;
    try {
      geometry = runLayerJob(mask, job, undefined, signal);
    } catch (e) {
      // Stopped (a time budget, a cancel): say at which layer.
      if (e instanceof PrepareCancelled) throw new LayerPrepareError(layer.id, `${e.message} while preparing this layer`);
      throw e;
    }
    cache?.set(key, geometry);
    return { geometry, cached: false };
  };
}

/**
 * Every layer prepared inline from its decoded mask (load.ts, steps 4–5). A layer that cannot be
 * prepared refuses the document with a ValidationError naming its JSON path (prepareRefusal).
 */
export function prepareCharacter(doc: CharacterDocument, masks: Map<string, AlphaMask>, signal?: PrepareSignal, cache?: Map<string, LayerGeometry>): PreparedCharacter {
  const images = new Map<string, CheckedImage<unknown, AlphaMask>>([...masks].map(([id, mask]) => [id, { image: mask, decoded: mask }]));
  return runSync(prepareLayers(doc, images, inlineGeometry(signal, cache))).prepared;
}
