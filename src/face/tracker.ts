/**
 * The face tracker: @vladmandic/face-api (TensorFlow.js) in the page, its models served by the app
 * at `face-models/` (scripts/vite-plugin-face-models.ts) — nothing is fetched from elsewhere and no
 * image leaves the machine. Per video frame: the tiny face detector (224 px input), then the 68
 * landmarks in the face box (the full or the tiny landmark net), then the head pose (pose.ts).
 * The library (1.3 MB with TensorFlow.js) loads only when the face panel starts the camera.
 */
import { headPose, type HeadPose } from './pose';

export type LandmarkModel = 'full' | 'tiny';
export type FaceBackend = 'auto' | 'webgl' | 'cpu';

/** True when WebGL is there but drawn by a software rasteriser (or not there at all). */
export function softwareWebGl(): boolean {
  const gl = document.createElement('canvas').getContext('webgl2') ?? document.createElement('canvas').getContext('webgl');
  if (!gl) return true;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return /swiftshader|llvmpipe|softpipe|software/i.test(name);
}

export interface TrackResult {
  pose: HeadPose | null;
  /** Whether the detector ran on this frame (else the box came from the last landmarks). */
  detected: boolean;
  /** Detection (when it ran) + landmarks, milliseconds. */
  ms: number;
}

type FaceApi = typeof import('@vladmandic/face-api');
type Box = { x: number; y: number; width: number; height: number };

/** The detector runs again after this many tracked frames, or when tracking looks lost. */
const REDETECT_EVERY = 45;

/** A square face box around the landmarks, as the detector would draw it (brows to chin, a margin around). */
export function boxFromLandmarks(points: readonly { x: number; y: number }[]): Box {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const p of points) {
    x0 = Math.min(x0, p.x); x1 = Math.max(x1, p.x);
    y0 = Math.min(y0, p.y); y1 = Math.max(y1, p.y);
  }
  const size = 1.15 * Math.max(x1 - x0, y1 - y0);
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2 - 0.05 * size;
  return { x: cx - size / 2, y: cy - size / 2, width: size, height: size };
}

export class FaceTracker {
  private box: Box | null = null;
  private sinceDetect = 0;
  private readonly frame = document.createElement('canvas');
  private readonly crop = document.createElement('canvas');

  private constructor(
    private readonly api: FaceApi,
    readonly backend: string,
    readonly landmarks: LandmarkModel,
  ) {}

  /**
   * Loads the library and the models. Backend 'auto' (default) takes WebGL on a GPU and the CPU
   * backend where WebGL is drawn in software (SwiftShader, llvmpipe), where it is many times
   * slower; 'webgl' falls back to 'cpu' where WebGL fails.
   */
  static async create(options: { modelsUrl?: string; backend?: FaceBackend; landmarks?: LandmarkModel } = {}): Promise<FaceTracker> {
    const api = await import('@vladmandic/face-api');
    const url = options.modelsUrl ?? new URL('face-models/', document.baseURI).href;
    // The bundled TensorFlow.js (its typings in the package list only part of it).
    const tf = api.tf as unknown as { setBackend(name: string): Promise<boolean>; ready(): Promise<void>; getBackend(): string };
    const wanted = !options.backend || options.backend === 'auto' ? (softwareWebGl() ? 'cpu' : 'webgl') : options.backend;
    let ok = false;
    try {
      ok = await tf.setBackend(wanted);
    } catch {
      ok = false;
    }
    if (!ok) await tf.setBackend('cpu');
    await tf.ready();
    const landmarks = options.landmarks ?? 'tiny';
    await api.nets.tinyFaceDetector.loadFromUri(url);
    await (landmarks === 'tiny' ? api.nets.faceLandmark68TinyNet : api.nets.faceLandmark68Net).loadFromUri(url);
    return new FaceTracker(api, tf.getBackend(), landmarks);
  }

  /** Forget the face (the next frame runs the detector). */
  reset(): void {
    this.box = null;
  }

  /**
   * One frame. The frame is copied first (a live video moves on while the nets run). The face
   * box comes from the detector on the first frame, every REDETECT_EVERY frames and whenever
   * tracking looks lost, else from the previous frame's landmarks; then the landmark net runs on
   * that box alone.
   */
  async track(input: HTMLVideoElement | HTMLCanvasElement | HTMLImageElement): Promise<TrackResult> {
    const t0 = performance.now();
    const w = input instanceof HTMLVideoElement ? input.videoWidth : input instanceof HTMLImageElement ? input.naturalWidth : input.width;
    const h = input instanceof HTMLVideoElement ? input.videoHeight : input instanceof HTMLImageElement ? input.naturalHeight : input.height;
    if (!w || !h) return { pose: null, detected: false, ms: 0 };
    this.frame.width = w;
    this.frame.height = h;
    this.frame.getContext('2d')!.drawImage(input, 0, 0, w, h);
    let detected = false;
    if (!this.box || this.sinceDetect >= REDETECT_EVERY) {
      const d = await this.api.detectSingleFace(this.frame, new this.api.TinyFaceDetectorOptions({ inputSize: 160, scoreThreshold: 0.3 }));
      detected = true;
      this.sinceDetect = 0;
      this.box = d ? { x: d.box.x, y: d.box.y, width: d.box.width, height: d.box.height } : null;
      if (!this.box) return { pose: null, detected, ms: performance.now() - t0 };
    }
    this.sinceDetect++;
    const b = this.box;
    const x0 = Math.max(0, Math.floor(b.x)), y0 = Math.max(0, Math.floor(b.y));
    const x1 = Math.min(w, Math.ceil(b.x + b.width)), y1 = Math.min(h, Math.ceil(b.y + b.height));
    if (x1 - x0 < 16 || y1 - y0 < 16) {
      this.box = null;
      return { pose: null, detected, ms: performance.now() - t0 };
    }
    this.crop.width = x1 - x0;
    this.crop.height = y1 - y0;
    this.crop.getContext('2d')!.drawImage(this.frame, x0, y0, x1 - x0, y1 - y0, 0, 0, x1 - x0, y1 - y0);
    const net = this.landmarks === 'tiny' ? this.api.nets.faceLandmark68TinyNet : this.api.nets.faceLandmark68Net;
    const lm = await net.detectLandmarks(this.crop);
    const one = Array.isArray(lm) ? lm[0] : lm;
    const points = one.positions.map((p) => ({ x: p.x + x0, y: p.y + y0 }));
    const pose = headPose(points);
    // Lost: eyes implausibly close or far for the box (the face left it).
    const size = Math.max(x1 - x0, y1 - y0);
    if (!pose || pose.eyeDistance < 0.18 * size || pose.eyeDistance > 0.6 * size) {
      this.box = null;
      return { pose: null, detected, ms: performance.now() - t0 };
    }
    this.box = boxFromLandmarks(points);
    return { pose, detected, ms: performance.now() - t0 };
  }
}
