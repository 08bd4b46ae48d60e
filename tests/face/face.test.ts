import { describe, expect, it } from 'vitest';
import { DEFAULT_ONE_EURO, OneEuroFilter } from '../../src/face/oneEuro';
import { headPose } from '../../src/face/pose';
import { defaultBindings, faceTargets, headOffset, DEFAULT_GAINS } from '../../src/face/mapping';

/** 68 landmarks of a face: eyes at given centres (other points between them). */
function landmarks(l: [number, number], r: [number, number]) {
  const pts = Array.from({ length: 68 }, () => ({ x: (l[0] + r[0]) / 2, y: (l[1] + r[1]) / 2 + 30 }));
  const ring = (c: [number, number], from: number) => {
    for (let i = 0; i < 6; i++) pts[from + i] = { x: c[0] + 6 * Math.cos((i * Math.PI) / 3), y: c[1] + 3 * Math.sin((i * Math.PI) / 3) };
  };
  ring(l, 36);
  ring(r, 42);
  return pts;
}

describe('One Euro filter', () => {
  it('removes jitter from a still signal and follows a step with little lag', () => {
    // Units of eye distances, 30 samples a second, as the tracker gives them.
    const f = new OneEuroFilter(DEFAULT_ONE_EURO);
    let rnd = 1;
    const noise = () => ((rnd = (rnd * 16807) % 2147483647) / 2147483647 - 0.5) * 0.1; // ±0.05
    const raw: number[] = [];
    const still: number[] = [];
    for (let i = 0; i < 120; i++) {
      raw.push(2 + noise());
      still.push(f.filter(raw[i], i / 30));
    }
    const spread = (xs: number[]) => Math.max(...xs) - Math.min(...xs);
    expect(spread(still.slice(60))).toBeLessThan(0.4 * spread(raw.slice(60)));
    // A fast move of 2 eye distances: the speed raises the cutoff, so within 0.2 s it is most of the way there.
    let y = 0;
    for (let i = 120; i < 126; i++) y = f.filter(4, i / 30);
    expect(y).toBeGreaterThan(3.5);
  });
  it('keeps its last output on non-finite input and repeated times', () => {
    const f = new OneEuroFilter();
    expect(f.filter(5, 0)).toBe(5);
    expect(f.filter(NaN, 0.1)).toBe(5);
    expect(f.filter(9, 0)).toBe(5);
  });
});

describe('head pose from landmarks', () => {
  it('gives the point between the eyes, the roll and the eye distance', () => {
    const p = headPose(landmarks([100, 200], [160, 200 + 60 * Math.tan(0.2)]))!;
    expect(p.x).toBeCloseTo(130, 6);
    expect(p.roll).toBeCloseTo(0.2, 6);
    expect(p.eyeDistance).toBeCloseTo(60 / Math.cos(0.2), 6);
  });
  it('refuses wrong point counts, non-finite points and coinciding eyes', () => {
    expect(headPose(landmarks([1, 1], [2, 2]).slice(0, 67))).toBeNull();
    const bad = landmarks([1, 1], [50, 2]);
    bad[3] = { x: NaN, y: 0 };
    expect(headPose(bad)).toBeNull();
    expect(headPose(landmarks([10, 10], [10, 10]))).toBeNull();
  });
});

describe('mapping head offsets to handles', () => {
  const neutral = { x: 200, y: 150, roll: 0.1, eyeDistance: 50 };
  const rest = (id: string): [number, number] | null => ({ head: [480, 330], top: [480, 220], other: [100, 100] } as Record<string, [number, number]>)[id] ?? null;

  it('moves position handles by gain × eye distances, mirrored', () => {
    const off = headOffset({ x: 250, y: 175, roll: 0.1, eyeDistance: 50 }, neutral, true);
    expect(off).toEqual({ dx: -1, dy: 0.5, droll: -0 });
    const t = faceTargets([{ handle: 'head', axis: 'position' }], rest, off, { ...DEFAULT_GAINS, x: 80, y: 40 });
    expect(t.get('head')).toEqual([400, 350]);
  });
  it('turns tilt handles about the position handle, carried along with it', () => {
    const off = headOffset({ x: 200, y: 150, roll: 0.1 + 0.3, eyeDistance: 50 }, neutral, false);
    const t = faceTargets([{ handle: 'top', axis: 'tilt' }, { handle: 'head', axis: 'position' }], rest, off, { ...DEFAULT_GAINS, tilt: 1, mirror: false });
    const [x, y] = t.get('top')!;
    expect(Math.hypot(x - 480, y - 330)).toBeCloseTo(110, 6);
    expect(Math.atan2(x - 480, -(y - 330))).toBeCloseTo(0.3, 6); // a clockwise roll turns the top to the right
    expect(t.get('head')).toEqual([480, 330]);
  });
  it('wraps roll differences and skips handles that are not there', () => {
    const off = headOffset({ ...neutral, roll: Math.PI - 0.05 }, { ...neutral, roll: -Math.PI + 0.05 }, false);
    expect(off.droll).toBeCloseTo(-0.1, 9);
    expect(faceTargets([{ handle: 'gone', axis: 'position' }], rest, off, DEFAULT_GAINS).size).toBe(0);
  });
  it('guesses bindings from handle names', () => {
    expect(defaultBindings([{ id: 'a', name: 'Head' }, { id: 'b', name: 'Head tilt' }, { id: 'c' }])).toEqual([
      { handle: 'a', axis: 'position' },
      { handle: 'b', axis: 'tilt' },
    ]);
    expect(defaultBindings([{ id: 'plane-control' }])).toEqual([]);
  });
});
