/**
 * Encoding one range of export frames, the same on the page and in an export worker: each frame
 * is drawn by the caller (`draw(k)` returns the canvas holding output frame k) and handed to a
 * WebCodecs VideoEncoder, or quantised into GIF frames (gifenc). A range starts on a key frame
 * and carries everything needed to append it to the ranges before it: the encoded packets (in
 * decode order, timestamps of the whole export) and, for video, the decoder configuration.
 */
import type { VideoCodec } from 'mediabunny';
import { GIFEncoder, applyPalette, quantize } from 'gifenc';
import type { PreparedCharacter } from '../core/sim/prepare';
import type { Take } from '../core/take/types';
import type { Background } from './offscreen';
import { isKeyFrame, type FrameRange } from './plan';
import type { Raster } from './raster';

/** RGBA pixels in memory, premultiplied (a CPU raster, or frames held for the bare encoder). */
export type PixelFrame = Pick<Raster, 'width' | 'height' | 'data'> & Partial<Pick<Raster, 'straight'>>;

export type ExportFormat = 'webm' | 'mp4' | 'gif';

/** What draws export frames in the workers: the CPU rasteriser or Pixi's WebGL. */
export type DrawWith = 'cpu' | 'webgl';

export interface CodecChoice {
  config: VideoEncoderConfig;
  muxCodec: VideoCodec;
  alpha: boolean;
  /** Whether the browser offered a hardware encoder for this configuration. */
  hardware: boolean;
}

/**
 * Where the time of one range went, ms. setupMs: from the request until the range could draw,
 * made of startMs (the request reaching the worker: its structured clone), replayMs (building
 * the replay), texturesMs (the layer images as pixels), seekMs (simulating up to the range's
 * first frame) and the rest (the stage). Then per frame: simulateMs, drawMs, captureMs (making
 * the VideoFrame), encodeWaitMs (waiting for the encoder's queue); flushMs: the encoder's flush
 * at the end.
 */
export interface RangeTiming {
  setupMs: number;
  startMs: number;
  replayMs: number;
  texturesMs: number;
  seekMs: number;
  simulateMs: number;
  drawMs: number;
  captureMs: number;
  encodeWaitMs: number;
  flushMs: number;
}

export const emptyTiming = (): RangeTiming => ({ setupMs: 0, startMs: 0, replayMs: 0, texturesMs: 0, seekMs: 0, simulateMs: 0, drawMs: 0, captureMs: 0, encodeWaitMs: 0, flushMs: 0 });

/** The shortest time between two progress reports from a worker to the page, ms. */
export const PROGRESS_MS = 100;

/** Milliseconds on a clock shared by the page and its workers. */
export const wallClock = (): number => performance.timeOrigin + performance.now();

/** One encoded frame: what mediabunny's EncodedPacket needs, in a form that crosses postMessage. */
export interface Packet {
  data: Uint8Array<ArrayBuffer>;
  key: boolean;
  /** Microseconds from the start of the export. */
  timestamp: number;
  duration: number;
}

export interface EncodedRange {
  packets: Packet[];
  /** The encoder's decoder configuration (codec string, size, avcC for H.264), null for GIF. */
  decoder: VideoDecoderConfig | null;
  /** GIF: this range's bytes (the first range has the header, no range has the trailer). */
  gif: Uint8Array<ArrayBuffer> | null;
  timing: RangeTiming;
  /** When the worker finished the range (wallClock), to time the result's way back. */
  doneAt?: number;
}

/** Draws output frame k (simulating up to it first) and returns what shows it: a canvas, or the CPU raster. */
export type DrawFrame<D = HTMLCanvasElement | OffscreenCanvas> = (k: number, timing: RangeTiming) => Promise<D>;

function bytesOf(src: AllowSharedBufferSource): Uint8Array<ArrayBuffer> {
  const view = ArrayBuffer.isView(src) ? new Uint8Array(src.buffer, src.byteOffset, src.byteLength) : new Uint8Array(src);
  return new Uint8Array(view);
}

/** A plain copy of a decoder configuration (structured-cloneable, detached from the encoder's buffers). */
function plainDecoderConfig(c: VideoDecoderConfig): VideoDecoderConfig {
  const cs = c.colorSpace;
  return {
    codec: c.codec,
    ...(c.codedWidth !== undefined ? { codedWidth: c.codedWidth, codedHeight: c.codedHeight } : {}),
    ...(c.displayAspectWidth !== undefined ? { displayAspectWidth: c.displayAspectWidth, displayAspectHeight: c.displayAspectHeight } : {}),
    ...(c.description ? { description: bytesOf(c.description) } : {}),
    ...(cs ? { colorSpace: { primaries: cs.primaries, transfer: cs.transfer, matrix: cs.matrix, fullRange: cs.fullRange } } : {}),
  };
}

/** Makes the VideoFrame of a drawn frame. */
export type Capture<D = HTMLCanvasElement | OffscreenCanvas> = (drawn: D, init: VideoFrameInit) => VideoFrame;

