// The engine's one angle wrap and its one best-fit rotation (src/core/math/pose.ts).
import { describe, expect, it } from 'vitest';
import { fitRotation, wrapAngle } from '../../src/core/math/pose';
import { wrapAngle as physicsWrap } from '../../src/core/physics';

const PI = Math.PI;

describe('wrapAngle: (−π, π]', () => {
  it('maps −π to π and keeps π; a computed −π (a rounded odd multiple of π) is mapped to π too', () => {
    expect(wrapAngle(-PI)).toBe(PI);
    expect(wrapAngle(PI)).toBe(PI);
    // 3π rounds so that 3π − 2π·2 is exactly −π in floating point: the half-open range still holds.
    expect(3 * PI - 4 * PI).toBe(-PI);
    expect(wrapAngle(3 * PI)).toBe(PI);
    for (const k of [-7, -3, 5, 101]) {
      // fl(kπ) is a little off kπ either way, so the wrap is near +π or just above −π.
      const w = wrapAngle(k * PI);
      expect(w).toBeGreaterThan(-PI);
      expect(w).toBeLessThanOrEqual(PI);
      expect(PI - Math.abs(w)).toBeLessThan(1e-13 * Math.abs(k));
    }
  });

  it('returns angles already in range unchanged, bit for bit', () => {
    for (const a of [-PI + 1e-15, -3, -1e-300, -0, 0, 1e-9, 2, PI - 1e-15]) expect(Object.is(wrapAngle(a), a)).toBe(true);
  });

  it('every result is in (−π, π] and the same direction as the input', () => {
    for (let i = -2000; i <= 2000; i++) {
      const a = i * 0.0137 * PI + (i % 7) * 1e-13;
      const w = wrapAngle(a);
      expect(w).toBeGreaterThan(-PI);
      expect(w).toBeLessThanOrEqual(PI);
      expect(Math.abs(Math.sin(w) - Math.sin(a))).toBeLessThan(1e-12);
      expect(Math.abs(Math.cos(w) - Math.cos(a))).toBeLessThan(1e-12);
    }
    expect(wrapAngle(2 * PI + 0.25)).toBeCloseTo(0.25, 14);
    expect(wrapAngle(-2 * PI - 0.25)).toBeCloseTo(-0.25, 14);
  });

  it('just below −π wraps to just below π; NaN and Infinity give NaN', () => {
    const below = -PI - 1e-9;
    expect(wrapAngle(below)).toBeCloseTo(PI - 1e-9, 12);
    expect(wrapAngle(below)).toBeLessThan(PI);
    expect(wrapAngle(NaN)).toBeNaN();
    expect(wrapAngle(Infinity)).toBeNaN();
    expect(wrapAngle(-Infinity)).toBeNaN();
  });

  it('is the function the physics uses', () => {
    expect(physicsWrap).toBe(wrapAngle);
  });
});

function rotated(points: number[], angle: number, dx: number, dy: number): number[] {
  const c = Math.cos(angle), s = Math.sin(angle);
  const out: number[] = [];
  for (let i = 0; i < points.length; i += 2) out.push(c * points[i] - s * points[i + 1] + dx, s * points[i] + c * points[i + 1] + dy);
  return out;
}

describe('fitRotation', () => {
  const rest = [0, 0, 10, 0, 10, 5, -3, 8];

  it('recovers a rigid rotation about the centroids, whatever the translation', () => {
    for (const angle of [0.3, -2.5, 3.1]) expect(fitRotation(rest, rotated(rest, angle, 40, -7), 4)).toBeCloseTo(angle, 12);
  });

  it('about given centres: the rotation about the pivot, not about the centroids', () => {
    // Rotating about (0, 0) then moving the pivot to (5, 5): about the pivots it is exactly 1.2.
    const cur = rotated(rest, 1.2, 5, 5);
    expect(fitRotation(rest, cur, 4, { about: { rest: [0, 0], cur: [5, 5] } })).toBeCloseTo(1.2, 12);
    // About the wrong pivot a single point's turn is what is measured.
    expect(fitRotation([10, 0], [0, 10], 1, { about: { rest: [0, 0], cur: [0, 0] } })).toBeCloseTo(PI / 2, 12);
  });

  it('weights: a zero-weight point does not count', () => {
    const cur = rotated(rest, 0.7, 0, 0);
    cur[6] += 50; // the last point moved far off
    const w = [1, 1, 1, 0];
    expect(fitRotation(rest, cur, 4, { weights: w })).toBeCloseTo(0.7, 12);
    expect(Math.abs(fitRotation(rest, cur, 4) - 0.7)).toBeGreaterThan(0.05);
  });

  it('undefined rotation gives the fallback: one point about its centroid, coincident points, no weight', () => {
    expect(fitRotation([3, 4], [9, 9], 1)).toBe(0);
    expect(fitRotation([1, 1, 1, 1], [2, 2, 2, 2], 2, { fallback: 0.5 })).toBe(0.5);
    expect(fitRotation(rest, rest, 4, { weights: [0, 0, 0, 0], fallback: -1 })).toBe(-1);
    expect(fitRotation([], [], 0)).toBe(0);
  });
});
