/**
 * Continuous particle–boundary collision that accounts for the boundary's own motion, run after
 * every physics step on both backends (docs/rigs.md, "Particles and moving boundaries").
 *
 * The engines sweep a fast particle against a moving rectangle only approximately (Box2D v3 does
 * not sweep bullets against the joints between two dynamic rectangles, and a drop can sink into
 * the crease where two segments meet, then fall out underneath). So, per frame, every collision
 * polyline (handle to handle) and every particle are moved linearly from where they were at the
 * end of the last frame to where they are now, and a particle is resolved against all segments
 * at once:
 *
 * 1. The earliest moment in the frame its path meets any segment (exact: per segment the roots
 *    of the collinearity quadratic, the meeting point within the segment; an open polyline's free
 *    ends widened by the particle's radius). None: the engine's result stands.
 * 2. Otherwise candidate places on the side it came from, each accepted only if the straight path
 *    from the particle's start to it meets no segment of any rig (the same exact test, without
 *    widening), in this order: just clear of the segment it met (radius + half thickness +
 *    0.5 px), slid along it to where the engine left the particle; where that comes within the
 *    clearance of a neighbour bent towards the particle, the bend's mitre point (clear of both);
 *    carried by the wedge of the two segments meeting nearest (its affine frame: a particle in
 *    a fold that is closing stays in it, crossing neither side, as long as the fold does not
 *    flip over); carried by the segment it met (its similarity frame: it cannot cross that
 *    segment's line); carried by the nearest handle; and last, where it started.
 *    If none is free (a boundary crumpled into overlapping folds), the nearest free place on
 *    rings round the first candidate, then round the engine's place; if still none (a fold
 *    folding through itself, its sides sweeping through the particle), where it started.
 * 3. Its velocity relative to the boundary there is reflected with its bounce (clear places), or
 *    it takes the boundary's velocity (carried).
 * 4. A particle that met nothing but ends within CENTRE_BAND of a segment's centre line (deep in
 *    its box, where the engine may push it out either way) is moved out to the side it is on.
 *
 * No object or array is created per frame; particles and segments whose boxes over the frame do not meet
 * are skipped. The same input gives the same output bit for bit.
 */
import { hypot } from '../math/hypot';

export interface SweepSegment {
  /** Indices into the handle position arrays (x, y interleaved). */
  a: number;
  b: number;
  /**
   * For a closed boundary, the sign of the signed distance of points outside it (0: open). A
   * particle that starts within the boundary's thickness is put back outside if it can be,
   * whichever side of the centre line it was on.
   */
  outside?: number;
}

export interface SweepParticle {
  /** Position at the end of the previous frame (or where it spawned). */
  px: number;
  py: number;
  radius: number;
  bounce: number;
}

/** Per-particle correction, written by `sweepParticles` for the caller to apply. */
export interface SweepHit {
  x: number;
  y: number;
  vx: number;
  vy: number;
}

/** Search rings (in clearances) and directions for a place with a free path (ParticleSweep.search). */
const RADII = [0.5, 1, 2, 3, 5, 8, 12, 16];
const DIRS = new Float64Array(24);
for (let k = 0; k < 12; k++) (DIRS[2 * k] = Math.cos((Math.PI * k) / 6)), (DIRS[2 * k + 1] = Math.sin((Math.PI * k) / 6));

/** A particle ending closer than this (px) to a segment's centre line is moved out (ParticleSweep.unstick). */
const CENTRE_BAND = 1;

/** Tolerance on a meeting point's place along a segment (fraction of its length). */
const U_EPS = 1e-9;

/**
 * Checks `count` particles (positions now in `pos`, x/y interleaved, previous in `particles[i]`)
 * against every segment (handle positions `prev` at the start of the frame, `cur` at its end).
 * For each crossing particle calls `hit(i, correction)`; the correction object is reused.
 * `vel` holds the particles' velocities now (read by the caller); `halfThickness` is half the
 * boundary's thickness. Returns the number of corrected particles.
 */
