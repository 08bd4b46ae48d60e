/**
 * Frame-exact export of a take, independent of real time: the take is replayed (TakeReplay, the
 * same function as live replay and the tests), each output frame is drawn on an OffscreenStage
 * and handed to a WebCodecs VideoEncoder whose packets mediabunny muxes into WebM (VP9, else
 * VP8) or MP4 (H.264); or quantised into a GIF (gifenc). The file has exactly
 * round(duration x fps) frames, duration being the take's trimmed length. The page stays
 * responsive: the exporter yields to the event loop between frames, and an AbortSignal cancels.
 */
import type { Texture } from 'pixi.js';
import { BufferTarget, EncodedPacket, EncodedVideoPacketSource, Mp4OutputFormat, Output, WebMOutputFormat, type VideoCodec } from 'mediabunny';
import { GIFEncoder, applyPalette, quantize } from 'gifenc';
import type { PreparedCharacter } from '../core/sim/prepare';
import { TakeReplay } from '../core/take/replay';
import { takeDuration, type Take } from '../core/take/types';
import { OffscreenStage, type Background } from './offscreen';

export type ExportFormat = 'webm' | 'mp4' | 'gif';

export interface ExportOptions {
  format: ExportFormat;
  width: number;
  height: number;
  /** Output frames per second (24 by default); the take is sampled at these times. */
  fps?: number;
  background?: Background;
  /** Bits per second for video (default: about 0.1 bit per pixel per frame, at least 1 Mbit/s). */
  bitrate?: number;
  onProgress?: (done: number, total: number) => void;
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
  /** Where the time went, ms: replaying the simulation, drawing frames, encoding and muxing (the rest). */
  timing: { setupMs: number; simulateMs: number; drawMs: number; yieldMs: number; captureMs: number; encodeWaitMs: number };
}

export const MAX_EXPORT_SIZE = 3840;

export class ExportCancelled extends Error {
  constructor() {
    super('Export cancelled');
    this.name = 'AbortError';
  }
}

/** How many frames an export of `take` at `fps` has, and which take frame each shows. */
export function exportSchedule(take: Take, fps: number): number[] {
  const n = Math.max(1, Math.round(takeDuration(take) * fps));
  const [start, end] = take.trim;
  return Array.from({ length: n }, (_, k) => Math.min(end - 1, start + Math.floor((k * take.fps) / fps + 1e-9)));
}

let yieldTiming: ExportResult['timing'] | null = null;
const yieldToPage = async () => {
  const t = performance.now();
  await new Promise<void>((r) => setTimeout(r, 0));
  if (yieldTiming) yieldTiming.yieldMs += performance.now() - t;
};

interface CodecChoice {
  config: VideoEncoderConfig;
  muxCodec: VideoCodec;
  alpha: boolean;
}

