/**
 * Web Worker: meshes and bounded biharmonic weights for one layer at a time, off the main
 * thread, with progress, and cached in IndexedDB (keyed by the artwork and the handles) so a
 * reload does not recompute.
 */
import * as Comlink from 'comlink';
import { decodeAlphaMask } from '../core/geometry/png';
import { layerJobKey, type LayerGeometry, type LayerJob } from '../core/sim/prepare';
import { runLayerJob } from '../core/sim/build';
import { cacheGet, cachePut } from '../io/cache';
import type { PrepareResult, PrepareWorkerApi } from '../io/prepareApi';

const api: PrepareWorkerApi = {
  async prepareLayer(job: LayerJob, png: Uint8Array, onProgress?: (fraction: number) => void): Promise<PrepareResult> {
    const mask = decodeAlphaMask(png);
    const key = layerJobKey(job, mask);
    const hit = await cacheGet<LayerGeometry>(key);
    if (hit) return Comlink.transfer({ geometry: hit, cached: true, key }, transferables(hit));
    const geometry = runLayerJob(mask, job, onProgress ? (f) => void onProgress(f) : undefined);
    await cachePut(key, geometry);
    return Comlink.transfer({ geometry, cached: false, key }, transferables(geometry));
  },
};

function transferables(g: LayerGeometry): Transferable[] {
  const set = new Set<ArrayBufferLike>([g.mesh.vertices.buffer, g.mesh.triangles.buffer, g.uv.buffer, g.pointVertex.buffer, g.deformerRest.buffer]);
  if (g.full) set.add(g.full.weights.buffer);
  if (g.primary) set.add(g.primary.weights.buffer);
  return [...set] as Transferable[];
}

Comlink.expose(api);
