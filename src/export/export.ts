/**
 * Frame-exact export of a take, independent of real time. The take is replayed (TakeReplay, the
 * same function as live replay and the tests), each output frame is drawn and handed to a
 * WebCodecs VideoEncoder whose packets mediabunny muxes into WebM (VP9, else VP8) or MP4
 * (H.264); or quantised into a GIF (gifenc). The file has exactly round(duration x fps) frames,
 * duration being the take's trimmed length.
 *
 * Off the main thread, on every core: the frames are split into consecutive ranges (plan.ts),
 * each starting on a key frame; one export worker per range (src/worker/export.worker.ts)
 * replays the take, draws its range and encodes it; the ranges are joined in order (mux.ts).
 * The workers draw with the CPU rasteriser (raster.ts, rasterStage.ts) where WebGL is software
 * or missing (every worker then draws on its own core), with Pixi's WebGL on an OffscreenCanvas
 * where there is a GPU (`drawWith`). Where workers cannot draw WebGL the page draws instead (one
 * range, yielding to the event loop between frames). An AbortSignal cancels (the workers are
 * terminated at once).
 */
import * as Comlink from 'comlink';
import type { Texture } from 'pixi.js';
import type { VideoCodec } from 'mediabunny';
import type { PreparedCharacter } from '../core/sim/prepare';
import { TakeReplay } from '../core/take/replay';
import type { Take } from '../core/take/types';
import { NO_WORKER_WEBGL, captureFor, emptyTiming, wallClock, type DrawWith, encodeGifRange, encodeVideoRange, type CodecChoice, type EncodedRange, type ExportFormat, type ExportWorkerApi, type RangeRequest, type RangeTiming } from './encode';
import { SEEK_COST, defaultWorkers, exportSchedule, keyFrameInterval, minRangeFrames, splitFrames, type FrameRange } from './plan';
import { VideoMuxer, joinGif, rangesJoinable } from './mux';
import { progressCounter } from './progress';
import { OffscreenStage, frameDrawer, type Background } from './offscreen';
import { cssColour, rasterTexture } from './pixels';
import { RasterStage } from './rasterStage';

export type { DrawWith, ExportFormat } from './encode';
export { exportSchedule } from './plan';

export interface ExportOptions {
  format: ExportFormat;
  width: number;
  height: number;
  /** Output frames per second (24 by default); the take is sampled at these times. */
  fps?: number;
  background?: Background;
  /** Bits per second for video (default: about 0.1 bit per pixel per frame, at least 1 Mbit/s). */
  bitrate?: number;
  /** The encoder's latency mode (default 'quality'). */
  latencyMode?: LatencyMode;
  /** Where frames are drawn: export workers (default where the browser can) or the page. */
  renderIn?: 'worker' | 'page';
  /** At most this many workers (default: one per two cores, 1 to 8: plan.ts `defaultWorkers`). */
  workers?: number;
  /**
   * What draws the frames in the workers: 'cpu' (the rasteriser), 'webgl' (Pixi), or 'auto'
   * (default): the rasteriser where this browser's WebGL is software (SwiftShader, llvmpipe…)
   * or missing, WebGL where there is a GPU.
   */
  drawWith?: DrawWith | 'auto';
  /** Called as frames are done (at most once a second, the first a second after the start, and at the last: progress.ts REPORT_MS) with the frames done, the total and the estimated seconds left. */
  onProgress?: (done: number, total: number, etaSeconds?: number) => void;
  signal?: AbortSignal;
}

