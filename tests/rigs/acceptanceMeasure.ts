/**
 * Geometric measurements on traces (the `npm run simulate` output) for the issue-10 acceptance
 * suite. Everything is measured from the trace's frame-end positions, independently of how the
 * simulation keeps particles out (sweep.ts):
 *
 * - through (swept): a particle's straight path over a frame, against each boundary polyline
 *   with its handles moving linearly between their frame-end positions, meets the polyline
 *   (exact: per segment the roots in the frame of the collinearity quadratic where it changes
 *   sign, the meeting point within the segment; a shared handle counted once). Counted when the
 *   particle next ends more than 0.5 px from the polyline having met it an odd number of times
 *   since it was last that clear (it changed sides), or twice or more within one frame (through
 *   and back). So a leak cannot hide in a frame that ends on the boundary's centre line, nor in
 *   two segments' corrections undoing each other at a fold.
 * - entered (state), judged on positions only, against the polyline on each frame: for a closed
 *   boundary, a particle inside the polygon (more than 1 px from its edges) on a frame when it
 *   was outside on the previous one; for an open canopy, a particle under it (the vertical line
 *   through it meets the canopy once, above it) on a frame when it was over it (met once, below
 *   it) on the previous one, each judged against the canopy on its own frame, or the reverse.
 *   Undecided, so not counted: within 1 px of the canopy, or where the line meets it more than
 *   once (a wave folded over, a tip curled back, where "over" has no plain meaning; a drop in a
 *   crumpled stretch that later shows under a rising tip has gone round the tip as often as
 *   through). A wavy canopy changing its bulge flips nothing. Leaks that this misses (at a fold,
 *   or ending on the centre line) the swept count catches: it is the complete one.
 * - resets, settle time after each teleport, the largest per-frame jump beyond the
 *   2 x primary + 60 px rule outside the second after a teleport, and sag depth.
 */
import type { Trace, TraceFrame } from '../../src/core/sim/trace';
import type { Scene } from './acceptanceScenes';

type P = [number, number];

export interface Measured {
  particleFrames: number;
  nearBoundary: number;
  through: number;
  entered: number;
  resets: number;
  /** Per teleport, seconds until every response handle stays within SETTLE_PX of its reference and slower than SETTLE_SPEED. */
  settle: number[];
  /** Largest (response jump - (2 x primary jump + 60)) over every frame outside the second after each teleport (<= 0 passes). */
  jumpExcess: number;
  /** Largest per-frame response jump (px). */
  maxJump: number;
  /** Tip below origin at the end (px), for sag scenes. */
  sagDepth: number | null;
  /** Particle ids: count of frames where ids were not parallel/unique, reused after dying, or a particle jumped impossibly far. */
  idProblems: number;
}

export const SETTLE_PX = 3;
export const SETTLE_SPEED = 30;
/** A particle farther than this (px) from a boundary's centre line is clear of it (through, swept). */
const CLEAR_PX = 0.5;

/** Signed distance-ish cross product of (b - a) x (p - a). */
const cross = (ax: number, ay: number, bx: number, by: number, px: number, py: number) => (bx - ax) * (py - ay) - (by - ay) * (px - ax);

/**
 * Does a point moving linearly from p0 to p1 meet the segment moving linearly from (a0, b0) to
 * (a1, b1) during the frame, within the segment, ending on the other side by more than `tol`?
 */
