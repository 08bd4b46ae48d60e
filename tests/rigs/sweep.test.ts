/**
 * The particle sweep (src/core/rigs/sweep.ts): a particle is resolved against the whole moving
 * polyline, so that its straight path over the frame meets no segment (the acceptance suite's
 * swept count, tests/rigs/acceptanceMeasure.ts), at sharp bends too.
 */
import { describe, expect, it } from 'vitest';
import { ParticleSweep, type SweepHit, type SweepParticle, type SweepSegment } from '../../src/core/rigs/sweep';
import { COLLISION_THICKNESS } from '../../src/core/rigs/params';
import { pathCrossings } from './acceptanceMeasure';

type P = [number, number];
const HALF = COLLISION_THICKNESS / 2;

function chain(n: number, closed = false): SweepSegment[] {
  const out: SweepSegment[] = [];
  for (let k = 0; k + 1 < n; k++) out.push({ a: k, b: k + 1 });
  if (closed) out.push({ a: n - 1, b: 0 });
  return out;
}
const poly = (a: Float64Array): P[] => Array.from({ length: a.length / 2 }, (_, k) => [a[2 * k], a[2 * k + 1]] as P);

/** One particle through one frame; returns where it ends (the engine's place if not corrected). */
function sweepOne(segments: SweepSegment[], prev: Float64Array, cur: Float64Array, p0: P, p1: P, v: P, dt: number, radius = 2.5) {
  const pos = new Float64Array(p1), vel = new Float64Array(v);
  let hit: SweepHit | null = null;
  const sweep = new ParticleSweep();
  const n = sweep.run(segments, prev, cur, [{ px: p0[0], py: p0[1], radius, bounce: 0.3 }], pos, vel, 1, dt, HALF, (_, c) => (hit = { ...c }));
  const h = hit as SweepHit | null;
  return { n, hit: h, end: (h ? [h.x, h.y] : p1) as P, unresolved: sweep.unresolved };
}

