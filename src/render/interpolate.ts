/**
 * Display-rate interpolation for the live stage (no Pixi, so it is tested in Node): keeps the
 * layer vertices of the last two simulation frames and the particles of the previous frame by
 * id, and blends them by `alpha` (0: the older frame, 1: the newer, i.e. the simulation as it
 * is). It only blends between capture() calls on consecutive frames of the same simulation; a
 * simulation that was reset, stepped without a capture, swapped or exported is drawn as it is.
 */

/** What the interpolator reads of a Simulation. */
export interface FrameSource {
  readonly frame: number;
  layerVertices(layerId: string): Float64Array;
  particles(): [number, number][];
  particleIds(): number[];
}

export class PoseInterpolator {
  private layers: { prev: Float64Array; cur: Float64Array }[] = [];
  private ids: readonly string[] = [];
  private source: FrameSource | null = null;
  private frame = -1;
  private alphaNow = 1;
  /** Particles of the previous and the newest captured frame: id -> slot, and x, y per slot. */
  private prevIndex = new Map<number, number>();
  private prevXY = new Float64Array(0);
  private curIndex = new Map<number, number>();
  private curXY = new Float64Array(0);
  private readonly blended: [number, number][] = [];

  get alpha(): number {
    return this.alphaNow;
  }

  /** After each simulation frame of the live loop. */
  capture(sim: FrameSource, layerIds: readonly string[]): void {
    const fresh = sim !== this.source || sim.frame !== this.frame + 1 || layerIds !== this.ids;
    if (fresh) this.layers = layerIds.map((id) => ({ prev: Float64Array.from(sim.layerVertices(id)), cur: Float64Array.from(sim.layerVertices(id)) }));
    else
      for (let k = 0; k < layerIds.length; k++) {
        const b = this.layers[k];
        const t = b.prev;
        b.prev = b.cur;
        b.cur = t;
        b.cur.set(sim.layerVertices(layerIds[k]));
      }
    // Swap the particle maps, then record this frame's.
    const ti = this.prevIndex, txy = this.prevXY;
    this.prevIndex = this.curIndex;
    this.prevXY = this.curXY;
    this.curIndex = ti;
    this.curXY = txy;
    if (fresh) this.prevIndex.clear();
    const ps = sim.particles(), pids = sim.particleIds();
    const n = Math.min(ps.length, pids.length);
    this.curIndex.clear();
    if (this.curXY.length < 2 * n) this.curXY = new Float64Array(4 * n + 16);
    for (let i = 0; i < n; i++) {
      this.curIndex.set(pids[i], i);
      this.curXY[2 * i] = ps[i][0];
      this.curXY[2 * i + 1] = ps[i][1];
    }
    this.source = sim;
    this.frame = sim.frame;
    this.ids = layerIds;
  }

  setAlpha(alpha: number): void {
    this.alphaNow = Math.min(1, Math.max(0, alpha));
  }

  /** Blending now: the simulation is where the last capture() left it, and alpha < 1. */
  active(sim: FrameSource | null, layerIds: readonly string[]): boolean {
    return !!sim && sim === this.source && sim.frame === this.frame && layerIds === this.ids && this.alphaNow < 1;
  }

  /** Layer k's vertices, blended, into `out` (only when active()). */
  layerInto(k: number, out: Float32Array | Float64Array): void {
    const { prev, cur } = this.layers[k];
    const a = this.alphaNow;
    for (let i = 0; i < out.length; i++) out[i] = prev[i] + (cur[i] - prev[i]) * a;
  }

  /** The simulation's particles, each blended from where it was a frame ago when it was alive then. */
  particles(sim: FrameSource): [number, number][] {
    const ps = sim.particles(), ids = sim.particleIds();
    const out = this.blended;
    out.length = ps.length;
    const a = this.alphaNow;
    for (let i = 0; i < ps.length; i++) {
      const q = out[i] ?? (out[i] = [0, 0]);
      const j = i < ids.length ? this.prevIndex.get(ids[i]) : undefined;
      q[0] = j === undefined ? ps[i][0] : this.prevXY[2 * j] + (ps[i][0] - this.prevXY[2 * j]) * a;
      q[1] = j === undefined ? ps[i][1] : this.prevXY[2 * j + 1] + (ps[i][1] - this.prevXY[2 * j + 1]) * a;
    }
    return out;
  }
}