export function sweptThrough(p0: P, p1: P, a0: P, b0: P, a1: P, b1: P, tol = 0.5): boolean {
  const l0 = Math.hypot(b0[0] - a0[0], b0[1] - a0[1]), l1 = Math.hypot(b1[0] - a1[0], b1[1] - a1[1]);
  if (l0 < 1e-9 || l1 < 1e-9) return false;
  const d0 = cross(a0[0], a0[1], b0[0], b0[1], p0[0], p0[1]) / l0;
  const d1 = cross(a1[0], a1[1], b1[0], b1[1], p1[0], p1[1]) / l1;
  if (!(Math.abs(d0) > tol && Math.abs(d1) > tol && Math.sign(d0) !== Math.sign(d1))) return false;
  // c(t) = cross(b(t) - a(t), p(t) - a(t)) is quadratic in t: c0 + c1 t + c2 t^2.
  const e0x = b0[0] - a0[0], e0y = b0[1] - a0[1], dex = b1[0] - a1[0] - e0x, dey = b1[1] - a1[1] - e0y;
  const q0x = p0[0] - a0[0], q0y = p0[1] - a0[1], dqx = p1[0] - a1[0] - q0x, dqy = p1[1] - a1[1] - q0y;
  const c0 = e0x * q0y - e0y * q0x;
  const c1 = e0x * dqy - e0y * dqx + dex * q0y - dey * q0x;
  const c2 = dex * dqy - dey * dqx;
  const roots: number[] = [];
  if (Math.abs(c2) < 1e-12 * (Math.abs(c1) + Math.abs(c0) + 1)) {
    if (Math.abs(c1) > 0) roots.push(-c0 / c1);
  } else {
    const disc = c1 * c1 - 4 * c2 * c0;
    if (disc >= 0) {
      const s = Math.sqrt(disc);
      roots.push((-c1 - s) / (2 * c2), (-c1 + s) / (2 * c2));
    }
  }
  for (const t of roots) {
    if (!(t >= 0 && t <= 1)) continue;
    const ex = e0x + dex * t, ey = e0y + dey * t, qx = q0x + dqx * t, qy = q0y + dqy * t;
    const u = (qx * ex + qy * ey) / (ex * ex + ey * ey);
    if (u >= 0 && u <= 1) return true;
  }
  return false;
}

/** Roots in [0, 1] where c0 + c1 t + c2 t^2 changes sign, into `out` (0, 1 or 2 of them). */
function signChanges(c0: number, c1: number, c2: number, out: number[]): void {
  out.length = 0;
  if (Math.abs(c2) < 1e-12 * (Math.abs(c1) + Math.abs(c0) + 1)) {
    if (c1 !== 0) out.push(-c0 / c1);
  } else {
    const disc = c1 * c1 - 4 * c2 * c0;
    if (disc > 0) {
      const s = Math.sqrt(disc);
      out.push((-c1 - s) / (2 * c2), (-c1 + s) / (2 * c2));
    }
  }
  for (let k = out.length - 1; k >= 0; k--) if (!(out[k] >= 0 && out[k] <= 1)) out.splice(k, 1);
}

/**
 * How many times a point moving linearly from p0 to p1 meets a polyline whose vertices move
 * linearly from `poly0` to `poly1` over the frame (each segment over [0, 1) of its length, the
 * last of an open polyline over [0, 1], so a shared vertex counts once).
 */
export function pathCrossings(p0: P, p1: P, poly0: P[], poly1: P[], closed: boolean): number {
  const n = closed ? poly0.length : poly0.length - 1;
  const roots: number[] = [];
  let count = 0;
  for (let s = 0; s < n; s++) {
    const a0 = poly0[s], b0 = poly0[(s + 1) % poly0.length], a1 = poly1[s], b1 = poly1[(s + 1) % poly1.length];
    const e0x = b0[0] - a0[0], e0y = b0[1] - a0[1], dex = b1[0] - a1[0] - e0x, dey = b1[1] - a1[1] - e0y;
    const q0x = p0[0] - a0[0], q0y = p0[1] - a0[1], dqx = p1[0] - a1[0] - q0x, dqy = p1[1] - a1[1] - q0y;
    signChanges(e0x * q0y - e0y * q0x, e0x * dqy - e0y * dqx + dex * q0y - dey * q0x, dex * dqy - dey * dqx, roots);
    const last = !closed && s === n - 1;
    for (const t of roots) {
      const ex = e0x + dex * t, ey = e0y + dey * t, l2 = ex * ex + ey * ey;
      if (l2 < 1e-18) continue;
      const u = ((q0x + dqx * t) * ex + (q0y + dqy * t) * ey) / l2;
      if (u >= 0 && (u < 1 || (last && u <= 1))) count++;
    }
  }
  return count;
}