export interface ExportResult {
  blob: Blob;
  mime: string;
  /** WebCodecs codec string (or "gif"). */
  codec: string;
  frames: number;
  fps: number;
  width: number;
  height: number;
  /** Whether the file keeps transparency. */
  transparent: boolean;
  seconds: number;
  /** When the export started (wallClock, ms since the epoch): with `seconds`, its interval on the machine's clock. */
  startedAt: number;
  /**
   * Where the time went, ms. Wall times: prepareMs (from the call until the ranges are sent:
   * codec choice, layer images), setupMs (until the last range could draw), returnMs (the
   * slowest range's result on its way back), muxMs (joining the ranges into the file). Summed
   * over the ranges (so with several workers they can add up to more than `seconds`): the
   * ranges' setup parts (RangeTiming) and per-frame simulateMs, drawMs, captureMs,
   * encodeWaitMs, flushMs; yieldMs: the page fallback yielding to the page.
   */
  timing: ExportTiming;
  /** Where the frames were drawn, and by how many workers at once. */
  renderer?: 'worker' | 'page';
  /** What drew them: the CPU rasteriser or WebGL (the page always draws with WebGL). */
  drawnWith?: DrawWith;
  workers?: number;
  /** Whether the encoder was a hardware one. */
  hardware?: boolean;
}

export type ExportTiming = Omit<RangeTiming, 'setupMs'> & { setupMs: number; prepareMs: number; returnMs: number; muxMs: number; yieldMs: number };

export const MAX_EXPORT_SIZE = 3840;

export class ExportCancelled extends Error {
  constructor() {
    super('Export cancelled');
    this.name = 'AbortError';
  }
}

async function supported(config: VideoEncoderConfig): Promise<boolean> {
  const s = await VideoEncoder.isConfigSupported(config).catch(() => ({ supported: false }));
  return !!s.supported;
}

/** Codec choices already asked of this browser (isConfigSupported is slow under load and its answer does not change). */
const codecChoices = new Map<string, Promise<CodecChoice>>();

/**
 * The first codec this browser encodes at this size: VP9 then VP8 for WebM, H.264 for MP4; a
 * hardware encoder where the browser offers one for it, else any.
 */
export function chooseCodec(format: 'webm' | 'mp4', width: number, height: number, fps: number, bitrate: number, wantAlpha: boolean, latencyMode: LatencyMode = 'quality'): Promise<CodecChoice> {
  const key = JSON.stringify([format, width, height, fps, bitrate, wantAlpha, latencyMode]);
  let choice = codecChoices.get(key);
  if (!choice) {
    choice = askCodec(format, width, height, fps, bitrate, wantAlpha, latencyMode);
    codecChoices.set(key, choice);
    choice.catch(() => codecChoices.delete(key));
  }
  return choice;
}

async function askCodec(format: 'webm' | 'mp4', width: number, height: number, fps: number, bitrate: number, wantAlpha: boolean, latencyMode: LatencyMode): Promise<CodecChoice> {
  if (typeof VideoEncoder === 'undefined') throw new Error('this browser has no WebCodecs VideoEncoder; export a GIF instead');
  const tries: [string, VideoCodec][] =
    format === 'webm'
      ? [['vp09.00.10.08', 'vp9'], ['vp8', 'vp8']]
      : [[width * height > 1280 * 720 ? 'avc1.640033' : 'avc1.42001f', 'avc'], ['avc1.640033', 'avc'], ['avc1.4d0033', 'avc']];
  for (const alpha of wantAlpha && format === 'webm' ? [true, false] : [false]) {
    for (const [codec, muxCodec] of tries) {
      const base: VideoEncoderConfig = {
        codec,
        width,
        height,
        bitrate,
        framerate: fps,
        latencyMode,
        alpha: alpha ? 'keep' : 'discard',
        ...(muxCodec === 'avc' ? { avc: { format: 'avc' as const } } : {}),
      };
      const hw: VideoEncoderConfig = { ...base, hardwareAcceleration: 'prefer-hardware' };
      if (await supported(hw)) return { config: hw, muxCodec, alpha, hardware: true };
      if (await supported(base)) return { config: base, muxCodec, alpha, hardware: false };
    }
  }
  throw new Error(format === 'mp4' ? `this browser cannot encode H.264 (MP4) at ${width}x${height}; export WebM instead` : `this browser cannot encode VP9 or VP8 at ${width}x${height}`);
}

