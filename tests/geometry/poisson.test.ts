// Poisson-disk handle placement and the seeded PRNG.
import { describe, expect, it } from 'vitest';
import { poissonDiskInMask } from '../../src/core/geometry/poisson';
import { Random } from '../../src/core/util/random';
import { disc, lShape, maskFrom } from './helpers';

describe('poissonDiskInMask', () => {
  it('respects the minimum distance, stays inside with a margin, deterministic by seed', () => {
    const mask = lShape();
    const pts = poissonDiskInMask(mask, 100, 50, { radius: 18 }, 42);
    expect(pts.length).toBeGreaterThan(20);
    for (let i = 0; i < pts.length; i++) {
      for (let j = i + 1; j < pts.length; j++) expect(Math.hypot(pts[i][0] - pts[j][0], pts[i][1] - pts[j][1])).toBeGreaterThanOrEqual(18);
      const x = pts[i][0] - 100, y = pts[i][1] - 50;
      // L shape: x in [20,180), y in [20,180), and (x < 80 or y >= 120); margin ≥ 0.5 px
      const inside = x >= 20.5 && x <= 179.5 && y >= 20.5 && y <= 179.5 && (x <= 79.5 || y >= 120.5);
      expect(inside, `point ${x},${y} inside with margin`).toBe(true);
    }
    expect(poissonDiskInMask(mask, 100, 50, { radius: 18 }, 42)).toEqual(pts);
    expect(poissonDiskInMask(mask, 100, 50, { radius: 18 }, 43)).not.toEqual(pts);
  });

  it('density presets give increasing counts and cover separate islands', () => {
    const mask = disc(300, 300, 150, 150, 120);
    const n = (['low', 'medium', 'high'] as const).map((d) => poissonDiskInMask(mask, 0, 0, d, 1).length);
    expect(n[0]).toBeLessThan(n[1]);
    expect(n[1]).toBeLessThan(n[2]);
    expect(n[0]).toBeGreaterThanOrEqual(3);
    expect(n[2]).toBeLessThan(80);
    const two = maskFrom(300, 100, (x, y) => Math.hypot(x - 50, y - 50) < 40 || Math.hypot(x - 250, y - 50) < 40);
    const pts = poissonDiskInMask(two, 0, 0, { radius: 15 }, 3);
    expect(pts.some((p) => p[0] < 100)).toBe(true);
    expect(pts.some((p) => p[0] > 200)).toBe(true);
  });

  it('empty mask gives no points; bad density throws', () => {
    const empty = { width: 10, height: 10, data: new Uint8Array(100) };
    expect(poissonDiskInMask(empty, 0, 0, 'medium', 1)).toEqual([]);
    expect(() => poissonDiskInMask(disc(50, 50, 25, 25, 20), 0, 0, { radius: -1 }, 1)).toThrow(/radius/);
  });
});

describe('Random', () => {
  it('is deterministic and in range', () => {
    const a = new Random(123), b = new Random(123), c = new Random(124);
    const xs = Array.from({ length: 1000 }, () => a.next());
    expect(Array.from({ length: 1000 }, () => b.next())).toEqual(xs);
    expect(c.next()).not.toBe(xs[0]);
    expect(Math.min(...xs)).toBeGreaterThanOrEqual(0);
    expect(Math.max(...xs)).toBeLessThan(1);
    const mean = xs.reduce((s, x) => s + x, 0) / xs.length;
    expect(mean).toBeGreaterThan(0.45);
    expect(mean).toBeLessThan(0.55);
    const r = new Random(7);
    for (let i = 0; i < 100; i++) { const v = r.range(-2, 3); expect(v).toBeGreaterThanOrEqual(-2); expect(v).toBeLessThan(3); }
    const g = new Random(8);
    const ns = Array.from({ length: 4000 }, () => g.normal(1, 2));
    const m = ns.reduce((s, x) => s + x, 0) / ns.length;
    const sd = Math.sqrt(ns.reduce((s, x) => s + (x - m) ** 2, 0) / ns.length);
    expect(m).toBeGreaterThan(0.9);
    expect(m).toBeLessThan(1.1);
    expect(sd).toBeGreaterThan(1.9);
    expect(sd).toBeLessThan(2.1);
  });
});