describe('particle sweep against the whole polyline', () => {
  it('a drop falling into a sharp valley moving up ends at the mitre point, clear of both sides', () => {
    // A V of two 60 px segments meeting at (0, 0), 40 degrees apart, thrust up 1000 px/s at 60 FPS.
    const dt = 1 / 60, up = 1000 * dt, half = (20 * Math.PI) / 180;
    const v = (dy: number) => new Float64Array([-60 * Math.sin(half), -60 * Math.cos(half) + dy, 0, dy, 60 * Math.sin(half), -60 * Math.cos(half) + dy]);
    const prev = v(0), cur = v(-up);
    // Falling at 2000 px/s just right of the bisector, near the bottom of the V.
    const p0: P = [1.2, -30], p1: P = [1.2, -30 + 2000 * dt];
    const r = sweepOne(chain(3), prev, cur, p0, p1, [0, 2000], dt);
    expect(pathCrossings(p0, p1, poly(prev), poly(cur), false)).toBeGreaterThan(0);
    expect(r.n).toBe(1);
    expect(pathCrossings(p0, r.end, poly(prev), poly(cur), false)).toBe(0);
    // The mitre point: on the bisector, (radius + half thickness + 0.5) / sin(20 deg) above the vertex.
    const gap = 2.5 + HALF + 0.5;
    expect(r.end[0]).toBeCloseTo(0, 6);
    expect(r.end[1]).toBeCloseTo(-up - gap / Math.sin(half), 6);
    // It moves up with the valley (its relative velocity no longer into it).
    expect(r.hit!.vy).toBeLessThanOrEqual(-1000 + 1e-6);
  });

  it('a drop on the inside of a bend is not pushed across the neighbour (where one segment alone would)', () => {
    // Segments (0,0)-(40,0) and (40,0)-(10,-25): a sharp bend up; a drop falls onto the first
    // segment near the joint, where its normal offset lands across the second.
    const dt = 1 / 24;
    const prev = new Float64Array([0, 0, 40, 0, 10, -25]), cur = new Float64Array([0, 0, 40, 0, 10, -25]);
    const p0: P = [33, -6], p1: P = [33, 60];
    const r = sweepOne(chain(3), prev, cur, p0, p1, [0, 1600], dt);
    expect(r.n).toBe(1);
    expect(pathCrossings(p0, r.end, poly(prev), poly(cur), false)).toBe(0);
    expect(r.unresolved).toBe(0);
    // Clear of both segments.
    const d = (q: P, a: P, b: P) => {
      const ex = b[0] - a[0], ey = b[1] - a[1], w = Math.max(0, Math.min(1, ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / (ex * ex + ey * ey)));
      return Math.hypot(q[0] - a[0] - ex * w, q[1] - a[1] - ey * w);
    };
    expect(d(r.end, [0, 0], [40, 0])).toBeGreaterThanOrEqual(2.5 + HALF);
    expect(d(r.end, [40, 0], [10, -25])).toBeGreaterThanOrEqual(2.5 + HALF);
  });

  it('a drop the engine left on a centre line (not through) is moved out on the side it is on', () => {
    // A still segment; the drop came from above and ends 0.2 px above its centre line.
    const dt = 1 / 30;
    const prev = new Float64Array([0, 0, 50, 0]), cur = new Float64Array([0, 0, 50, 0]);
    const p0: P = [20, -10], p1: P = [21, -0.2];
    const r = sweepOne(chain(2), prev, cur, p0, p1, [30, 300], dt);
    expect(r.n).toBe(1);
    expect(r.end[0]).toBeCloseTo(21, 9);
    expect(r.end[1]).toBeCloseTo(-(2.5 + HALF + 0.5), 9);
    // Bounced: moving up at 0.3 x its speed into the segment, along it as before.
    expect(r.hit!.vx).toBeCloseTo(30, 9);
    expect(r.hit!.vy).toBeCloseTo(-90, 9);
    // 2 px above: left to the engine.
    expect(sweepOne(chain(2), prev, cur, p0, [21, -2], [30, 300], dt).n).toBe(0);
  });

  it('random bent, moving polylines (6-16 handles, up to 1000 px/s) and drops at 2000 px/s: no path left meeting a segment, the same output twice', () => {
    let seed = 12345;
    const rnd = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
    let checked = 0, corrected = 0, flips = 0;
    for (let trial = 0; trial < 300; trial++) {
      const n = 6 + Math.floor(rnd() * 11), closed = trial % 5 === 4;
      const fps = [24, 30, 60, 120][trial % 4], dt = 1 / fps;
      // A wavy canopy (or ring) at frame start; at frame end moved by up to 1000 px/s, turned,
      // and each handle jittered (bends changing) by up to 300 px/s.
      const prev = new Float64Array(2 * n), cur = new Float64Array(2 * n);
      for (let k = 0; k < n; k++) {
        const a = closed ? (2 * Math.PI * k) / n : -0.6 + (1.2 * k) / (n - 1);
        const r = closed ? 70 : 300;
        prev[2 * k] = r * Math.sin(a) + (rnd() - 0.5) * 20;
        prev[2 * k + 1] = (closed ? -r * Math.cos(a) : r * (1 - Math.cos(a))) + (rnd() - 0.5) * 30;
      }
      const speed = 1000 * rnd(), dir = 2 * Math.PI * rnd(), turn = (rnd() - 0.5) * 6 * dt;
      for (let k = 0; k < n; k++) {
        const x = prev[2 * k], y = prev[2 * k + 1];
        cur[2 * k] = x * Math.cos(turn) - y * Math.sin(turn) + speed * dt * Math.cos(dir) + (rnd() - 0.5) * 600 * dt;
        cur[2 * k + 1] = x * Math.sin(turn) + y * Math.cos(turn) + speed * dt * Math.sin(dir) + (rnd() - 0.5) * 600 * dt;
      }
      const segments = chain(n, closed);
      // Does any bend fold through itself over the frame (no place is then free of crossings)?
      let flip = false;
      for (let s = 0; s + 1 < segments.length || (closed && s < segments.length); s++) {
        const A = segments[s], B = segments[(s + 1) % segments.length];
        const c = (q: Float64Array) => (q[2 * A.b] - q[2 * A.a]) * (q[2 * B.b + 1] - q[2 * B.a + 1]) - (q[2 * A.b + 1] - q[2 * A.a + 1]) * (q[2 * B.b] - q[2 * B.a]);
        const d = (q: Float64Array) => (q[2 * A.b] - q[2 * A.a]) * (q[2 * B.b] - q[2 * B.a]) + (q[2 * A.b + 1] - q[2 * A.a + 1]) * (q[2 * B.b + 1] - q[2 * B.a + 1]);
        if (Math.sign(c(prev)) !== Math.sign(c(cur)) && d(prev) < 0) flip = true;
      }
      if (flip) {
        flips++;
        continue;
      }
      // 40 drops falling (2000 px/s, slanted) from above through the boundary's region.
      const count = 40, pos = new Float64Array(2 * count), vel = new Float64Array(2 * count);
      const drops: SweepParticle[] = [];
      for (let i = 0; i < count; i++) {
        const x = (rnd() - 0.5) * 500, y = -80 + (rnd() - 0.5) * 200, vx = (rnd() - 0.5) * 800;
        drops.push({ px: x, py: y, radius: 2.5, bounce: 0.3 });
        pos[2 * i] = x + vx * dt;
        pos[2 * i + 1] = y + 2000 * dt;
        vel[2 * i] = vx;
        vel[2 * i + 1] = 2000;
      }
      const run = () => {
        const p = Float64Array.from(pos), v = Float64Array.from(vel);
        const sweep = new ParticleSweep();
        const fixed = sweep.run(segments, prev, cur, drops, p, v, count, dt, HALF, () => {});
        return { p, fixed };
      };
      const first = run(), second = run();
      expect(Array.from(second.p)).toEqual(Array.from(first.p));
      corrected += first.fixed;
      for (let i = 0; i < count; i++) {
        expect(Number.isFinite(first.p[2 * i]) && Number.isFinite(first.p[2 * i + 1])).toBe(true);
        const crossings = pathCrossings([drops[i].px, drops[i].py], [first.p[2 * i], first.p[2 * i + 1]], poly(prev), poly(cur), closed);
        expect(crossings, `trial ${trial} drop ${i}`).toBe(0);
        checked++;
      }
    }
    console.log(`sweep fuzz: ${checked} drops checked, ${corrected} corrected, ${flips} frames skipped (a bend folding through itself)`);
    expect(corrected).toBeGreaterThan(500);
    expect(flips).toBeLessThan(30);
  });
});