function checkOptions(o: ExportOptions): void {
  for (const [k, v] of [['width', o.width], ['height', o.height]] as const) {
    if (!Number.isInteger(v) || v < 16 || v > MAX_EXPORT_SIZE) throw new Error(`export ${k} must be a whole number from 16 to ${MAX_EXPORT_SIZE}, got ${v}`);
  }
  if (o.format === 'mp4' && (o.width % 2 || o.height % 2)) throw new Error('MP4 (H.264) needs an even width and height');
  const fps = o.fps ?? 24;
  if (!Number.isFinite(fps) || fps < 1 || fps > 120) throw new Error(`export FPS must be from 1 to 120, got ${fps}`);
  if (o.drawWith !== undefined && !['auto', 'cpu', 'webgl'].includes(o.drawWith)) throw new Error(`export drawWith must be 'auto', 'cpu' or 'webgl', got ${String(o.drawWith)}`);
  if (o.workers !== undefined && (!Number.isInteger(o.workers) || o.workers < 1)) throw new Error(`export workers must be a whole number of at least 1, got ${o.workers}`);
}

let probedDrawWith: DrawWith | null = null;

/**
 * 'auto': the CPU rasteriser when WebGL here is a software rasteriser or missing (it then draws
 * 40–150 ms a frame and every context shares one GPU process, so workers do not draw in
 * parallel), WebGL when there is a GPU (well under a millisecond a frame, and a hardware encoder
 * takes the canvas itself). Asked once per page: the renderer's name, from a 1×1 context.
 */
export function autoDrawWith(): DrawWith {
  if (probedDrawWith) return probedDrawWith;
  let name = '';
  try {
    const gl = new OffscreenCanvas(1, 1).getContext('webgl');
    if (gl) {
      const info = gl.getExtension('WEBGL_debug_renderer_info');
      name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
      gl.getExtension('WEBGL_lose_context')?.loseContext();
    }
  } catch {
    name = '';
  }
  probedDrawWith = !name || /swiftshader|llvmpipe|softpipe|software|basic render/i.test(name) ? 'cpu' : 'webgl';
  return probedDrawWith;
}

const defaultBitrate = (o: ExportOptions, fps: number) => o.bitrate ?? Math.max(1_000_000, Math.round(0.1 * o.width * o.height * fps));

/** What one export needs besides its ranges. */
interface Plan {
  prepared: PreparedCharacter;
  textures: Map<string, Texture>;
  take: Take;
  options: ExportOptions;
  fps: number;
  background: Background;
  schedule: number[];
  choice: CodecChoice | null;
  drawWith: DrawWith;
}

function sumTiming(ranges: EncodedRange[], wall: Pick<ExportTiming, 'prepareMs' | 'returnMs' | 'muxMs' | 'yieldMs'>): ExportTiming {
  const out = { ...emptyTiming(), ...wall };
  for (const r of ranges) for (const k of Object.keys(r.timing) as (keyof RangeTiming)[]) if (k !== 'setupMs') out[k] += r.timing[k];
  out.setupMs = Math.max(...ranges.map((r) => r.timing.setupMs));
  return out;
}

/** Keys of the characters workers have been sent (a PreparedCharacter is replaced, never changed in place). */
const preparedKeys = new WeakMap<PreparedCharacter, string>();
let preparedCount = 0;

function preparedKey(p: PreparedCharacter): string {
  let key = preparedKeys.get(p);
  if (!key) preparedKeys.set(p, (key = `character${++preparedCount}`));
  return key;
}

/** Keys of the images workers have been sent: an ImageBitmap never changes, so its key stands for its pixels. */
const imageKeys = new WeakMap<ImageBitmap, string>();
let imageCount = 0;

/** The layer images as ImageBitmaps with their keys (an image of another kind is copied into a new bitmap, under a new key). */
async function layerImages(textures: Map<string, Texture>): Promise<{ id: string; key: string; bitmap: ImageBitmap }[]> {
  const out: { id: string; key: string; bitmap: ImageBitmap }[] = [];
  for (const [id, t] of textures) {
    const r: unknown = t.source.resource;
    let bitmap: ImageBitmap;
    if (r instanceof ImageBitmap) bitmap = r;
    else if (r && typeof r === 'object') bitmap = await createImageBitmap(r as ImageBitmapSource);
    else continue;
    let key = imageKeys.get(bitmap);
    if (!key) imageKeys.set(bitmap, (key = `image${++imageCount}`));
    out.push({ id, key, bitmap });
  }
  return out;
}

