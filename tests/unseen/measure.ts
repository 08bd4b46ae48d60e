/**
 * Measures of issue 10's criteria on a simulate trace (docs/character-format.md, "Traces"), written
 * for this review from the issue's words, independent of tests/rigs/acceptanceMeasure.ts.
 */
import type { Trace, TraceFrame } from '../../src/core/sim/trace';
import type { CharacterDocument } from '../../src/core/format/types';

type V = [number, number];
const sub = (a: V, b: V): V => [a[0] - b[0], a[1] - b[1]];
const cross = (a: V, b: V) => a[0] * b[1] - a[1] * b[0];
const dist = (a: readonly number[], b: readonly number[]) => Math.hypot(a[0] - b[0], a[1] - b[1]);

/** A primary handle moving more than this in one frame is a teleport (the 1000 px jumps). */
export const TELEPORT_STEP = 200;

/** Every number in the trace finite. */
export function nonFinite(trace: Trace): number {
  let bad = 0;
  for (const f of trace.frames) {
    for (const v of Object.values(f.handles)) for (const x of v) if (!Number.isFinite(x)) bad++;
    for (const v of Object.values(f.references)) for (const x of v) if (!Number.isFinite(x)) bad++;
    for (const v of f.particles) for (const x of v) if (!Number.isFinite(x)) bad++;
  }
  return bad;
}

export function resetFrames(trace: Trace): number[] {
  return trace.frames.filter((f) => f.resets && f.resets.length > 0).map((f) => f.frame);
}

function segments(doc: CharacterDocument, rigId: string): { ids: [string, string][]; closed: boolean } {
  const rig = doc.rigs.find((r) => r.id === rigId);
  if (!rig || rig.type !== 'collision') throw new Error(`no collision rig ${rigId}`);
  const h = rig.handles;
  const ids: [string, string][] = [];
  for (let i = 0; i + 1 < h.length; i++) ids.push([h[i], h[i + 1]]);
  if (rig.closed) ids.push([h[h.length - 1], h[0]]);
  return { ids, closed: rig.closed };
}

function particleMap(f: TraceFrame): Map<number, V> {
  const m = new Map<number, V>();
  if (!f.particleIds) return m;
  f.particleIds.forEach((id, i) => m.set(id, f.particles[i]));
  return m;
}

/**
 * Did a point moving linearly p0 -> p1 cross a segment moving linearly (a0, b0) -> (a1, b1) within
 * the frame? The first time t in [0, 1] with cross(b - a, p - a) = 0 (a quadratic in t) at which
 * p's projection lies on the segment.
 */
export function sweptCross(p0: V, p1: V, a0: V, b0: V, a1: V, b1: V): boolean {
  const e0 = sub(b0, a0), de = sub(sub(b1, a1), e0);
  const q0 = sub(p0, a0), dq = sub(sub(p1, a1), q0);
  // cross(e0 + t de, q0 + t dq) = A t^2 + B t + C
  const A = cross(de, dq), B = cross(e0, dq) + cross(de, q0), C = cross(e0, q0);
  const roots: number[] = [];
  if (Math.abs(A) < 1e-12) {
    if (Math.abs(B) > 1e-12) roots.push(-C / B);
  } else {
    const disc = B * B - 4 * A * C;
    if (disc >= 0) {
      const s = Math.sqrt(disc);
      roots.push((-B - s) / (2 * A), (-B + s) / (2 * A));
    }
  }
  for (const t of roots.sort((x, y) => x - y)) {
    if (t < 0 || t > 1) continue;
    const e: V = [e0[0] + t * de[0], e0[1] + t * de[1]], q: V = [q0[0] + t * dq[0], q0[1] + t * dq[1]];
    const len2 = e[0] * e[0] + e[1] * e[1];
    if (len2 < 1e-9) continue;
    const u = (e[0] * q[0] + e[1] * q[1]) / len2;
    if (u >= 0 && u <= 1) return true;
  }
  return false;
}

/** Signed distance of p from the line a -> b. */
const side = (p: V, a: V, b: V) => cross(sub(b, a), sub(p, a)) / Math.max(1e-9, Math.hypot(b[0] - a[0], b[1] - a[1]));

