/**
 * planck-distance.ts is planck's Distance (GJK with a simplex cache) and TimeOfImpact in scalar
 * code and must give the same bits. Compared with planck's own functions on random circles and
 * boxes: Distance's witness points, distance, iteration count and the cache it writes (metric,
 * count, index pairs), over chains of calls that reuse the cache as TimeOfImpact does; and
 * TimeOfImpact's state, time and iteration count on random sweeps, touching starts, deep
 * overlaps, head-on hits and grazing passes.
 */
import { describe, expect, it } from 'vitest';
import {
  Box,
  Circle,
  Distance,
  DistanceInput,
  DistanceOutput,
  SimplexCache,
  Sweep,
  TimeOfImpact,
  TOIInput,
  TOIOutput,
  Vec2,
  stats,
  type Shape,
} from 'planck';
import { Random } from '../../src/core/util/random';
import {
  CACHE,
  CACHE_I,
  OUT,
  TOI_STATE,
  TOI_T,
  XF,
  cacheCountOf,
  distance,
  distanceIterations,
  setCache,
  setProxy,
  timeOfImpact,
  toiIterations,
  type ProxyShape,
} from '../../src/core/physics/planck-distance';

function rng(seed: number): () => number {
  const g = new Random(seed);
  return () => g.next();
}

function randomShape(r: () => number): Shape {
  if (r() < 0.4) return new Circle(Vec2((r() - 0.5) * 0.2, (r() - 0.5) * 0.2), 0.01 + r() * 0.2);
  return new Box(0.02 + r() * 1.2, 0.02 + r() * 0.3, Vec2((r() - 0.5) * 0.3, (r() - 0.5) * 0.3), (r() - 0.5) * 3);
}

function randomSweep(r: () => number, spread: number): Sweep {
  const s = new Sweep();
  s.localCenter.set((r() - 0.5) * 0.2, (r() - 0.5) * 0.2);
  s.c0.set((r() - 0.5) * spread, (r() - 0.5) * spread);
  const move = r() < 0.2 ? 0 : r() * 1.5;
  s.c.set(s.c0.x + (r() - 0.5) * move, s.c0.y + (r() - 0.5) * move);
  s.a0 = (r() - 0.5) * 20;
  s.a = s.a0 + (r() < 0.4 ? 0 : (r() - 0.5) * 1.2);
  s.alpha0 = 0;
  return s;
}

function copySweep(s: Sweep): Sweep {
  const t = new Sweep();
  t.set(s);
  return t;
}

/** A sweep for B that starts at A's start pose plus an offset and ends near A's end pose (a hit). */
function hittingSweep(r: () => number, a: Sweep, startGap: number, endGap: number): Sweep {
  const s = new Sweep();
  s.localCenter.set((r() - 0.5) * 0.1, (r() - 0.5) * 0.1);
  const ang = r() * 2 * Math.PI;
  s.c0.set(a.c0.x + Math.cos(ang) * startGap, a.c0.y + Math.sin(ang) * startGap);
  const ang2 = ang + (r() - 0.5) * 0.6;
  s.c.set(a.c.x + Math.cos(ang2) * endGap, a.c.y + Math.sin(ang2) * endGap);
  s.a0 = (r() - 0.5) * 6;
  s.a = s.a0 + (r() - 0.5) * 0.5;
  s.alpha0 = 0;
  return s;
}

function same(a: number, b: number): boolean {
  return Object.is(a, b);
}

describe('planck-distance: Distance', () => {
  it('matches planck Distance bit for bit (output, iterations, cache) over cache-reusing chains', () => {
    const r = rng(11);
    let mismatches = 0, calls = 0, counts = [0, 0, 0, 0];
    for (let i = 0; i < 3000; i++) {
      const sa = randomShape(r), sb = randomShape(r);
      const input = new DistanceInput();
      input.proxyA.set(sa, 0);
      input.proxyB.set(sb, 0);
      input.useRadii = r() < 0.3;
      const cache = new SimplexCache();
      setCache(0, 0);
      setProxy(0, sa as unknown as ProxyShape);
      setProxy(1, sb as unknown as ProxyShape);
      // A chain of nearby poses (as TimeOfImpact's advancing transforms), sometimes overlapping.
      const spread = r() < 0.5 ? 0.6 : 2;
      let ax = (r() - 0.5) * spread, ay = (r() - 0.5) * spread, aa = (r() - 0.5) * 8;
      let bx = (r() - 0.5) * spread, by = (r() - 0.5) * spread, ba = (r() - 0.5) * 8;
      for (let k = 0; k < 6; k++) {
        input.transformA.set(Vec2(ax, ay), aa);
        input.transformB.set(Vec2(bx, by), ba);
        const out = new DistanceOutput();
        const gjk0 = stats.gjkIters;
        Distance(out, cache, input);
        const tA = input.transformA, tB = input.transformB;
        XF[0] = tA.q.c; XF[1] = tA.q.s; XF[2] = tA.p.x; XF[3] = tA.p.y;
        XF[4] = tB.q.c; XF[5] = tB.q.s; XF[6] = tB.p.x; XF[7] = tB.p.y;
        expect(distance(input.useRadii)).toBe(true);
        calls++;
        counts[cache.count]++;
        let ok = same(OUT[0], out.pointA.x) && same(OUT[1], out.pointA.y) && same(OUT[2], out.pointB.x) && same(OUT[3], out.pointB.y);
        ok = ok && same(OUT[4], out.distance) && distanceIterations() === out.iterations && out.iterations === stats.gjkIters - gjk0;
        ok = ok && same(CACHE[0], cache.metric) && cacheCountOf() === cache.count;
        for (let j = 0; j < cache.count; j++) ok = ok && CACHE_I[j * 2] === cache.indexA[j] && CACHE_I[j * 2 + 1] === cache.indexB[j];
        if (!ok) mismatches++;
        ax += (r() - 0.5) * 0.1; ay += (r() - 0.5) * 0.1; aa += (r() - 0.5) * 0.2;
        bx += (r() - 0.5) * 0.1; by += (r() - 0.5) * 0.1; ba += (r() - 0.5) * 0.2;
      }
    }
    expect(mismatches).toBe(0);
    expect(calls).toBe(18000);
    // Every simplex size occurred (points, edges, full triangles on overlaps).
    expect(counts[1]).toBeGreaterThan(500);
    expect(counts[2]).toBeGreaterThan(500);
    expect(counts[3]).toBeGreaterThan(100);
  });
});

