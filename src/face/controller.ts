/**
 * Face performance (docs/face.md): the camera, the tracking loop, smoothing, calibration and the
 * handles it drives. Each tracked video frame: head pose → One Euro filters (x, y, roll) → offset
 * from the neutral pose → targets of the bound control handles → Simulation.setControl, exactly as
 * a pointer holds a handle; so takes record face motion as ordinary tracks. Bound handles are
 * reserved on the player (pointers take the others). Stopping releases them and the camera.
 */
import { create } from 'zustand';
import type { Simulation } from '../core/sim/simulation';

/** What the face controller needs of the live player (src/app/player.ts's Player is one). */
export interface FacePlayer {
  readonly sim: Simulation;
  /** Handles the pointer must leave alone (driven by the face). */
  readonly reserved: Set<string>;
  /** Handles a pointer holds now. */
  readonly grabbed: Iterable<string>;
}
import { DEFAULT_ONE_EURO, OneEuroFilter, type OneEuroParams } from './oneEuro';
import { DEFAULT_GAINS, faceTargets, headOffset, type FaceBinding, type FaceGains, type Neutral } from './mapping';
import type { HeadPose } from './pose';
import type { FaceBackend, FaceTracker, LandmarkModel } from './tracker';

export interface FaceState {
  /** Camera and tracker state. */
  status: 'off' | 'starting' | 'on' | 'error';
  error: string | null;
  /** A face in the latest frame. */
  face: boolean;
  /** Tracking time of the latest frame and the median of the last 30 (ms). */
  trackMs: number;
  trackMedianMs: number;
  backend: string | null;
  bindings: FaceBinding[];
  gains: FaceGains;
  smoothing: OneEuroParams;
  neutral: Neutral | null;
  /** Latest filtered pose (for the panel), image pixels. */
  pose: HeadPose | null;
}

export const useFace = create<FaceState>(() => ({
  status: 'off',
  error: null,
  face: false,
  trackMs: 0,
  trackMedianMs: 0,
  backend: null,
  bindings: [],
  gains: { ...DEFAULT_GAINS },
  smoothing: { ...DEFAULT_ONE_EURO },
  neutral: null,
  pose: null,
}));

/** One sample of the tracking log (tests, diagnostics): raw and filtered pose, targets set. */
export interface FaceSample {
  t: number;
  raw: HeadPose | null;
  filtered: HeadPose | null;
  targets: Record<string, [number, number]>;
  ms: number;
  /** The detector ran (else only the landmarks, in the box the last frame's landmarks gave). */
  detected: boolean;
}

export class FaceController {
  private stream: MediaStream | null = null;
  readonly video: HTMLVideoElement;
  private tracker: FaceTracker | null = null;
  private running = false;
  private filters = { x: new OneEuroFilter(), y: new OneEuroFilter(), roll: new OneEuroFilter(), eyes: new OneEuroFilter() };
  private held = new Set<string>();
  /** Eye distance of the first face since the camera started (the filters' unit). */
  private unit: number | null = null;
  private recent: number[] = [];
  /** The last samples (at most 2000). */
  readonly log: FaceSample[] = [];

  constructor(
    private readonly currentPlayer: () => FacePlayer | null,
    private readonly options: { backend?: FaceBackend; landmarks?: LandmarkModel } = {},
  ) {
    this.video = document.createElement('video');
    this.video.muted = true;
    this.video.playsInline = true;
    this.video.setAttribute('aria-label', 'Camera preview');
  }

  async start(): Promise<void> {
    if (this.running || useFace.getState().status === 'starting') return;
    useFace.setState({ status: 'starting', error: null });
    try {
      if (!navigator.mediaDevices?.getUserMedia) throw new Error('this browser gives no camera access here (a secure context is needed)');
      this.stream = await navigator.mediaDevices.getUserMedia({ video: { width: { ideal: 640 }, height: { ideal: 480 }, facingMode: 'user' }, audio: false });
      this.video.srcObject = this.stream;
      await this.video.play();
      const { FaceTracker } = await import('./tracker');
      this.tracker ??= await FaceTracker.create(this.options);
      if (!this.stream) return; // stopped meanwhile
      this.running = true;
      for (const f of Object.values(this.filters)) f.reset();
      this.tracker.reset();
      this.unit = null;
      useFace.setState({ status: 'on', backend: this.tracker.backend, neutral: null });
      void this.loop();
    } catch (e) {
      this.stopCamera();
      useFace.setState({ status: 'error', error: `Camera: ${(e as Error).message}` });
    }
  }