/**
 * Over or under an open polyline (y down), where that is plain: the vertical line through the
 * point meets the polyline once, above the point ('under') or below it ('over'); not at all:
 * 'other' (beside it); more than once (a wave folded over, a tip curled back): undecided.
 */
export function overUnder(poly: P[], x: number, y: number): 'over' | 'under' | 'other' | 'undecided' {
  let above = 0, below = 0;
  for (let i = 0; i + 1 < poly.length; i++) {
    const [ax, ay] = poly[i], [bx, by] = poly[i + 1];
    if (ax <= x === bx <= x) continue;
    const yy = ay + ((by - ay) * (x - ax)) / (bx - ax);
    if (yy < y) above++;
    else below++;
  }
  return above + below === 0 ? 'other' : above + below > 1 ? 'undecided' : above === 1 ? 'under' : 'over';
}

/** Even-odd point in polygon. */
export function inPolygon(poly: P[], x: number, y: number): boolean {
  let c = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i], [xj, yj] = poly[j];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) c = !c;
  }
  return c;
}

/** Distance from a point to a polyline (closed or open). */
function edgeDistance(poly: P[], closed: boolean, x: number, y: number): number {
  let best = Infinity;
  const n = closed ? poly.length : poly.length - 1;
  for (let i = 0; i < n; i++) {
    const [ax, ay] = poly[i], [bx, by] = poly[(i + 1) % poly.length];
    const ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
    const u = l2 > 0 ? Math.max(0, Math.min(1, ((x - ax) * ex + (y - ay) * ey) / l2)) : 0;
    best = Math.min(best, Math.hypot(x - ax - ex * u, y - ay - ey * u));
  }
  return best;
}

type Where = 'inside' | 'over' | 'under' | 'other' | 'undecided';

/** Where a particle is relative to one boundary on one frame (undecided within 1 px of it). */
function where(frame: TraceFrame, b: Scene['boundaries'][number], p: P): Where {
  const poly = b.ids.map((id) => [frame.handles[id][0], frame.handles[id][1]] as P);
  if (edgeDistance(poly, b.closed, p[0], p[1]) <= 1) return 'undecided';
  if (b.closed) return inPolygon(poly, p[0], p[1]) ? 'inside' : 'other';
  return overUnder(poly, p[0], p[1]);
}

/** Per particle and boundary: its state on the last frame, and the crossings since it was last clear. */
interface Track {
  state: Where;
  crossings: number;
  multiple: boolean;
}

