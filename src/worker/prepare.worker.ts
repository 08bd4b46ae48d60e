/**
 * Web Worker: meshes and bounded biharmonic weights for one layer at a time, off the main
 * thread, with progress, and cached in IndexedDB (keyed by the artwork and the handles) so a
 * reload does not recompute.
 */
import * as Comlink from 'comlink';
import { decodeAlphaMask } from '../core/geometry/png';
import { imageBudgetProblem, layerJobKey, LayerPrepareError, PrepareCancelled, pngSize, type LayerGeometry, type LayerJob, type PrepareSignal } from '../core/sim/prepare';
import { runLayerJob } from '../core/sim/build';
import { cacheGet, cachePut } from '../host/cache';
import type { PrepareRefused, PrepareResult, PrepareWorkerApi } from '../host/prepareApi';

/**
 * Cancellation: `cancel()` stops every job asked for before it. A job yields to the message
 * queue once before its work starts, so jobs queued behind the running one see the cancel and
 * stop (PrepareCancelled) without meshing or solving. The running job is synchronous: to stop it
 * mid-solve the app terminates the worker.
 */
let generation = 0;

const api: PrepareWorkerApi = {
  cancel(): void {
    generation++;
  },
  async prepareLayer(job: LayerJob, png: Uint8Array, onProgress?: (fraction: number) => void): Promise<PrepareResult | PrepareRefused> {
    try {
      return await prepare(job, png, onProgress);
    } catch (e) {
      if (e instanceof LayerPrepareError) return { refused: { detail: e.detail, where: e.where } };
      throw e;
    }
  },
};

async function prepare(job: LayerJob, png: Uint8Array, onProgress?: (fraction: number) => void): Promise<PrepareResult> {
  const mine = generation;
  const signal: PrepareSignal = {
    get aborted() {
      return generation !== mine;
    },
  };
  await new Promise((resolve) => setTimeout(resolve, 0)); // let a queued cancel() through
  if (signal.aborted) throw new PrepareCancelled();
  void onProgress?.(0); // started: from here only terminating the worker stops it
  // Budgets before work: a PNG whose header asks for too many pixels is not decoded.
  let size;
  try {
    size = pngSize(png);
  } catch (e) {
    throw new LayerPrepareError(job.layerId, (e as Error).message, { field: 'image' });
  }
  const tooBig = imageBudgetProblem(size.width, size.height);
  if (tooBig) throw new LayerPrepareError(job.layerId, tooBig, { field: 'image' });
  let mask;
  try {
    mask = decodeAlphaMask(png);
  } catch (e) {
    throw new LayerPrepareError(job.layerId, (e as Error).message, { field: 'image' });
  }
  const key = layerJobKey(job, mask);
  const hit = await cacheGet<LayerGeometry>(key);
  if (hit) return Comlink.transfer({ geometry: hit, cached: true, key }, transferables(hit));
  const geometry = runLayerJob(mask, job, onProgress ? (f) => void onProgress(f) : undefined, signal);
  await cachePut(key, geometry);
  return Comlink.transfer({ geometry, cached: false, key }, transferables(geometry));
}

function transferables(g: LayerGeometry): Transferable[] {
  const set = new Set<ArrayBufferLike>([g.mesh.vertices.buffer, g.mesh.triangles.buffer, g.uv.buffer, g.pointVertex.buffer, g.deformerRest.buffer]);
  if (g.full) set.add(g.full.weights.buffer);
  if (g.primary) set.add(g.primary.weights.buffer);
  return [...set] as Transferable[];
}

Comlink.expose(api);
