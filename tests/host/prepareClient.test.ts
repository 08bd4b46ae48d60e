/**
 * The app's prepare-worker client: a problem with a layer keeps its field (Comlink alone would
 * keep only the message), a queued job is cancelled through the worker's cancel(), a running one
 * by terminating the worker, and the next job runs on a new worker. The "worker" here is the
 * protocol exposed on a MessageChannel port.
 */
import * as Comlink from 'comlink';
import { afterEach, describe, expect, it } from 'vitest';
import { LayerPrepareError, PrepareCancelled, type LayerJob } from '../../src/core/sim/prepare';
import type { PrepareRefused, PrepareResult, PrepareWorkerApi } from '../../src/host/prepareApi';
import { PrepareClient, type PrepareEndpoint } from '../../src/host/prepareClient';

const job = (layerId: string) => ({ layerId }) as unknown as LayerJob;

/** A fake worker: `behave` decides what each job does; records cancels and terminations. */
function fakeWorkers(behave: (layerId: string, onProgress?: (f: number) => void) => Promise<PrepareResult | PrepareRefused>) {
  const log = { spawned: 0, terminated: 0, cancels: 0 };
  const ports: MessagePort[] = [];
  const spawn = (): PrepareEndpoint => {
    const { port1, port2 } = new MessageChannel();
    ports.push(port1, port2);
    const api: PrepareWorkerApi = {
      cancel: () => void log.cancels++,
      prepareLayer: (j, _png, onProgress) => behave(j.layerId, onProgress),
    };
    Comlink.expose(api, port2);
    log.spawned++;
    return {
      endpoint: port1,
      terminate: () => {
        log.terminated++;
        port1.close();
        port2.close();
      },
    };
  };
  return { log, spawn, close: () => ports.forEach((p) => p.close()) };
}

const done = (layerId: string): PrepareResult => ({ geometry: { layerId } as never, cached: false, key: layerId });

let cleanup: (() => void) | null = null;
afterEach(() => cleanup?.());

describe('PrepareClient', () => {
  it('returns a layer problem as a LayerPrepareError with its field', async () => {
    const w = fakeWorkers(async () => ({ refused: { detail: 'not a PNG file', where: { field: 'image' } } }));
    cleanup = w.close;
    const client = new PrepareClient(w.spawn);
    const e = await client.prepareLayer(job('arm'), new Uint8Array(4)).catch((x: unknown) => x);
    expect(e).toBeInstanceOf(LayerPrepareError);
    expect((e as LayerPrepareError).layerId).toBe('arm');
    expect((e as LayerPrepareError).where).toEqual({ field: 'image' });
    expect((e as LayerPrepareError).detail).toBe('not a PNG file');
  });

  it('cancels a queued job through the worker, and a running one by restarting the worker', async () => {
    let release: (() => void) | null = null;
    const w = fakeWorkers((layerId, onProgress) => {
      if (layerId === 'queued') return new Promise(() => {}); // never starts (waits behind another job)
      void onProgress?.(0); // started
      if (layerId === 'slow') return new Promise(() => {}); // a long solve
      return new Promise((r) => (release = () => r(done(layerId))));
    });
    cleanup = w.close;
    const client = new PrepareClient(w.spawn);

    const queued = client.prepareLayer(job('queued'), new Uint8Array(4)).catch((x: unknown) => x);
    await new Promise((r) => setTimeout(r, 20));
    client.cancel();
    expect(await queued).toBeInstanceOf(PrepareCancelled);
    await new Promise((r) => setTimeout(r, 20));
    expect(w.log).toEqual({ spawned: 1, terminated: 0, cancels: 1 });

    let progress = -1;
    const slow = client.prepareLayer(job('slow'), new Uint8Array(4), (f) => (progress = f)).catch((x: unknown) => x);
    await new Promise((r) => setTimeout(r, 20));
    expect(progress).toBe(0);
    client.cancel();
    expect(await slow).toBeInstanceOf(PrepareCancelled);
    expect(w.log.terminated).toBe(1);
    expect(client.pending).toBe(0);

    // The next job runs on a new worker and finishes.
    const next = client.prepareLayer(job('next'), new Uint8Array(4));
    await new Promise((r) => setTimeout(r, 20));
    expect(w.log.spawned).toBe(2);
    release!();
    expect((await next).key).toBe('next');
  });
});