export class ParticleSweep {
  private readonly out: SweepHit = { x: 0, y: 0, vx: 0, vy: 0 };
  /** Corrections where no candidate was free of crossings (the particle was left where it started). */
  unresolved = 0;
  /** Per segment: the segment before and after it sharing its handle a / b (-1: a free end). */
  private before = new Int32Array(0);
  private after = new Int32Array(0);
  private known: readonly SweepSegment[] | null = null;
  private knownLength = -1;
  // The earliest meeting found by `meet`: segment, time, place along it, side it came from.
  private ms = -1;
  private mt = 0;
  private mu = 0;
  private mside = 0;
  // The segment nearest the end of the path checked by the last widened `meet`, its distance, and where on it.
  private ns = -1;
  private nd = Infinity;
  private nw = 0;

  /** Neighbours along each polyline (once per segment list). */
  private link(segments: readonly SweepSegment[]): void {
    if (this.known === segments && this.knownLength === segments.length) return;
    const n = segments.length;
    this.before = new Int32Array(n).fill(-1);
    this.after = new Int32Array(n).fill(-1);
    for (let s = 0; s < n; s++)
      for (let r = 0; r < n; r++) {
        if (r === s) continue;
        if (segments[r].b === segments[s].a) this.before[s] = r;
        if (segments[r].a === segments[s].b) this.after[s] = r;
      }
    this.known = segments;
    this.knownLength = n;
  }

  /**
   * Earliest meeting of the path (x0, y0) -> (x1, y1) with any segment during the frame; `widen`
   * (the particle's radius, or 0) lengthens free ends. Sets ms/mt/mu/mside; false if none.
   */
  private meet(segments: readonly SweepSegment[], prev: Float64Array, cur: Float64Array, x0: number, y0: number, x1: number, y1: number, pad: number, widen: number): boolean {
    let best = 2;
    this.ms = -1;
    this.nd = Infinity;
    const pminX = Math.min(x0, x1) - pad, pmaxX = Math.max(x0, x1) + pad;
    const pminY = Math.min(y0, y1) - pad, pmaxY = Math.max(y0, y1) + pad;
    for (let s = 0; s < segments.length; s++) {
      const S = segments[s];
      const ax0 = prev[2 * S.a], ay0 = prev[2 * S.a + 1], bx0 = prev[2 * S.b], by0 = prev[2 * S.b + 1];
      const ax1 = cur[2 * S.a], ay1 = cur[2 * S.a + 1], bx1 = cur[2 * S.b], by1 = cur[2 * S.b + 1];
      // Cheap reject: the path's and the swept segment's boxes do not meet.
      if (pmaxX < Math.min(ax0, ax1, bx0, bx1) || pminX > Math.max(ax0, ax1, bx0, bx1)) continue;
      if (pmaxY < Math.min(ay0, ay1, by0, by1) || pminY > Math.max(ay0, ay1, by0, by1)) continue;
      if (widen > 0) {
        // The segment nearest the end of the path (for a particle left on a centre line).
        const fx = bx1 - ax1, fy = by1 - ay1, f2 = fx * fx + fy * fy;
        const w = f2 > 1e-12 ? Math.min(1, Math.max(0, ((x1 - ax1) * fx + (y1 - ay1) * fy) / f2)) : 0;
        const d = hypot(x1 - ax1 - fx * w, y1 - ay1 - fy * w);
        if (d < this.nd) (this.nd = d), (this.ns = s), (this.nw = w);
      }
      // c(t) = cross(b(t) - a(t), p(t) - a(t)), quadratic in t: c0 + c1 t + c2 t^2.
      const ex0 = bx0 - ax0, ey0 = by0 - ay0, dex = bx1 - ax1 - ex0, dey = by1 - ay1 - ey0;
      const qx = x0 - ax0, qy = y0 - ay0, dqx = x1 - ax1 - qx, dqy = y1 - ay1 - qy;
      const c0 = ex0 * qy - ey0 * qx, c1 = ex0 * dqy - ey0 * dqx + dex * qy - dey * qx, c2 = dex * dqy - dey * dqx;
      let r0 = NaN, r1 = NaN;
      if (Math.abs(c2) <= 1e-12 * (Math.abs(c1) + Math.abs(c0) + 1e-300)) {
        if (c1 !== 0) r0 = -c0 / c1;
      } else {
        const disc = c1 * c1 - 4 * c2 * c0;
        if (!(disc > 0)) continue; // no root, or a touch without crossing
        // Roots without cancellation.
        const q = -0.5 * (c1 + (c1 >= 0 ? Math.sqrt(disc) : -Math.sqrt(disc)));
        const ra = q / c2, rb = q !== 0 ? c0 / q : ra;
        r0 = Math.min(ra, rb);
        r1 = Math.max(ra, rb);
      }
      for (let k = 0; k < 2; k++) {
        const t = k === 0 ? r0 : r1;
        if (!(t >= 0 && t <= 1) || t >= best) continue;
        const ex = ex0 + dex * t, ey = ey0 + dey * t;
        const len2 = ex * ex + ey * ey;
        if (len2 < 1e-12) continue;
        const u = ((qx + dqx * t) * ex + (qy + dqy * t) * ey) / len2;
        const m = widen / Math.sqrt(len2);
        if (u < -U_EPS - (this.before[s] < 0 ? m : 0) || u > 1 + U_EPS + (this.after[s] < 0 ? m : 0)) continue;
        best = t;
        this.ms = s;
        this.mt = t;
        this.mu = u;
        // The side it came from: c falls through 0 from positive (came from +) or rises.
        const slope = c1 + 2 * c2 * t;
        this.mside = slope < 0 ? 1 : slope > 0 ? -1 : c0 >= 0 ? 1 : -1;
        break;
      }
    }
    return this.ms >= 0;
  }