/** The first codec this browser encodes at this size: VP9 then VP8 for WebM, H.264 for MP4. */
export async function chooseCodec(format: 'webm' | 'mp4', width: number, height: number, fps: number, bitrate: number, wantAlpha: boolean): Promise<CodecChoice> {
  if (typeof VideoEncoder === 'undefined') throw new Error('this browser has no WebCodecs VideoEncoder; export a GIF instead');
  const tries: [string, VideoCodec][] =
    format === 'webm'
      ? [['vp09.00.10.08', 'vp9'], ['vp8', 'vp8']]
      : [[width * height > 1280 * 720 ? 'avc1.640033' : 'avc1.42001f', 'avc'], ['avc1.640033', 'avc'], ['avc1.4d0033', 'avc']];
  for (const alpha of wantAlpha && format === 'webm' ? [true, false] : [false]) {
    for (const [codec, muxCodec] of tries) {
      const config: VideoEncoderConfig = {
        codec,
        width,
        height,
        bitrate,
        framerate: fps,
        latencyMode: 'quality',
        alpha: alpha ? 'keep' : 'discard',
        ...(muxCodec === 'avc' ? { avc: { format: 'avc' as const } } : {}),
      };
      const s = await VideoEncoder.isConfigSupported(config).catch(() => ({ supported: false }));
      if (s.supported) return { config, muxCodec, alpha };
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
}

export async function exportTake(prepared: PreparedCharacter, textures: Map<string, Texture>, take: Take, options: ExportOptions): Promise<ExportResult> {
  checkOptions(options);
  const t0 = performance.now();
  const fps = options.fps ?? 24;
  const background = options.background ?? { kind: 'document' };
  const { width, height, format, signal } = options;
  const schedule = exportSchedule(take, fps);
  const replay = await TakeReplay.create(prepared, take, { transparent: background.kind !== 'document' });
  let out: OffscreenStage | null = null;
  try {
    out = await OffscreenStage.create(replay.sim, textures, width, height, background);
    const stage = out;
    const timing = { setupMs: performance.now() - t0, simulateMs: 0, drawMs: 0, yieldMs: 0, captureMs: 0, encodeWaitMs: 0 };
    yieldTiming = timing;
    const frameAt = async (k: number) => {
      if (signal?.aborted) throw new ExportCancelled();
      const a = performance.now();
      replay.seek(schedule[k]);
      const b = performance.now();
      const canvas = stage.draw();
      timing.simulateMs += b - a;
      timing.drawMs += performance.now() - b;
      options.onProgress?.(k + 1, schedule.length);
      return canvas;
    };
    let result: Omit<ExportResult, 'seconds' | 'timing'>;
    if (format === 'gif') result = await encodeGif(stage, schedule.length, fps, background.kind === 'transparent', frameAt);
    else result = await encodeVideo(format, width, height, fps, schedule.length, options.bitrate ?? Math.max(1_000_000, Math.round(0.1 * width * height * fps)), background.kind === 'transparent', frameAt, signal);
    return { ...result, seconds: (performance.now() - t0) / 1000, timing };
  } finally {
    out?.destroy();
    replay.destroy();
  }
}

async function encodeVideo(
  format: 'webm' | 'mp4',
  width: number,
  height: number,
  fps: number,
  count: number,
  bitrate: number,
  wantAlpha: boolean,
  frameAt: (k: number) => Promise<HTMLCanvasElement>,
  signal?: AbortSignal,
): Promise<Omit<ExportResult, 'seconds' | 'timing'>> {
  const choice = await chooseCodec(format, width, height, fps, bitrate, wantAlpha);
  const output = new Output({ format: format === 'webm' ? new WebMOutputFormat() : new Mp4OutputFormat({ fastStart: 'in-memory' }), target: new BufferTarget() });
  const source = new EncodedVideoPacketSource(choice.muxCodec);
  output.addVideoTrack(source, { frameRate: fps });
  await output.start();
  let failure: Error | null = null;
  let muxing: Promise<void> = Promise.resolve();
  let first = true;
  const encoder = new VideoEncoder({
    output: (chunk, meta) => {
      const packet = EncodedPacket.fromEncodedChunk(chunk);
      const m = first ? meta : undefined;
      first = false;
      muxing = muxing.then(() => source.add(packet, m)).catch((e: Error) => {
        failure ??= e;
      });
    },
    error: (e) => {
      failure ??= new Error(`video encoder: ${e.message}`);
    },
  });
  encoder.configure(choice.config);
  const frameUs = 1e6 / fps;
  const keyEvery = Math.max(1, Math.round(fps * 2));
  try {
    for (let k = 0; k < count; k++) {
      const canvas = await frameAt(k);
      if (failure) throw failure;
      const c0 = performance.now();
      const frame = new VideoFrame(canvas, { timestamp: Math.round(k * frameUs), duration: Math.round((k + 1) * frameUs) - Math.round(k * frameUs), alpha: choice.alpha ? 'keep' : 'discard' });
      const c1 = performance.now();
      encoder.encode(frame, { keyFrame: k % keyEvery === 0 });
      frame.close();
      // Backpressure: let the encoder drain, and let the page breathe.
      while (encoder.encodeQueueSize > 4) await new Promise<void>((r) => encoder.addEventListener('dequeue', () => r(), { once: true }));
      if (yieldTiming) {
        yieldTiming.captureMs += c1 - c0;
        yieldTiming.encodeWaitMs += performance.now() - c1;
      }
      await yieldToPage();
    }
    const f0 = performance.now();
    await encoder.flush();
    await muxing;
    if (yieldTiming) yieldTiming.encodeWaitMs += performance.now() - f0;
    if (failure) throw failure;
    if (signal?.aborted) throw new ExportCancelled();
    await output.finalize();
  } catch (e) {
    if (encoder.state !== 'closed') encoder.close();
    if (output.state !== 'finalized') await output.cancel().catch(() => {});
    throw e;
  }
  if (encoder.state !== 'closed') encoder.close();
  const buffer = output.target.buffer!;
  const mime = format === 'webm' ? 'video/webm' : 'video/mp4';
  return { blob: new Blob([buffer], { type: mime }), mime, codec: choice.config.codec, frames: count, fps, width, height, transparent: choice.alpha };
}

async function encodeGif(stage: OffscreenStage, count: number, fps: number, transparent: boolean, frameAt: (k: number) => Promise<HTMLCanvasElement>): Promise<Omit<ExportResult, 'seconds' | 'timing'>> {
  const gif = GIFEncoder();
  const { width, height } = stage;
  // GIF delays are whole centiseconds: spread the rounding so frame k starts at round(k/fps) cs.
  const cs = (k: number) => Math.round((k * 100) / fps);
  for (let k = 0; k < count; k++) {
    await frameAt(k);
    const rgba = stage.pixels();
    const format = transparent ? 'rgba4444' : 'rgb565';
    const palette = quantize(rgba, 256, transparent ? { format, oneBitAlpha: true } : { format });
    const index = applyPalette(rgba, palette, format);
    const transparentIndex = transparent ? Math.max(0, palette.findIndex((c) => c[3] === 0)) : 0;
    gif.writeFrame(index, width, height, { palette, delay: Math.max(1, cs(k + 1) - cs(k)) * 10, repeat: 0, ...(transparent ? { transparent: true, transparentIndex, dispose: 2 } : {}) });
    await yieldToPage();
  }
  gif.finish();
  const bytes = gif.bytes();
  return { blob: new Blob([bytes as Uint8Array<ArrayBuffer>], { type: 'image/gif' }), mime: 'image/gif', codec: 'gif', frames: count, fps, width, height, transparent };
}
