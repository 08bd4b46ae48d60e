/**
 * Recent (src/core/util/recent.ts) against the plain array it replaces in the rig guard
 * (push, shift past the window, [0] the oldest), on random values with windows that change.
 */
import { describe, expect, it } from 'vitest';
import { Recent } from '../../src/core/util/recent';
import { Random } from '../../src/core/util/random';

describe('Recent', () => {
  it('holds the same values as push + shift, windows changing, clears included', () => {
    const r = new Random(3);
    const ring = new Recent();
    let ref: number[] = [];
    let window = 5;
    let checks = 0;
    for (let step = 0; step < 5000; step++) {
      if (r.next() < 0.01) window = 1 + Math.floor(r.next() * 40);
      if (r.next() < 0.005) {
        ring.clear();
        ref = [];
      }
      const v = r.range(-10, 10);
      ring.push(v, window);
      ref.push(v);
      while (ref.length > window) ref.shift();
      expect(ring.count).toBe(ref.length);
      expect(ring.full()).toBe(ref.length === window);
      expect(Object.is(ring.oldest(), ref[0])).toBe(true);
      if (ring.full()) checks++;
    }
    expect(checks).toBeGreaterThan(1000);
  });

  it('is empty before a push and after clear, and refuses a window below 1', () => {
    const ring = new Recent();
    expect(ring.oldest()).toBeNaN();
    expect(ring.full()).toBe(false);
    ring.push(2, 1);
    expect(ring.full()).toBe(true);
    expect(ring.oldest()).toBe(2);
    ring.push(3, 1);
    expect(ring.oldest()).toBe(3);
    ring.clear();
    expect(ring.count).toBe(0);
    expect(() => ring.push(1, 0)).toThrow(/size must be an integer >= 1, got 0/);
    expect(() => ring.push(1, 2.5)).toThrow(/got 2.5/);
  });
});