const rasterTextures = (images: { id: string; bitmap: ImageBitmap }[]) => new Map(images.map(({ id, bitmap }) => [id, rasterTexture(bitmap)]));

function workersWanted(o: ExportOptions): number {
  const cores = typeof navigator !== 'undefined' && navigator.hardwareConcurrency ? navigator.hardwareConcurrency : 1;
  return o.workers ?? defaultWorkers(cores);
}

/** The ranges an export's workers encode (the bare encoder splits its frames the same way). */
const exportRanges = (frames: number, o: ExportOptions, fps: number) => splitFrames(frames, workersWanted(o), minRangeFrames(fps), SEEK_COST);

/** An export worker with its one Comlink proxy (kept: dropping it would release the worker's endpoint). */
interface PooledWorker {
  worker: Worker;
  api: Comlink.Remote<ExportWorkerApi>;
  /** Keys of the images it holds (those of its last range). */
  images: Set<string>;
  /** Key of the character it holds (that of its last range). */
  prepared: string | null;
}

/**
 * Workers of finished exports, loaded and warm (their code compiled), for the next export: a
 * worker holds nothing between ranges (each range builds and destroys its own replay). At most
 * 8; a cancelled or failed export terminates its workers instead.
 */
const idleWorkers: PooledWorker[] = [];

function takeWorkers(n: number): PooledWorker[] {
  const out = idleWorkers.splice(0, n);
  while (out.length < n) {
    const worker = new Worker(new URL('../worker/export.worker.ts', import.meta.url), { type: 'module', name: 'export' });
    out.push({ worker, api: Comlink.wrap<ExportWorkerApi>(worker), images: new Set(), prepared: null });
  }
  return out;
}

/** Renders and encodes `ranges` in one worker each; rejects with ExportCancelled on abort. */
async function encodeInWorkers(plan: Plan, ranges: FrameRange[], tick: (frames: number) => void, returned: { ms: number }, sent: { at: number }, onRange: (r: EncodedRange) => void = () => {}): Promise<EncodedRange[]> {
  const { options, schedule, fps, background, choice, drawWith } = plan;
  const images = await layerImages(plan.textures);
  const character = preparedKey(plan.prepared);
  const workers = takeWorkers(ranges.length);
  sent.at = performance.now();
  let finished = false;
  const signal = options.signal;
  let onAbort: () => void = () => {};
  const aborted = new Promise<never>((_, reject) => {
    onAbort = () => reject(new ExportCancelled());
    signal?.addEventListener('abort', onAbort, { once: true });
  });
  try {
    if (signal?.aborted) throw new ExportCancelled();
    const onFrame = Comlink.proxy(tick);
    // Each range handed on in order as soon as it and those before it are in.
    const arrived: (EncodedRange | undefined)[] = [];
    let next = 0;
    const inOrder = (i: number, r: EncodedRange) => {
      arrived[i] = r;
      for (; next < ranges.length && arrived[next]; next++) onRange(arrived[next]!);
    };
    const jobs = ranges.map((range, i) => {
      const req: RangeRequest = {
        prepared: workers[i].prepared === character ? null : plan.prepared,
        preparedKey: character,
        take: plan.take,
        images: images.map(({ id, key, bitmap }) => ({ id, key, bitmap: workers[i].images.has(key) ? null : bitmap })),
        width: options.width,
        height: options.height,
        background,
        schedule,
        drawWith,
        job: choice
          ? { kind: 'video', video: { choice, fps, range, keyEvery: keyFrameInterval(fps) } }
          : { kind: 'gif', gif: { fps, range, transparent: background.kind === 'transparent', width: options.width, height: options.height } },
        sentAt: wallClock(),
      };
      return workers[i].api.encodeRange(req, onFrame).then((r) => {
        if (r.doneAt !== undefined) returned.ms = Math.max(returned.ms, wallClock() - r.doneAt);
        workers[i].images = new Set(images.map((m) => m.key));
        workers[i].prepared = character;
        if (!signal?.aborted) inOrder(i, r);
        return r;
      });
    });
    const done = await Promise.race([Promise.all(jobs), aborted]);
    finished = !signal?.aborted;
    return done;
  } finally {
    signal?.removeEventListener('abort', onAbort);
    aborted.catch(() => {});
    for (const w of workers) {
      if (finished && idleWorkers.length < 8) idleWorkers.push(w);
      else w.worker.terminate();
    }
  }
}

