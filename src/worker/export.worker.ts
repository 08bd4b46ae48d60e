/**
 * Export worker: renders and encodes one range of an export's frames off the main thread. It
 * replays the take from its start (deterministic, so every worker sees the same simulation),
 * draws the frames of its range — with the CPU rasteriser (src/export/raster.ts: no WebGL, so
 * workers on different cores draw in parallel) or with Pixi on an OffscreenCanvas — and encodes
 * them (VideoEncoder, or gifenc for GIF). src/export/export.ts starts one per range and joins the
 * results in order. It also serves the benchmark's bare encoder (`bareLoad`, `bareEncode`).
 */
import * as Comlink from 'comlink';
import { TakeReplay } from '../core/take/replay';
import { encodeGifRange, encodeVideoRange, rasterCapture, type EncodedRange, type ExportWorkerApi, type PixelFrame, type RangeRequest, type VideoRangeJob } from '../export/encode';
import { frameDrawer } from '../export/frames';
import { cssColour, rasterTexture } from '../export/pixels';
import { RasterStage } from '../export/rasterStage';
import type { Raster } from '../export/raster';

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
  // An output frame showing the same take frame as the one before (exporting above the take's
  // rate) is the same picture: not drawn again.
  let shown = -1;
  const draw = frameDrawer<Raster>(replay, req.schedule, (f) => (f === shown ? stage.raster : ((shown = f), stage.draw())));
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

let held: { frames: Uint8ClampedArray<ArrayBuffer>[]; width: number; height: number } | null = null;

const api: ExportWorkerApi = {
  async encodeRange(req: RangeRequest, onFrame: () => void): Promise<EncodedRange> {
    const t0 = performance.now();
    const replay = await TakeReplay.create(req.prepared, req.take, { transparent: req.background.kind !== 'document' });
    try {
      // Pixi and the WebGL stage load only when a range is drawn with them.
      const draw = req.drawWith === 'cpu' ? rangeOnCpu : (await import('../export/webglRange')).rangeOnWebgl;
      return transferOut(await draw(req, replay, t0, onFrame));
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
