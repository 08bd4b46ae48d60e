/**
 * Export worker: renders and encodes one range of an export's frames off the main thread. It
 * replays the take from its start (deterministic, so every worker sees the same simulation),
 * draws the frames of its range with Pixi on an OffscreenCanvas and encodes them (VideoEncoder,
 * or gifenc for GIF). src/export/export.ts starts one per range and joins the results in order.
 */
import * as Comlink from 'comlink';
import { DOMAdapter, Texture, WebWorkerAdapter } from 'pixi.js';
import { Stage } from '../render/stage';
import { TakeReplay } from '../core/take/replay';
import { NO_WORKER_WEBGL, captureFor, encodeGifRange, encodeVideoRange, type EncodedRange, type ExportWorkerApi, type RangeRequest } from '../export/encode';
import { clearedBackgroundRenderer, dressExportStage, frameDrawer, pixelReader } from '../export/offscreen';

DOMAdapter.set(WebWorkerAdapter);

const api: ExportWorkerApi = {
  async encodeRange(req: RangeRequest, onFrame: () => void): Promise<EncodedRange> {
    const t0 = performance.now();
    const range = req.job.kind === 'video' ? req.job.video.range : req.job.gif.range;
    const replay = await TakeReplay.create(req.prepared, req.take, { transparent: req.background.kind !== 'document' });
    const canvas = new OffscreenCanvas(req.width, req.height);
    let stage: Stage;
    try {
      stage = await Stage.createOffscreen(canvas, { preserveDrawingBuffer: true });
    } catch (e) {
      replay.destroy();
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
      const transfer: Transferable[] = result.packets.map((p) => p.data.buffer);
      if (result.gif) transfer.push(result.gif.buffer);
      return Comlink.transfer(result, transfer);
    } finally {
      stage.destroy();
      replay.destroy();
    }
  },
};

Comlink.expose(api);
