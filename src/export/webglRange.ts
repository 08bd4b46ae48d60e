/**
 * One export range drawn by Pixi's WebGL on an OffscreenCanvas in an export worker (drawWith
 * 'webgl'); the worker imports this only then, so a worker drawing on the CPU loads no Pixi.
 */
import { DOMAdapter, Texture, WebWorkerAdapter } from 'pixi.js';
import { Stage } from '../render/stage';
import type { TakeReplay } from '../core/take/replay';
import { NO_WORKER_WEBGL, captureFor, encodeGifRange, encodeVideoRange, type EncodedRange, type OpenEncoder, type RangeRequest, type RangeTiming } from './encode';
import { clearedBackgroundRenderer, dressExportStage, frameDrawer, pixelReader } from './offscreen';

DOMAdapter.set(WebWorkerAdapter);

export async function rangeOnWebgl(req: RangeRequest, images: Map<string, ImageBitmap>, replay: TakeReplay, t0: number, tick: () => void, setup: Partial<RangeTiming>, encoder: OpenEncoder | null): Promise<EncodedRange> {
  const range = req.job.kind === 'video' ? req.job.video.range : req.job.gif.range;
  const canvas = new OffscreenCanvas(req.width, req.height);
  let stage: Stage;
  try {
    stage = await Stage.createOffscreen(canvas, { preserveDrawingBuffer: true });
  } catch (e) {
    const err = new Error(`export worker: no WebGL on an OffscreenCanvas here (${(e as Error).message})`);
    err.name = NO_WORKER_WEBGL;
    throw err;
  }
  try {
    const x0 = performance.now();
    const textures = new Map([...images].map(([id, bitmap]) => [id, Texture.from(bitmap)]));
    dressExportStage(stage, replay.sim, textures, req.width, req.height, req.background);
    stage.swaps = replay.swaps;
    const x1 = performance.now();
    // Simulate up to the range's first frame (nothing drawn before it).
    replay.seek(req.schedule[range.from]);
    setup.texturesMs = x1 - x0;
    setup.seekMs = performance.now() - x1;
    const render = clearedBackgroundRenderer(stage, canvas, replay.sim, req.width, req.height, req.background);
    const draw = frameDrawer(replay, req.schedule, () => {
      render();
      return canvas;
    });
    const setupMs = performance.now() - t0;
    const result = req.job.kind === 'video' ? await encodeVideoRange(req.job.video, draw, captureFor(req.job.video.choice, canvas, req.width, req.height), () => false, tick, encoder ?? undefined) : await encodeGifRange(req.job.gif, draw, pixelReader(canvas, req.width, req.height), () => false, tick);
    Object.assign(result.timing, setup, { setupMs });
    return result;
  } finally {
    stage.destroy();
  }
}