describe('planck-distance: TimeOfImpact', () => {
  function compare(sa: Shape, sb: Shape, swA: Sweep, swB: Sweep, tMax: number): { state: number; ok: boolean } {
    const input = new TOIInput();
    input.proxyA.set(sa, 0);
    input.proxyB.set(sb, 0);
    input.sweepA.set(swA);
    input.sweepB.set(swB);
    input.tMax = tMax;
    const out = new TOIOutput();
    const it0 = stats.toiIters;
    TimeOfImpact(out, input);
    const planckIters = stats.toiIters - it0;
    const a0 = swA.a0, b0 = swB.a0;
    setProxy(0, sa as unknown as ProxyShape);
    setProxy(1, sb as unknown as ProxyShape);
    const done = timeOfImpact(swA, swB, tMax);
    // The sweeps are read only.
    const untouched = swA.a0 === a0 && swB.a0 === b0;
    return { state: out.state, ok: done && untouched && TOI_STATE[0] === out.state && same(TOI_T[0], out.t) && toiIterations() === planckIters };
  }

  it('matches planck on random sweeps of circles and boxes', () => {
    const r = rng(5);
    const states = [0, 0, 0, 0, 0];
    let bad = 0;
    for (let i = 0; i < 6000; i++) {
      const sa = randomShape(r), sb = randomShape(r);
      const swA = randomSweep(r, r() < 0.5 ? 1 : 3), swB = randomSweep(r, r() < 0.5 ? 1 : 3);
      const res = compare(sa, sb, swA, swB, r() < 0.8 ? 1 : 0.3 + 0.7 * r());
      states[res.state]++;
      if (!res.ok) bad++;
    }
    expect(bad).toBe(0);
    // Separated, touching and overlapped all occur.
    expect(states[4]).toBeGreaterThan(500);
    expect(states[3]).toBeGreaterThan(500);
    expect(states[2]).toBeGreaterThan(100);
  });

  it('matches planck on hits, touching starts, deep overlaps and grazing passes', () => {
    const r = rng(9);
    const states = [0, 0, 0, 0, 0];
    let bad = 0;
    for (let i = 0; i < 6000; i++) {
      const sa = randomShape(r), sb = randomShape(r);
      const swA = randomSweep(r, 1);
      const kind = i % 4;
      let swB: Sweep;
      const size = sa.m_radius + sb.m_radius;
      if (kind === 0) swB = hittingSweep(r, swA, 1 + r() * 2, r() * 0.2); // head-on hit
      else if (kind === 1) swB = hittingSweep(r, swA, size + r() * 0.3, size + r() * 0.3); // touching start
      else if (kind === 2) swB = hittingSweep(r, swA, r() * 0.05, r() * 0.05); // deep
      else {
        // Grazing: B passes A at about the contact distance, sideways.
        swB = copySweep(swA);
        const off = 0.2 + r() * 0.6 + (r() - 0.5) * 0.02;
        swB.c0.set(swA.c0.x - 1.5, swA.c0.y + off);
        swB.c.set(swA.c.x + 1.5, swA.c.y + off + (r() - 0.5) * 0.01);
      }
      const res = compare(sa, sb, swA, swB, 1);
      states[res.state]++;
      if (!res.ok) bad++;
    }
    expect(bad).toBe(0);
    expect(states[3]).toBeGreaterThan(1000);
    expect(states[2]).toBeGreaterThan(300);
    expect(states[4]).toBeGreaterThan(300);
  });

  it('declines (for planck to handle) sweeps with NaN instead of reporting', () => {
    const sa = new Circle(Vec2(0, 0), 0.1), sb = new Box(0.5, 0.1);
    const swA = new Sweep(), swB = new Sweep();
    swA.c.set(NaN, 0);
    swB.c0.set(1, 1);
    swB.c.set(1, 1);
    setProxy(0, sa as unknown as ProxyShape);
    setProxy(1, sb as unknown as ProxyShape);
    const ok = timeOfImpact(swA, swB, 1);
    expect(ok).toBe(false);
    expect(TOI_STATE[0]).toBe(0);
  });
});