/** The canvas itself as the frame (a GPU-backed frame: the fast path into a hardware encoder). */
export const canvasCapture: Capture = (canvas, init) => new VideoFrame(canvas, init);

/**
 * The drawn pixels read back (WebGL readPixels) into a frame in memory: what a software encoder
 * wants. Handing it the canvas instead makes the browser read the GPU frame back on the encoder's
 * side, which in Chromium with software WebGL takes several times longer than encoding. Opaque
 * frames only (the pixels are premultiplied by alpha).
 */
export function readbackCapture(canvas: HTMLCanvasElement | OffscreenCanvas, width: number, height: number): Capture {
  const gl = canvas.getContext('webgl2') ?? canvas.getContext('webgl');
  if (!gl) throw new Error('export: the stage canvas has no WebGL context to read frames from');
  const rowBytes = width * 4;
  const raw = new Uint8Array(rowBytes * height);
  return (_, init) => {
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, raw);
    // WebGL rows run bottom to top; a VideoFrame's top to bottom.
    const top = new Uint8Array(rowBytes * height);
    for (let y = 0; y < height; y++) top.set(raw.subarray((height - 1 - y) * rowBytes, (height - y) * rowBytes), y * rowBytes);
    return new VideoFrame(top, { format: 'RGBX', codedWidth: width, codedHeight: height, timestamp: init.timestamp ?? 0, ...(init.duration !== undefined ? { duration: init.duration } : {}) });
  };
}

/**
 * A frame drawn by the CPU rasteriser, copied into a VideoFrame in memory: RGBX of the
 * premultiplied pixels when opaque (what WebGL's read-back gives: uncovered pixels are black),
 * straight RGBA when the encoder keeps alpha.
 */
export function rasterCapture(alpha: boolean): Capture<PixelFrame> {
  let straight: Uint8ClampedArray<ArrayBuffer> | null = null;
  return (raster, init) => {
    if (alpha && !raster.straight) throw new Error('export: a frame with alpha needs its straight pixels');
    const data = alpha && raster.straight ? raster.straight((straight ??= new Uint8ClampedArray(raster.data.length))) : raster.data;
    return new VideoFrame(data, { format: alpha ? 'RGBA' : 'RGBX', codedWidth: raster.width, codedHeight: raster.height, timestamp: init.timestamp ?? 0, ...(init.duration !== undefined ? { duration: init.duration } : {}) });
  };
}

/** The capture an encoder wants: the canvas for a hardware encoder or a transparent frame, read-back pixels otherwise. */
export function captureFor(choice: CodecChoice, canvas: HTMLCanvasElement | OffscreenCanvas, width: number, height: number): Capture {
  return choice.hardware || choice.alpha ? canvasCapture : readbackCapture(canvas, width, height);
}

export interface VideoRangeJob {
  choice: CodecChoice;
  fps: number;
  range: FrameRange;
  keyEvery: number;
}

/** A configured VideoEncoder collecting its packets (configuring starts the codec: a worker opens it before its setup, which then overlaps). */
export interface OpenEncoder {
  encoder: VideoEncoder;
  packets: Packet[];
  decoder: VideoDecoderConfig | null;
  failure: Error | null;
}

export function openEncoder(choice: CodecChoice): OpenEncoder {
  const open: OpenEncoder = { encoder: null as unknown as VideoEncoder, packets: [], decoder: null, failure: null };
  open.encoder = new VideoEncoder({
    output: (chunk, meta) => {
      const data = new Uint8Array(chunk.byteLength);
      chunk.copyTo(data);
      if (meta?.decoderConfig && !open.decoder) open.decoder = plainDecoderConfig(meta.decoderConfig);
      open.packets.push({ data, key: chunk.type === 'key', timestamp: chunk.timestamp, duration: chunk.duration ?? 0 });
    },
    error: (e) => {
      open.failure ??= new Error(`video encoder: ${e.message}`);
    },
  });
  open.encoder.configure(choice.config);
  return open;
}

/**
 * Encodes output frames `range.from`..`range.to` into packets, with `open` (default: an encoder
 * opened now; it is closed at the end either way). `aborted()` is asked before every frame.
 */
export async function encodeVideoRange<D>(job: VideoRangeJob, draw: DrawFrame<D>, capture: Capture<D>, aborted: () => boolean, onFrame: () => void, open: OpenEncoder = openEncoder(job.choice)): Promise<EncodedRange> {
  const { choice, fps, range, keyEvery } = job;
  const timing = emptyTiming();
  const { encoder, packets } = open;
  const frameUs = 1e6 / fps;
  try {
    for (let k = range.from; k < range.to; k++) {
      if (aborted()) return { packets: [], decoder: null, gif: null, timing };
      const drawn = await draw(k, timing);
      if (open.failure) throw open.failure;
      const c0 = performance.now();
      const frame = capture(drawn, { timestamp: Math.round(k * frameUs), duration: Math.round((k + 1) * frameUs) - Math.round(k * frameUs), alpha: choice.alpha ? 'keep' : 'discard' });
      const c1 = performance.now();
      encoder.encode(frame, { keyFrame: isKeyFrame(k, range.from, keyEvery) });
      frame.close();
      // Backpressure: a few frames in flight keep the encoder busy while the next one is drawn.
      while (encoder.encodeQueueSize > 2) await new Promise<void>((r) => encoder.addEventListener('dequeue', () => r(), { once: true }));
      timing.captureMs += c1 - c0;
      timing.encodeWaitMs += performance.now() - c1;
      onFrame();
    }
    const f0 = performance.now();
    await encoder.flush();
    timing.flushMs += performance.now() - f0;
    if (open.failure) throw open.failure;
  } finally {
    if (encoder.state !== 'closed') encoder.close();
  }
  if (packets.length !== range.to - range.from) throw new Error(`the video encoder gave ${packets.length} packets for ${range.to - range.from} frames`);
  return { packets, decoder: open.decoder, gif: null, timing };
}