  stop(): void {
    this.running = false;
    this.stopCamera();
    this.release();
    useFace.setState({ status: 'off', face: false, pose: null });
  }

  /** The current (filtered) pose becomes the neutral pose: the bound handles go back to rest. */
  calibrate(): void {
    const p = useFace.getState().pose;
    if (p) useFace.setState({ neutral: { ...p } });
  }

  setBindings(bindings: FaceBinding[]): void {
    this.release();
    useFace.setState({ bindings });
  }

  setSmoothing(p: OneEuroParams): void {
    for (const f of Object.values(this.filters)) f.params = p;
    useFace.setState({ smoothing: p });
  }

  private stopCamera(): void {
    this.stream?.getTracks().forEach((t) => t.stop());
    this.stream = null;
    this.video.srcObject = null;
  }

  /** Lets go of every handle the face held. */
  private release(): void {
    const p = this.currentPlayer();
    for (const id of this.held) {
      p?.reserved.delete(id);
      if (p && p.sim.character.handleIndex.has(id)) p.sim.releaseControl(id);
    }
    this.held.clear();
  }

  private async loop(): Promise<void> {
    let lastTime = -1;
    while (this.running && this.tracker) {
      // One tracking at a time, on a new video frame.
      await new Promise<void>((resolve) => {
        const v = this.video as HTMLVideoElement & { requestVideoFrameCallback?: (cb: () => void) => number };
        if (v.requestVideoFrameCallback) v.requestVideoFrameCallback(() => resolve());
        else requestAnimationFrame(() => resolve());
      });
      if (!this.running) break;
      if (this.video.currentTime === lastTime || this.video.readyState < 2) continue;
      lastTime = this.video.currentTime;
      let r;
      try {
        r = await this.tracker.track(this.video);
      } catch (e) {
        useFace.setState({ status: 'error', error: `Tracking: ${(e as Error).message}` });
        this.stop();
        return;
      }
      if (!this.running) break;
      this.onResult(r.pose, r.ms, performance.now() / 1000, r.detected);
    }
  }

  /** One tracking result (also the entry point for tests with synthetic poses). */
  onResult(raw: HeadPose | null, ms: number, t: number, detected = false): void {
    this.recent.push(ms);
    if (this.recent.length > 30) this.recent.shift();
    const sorted = [...this.recent].sort((a, b) => a - b);
    const patch: Partial<FaceState> = { trackMs: ms, trackMedianMs: sorted[sorted.length >> 1], face: !!raw };
    const sample: FaceSample = { t, raw, filtered: null, targets: {}, ms, detected };
    if (raw) {
      const f = this.filters;
      // Position is filtered in eye distances (the first face's), so one set of parameters fits any camera.
      const k = (this.unit ??= raw.eyeDistance);
      const filtered: HeadPose = { x: k * f.x.filter(raw.x / k, t), y: k * f.y.filter(raw.y / k, t), roll: f.roll.filter(raw.roll, t), eyeDistance: k * f.eyes.filter(raw.eyeDistance / k, t) };
      sample.filtered = filtered;
      patch.pose = filtered;
      const st = useFace.getState();
      const neutral = st.neutral ?? filtered;
      if (!st.neutral) patch.neutral = { ...filtered };
      this.apply(filtered, neutral, st, sample);
    }
    useFace.setState(patch);
    this.log.push(sample);
    if (this.log.length > 2000) this.log.shift();
  }

  private apply(pose: HeadPose, neutral: Neutral, st: FaceState, sample: FaceSample): void {
    const p = this.currentPlayer();
    if (!p) return;
    const sim = p.sim;
    const doc = sim.character.doc;
    const rest = (id: string): [number, number] | null => {
      const i = sim.character.handleIndex.get(id);
      const h = i === undefined ? undefined : doc.handles[i];
      return h && h.kind === 'control' ? [h.x, h.y] : null;
    };
    const grabbed = new Set(p.grabbed);
    const targets = faceTargets(st.bindings, rest, headOffset(pose, neutral, st.gains.mirror), st.gains);
    for (const [id, [x, y]] of targets) {
      if (grabbed.has(id) || !Number.isFinite(x) || !Number.isFinite(y)) continue;
      p.reserved.add(id);
      this.held.add(id);
      sim.setControl(id, x, y);
      sample.targets[id] = [x, y];
    }
  }

  destroy(): void {
    this.stop();
  }
}