function insidePolygon(p: V, poly: V[]): boolean {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i], [xj, yj] = poly[j];
    if (yi > p[1] !== yj > p[1] && p[0] < ((xj - xi) * (p[1] - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

function distToPolygon(p: V, poly: V[]): number {
  let best = Infinity;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const a = poly[j], b = poly[i], e = sub(b, a), q = sub(p, a);
    const u = Math.max(0, Math.min(1, (e[0] * q[0] + e[1] * q[1]) / Math.max(1e-9, e[0] * e[0] + e[1] * e[1])));
    best = Math.min(best, Math.hypot(q[0] - u * e[0], q[1] - u * e[1]));
  }
  return best;
}

export interface ParticleReport {
  /** Particle ids whose path crossed a moving segment of the rig and ended > 0.5 px on the other side. */
  through: number[];
  /** Closed rigs: ids found inside the boundary by more than 0.5 px at any frame. */
  inside: number[];
  /** [particle id, frame] of each crossing and each first frame found inside. */
  events: [number, number][];
  /** Particle-frames near the rig (within 40 px of a segment line and over it): how much the rig was tested. */
  contacts: number;
}

/**
 * Particles through a collision rig. `skip(frame)` leaves out frames (the teleport frames: a
 * boundary jumping 1000 px in one frame is not a moving rig; reported apart).
 */
export function particlesThrough(trace: Trace, doc: CharacterDocument, rigId: string, skip: (frame: number) => boolean = () => false): ParticleReport {
  const { ids, closed } = segments(doc, rigId);
  const through = new Set<number>(), inside = new Set<number>();
  let contacts = 0;
  const events: [number, number][] = [];
  let prev = particleMap(trace.frames[0]);
  for (let f = 1; f < trace.frames.length; f++) {
    const F0 = trace.frames[f - 1], F1 = trace.frames[f];
    const cur = particleMap(F1);
    if (!skip(f)) {
      for (const [id, p1] of cur) {
        const p0 = prev.get(id);
        if (!p0) continue;
        for (const [ia, ib] of ids) {
          const a0 = F0.handles[ia] as unknown as V, b0 = F0.handles[ib] as unknown as V, a1 = F1.handles[ia] as unknown as V, b1 = F1.handles[ib] as unknown as V;
          const s1 = side(p1, a1, b1);
          if (Math.abs(s1) < 40) {
            const e = sub(b1, a1), q = sub(p1, a1), u = (e[0] * q[0] + e[1] * q[1]) / (e[0] * e[0] + e[1] * e[1]);
            if (u >= 0 && u <= 1) contacts++;
          }
          const s0 = side(p0, a0, b0);
          if (Math.sign(s0) !== Math.sign(s1) && Math.abs(s1) > 0.5 && sweptCross(p0, p1, a0, b0, a1, b1)) {
            through.add(id);
            events.push([id, f]);
          }
        }
        if (closed) {
          const poly = ids.map(([ia]) => F1.handles[ia] as unknown as V);
          if (insidePolygon(p1, poly) && distToPolygon(p1, poly) > 0.5) {
            if (!inside.has(id)) events.push([id, f]);
            inside.add(id);
          }
        }
      }
    }
    prev = cur;
  }
  return { through: [...through].sort((a, b) => a - b), inside: [...inside].sort((a, b) => a - b), events, contacts };
}

/** Frames at which some primary (non-response) handle moved more than TELEPORT_STEP. */
export function teleportFrames(trace: Trace, doc: CharacterDocument): number[] {
  const primary = doc.handles.filter((h) => h.kind !== 'response').map((h) => h.id);
  const out: number[] = [];
  for (let f = 1; f < trace.frames.length; f++) {
    let P = 0;
    for (const id of primary) P = Math.max(P, dist(trace.frames[f].handles[id], trace.frames[f - 1].handles[id]));
    if (P > TELEPORT_STEP) out.push(f);
  }
  return out;
}

export interface JumpReport {
  /** Largest (response step - (2 P + 60)) over frames outside the second after a teleport; <= 0 passes. */
  excess: number;
  frame: number;
  handle: string;
  /** Fastest response step seen, px per frame (for the table). */
  maxStep: number;
}

/** The jump rule: outside the second after a teleport, response step <= 2 x largest primary step + 60 px. */
export function jumpRule(trace: Trace, doc: CharacterDocument): JumpReport {
  const fps = trace.fps;
  const primary = doc.handles.filter((h) => h.kind !== 'response').map((h) => h.id);
  const responses = doc.handles.filter((h) => h.kind === 'response').map((h) => h.id);
  const tele = teleportFrames(trace, doc);
  const excluded = (f: number) => tele.some((t) => f >= t && f < t + fps);
  const out: JumpReport = { excess: -Infinity, frame: -1, handle: '', maxStep: 0 };
  for (let f = 1; f < trace.frames.length; f++) {
    if (excluded(f)) continue;
    const A = trace.frames[f - 1].handles, B = trace.frames[f].handles;
    let P = 0;
    for (const id of primary) P = Math.max(P, dist(B[id], A[id]));
    for (const id of responses) {
      const d = dist(B[id], A[id]);
      out.maxStep = Math.max(out.maxStep, d);
      const e = d - (2 * P + 60);
      if (e > out.excess) Object.assign(out, { excess: e, frame: f, handle: id });
    }
  }
  return out;
}

export interface SettleReport {
  /** Seconds from each teleport until every response of the rigs stays within `near` px of its reference and slower than `slow` px/s (Infinity: never, before the next teleport or the end). */
  seconds: number[];
}

/** Settling after each teleport frame, for the responses of `rigIds`. */
export function settling(trace: Trace, doc: CharacterDocument, rigIds: string[], near = 3, slow = 30): SettleReport {
  const fps = trace.fps;
  const ids = [...new Set(doc.rigs.filter((r) => rigIds.includes(r.id)).flatMap((r) => r.handles))];
  const tele = teleportFrames(trace, doc);
  const seconds: number[] = [];
  tele.forEach((t, i) => {
    const end = i + 1 < tele.length ? tele[i + 1] : trace.frames.length;
    let settledFrom = Infinity;
    for (let f = end - 1; f >= t; f--) {
      const F = trace.frames[f], G = trace.frames[f - 1];
      const ok = ids.every((id) => dist(F.handles[id], F.references[id]) <= near && dist(F.handles[id], G.handles[id]) * fps <= slow);
      if (!ok) break;
      settledFrom = f;
    }
    // Settled only if it stays so for at least half a second before the window ends.
    seconds.push(settledFrom <= end - fps / 2 ? (settledFrom - t) / fps : Infinity);
  });
  return { seconds };
}

/** How far the tip hangs below the origin on the last frame (px, y down). */
export function sagDrop(trace: Trace, originId: string, tipId: string): number {
  const f = trace.frames[trace.frames.length - 1];
  return f.handles[tipId][1] - f.handles[originId][1];
}

/**
 * 120 FPS against 24 FPS: the largest distance of any response between the two runs at the same
 * instant (every 5th frame at 120), over the largest secondary offset of the 24 FPS run. The
 * review scenes move every layer rigidly by one control's translation, so a response's secondary
 * offset is its displacement since frame 0 less the control's (`carrier`).
 */
export function rateDifference(t24: Trace, t120: Trace, doc: CharacterDocument, carrier: string): { diff: number; offset: number; ratio: number; frame: number } {
  const responses = doc.handles.filter((h) => h.kind === 'response').map((h) => h.id);
  const F0 = t24.frames[0];
  let diff = 0, offset = 0, frame = 0;
  t24.frames.forEach((F, f) => {
    const G = t120.frames[5 * f];
    if (!G) return;
    const cx = F.handles[carrier][0] - F0.handles[carrier][0], cy = F.handles[carrier][1] - F0.handles[carrier][1];
    for (const id of responses) {
      const d = dist(F.handles[id], G.handles[id]);
      if (d > diff) [diff, frame] = [d, f];
      offset = Math.max(offset, Math.hypot(F.handles[id][0] - F0.handles[id][0] - cx, F.handles[id][1] - F0.handles[id][1] - cy));
    }
  });
  return { diff, offset, ratio: offset > 0 ? diff / offset : 0, frame };
}