export interface GifRangeJob {
  fps: number;
  range: FrameRange;
  transparent: boolean;
  width: number;
  height: number;
}

/** GIF delays are whole centiseconds: spread the rounding so frame k starts at round(k/fps) cs. */
const gifDelayMs = (k: number, fps: number) => {
  const cs = (i: number) => Math.round((i * 100) / fps);
  return Math.max(1, cs(k + 1) - cs(k)) * 10;
};

/** Quantises output frames of `range` into GIF frames; `pixels()` reads the frame `draw` made. */
export async function encodeGifRange<D>(job: GifRangeJob, draw: DrawFrame<D>, pixels: () => Uint8ClampedArray, aborted: () => boolean, onFrame: () => void): Promise<EncodedRange> {
  const { fps, range, transparent, width, height } = job;
  const timing = emptyTiming();
  // The first range writes the header with its first frame; later ranges only frames.
  const gif = GIFEncoder({ auto: range.from === 0 });
  const format = transparent ? 'rgba4444' : 'rgb565';
  for (let k = range.from; k < range.to; k++) {
    if (aborted()) break;
    await draw(k, timing);
    const c0 = performance.now();
    const rgba = pixels();
    const c1 = performance.now();
    const palette = quantize(rgba, 256, transparent ? { format, oneBitAlpha: true } : { format });
    const index = applyPalette(rgba, palette, format);
    const transparentIndex = transparent ? Math.max(0, palette.findIndex((c) => c[3] === 0)) : 0;
    gif.writeFrame(index, width, height, { palette, delay: gifDelayMs(k, fps), repeat: 0, ...(transparent ? { transparent: true, transparentIndex, dispose: 2 } : {}) });
    timing.captureMs += c1 - c0;
    timing.encodeWaitMs += performance.now() - c1;
    onFrame();
  }
  return { packets: [], decoder: null, gif: new Uint8Array(gif.bytesView()), timing };
}

/**
 * A layer's image for an export worker: `key` names the image for as long as it exists (the
 * same image, the same key), so a warm worker keeps what it made of it (its pixels) for the next
 * export; `bitmap` is null when the worker holds that key already.
 */
export interface LayerImage {
  /** Layer id, or alternativeKey of a swap set's image. */
  id: string;
  key: string;
  bitmap: ImageBitmap | null;
}

/** What the main thread asks an export worker (src/worker/export.worker.ts) to do: one range. */
export interface RangeRequest {
  /** The character, or null when the worker holds it from its last range (under `preparedKey`). */
  prepared: PreparedCharacter | null;
  /** Names `prepared` for as long as that object exists (a prepared character is never changed in place). */
  preparedKey: string;
  take: Take;
  /** The layer images (an image the worker already holds from its last range comes without its bitmap). */
  images: LayerImage[];
  width: number;
  height: number;
  background: Background;
  schedule: number[];
  /** Who draws the frames: the CPU rasteriser (raster.ts) or Pixi's WebGL on an OffscreenCanvas. */
  drawWith: DrawWith;
  job: { kind: 'video'; video: VideoRangeJob } | { kind: 'gif'; gif: GifRangeJob };
  /** When the page sent the request (wallClock). */
  sentAt: number;
}

/** Thrown (by name) when this browser's workers cannot draw WebGL; the exporter then draws on the page. */
export const NO_WORKER_WEBGL = 'ExportNoWorkerWebGL';


/** The export worker's protocol (src/worker/export.worker.ts implements it; export.ts calls it through Comlink). */
export interface ExportWorkerApi {
  /** Encodes one range; `onFrames(n)`: n more frames are done (told at most every PROGRESS_MS, and all by the end). */
  encodeRange(req: RangeRequest, onFrames: (n: number) => void): Promise<EncodedRange>;
  /** The benchmark's bare encoder: holds these frames (premultiplied RGBA, opaque) for `bareEncode`. */
  bareLoad(frames: Uint8ClampedArray<ArrayBuffer>[], width: number, height: number): Promise<void>;
  /** Encodes the held frames as `job` (frame `range.from + i` is the i-th held one); resolves with the packet count. */
  bareEncode(job: VideoRangeJob): Promise<number>;
}