  run(
    segments: readonly SweepSegment[],
    prev: Float64Array,
    cur: Float64Array,
    particles: readonly SweepParticle[],
    pos: Float64Array,
    vel: Float64Array,
    count: number,
    dt: number,
    halfThickness: number,
    hit: (i: number, c: SweepHit) => void,
  ): number {
    this.link(segments);
    let fixed = 0;
    const o = this.out;
    for (let i = 0; i < count; i++) {
      const P = particles[i];
      const x0 = P.px, y0 = P.py;
      const x1 = pos[2 * i], y1 = pos[2 * i + 1];
      const clear = P.radius + halfThickness;
      if (!this.meet(segments, prev, cur, x0, y0, x1, y1, clear, P.radius)) {
        // Not through, but left on a segment's centre line (deep in its box, where the engine
        // may push it out either way): out on the side it is on.
        if (this.nd < CENTRE_BAND && this.unstick(segments, prev, cur, P, x0, y0, x1, y1, i, vel, dt, clear + 0.5)) {
          pos[2 * i] = o.x;
          pos[2 * i + 1] = o.y;
          hit(i, o);
          fixed++;
        }
        continue;
      }
      const s = this.ms, u = this.mu;
      const S = segments[s];
      const ax0 = prev[2 * S.a], ay0 = prev[2 * S.a + 1], bx0 = prev[2 * S.b], by0 = prev[2 * S.b + 1];
      const ax1 = cur[2 * S.a], ay1 = cur[2 * S.a + 1], bx1 = cur[2 * S.b], by1 = cur[2 * S.b + 1];
      const ex0 = bx0 - ax0, ey0 = by0 - ay0, ex1 = bx1 - ax1, ey1 = by1 - ay1;
      const l0 = hypot(ex0, ey0), l1 = hypot(ex1, ey1);
      let side = this.mside;
      if (S.outside && l0 > 1e-9 && Math.abs((ex0 * (y0 - ay0) - ey0 * (x0 - ax0)) / l0) < clear) side = S.outside;
      const gap = clear + 0.5;
      let qx = x0, qy = y0, vx = vel[2 * i], vy = vel[2 * i + 1];
      let done = false;
      this.ax = x1;
      this.ay = y1;
      if (l1 > 1e-9) {
        // (a) Just clear of the segment met, on the side it came from, slid along it to where the
        // engine left the particle (within the segment).
        const tx = ex1 / l1, ty = ey1 / l1, nx = -ty * side, ny = tx * side;
        const uc = Math.min(1, Math.max(0, u));
        const cx = ax1 + ex1 * uc, cy = ay1 + ey1 * uc;
        const along = Math.min(Math.max((x1 - cx) * tx + (y1 - cy) * ty, -uc * l1), (1 - uc) * l1);
        const ux = uc + along / l1;
        let px = cx + tx * along + nx * gap, py = cy + ty * along + ny * gap;
        let mx = nx, my = ny;
        this.ax = px;
        this.ay = py;
        // A neighbour bent towards the particle, within the clearance of that place: the mitre
        // point of the two offset lines (clear of both) when it lies on both segments.
        const j = ux < 0.5 ? this.before[s] : this.after[s];
        if (j >= 0) {
          const J = segments[j];
          const jax = cur[2 * J.a], jay = cur[2 * J.a + 1], jex = cur[2 * J.b] - jax, jey = cur[2 * J.b + 1] - jay;
          const jl = hypot(jex, jey);
          if (jl > 1e-9) {
            const jnx = (-jey / jl) * side, jny = (jex / jl) * side;
            const dj = (px - jax) * jnx + (py - jay) * jny;
            const wj = ((px - jax) * jex + (py - jay) * jey) / (jl * jl);
            if (dj < gap && wj > -0.01 && wj < 1.01) {
              const det = nx * jny - ny * jnx;
              if (Math.abs(det) > 1e-6) {
                // n . m = n . a + gap and jn . m = jn . ja + gap.
                const r1 = nx * ax1 + ny * ay1 + gap, r2 = jnx * jax + jny * jay + gap;
                const X = (r1 * jny - ny * r2) / det, Y = (nx * r2 - r1 * jnx) / det;
                const us = ((X - ax1) * ex1 + (Y - ay1) * ey1) / (l1 * l1), uj = ((X - jax) * jex + (Y - jay) * jey) / (jl * jl);
                if (us >= 0 && us <= 1 && uj >= 0 && uj <= 1) {
                  px = X;
                  py = Y;
                  const h = hypot(nx + jnx, ny + jny);
                  if (h > 1e-9) (mx = (nx + jnx) / h), (my = (ny + jny) / h);
                }
              }
            }
          }
        }
        if (!this.meet(segments, prev, cur, x0, y0, px, py, 0, 0)) {
          // The boundary's velocity there over the frame, and the bounce.
          const ub = Math.min(1, Math.max(0, ((px - ax1) * ex1 + (py - ay1) * ey1) / (l1 * l1)));
          const svx = (ax1 + ex1 * ub - (ax0 + ex0 * ub)) / dt, svy = (ay1 + ey1 * ub - (ay0 + ey0 * ub)) / dt;
          let rvx = vx - svx, rvy = vy - svy;
          const vn = rvx * mx + rvy * my;
          if (vn < 0) {
            rvx -= (1 + P.bounce) * vn * mx;
            rvy -= (1 + P.bounce) * vn * my;
          }
          qx = px;
          qy = py;
          vx = svx + rvx;
          vy = svy + rvy;
          done = true;
        }
      }
      if (!done && this.carried(segments, prev, cur, s, u, x0, y0, gap)) {
        qx = this.cx;
        qy = this.cy;
        vx = (qx - x0) / dt;
        vy = (qy - y0) / dt;
        done = true;
      }
      if (!done && (this.search(segments, prev, cur, this.ax, this.ay, x0, y0, gap, clear) || this.search(segments, prev, cur, x1, y1, x0, y0, gap, clear))) {
        // Somewhere near with a free path (the boundary crumpled into overlapping folds): at
        // the velocity of the boundary where it was met.
        qx = this.cx;
        qy = this.cy;
        const uc = Math.min(1, Math.max(0, u));
        vx = (ax1 + ex1 * uc - (ax0 + ex0 * uc)) / dt;
        vy = (ay1 + ey1 * uc - (ay0 + ey0 * uc)) / dt;
        done = true;
      }
      if (!done) {
        // Nothing free of crossings: it stays where it started, at rest.
        this.unresolved++;
        qx = x0;
        qy = y0;
        vx = 0;
        vy = 0;
      }
      o.x = qx;
      o.y = qy;
      o.vx = vx;
      o.vy = vy;
      pos[2 * i] = qx;
      pos[2 * i + 1] = qy;
      hit(i, o);
      fixed++;
    }
    return fixed;
  }