export function measure(scene: Scene, trace: Trace): Measured {
  const F = trace.frames, dt = 1 / trace.fps;
  const responses = Object.keys(F[0].references);
  const primaries = Object.keys(F[0].handles).filter((id) => !(id in F[0].references));
  const m: Measured = { particleFrames: 0, nearBoundary: 0, through: 0, entered: 0, resets: 0, settle: [], jumpExcess: -Infinity, maxJump: 0, sagDepth: null, idProblems: 0 };
  const teleportFrames = scene.teleports.map((t) => Math.ceil(t * trace.fps - 1e-9));
  const lastUnsettled = teleportFrames.map(() => -1);
  const dead = new Set<number>();
  let maxId = -1;
  // Particles: id -> position on the previous frame, and where it was per boundary.
  let prev = new Map<number, { p: P; track: Track[] }>();
  for (let f = 0; f < F.length; f++) {
    const fr = F[f];
    if (fr.resets) m.resets += fr.resets.length;
    // Particles.
    const ids = fr.particleIds ?? [];
    if (fr.particles.length > 0 && (ids.length !== fr.particles.length || new Set(ids).size !== ids.length)) m.idProblems++;
    const now = new Map<number, { p: P; track: Track[] }>();
    const polys = scene.boundaries.map((b) => b.ids.map((id) => [fr.handles[id][0], fr.handles[id][1]] as P));
    const lastPolys = f > 0 ? scene.boundaries.map((b) => b.ids.map((id) => [F[f - 1].handles[id][0], F[f - 1].handles[id][1]] as P)) : polys;
    fr.particles.forEach((p, i) => {
      const id = ids[i];
      if (dead.has(id)) m.idProblems++;
      if (!prev.has(id) && id <= maxId && f > 0) m.idProblems++; // a new particle gets a new, larger id
      maxId = Math.max(maxId, id);
      m.particleFrames++;
      const before = prev.get(id);
      const track = scene.boundaries.map((b, k): Track => {
        const wh = where(fr, b, p);
        if (!before) return { state: wh, crossings: 0, multiple: false };
        const last = before.track[k];
        const state = wh;
        if (b.closed ? state === 'inside' && last.state !== 'inside' : (state === 'under' && last.state === 'over') || (state === 'over' && last.state === 'under')) m.entered++;
        const c = pathCrossings(before.p, p, lastPolys[k], polys[k], b.closed);
        const crossings = last.crossings + c, multiple = last.multiple || c >= 2;
        if (edgeDistance(polys[k], b.closed, p[0], p[1]) <= CLEAR_PX) return { state, crossings, multiple };
        if (crossings % 2 === 1 || multiple) m.through++;
        return { state, crossings: 0, multiple: false };
      });
      if (before) {
        // The same particle: it moves no faster than rain, gravity and a bounce off a fast
        // boundary allow (a boundary thrown by a teleport may fling drops faster: skipped then).
        const flung = teleportFrames.some((tf) => f >= tf && (f - tf) * dt < 1);
        if (!flung && Math.hypot(p[0] - before.p[0], p[1] - before.p[1]) > 6000 * dt + 5) m.idProblems++;
      }
      polys.forEach((poly, k) => edgeDistance(poly, scene.boundaries[k].closed, p[0], p[1]) < 10 && m.nearBoundary++);
      now.set(id, { p, track });
    });
    for (const id of prev.keys()) if (!now.has(id)) dead.add(id);
    prev = now;
    if (f === 0) continue;
    // Jumps.
    const last = F[f - 1];
    let rj = 0, pj = 0;
    for (const id of responses) rj = Math.max(rj, Math.hypot(fr.handles[id][0] - last.handles[id][0], fr.handles[id][1] - last.handles[id][1]));
    for (const id of primaries) pj = Math.max(pj, Math.hypot(fr.handles[id][0] - last.handles[id][0], fr.handles[id][1] - last.handles[id][1]));
    m.maxJump = Math.max(m.maxJump, rj);
    const nearTeleport = teleportFrames.some((tf) => f >= tf && (f - tf) * dt < 1);
    // Judged on every frame outside the second after each teleport.
    if (!nearTeleport) m.jumpExcess = Math.max(m.jumpExcess, rj - (2 * pj + 60));
    // Settling after each teleport (until the next one).
    teleportFrames.forEach((tf, k) => {
      const end = k + 1 < teleportFrames.length ? teleportFrames[k + 1] : F.length;
      if (f < tf || f >= end) return;
      let unsettled = false;
      for (const id of responses) {
        const h = fr.handles[id], r = fr.references[id], l = last.handles[id];
        if (Math.hypot(h[0] - r[0], h[1] - r[1]) > SETTLE_PX || Math.hypot(h[0] - l[0], h[1] - l[1]) / dt > SETTLE_SPEED) unsettled = true;
      }
      if (unsettled) lastUnsettled[k] = f;
    });
  }
  m.settle = teleportFrames.map((tf, k) => (lastUnsettled[k] < 0 ? 0 : (lastUnsettled[k] + 1 - tf) * dt));
  if (scene.sag) {
    const end = F[F.length - 1];
    m.sagDepth = end.handles[scene.sag.tip][1] - end.handles[scene.sag.origin][1];
  }
  return m;
}
