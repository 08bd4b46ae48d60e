/**
 * One export range drawn by Pixi's WebGL on an OffscreenCanvas in an export worker (drawWith
 * 'webgl'); the worker imports this only then, so a worker drawing on the CPU loads no Pixi.
 */
import { DOMAdapter, Texture, WebWorkerAdapter } from 'pixi.js';
import { Stage } from '../render/stage';
import type { TakeReplay } from '../core/take/replay';
import { NO_WORKER_WEBGL, captureFor, encodeGifRange, encodeVideoRange, type EncodedRange, type RangeRequest } from './encode';
import { clearedBackgroundRenderer, dressExportStage, frameDrawer, pixelReader } from './offscreen';

DOMAdapter.set(WebWorkerAdapter);

export async function rangeOnWebgl(req: RangeRequest, replay: TakeReplay, t0: number, onFrame: () => void): Promise<EncodedRange> {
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
    const textures = new Map(req.images.map(([id, bitmap]) => [id, Texture.from(bitmap)]));
    dressExportStage(stage, replay.sim, textures, req.width, req.height, req.background);
    stage.swaps = replay.swaps;
    // Simulate up to the range's first frame (nothing drawn before it).
    replay.seek(req.schedule[range.from]);
    const render = clearedBackgroundRenderer(stage, canvas, replay.sim, req.width, req.height, req.background);
    const draw = frameDrawer(replay, req.schedule, () => {
      render();
      return canvas;
    });
    const setupMs = performance.now() - t0;
    const tick = () => void onFrame();
    const result = req.job.kind === 'video' ? await encodeVideoRange(req.job.video, draw, captureFor(req.job.video.choice, canvas, req.width, req.height), () => false, tick) : await encodeGifRange(req.job.gif, draw, pixelReader(canvas, req.width, req.height), () => false, tick);
    result.timing.setupMs = setupMs;
    return result;
  } finally {
    stage.destroy();
  }
}
