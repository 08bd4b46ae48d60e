/**
 * The One Euro filter (Casiez, Roussel and Vogel, CHI 2012): a low-pass filter whose cutoff rises
 * with the signal's speed, so a still head is steady (little jitter) and a moving one has little
 * lag. `minCutoff` (Hz) sets the smoothing at rest, `beta` how fast the cutoff rises with speed,
 * `dCutoff` (Hz) the smoothing of the speed estimate.
 */
export interface OneEuroParams {
  minCutoff: number;
  beta: number;
  dCutoff: number;
}

/** For signals in eye distances (position) and radians (roll), which move about alike. */
export const DEFAULT_ONE_EURO: OneEuroParams = { minCutoff: 1.0, beta: 0.5, dCutoff: 1.0 };

const alpha = (cutoff: number, dt: number) => {
  const tau = 1 / (2 * Math.PI * cutoff);
  return 1 / (1 + tau / dt);
};

export class OneEuroFilter {
  private x: number | null = null;
  private dx = 0;
  private t = 0;

  constructor(public params: OneEuroParams = DEFAULT_ONE_EURO) {}

  /** The filtered value of `value` sampled at time `t` (seconds). Non-finite input keeps the last output. */
  filter(value: number, t: number): number {
    if (!Number.isFinite(value)) return this.x ?? 0;
    if (this.x === null || !(t > this.t)) {
      if (this.x === null) {
        this.x = value;
        this.t = t;
      }
      return this.x;
    }
    const dt = t - this.t;
    const { minCutoff, beta, dCutoff } = this.params;
    const rawDx = (value - this.x) / dt;
    this.dx += alpha(dCutoff, dt) * (rawDx - this.dx);
    const cutoff = minCutoff + beta * Math.abs(this.dx);
    this.x += alpha(cutoff, dt) * (value - this.x);
    this.t = t;
    return this.x;
  }

  reset(): void {
    this.x = null;
    this.dx = 0;
    this.t = 0;
  }
}
