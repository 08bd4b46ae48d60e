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
import type { PreparedCharacter } from '../core/sim/prepare';
import { encodeGifRange, encodeVideoRange, openEncoder, rasterCapture, type OpenEncoder, type EncodedRange, type ExportWorkerApi, type PixelFrame, type RangeRequest, type RangeTiming, type VideoRangeJob, PROGRESS_MS, wallClock } from '../export/encode';
import { frameDrawer } from '../export/frames';
import { cssColour, rasterTexture } from '../export/pixels';
import { RasterStage } from '../export/rasterStage';
import type { Raster, RasterTexture } from '../export/raster';

function transferOut(result: EncodedRange): EncodedRange {
  const transfer: Transferable[] = result.packets.map((p) => p.data.buffer);
  if (result.gif) transfer.push(result.gif.buffer);
  return Comlink.transfer(result, transfer);
}

/**
 * The images of this worker's last range by key, with their pixels once the rasteriser has read
 * them: a warm worker's next range names the images it holds and gets no bitmap for them.
 */
const heldImages = new Map<string, { bitmap: ImageBitmap; pixels?: RasterTexture }>();

/** This range's images by layer id; the held ones are kept, the others dropped. */
function takeImages(req: RangeRequest): Map<string, { bitmap: ImageBitmap; pixels?: RasterTexture }> {
  const byId = new Map<string, { bitmap: ImageBitmap; pixels?: RasterTexture }>();
  const keep = new Map<string, { bitmap: ImageBitmap; pixels?: RasterTexture }>();
  for (const { id, key, bitmap } of req.images) {
    const entry = bitmap ? (keep.get(key) ?? { bitmap }) : (keep.get(key) ?? heldImages.get(key));
    if (!entry) throw new Error(`export worker: the image "${key}" of layer "${id}" was neither sent nor held`);
    keep.set(key, entry);
    byId.set(id, entry);
  }
  heldImages.clear();
  for (const [k, v] of keep) heldImages.set(k, v);
  return byId;
}

/**
 * Frames done, told to the page at most every PROGRESS_MS and when the range is done (`flush`):
 * a message per frame would cost the page and this thread a little of the CPU the export uses.
 */
function batchedProgress(onFrames: (n: number) => void): { tick: () => void; flush: () => void } {
  let pending = 0;
  let sentAt = performance.now();
  const flush = () => {
    if (pending) void onFrames(pending);
    pending = 0;
    sentAt = performance.now();
  };
  return {
    tick: () => {
      pending++;
      if (performance.now() - sentAt >= PROGRESS_MS) flush();
    },
    flush,
  };
}

/** The character of this worker's last range, for the next range of a warm worker. */
let heldCharacter: { key: string; prepared: PreparedCharacter } | null = null;

function takeCharacter(req: RangeRequest): PreparedCharacter {
  if (req.prepared) heldCharacter = { key: req.preparedKey, prepared: req.prepared };
  else if (heldCharacter?.key !== req.preparedKey) throw new Error(`export worker: the character "${req.preparedKey}" was neither sent nor held`);
  return heldCharacter.prepared;
}

/** The range drawn by the CPU rasteriser. */
async function rangeOnCpu(req: RangeRequest, replay: TakeReplay, t0: number, tick: () => void, setup: Partial<RangeTiming>, encoder: OpenEncoder | null): Promise<EncodedRange> {
  const range = req.job.kind === 'video' ? req.job.video.range : req.job.gif.range;
  const x0 = performance.now();
  const textures = new Map([...takeImages(req)].map(([id, image]) => [id, (image.pixels ??= rasterTexture(image.bitmap))]));
  const x1 = performance.now();
  const stage = new RasterStage(replay.sim, textures, req.width, req.height, req.background, cssColour);
  stage.swaps = replay.swaps;
  replay.seek(req.schedule[range.from]);
  setup.texturesMs = x1 - x0;
  setup.seekMs = performance.now() - x1;
  // An output frame showing the same take frame as the one before (exporting above the take's
  // rate) is the same picture: not drawn again.
  let shown = -1;
  const draw = frameDrawer<Raster>(replay, req.schedule, (f) => (f === shown ? stage.raster : ((shown = f), stage.draw())));
  const setupMs = performance.now() - t0;
  let straight: Uint8ClampedArray<ArrayBuffer> | null = null;
  const result =
    req.job.kind === 'video'
      ? await encodeVideoRange(req.job.video, draw, rasterCapture(req.job.video.choice.alpha), () => false, tick, encoder ?? undefined)
      : await encodeGifRange(req.job.gif, draw, () => (straight = stage.raster.straight(straight ?? undefined)), () => false, tick);
  Object.assign(result.timing, setup, { setupMs });
  return result;
}

let held: { frames: Uint8ClampedArray<ArrayBuffer>[]; width: number; height: number } | null = null;

const api: ExportWorkerApi = {
  async encodeRange(req: RangeRequest, onFrames: (n: number) => void): Promise<EncodedRange> {
    const startMs = Math.max(0, wallClock() - req.sentAt);
    const t0 = performance.now() - startMs;
    // The codec starts while the replay and the stage are built.
    const encoder = req.job.kind === 'video' ? openEncoder(req.job.video.choice) : null;
    let replay: TakeReplay | null = null;
    const progress = batchedProgress(onFrames);
    try {
      const r0 = performance.now();
      replay = await TakeReplay.create(takeCharacter(req), req.take, { transparent: req.background.kind !== 'document' });
      const setup: Partial<RangeTiming> = { startMs, replayMs: performance.now() - r0 };
      // Pixi and the WebGL stage load only when a range is drawn with them.
      const result =
        req.drawWith === 'cpu'
          ? await rangeOnCpu(req, replay, t0, progress.tick, setup, encoder)
          : await (await import('../export/webglRange')).rangeOnWebgl(req, new Map([...takeImages(req)].map(([id, image]) => [id, image.bitmap])), replay, t0, progress.tick, setup, encoder);
      progress.flush();
      result.doneAt = wallClock();
      return transferOut(result);
    } finally {
      // Closed by the range when it got that far; here when setup failed.
      if (encoder && encoder.encoder.state !== 'closed') encoder.encoder.close();
      replay?.destroy();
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