/** The page fallback: one range drawn on a hidden stage, yielding to the page between frames. */
async function encodeOnPage(plan: Plan, tick: (frames?: number) => void, yieldMs: { ms: number }): Promise<EncodedRange[]> {
  const { options, fps, background, choice, schedule } = plan;
  const replay = await TakeReplay.create(plan.prepared, plan.take, { transparent: background.kind !== 'document' });
  let out: OffscreenStage | null = null;
  try {
    out = await OffscreenStage.create(replay.sim, plan.textures, options.width, options.height, background);
    const stage = out;
    stage.stage.swaps = replay.swaps;
    const drawn = frameDrawer(replay, schedule, () => stage.draw());
    const draw = async (k: number, timing: RangeTiming) => {
      const t = performance.now();
      await new Promise<void>((r) => setTimeout(r, 0));
      yieldMs.ms += performance.now() - t;
      if (options.signal?.aborted) throw new ExportCancelled();
      return drawn(k, timing);
    };
    const range = { from: 0, to: schedule.length };
    const aborted = () => !!options.signal?.aborted;
    const r = choice
      ? await encodeVideoRange({ choice, fps, range, keyEvery: keyFrameInterval(fps) }, draw, captureFor(choice, stage.canvas, options.width, options.height), aborted, tick)
      : await encodeGifRange({ fps, range, transparent: background.kind === 'transparent', width: options.width, height: options.height }, draw, stage.pixels, aborted, tick);
    if (options.signal?.aborted) throw new ExportCancelled();
    return [r];
  } finally {
    out?.destroy();
    replay.destroy();
  }
}

const canUseWorkers = () => typeof Worker !== 'undefined' && typeof OffscreenCanvas !== 'undefined';