  /**
   * Moves a particle ending within CENTRE_BAND of segment `ns` (not having crossed any) out to
   * `gap` on the side it is on, reflecting its velocity relative to the segment there; into
   * `out` if that path is free of every segment.
   */
  private unstick(segments: readonly SweepSegment[], prev: Float64Array, cur: Float64Array, P: SweepParticle, x0: number, y0: number, x1: number, y1: number, i: number, vel: Float64Array, dt: number, gap: number): boolean {
    const S = segments[this.ns], w = this.nw;
    const ax1 = cur[2 * S.a], ay1 = cur[2 * S.a + 1], ex1 = cur[2 * S.b] - ax1, ey1 = cur[2 * S.b + 1] - ay1;
    const ax0 = prev[2 * S.a], ay0 = prev[2 * S.a + 1], ex0 = prev[2 * S.b] - ax0, ey0 = prev[2 * S.b + 1] - ay0;
    const l1 = hypot(ex1, ey1);
    if (l1 < 1e-9) return false;
    const cx = ax1 + ex1 * w, cy = ay1 + ey1 * w;
    const c1 = ex1 * (y1 - ay1) - ey1 * (x1 - ax1), c0 = ex0 * (y0 - ay0) - ey0 * (x0 - ax0);
    const side = c1 > 0 ? 1 : c1 < 0 ? -1 : c0 >= 0 ? 1 : -1;
    let nx = (-ey1 / l1) * side, ny = (ex1 / l1) * side;
    const dx = x1 - cx, dy = y1 - cy, d = hypot(dx, dy);
    // Beyond an end (at a free tip): straight away from it.
    if ((w <= 0 || w >= 1) && d > 1e-6) (nx = dx / d), (ny = dy / d);
    const px = cx + nx * gap, py = cy + ny * gap;
    if (!this.free(segments, prev, cur, x0, y0, px, py)) return false;
    const svx = (cx - (ax0 + ex0 * w)) / dt, svy = (cy - (ay0 + ey0 * w)) / dt;
    let rvx = vel[2 * i] - svx, rvy = vel[2 * i + 1] - svy;
    const vn = rvx * nx + rvy * ny;
    if (vn < 0) {
      rvx -= (1 + P.bounce) * vn * nx;
      rvy -= (1 + P.bounce) * vn * ny;
    }
    const o = this.out;
    o.x = px;
    o.y = py;
    o.vx = svx + rvx;
    o.vy = svy + rvy;
    return true;
  }

