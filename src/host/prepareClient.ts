/**
 * The app's side of the prepare worker: one job at a time through Comlink, with cancellation.
 * `cancel()` stops what was asked for: jobs still queued in the worker are told to stop (the
 * worker's `cancel()`, they reject with PrepareCancelled); a job whose work has started (the
 * worker reports progress 0 when it starts) cannot be interrupted, so the worker is terminated
 * and a new one is started for the next job. Either way the caller's promise rejects with
 * PrepareCancelled at once. Problems with the layer come back as LayerPrepareError, with the
 * field or handle at fault (Comlink keeps only an error's message, so the worker sends them as data).
 */
import * as Comlink from 'comlink';
import { LayerPrepareError, PrepareCancelled, type LayerJob } from '../core/sim/prepare';
import type { PrepareResult, PrepareWorkerApi } from './prepareApi';

/** What the client needs of a worker: a Comlink endpoint and a way to stop it. */
export interface PrepareEndpoint {
  endpoint: Comlink.Endpoint;
  terminate(): void;
}

interface Job {
  started: boolean;
  stop: (e: Error) => void;
}

export class PrepareClient {
  private current: { remote: Comlink.Remote<PrepareWorkerApi>; handle: PrepareEndpoint } | null = null;
  private readonly jobs = new Set<Job>();
  /** Workers started so far (a cancel of a running job starts a new one). */
  started = 0;

  constructor(private readonly spawn: () => PrepareEndpoint) {}

  private worker(): Comlink.Remote<PrepareWorkerApi> {
    if (!this.current) {
      const handle = this.spawn();
      this.started++;
      this.current = { remote: Comlink.wrap<PrepareWorkerApi>(handle.endpoint), handle };
    }
    return this.current.remote;
  }

  /** Jobs asked for and not finished. */
  get pending(): number {
    return this.jobs.size;
  }

  prepareLayer(job: LayerJob, png: Uint8Array, onProgress?: (fraction: number) => void): Promise<PrepareResult> {
    const remote = this.worker();
    return new Promise<PrepareResult>((resolve, reject) => {
      const mine: Job = { started: false, stop: reject };
      this.jobs.add(mine);
      const progress = Comlink.proxy((f: number) => {
        mine.started = true;
        if (this.jobs.has(mine)) onProgress?.(f);
      });
      remote.prepareLayer(job, png, progress).then(
        (r) => {
          if (!this.jobs.delete(mine)) return;
          if ('refused' in r) reject(new LayerPrepareError(job.layerId, r.refused.detail, r.refused.where));
          else resolve(r);
        },
        (e: Error) => {
          if (!this.jobs.delete(mine)) return;
          reject(e.name === 'PrepareCancelled' ? new PrepareCancelled(e.message) : e);
        },
      );
    });
  }

  /** Stops every job asked for so far (see the module comment); the next job runs normally. */
  cancel(): void {
    if (!this.current || this.jobs.size === 0) return;
    const running = [...this.jobs].some((j) => j.started);
    for (const j of this.jobs) j.stop(new PrepareCancelled());
    this.jobs.clear();
    if (running) {
      this.current.handle.terminate();
      this.current = null;
    } else void this.current.remote.cancel();
  }

  /** Stops the worker for good (the next job would start a new one). */
  close(): void {
    this.cancel();
    this.current?.handle.terminate();
    this.current = null;
  }
}

/** The browser's prepare worker. */
export function browserPrepareWorker(name: string): () => PrepareEndpoint {
  return () => {
    const w = new Worker(new URL('../worker/prepare.worker.ts', import.meta.url), { type: 'module', name });
    return { endpoint: w, terminate: () => w.terminate() };
  };
}