export async function exportTake(prepared: PreparedCharacter, textures: Map<string, Texture>, take: Take, options: ExportOptions): Promise<ExportResult> {
  checkOptions(options);
  const t0 = performance.now();
  const startedAt = wallClock();
  const fps = options.fps ?? 24;
  const background = options.background ?? { kind: 'document' };
  const { width, height, format } = options;
  const schedule = exportSchedule(take, fps);
  const choice = format === 'gif' ? null : await chooseCodec(format, width, height, fps, defaultBitrate(options, fps), background.kind === 'transparent', options.latencyMode);
  const drawWith = !options.drawWith || options.drawWith === 'auto' ? autoDrawWith() : options.drawWith;
  const plan: Plan = { prepared, textures, take, options, fps, background, schedule, choice, drawWith };
  const yieldMs = { ms: 0 };
  const returned = { ms: 0 };
  const sent = { at: t0 };
  let renderer: 'worker' | 'page' = options.renderIn ?? (canUseWorkers() ? 'worker' : 'page');
  let ranges: EncodedRange[] = [];
  // Video ranges are muxed as they arrive, while later ones still encode.
  let muxer: VideoMuxer | null = null;
  const newMuxer = () => {
    void muxer?.cancel();
    muxer = choice ? new VideoMuxer(format as 'webm' | 'mp4', choice, fps) : null;
    const m = muxer;
    return (r: EncodedRange) => void m?.add(r);
  };
  let workers = 1;
  const counters: ReturnType<typeof progressCounter>[] = [];
  const counter = (c: ReturnType<typeof progressCounter>) => (counters.push(c), c);
  try {
    if (renderer === 'worker') {
      let parts = exportRanges(schedule.length, options, fps);
      try {
        const progress = counter(progressCounter(schedule.length, t0, options.onProgress));
        ranges = await encodeInWorkers(plan, parts, progress, returned, sent, newMuxer());
        // Parallel H.264 encoders may choose different parameter sets: then one range, one encoder.
        if (choice && !rangesJoinable(ranges) && parts.length > 1) {
          parts = [{ from: 0, to: schedule.length }];
          progress.stop();
          const again = counter(progressCounter(schedule.length, performance.now(), options.onProgress));
          ranges = await encodeInWorkers(plan, parts, again, returned, sent, newMuxer());
          again.finish();
        } else progress.finish();
        workers = parts.length;
      } catch (e) {
        if ((e as Error).name !== NO_WORKER_WEBGL) throw e;
        for (const c of counters) c.stop();
        renderer = 'page';
        newMuxer();
      }
    }
    if (renderer === 'page') {
      const progress = counter(progressCounter(schedule.length, t0, options.onProgress));
      sent.at = performance.now();
      ranges = await encodeOnPage(plan, progress, yieldMs);
      const add = newMuxer();
      for (const r of ranges) add(r);
      progress.finish();
    }
  } catch (e) {
    for (const c of counters) c.stop();
    void (muxer as VideoMuxer | null)?.cancel();
    throw e;
  }
  if (options.signal?.aborted) {
    void (muxer as VideoMuxer | null)?.cancel();
    throw new ExportCancelled();
  }
  const m0 = performance.now();
  const done = muxer as VideoMuxer | null;
  const blob = done ? await done.finish() : joinGif(ranges);
  const timing = sumTiming(ranges, { prepareMs: sent.at - t0, returnMs: returned.ms, muxMs: performance.now() - m0, yieldMs: yieldMs.ms });
  return {
    blob,
    mime: blob.type,
    codec: choice ? choice.config.codec : 'gif',
    frames: schedule.length,
    fps,
    width,
    height,
    transparent: choice ? choice.alpha : background.kind === 'transparent',
    seconds: (performance.now() - t0) / 1000,
    startedAt,
    timing,
    renderer,
    drawnWith: renderer === 'worker' ? drawWith : 'webgl',
    workers,
    hardware: choice?.hardware ?? false,
  };
}

export interface BareEncoderResult {
  /** Wall time from the start signal until the last worker was done. */
  ms: number;
  /** When the timed part started (wallClock, ms since the epoch). */
  startedAt: number;
  frames: number;
  codec: string;
  workers: number;
}

/**
 * The bare encoder, for the benchmark: the export's frames drawn first (on the page by the CPU
 * rasteriser, not timed) and handed to as many export workers as the export uses, each holding
 * the frames of its range; then, timed, each worker encodes its range with the configuration the
 * export uses, through the same encoding loop (encodeVideoRange with in-memory frames), all at
 * once. Returns the wall time from the start signal until the last worker is done, ms.
 */
