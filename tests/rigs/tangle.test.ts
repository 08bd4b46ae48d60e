import { describe, expect, it } from 'vitest';
import { TANGLE_SECONDS, TangleWatch, type TangleRig } from '../../src/core/rigs/tangle';

/** A closed square ring of 4 slots starting at slot `first`, and its positions. */
function square(first: number, cx: number, cy: number, r: number): { slots: number[]; pos: number[] } {
  return { slots: [first, first + 1, first + 2, first + 3], pos: [cx - r, cy - r, cx + r, cy - r, cx + r, cy + r, cx - r, cy + r] };
}

function rig(slots: number[], closed: boolean, log: boolean[]): TangleRig {
  return { slots, closed, setPassThrough: (on) => log.push(on) };
}

describe('tangle watch', () => {
  const a = square(0, 0, 0, 50), b = square(4, 120, 0, 20);
  const rest = Float64Array.from([...a.pos, ...b.pos]);
  const at = (bx: number, by = 0) => Float64Array.from([...a.pos, ...square(4, bx, by, 20).pos]);

  it('lets a pair through only after it stays tangled, and collides again once apart', () => {
    const la: boolean[] = [], lb: boolean[] = [];
    const w = new TangleWatch([rig(a.slots, true, la), rig(b.slots, true, lb)], rest);
    const dt = 1 / 24;
    // Crossing (b straddles a's right side at x = 50) for just under the time: nothing happens.
    const frames = Math.round(TANGLE_SECONDS / dt);
    for (let f = 0; f < frames - 1; f++) w.check(at(55), dt);
    expect(la).toEqual([]);
    w.check(at(120), dt); // apart again: the count starts over
    for (let f = 0; f < frames - 1; f++) w.check(at(55), dt);
    expect(la).toEqual([]);
    w.check(at(55), dt);
    expect([la, lb]).toEqual([[true], [true]]);
    expect(w.untangles).toBe(2);
    // Wholly inside (no crossing) still counts as tangled while passing through.
    w.check(at(0), dt);
    expect(w.passingThrough(0)).toBe(true);
    // Touching boxes but not crossing and not inside: apart.
    w.check(at(71), dt);
    expect([la, lb]).toEqual([[true, false], [true, false]]);
  });

  it('counts one rig inside another as tangled, whichever is inside', () => {
    const la: boolean[] = [];
    const w = new TangleWatch([rig(a.slots, true, la), rig(b.slots, true, [])], rest);
    for (let f = 0; f < 10; f++) w.check(at(10, -5), 1 / 24);
    expect(la).toEqual([true]);
    const lc: boolean[] = [];
    const big = square(4, 0, 0, 80); // b drawn apart, later around a
    const w2 = new TangleWatch([rig(a.slots, true, lc), rig(b.slots, true, [])], rest);
    for (let f = 0; f < 10; f++) w2.check(Float64Array.from([...a.pos, ...big.pos]), 1 / 24);
    expect(lc).toEqual([true]);
  });

  it('leaves pairs drawn overlapping alone, and open chains count only by crossing', () => {
    const overlapping = Float64Array.from([...a.pos, ...square(4, 40, 0, 20).pos]);
    const lo: boolean[] = [];
    const w = new TangleWatch([rig(a.slots, true, lo), rig(b.slots, true, [])], overlapping);
    for (let f = 0; f < 20; f++) w.check(overlapping, 1 / 24);
    expect(lo).toEqual([]);
    // An open chain (3 of b's sides) wholly inside the open chain of a: no closed rig, no tangle.
    const lp: boolean[] = [];
    const w2 = new TangleWatch([rig(a.slots, false, lp), rig(b.slots, false, [])], rest);
    for (let f = 0; f < 20; f++) w2.check(at(0), 1 / 24);
    expect(lp).toEqual([]);
  });

  it('puts everything back at a reset', () => {
    const la: boolean[] = [];
    const w = new TangleWatch([rig(a.slots, true, la), rig(b.slots, true, [])], rest);
    for (let f = 0; f < 10; f++) w.check(at(55), 1 / 24);
    w.reset();
    expect(la).toEqual([true, false]);
    expect(w.passingThrough(0)).toBe(false);
  });
});