  // The place found by `carried` or `search`; the first candidate's place.
  private cx = 0;
  private cy = 0;
  private ax = 0;
  private ay = 0;

  /**
   * Rings round (sx, sy) (radii 0.5 to 16 clearances, 12 directions): the first place whose path
   * from (x0, y0) meets no segment and that is at least `clear` from every segment now, else the
   * first with a free path. Sets cx/cy.
   */
  private search(segments: readonly SweepSegment[], prev: Float64Array, cur: Float64Array, sx: number, sy: number, x0: number, y0: number, gap: number, clear: number): boolean {
    let found = false;
    for (let r = 0; r < RADII.length; r++)
      for (let k = 0; k < 12; k++) {
        const px = sx + RADII[r] * gap * DIRS[2 * k], py = sy + RADII[r] * gap * DIRS[2 * k + 1];
        if (this.meet(segments, prev, cur, x0, y0, px, py, 0, 0)) continue;
        if (this.distance(segments, cur, px, py) >= clear) {
          this.cx = px;
          this.cy = py;
          return true;
        }
        if (!found) {
          found = true;
          this.cx = px;
          this.cy = py;
        }
      }
    return found;
  }

  /** Distance from (x, y) to the nearest segment at the end of the frame. */
  private distance(segments: readonly SweepSegment[], cur: Float64Array, x: number, y: number): number {
    let best = Infinity;
    for (let s = 0; s < segments.length; s++) {
      const S = segments[s];
      const ax = cur[2 * S.a], ay = cur[2 * S.a + 1], ex = cur[2 * S.b] - ax, ey = cur[2 * S.b + 1] - ay;
      const l2 = ex * ex + ey * ey;
      const w = l2 > 1e-12 ? Math.min(1, Math.max(0, ((x - ax) * ex + (y - ay) * ey) / l2)) : 0;
      best = Math.min(best, hypot(x - ax - ex * w, y - ay - ey * w));
    }
    return best;
  }