export async function bareEncoderMs(prepared: PreparedCharacter, textures: Map<string, Texture>, take: Take, options: ExportOptions): Promise<BareEncoderResult> {
  checkOptions(options);
  if (options.format === 'gif') throw new Error('the bare encoder is for video formats');
  const fps = options.fps ?? 24;
  const { width, height } = options;
  const background = options.background ?? { kind: 'document' };
  const schedule = exportSchedule(take, fps);
  const choice = await chooseCodec(options.format, width, height, fps, defaultBitrate(options, fps), false, options.latencyMode);
  const parts = exportRanges(schedule.length, options, fps);
  const replay = await TakeReplay.create(prepared, take, { transparent: background.kind !== 'document' });
  const frames: Uint8ClampedArray<ArrayBuffer>[] = [];
  try {
    const images = await layerImages(textures);
    const stage = new RasterStage(replay.sim, rasterTextures(images), width, height, background, cssColour);
    stage.swaps = replay.swaps;
    for (const f of schedule) {
      replay.seek(f);
      frames.push(stage.draw().data.slice());
    }
  } finally {
    replay.destroy();
  }
  const workers = parts.map(() => new Worker(new URL('../worker/export.worker.ts', import.meta.url), { type: 'module', name: 'export' }));
  try {
    const apis = workers.map((w) => Comlink.wrap<ExportWorkerApi>(w));
    await Promise.all(parts.map((p, i) => {
      const mine = frames.slice(p.from, p.to);
      return apis[i].bareLoad(Comlink.transfer(mine, mine.map((f) => f.buffer)), width, height);
    }));
    const startedAt = wallClock();
    const t0 = performance.now();
    const packets = await Promise.all(parts.map((range, i) => apis[i].bareEncode({ choice, fps, range, keyEvery: keyFrameInterval(fps) })));
    const ms = performance.now() - t0;
    const total = packets.reduce((a, b) => a + b, 0);
    if (total !== schedule.length) throw new Error(`bare encoder gave ${total} packets for ${schedule.length} frames`);
    return { ms, startedAt, frames: schedule.length, codec: choice.config.codec, workers: parts.length };
  } finally {
    for (const w of workers) w.terminate();
  }
}

/** How far the CPU rasteriser's frames are from the Pixi stage's (straight RGBA, 0..255 per channel). */
export interface FrameComparison {
  frames: number;
  /** Mean over frames of the mean absolute difference per channel. */
  meanDiff: number;
  /** The largest difference of any channel of any pixel. */
  maxDiff: number;
  /** Fraction of pixels (over all frames) with some channel differing by more than 8. */
  over8: number;
  /** Mean absolute difference between the first and the last frame compared (the comparison can tell frames apart). */
  firstToLast: number;
}

/**
 * For the browser test: output frames `ks` of an export drawn by the CPU rasteriser and by a
 * Pixi stage on the page (`Stage.render`, as the live stage draws; the page exporter's stage),
 * compared pixel by pixel.
 */
export async function rasterAgainstStage(prepared: PreparedCharacter, textures: Map<string, Texture>, take: Take, options: ExportOptions, ks: number[]): Promise<FrameComparison> {
  checkOptions(options);
  const { width, height } = options;
  const fps = options.fps ?? 24;
  const background = options.background ?? { kind: 'document' };
  const schedule = exportSchedule(take, fps);
  const replay = await TakeReplay.create(prepared, take, { transparent: background.kind !== 'document' });
  let pixi: OffscreenStage | null = null;
  try {
    const images = await layerImages(textures);
    const cpu = new RasterStage(replay.sim, rasterTextures(images), width, height, background, cssColour);
    cpu.swaps = replay.swaps;
    pixi = await OffscreenStage.create(replay.sim, textures, width, height, background);
    pixi.stage.swaps = replay.swaps;
    const drawn: Uint8ClampedArray[] = [];
    let sum = 0, max = 0, over = 0;
    for (const k of [...ks].sort((a, b) => a - b)) {
      if (!(k >= 0 && k < schedule.length)) throw new Error(`frame ${k} is not in the export (0..${schedule.length - 1})`);
      replay.seek(schedule[k]);
      const a = cpu.draw().straight();
      pixi.draw();
      const b = pixi.pixels();
      let s = 0;
      for (let i = 0; i < a.length; i += 4) {
        let worst = 0;
        for (let c = 0; c < 4; c++) {
          const d = Math.abs(a[i + c] - b[i + c]);
          s += d;
          if (d > worst) worst = d;
        }
        if (worst > max) max = worst;
        if (worst > 8) over++;
      }
      sum += s / a.length;
      drawn.push(a);
    }
    const [first, last] = [drawn[0], drawn[drawn.length - 1]];
    let fl = 0;
    for (let i = 0; i < first.length; i++) fl += Math.abs(first[i] - last[i]);
    return { frames: drawn.length, meanDiff: sum / drawn.length, maxDiff: max, over8: over / ((drawn.length * first.length) / 4), firstToLast: fl / first.length };
  } finally {
    pixi?.destroy();
    replay.destroy();
  }
}
