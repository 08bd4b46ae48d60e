/**
 * Export worker: renders and encodes one range of an export's frames off the main thread. It
 * replays the take from its start (deterministic, so every worker sees the same simulation),
 * draws the frames of its range — with the CPU rasteriser (src/export/raster.ts: no WebGL, so
 * workers on different cores draw in parallel) or with Pixi on an OffscreenCanvas — and encodes
 * them (VideoEncoder, or gifenc for GIF). src/export/export.ts starts one per range and joins the
 * results in order. It also serves the benchmark's bare encoder (`bareLoad`, `bareEncode`).
 */
import * as Comlink from 'comlink';
import { DOMAdapter, Texture, WebWorkerAdapter } from 'pixi.js';
import { Stage } from '../render/stage';
import { TakeReplay } from '../core/take/replay';
import { NO_WORKER_WEBGL, captureFor, encodeGifRange, encodeVideoRange, rasterCapture, type EncodedRange, type ExportWorkerApi, type PixelFrame, type RangeRequest, type VideoRangeJob } from '../export/encode';
import { clearedBackgroundRenderer, cssColour, dressExportStage, frameDrawer, pixelReader, rasterTexture } from '../export/offscreen';
import { RasterStage } from '../export/rasterStage';
import type { Raster } from '../export/raster';

DOMAdapter.set(WebWorkerAdapter);

function transferOut(result: EncodedRange): EncodedRange {
  const transfer: Transferable[] = result.packets.map((p) => p.data.buffer);
  if (result.gif) transfer.push(result.gif.buffer);
  return Comlink.transfer(result, transfer);
}

/** The range drawn by the CPU rasteriser. */
async function rangeOnCpu(req: RangeRequest, replay: TakeReplay, t0: number, onFrame: () => void): Promise<EncodedRange> {
  const range = req.job.kind === 'video' ? req.job.video.range : req.job.gif.range;
  const textures = new Map(req.images.map(([id, bitmap]) => [id, rasterTexture(bitmap)]));
  const stage = new RasterStage(replay.sim, textures, req.width, req.height, req.background, cssColour);
  stage.swaps = replay.swaps;
  replay.seek(req.schedule[range.from]);
  const draw = frameDrawer<Raster>(replay, req.schedule, () => stage.draw());
  const setupMs = performance.now() - t0;
  const tick = () => void onFrame();
  let straight: Uint8ClampedArray<ArrayBuffer> | null = null;
  const result =
    req.job.kind === 'video'
      ? await encodeVideoRange(req.job.video, draw, rasterCapture(req.job.video.choice.alpha), () => false, tick)
      : await encodeGifRange(req.job.gif, draw, () => (straight = stage.raster.straight(straight ?? undefined)), () => false, tick);
  result.timing.setupMs = setupMs;
  return result;
}

/** The range drawn by Pixi's WebGL on an OffscreenCanvas. */
async function rangeOnWebgl(req: RangeRequest, replay: TakeReplay, t0: number, onFrame: () => void): Promise<EncodedRange> {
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

let held: { frames: Uint8ClampedArray<ArrayBuffer>[]; width: number; height: number } | null = null;

const api: ExportWorkerApi = {
  async encodeRange(req: RangeRequest, onFrame: () => void): Promise<EncodedRange> {
    const t0 = performance.now();
    const replay = await TakeReplay.create(req.prepared, req.take, { transparent: req.background.kind !== 'document' });
    try {
      return transferOut(await (req.drawWith === 'cpu' ? rangeOnCpu : rangeOnWebgl)(req, replay, t0, onFrame));
    } finally {
      replay.destroy();
    }
  },

  async bareLoad(frames, width, height) {
    held = { frames, width, height };
  },

  async bareEncode(job: VideoRangeJob) {
    const h = held;
    if (!h || h.frames.length !== job.range.to - job.range.from) throw new Error(`bare encoder: ${h?.frames.length ?? 0} frames held for a range of ${job.range.to - job.range.from}`);
    // The same encoding loop and frame copy as an export drawn on the CPU, minus the drawing.
    const r = await encodeVideoRange(job, async (k): Promise<PixelFrame> => ({ width: h.width, height: h.height, data: h.frames[k - job.range.from] }), rasterCapture(false), () => false, () => {});
    held = null;
    return r.packets.length;
  },
};

Comlink.expose(api);
