import { hypot } from '../math/hypot';

/**
 * The origin's trajectory for the follow rig: a polyline of the origin's past positions,
 * parametrised by arc length. Arc lengths grow with the path (the head is at `length`); old
 * points are dropped once no reference point can reach them. Before the first point the path
 * extends straight along its first segment.
 */
export class Trajectory {
  private xs: number[] = [];
  private ys: number[] = [];
  private ss: number[] = [];

  /** Starts over from a polyline, tail first, head (the origin) last. */
  resetFromPolyline(points: ArrayLike<number>): void {
    this.xs = [];
    this.ys = [];
    this.ss = [];
    const n = points.length / 2;
    let s = 0;
    for (let i = 0; i < n; i++) {
      const x = points[2 * i], y = points[2 * i + 1];
      if (i > 0) {
        const d = Math.hypot(x - this.xs[this.xs.length - 1], y - this.ys[this.ys.length - 1]);
        if (d < 1e-6) continue;
        s += d;
      }
      this.xs.push(x);
      this.ys.push(y);
      this.ss.push(s);
    }
  }

  get length(): number {
    return this.ss[this.ss.length - 1];
  }

  get start(): number {
    return this.ss[0];
  }

  get head(): [number, number] {
    return [this.xs[this.xs.length - 1], this.ys[this.ys.length - 1]];
  }

  /** Appends the origin's new position if it moved at least `minStep` px. */
  push(x: number, y: number, minStep = 0.25): void {
    const n = this.xs.length;
    const d = hypot(x - this.xs[n - 1], y - this.ys[n - 1]);
    if (d < minStep) {
      // Small moves still move the head so the path ends exactly at the origin.
      if (n >= 2) {
        this.xs[n - 1] = x;
        this.ys[n - 1] = y;
        this.ss[n - 1] = this.ss[n - 2] + hypot(x - this.xs[n - 2], y - this.ys[n - 2]);
      }
      return;
    }
    this.xs.push(x);
    this.ys.push(y);
    this.ss.push(this.ss[n - 1] + d);
  }

  /** Drops points older than arc length `s` (keeping one before it). */
  trimBefore(s: number): void {
    let k = 0;
    while (k + 2 < this.ss.length && this.ss[k + 1] < s) k++;
    if (k > 0) {
      dropFront(this.xs, k);
      dropFront(this.ys, k);
      dropFront(this.ss, k);
    }
  }

  /** Position at arc length s. */
  at(s: number, out: [number, number] = [0, 0]): [number, number] {
    const S = this.ss, n = S.length;
    if (n === 1) {
      out[0] = this.xs[0];
      out[1] = this.ys[0];
      return out;
    }
    let i: number;
    if (s <= S[0]) i = 0;
    else if (s >= S[n - 1]) i = n - 2;
    else {
      let lo = 0, hi = n - 1;
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (S[mid] <= s) lo = mid; else hi = mid;
      }
      i = lo;
    }
    const span = S[i + 1] - S[i];
    const u = span > 0 ? (s - S[i]) / span : 0;
    const clamped = s >= S[n - 1] ? 1 : u;
    out[0] = this.xs[i] + (this.xs[i + 1] - this.xs[i]) * clamped;
    out[1] = this.ys[i] + (this.ys[i + 1] - this.ys[i]) * clamped;
    return out;
  }

  get pointCount(): number {
    return this.xs.length;
  }
}

/** Removes the first k entries in place (splice would return them in a new array). */
function dropFront(a: number[], k: number): void {
  a.copyWithin(0, k);
  a.length -= k;
}