  /**
   * Carried with the boundary from where the particle started: in the affine frame of the
   * wedge of segment s and its neighbour nearest the meeting (a point of the wedge stays on the
   * same side of both its lines unless the wedge flips over), else in the similarity frame of
   * segment s (it stays on the same side of its line), else with the nearer handle of s. The
   * first whose path meets no segment; sets cx/cy.
   */
  private carried(segments: readonly SweepSegment[], prev: Float64Array, cur: Float64Array, s: number, u: number, x0: number, y0: number, gap: number): boolean {
    const S = segments[s];
    for (let k = 0; k < 2; k++) {
      const j = (k === 0) === u < 0.5 ? this.before[s] : this.after[s];
      if (j < 0) continue;
      const J = segments[j];
      // The shared handle h and the far ends f (of s) and g (of j).
      const h = j === this.before[s] ? S.a : S.b, f = h === S.a ? S.b : S.a, g = J.a === h ? J.b : J.a;
      const hx0 = prev[2 * h], hy0 = prev[2 * h + 1], hx1 = cur[2 * h], hy1 = cur[2 * h + 1];
      const fx0 = prev[2 * f] - hx0, fy0 = prev[2 * f + 1] - hy0, gx0 = prev[2 * g] - hx0, gy0 = prev[2 * g + 1] - hy0;
      const det = fx0 * gy0 - fy0 * gx0;
      if (Math.abs(det) < 1e-9 * (fx0 * fx0 + fy0 * fy0 + gx0 * gx0 + gy0 * gy0)) continue;
      const rx = x0 - hx0, ry = y0 - hy0;
      const al = (rx * gy0 - ry * gx0) / det, be = (fx0 * ry - fy0 * rx) / det;
      const fx1 = cur[2 * f] - hx1, fy1 = cur[2 * f + 1] - hy1, gx1 = cur[2 * g] - hx1, gy1 = cur[2 * g + 1] - hy1;
      const px = hx1 + al * fx1 + be * gx1, py = hy1 + al * fy1 + be * gy1;
      if (this.free(segments, prev, cur, x0, y0, px, py)) return true;
    }
    // The segment's own frame: p0 = a0 + w e0 + z perp(e0) -> a1 + w e1 + z perp(e1).
    const ax0 = prev[2 * S.a], ay0 = prev[2 * S.a + 1], ex0 = prev[2 * S.b] - ax0, ey0 = prev[2 * S.b + 1] - ay0;
    const ax1 = cur[2 * S.a], ay1 = cur[2 * S.a + 1], ex1 = cur[2 * S.b] - ax1, ey1 = cur[2 * S.b + 1] - ay1;
    const l2 = ex0 * ex0 + ey0 * ey0;
    if (l2 > 1e-12) {
      const w = ((x0 - ax0) * ex0 + (y0 - ay0) * ey0) / l2, z = (ex0 * (y0 - ay0) - ey0 * (x0 - ax0)) / l2;
      const px = ax1 + w * ex1 - z * ey1, py = ay1 + w * ey1 + z * ex1;
      if (this.free(segments, prev, cur, x0, y0, px, py)) return true;
    }
    // The nearer handle.
    const hh = u < 0.5 ? S.a : S.b;
    if (this.free(segments, prev, cur, x0, y0, x0 + cur[2 * hh] - prev[2 * hh], y0 + cur[2 * hh + 1] - prev[2 * hh + 1])) return true;
    // Round a free end of the polyline near by (a tip folding over the particle): just beyond
    // it, or beside it on either side.
    for (let k = 0; k < 3; k++) {
      const r = k === 0 ? s : k === 1 ? this.before[s] : this.after[s];
      if (r < 0) continue;
      const R = segments[r];
      for (let e = 0; e < 2; e++) {
        if ((e === 0 ? this.before[r] : this.after[r]) >= 0) continue;
        const end = e === 0 ? R.a : R.b, other = e === 0 ? R.b : R.a;
        const ex = cur[2 * end], ey = cur[2 * end + 1], dx = ex - cur[2 * other], dy = ey - cur[2 * other + 1];
        const l = hypot(dx, dy);
        if (l < 1e-9) continue;
        const ox = (dx / l) * gap, oy = (dy / l) * gap;
        if (this.free(segments, prev, cur, x0, y0, ex + ox, ey + oy)) return true;
        if (this.free(segments, prev, cur, x0, y0, ex + ox - oy, ey + oy + ox)) return true;
        if (this.free(segments, prev, cur, x0, y0, ex + ox + oy, ey + oy - ox)) return true;
      }
    }
    return false;
  }

  /** Is the path from (x0, y0) to (px, py) free of every segment? If so, (px, py) is the place. */
  private free(segments: readonly SweepSegment[], prev: Float64Array, cur: Float64Array, x0: number, y0: number, px: number, py: number): boolean {
    if (!Number.isFinite(px) || !Number.isFinite(py) || this.meet(segments, prev, cur, x0, y0, px, py, 0, 0)) return false;
    this.cx = px;
    this.cy = py;
    return true;
  }
}
