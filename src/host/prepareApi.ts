/**
 * The prepare worker's protocol (src/worker/prepare.worker.ts implements it; the loaders call it
 * through Comlink). Here, below the worker, so that its callers need not import the worker module.
 */
import type { LayerGeometry, LayerJob } from '../core/sim/prepare';

export interface PrepareResult {
  geometry: LayerGeometry;
  /** Came from the IndexedDB cache rather than being computed. */
  cached: boolean;
  key: string;
}

/** A problem with the layer (LayerPrepareError as data: Comlink would keep only its message). */
export interface PrepareRefused {
  refused: { detail: string; where: { field?: string; handleId?: string } };
}

export interface PrepareWorkerApi {
  /** Stops every job asked for before this call that has not started its work yet. */
  cancel(): void;
  /**
   * Meshes a layer's alpha mask (the PNG's bytes) and computes its weights, or reads them from the
   * cache. `onProgress(0)` is called when the job's work starts (it can no longer be cancelled
   * but by terminating the worker). A problem with the layer is returned, not thrown.
   */
  prepareLayer(job: LayerJob, png: Uint8Array, onProgress?: (fraction: number) => void): Promise<PrepareResult | PrepareRefused>;
}
