/**
 * The particle sweep (src/core/rigs/sweep.ts) at a fold: a drop that starts within the thickness
 * of two segments sharing a handle, under one and over the other (the crushed rim of a canopy
 * zig-zagging at 1000 px/s, from the acceptance suite on box2d3 at 120 FPS), must not be pushed
 * back and forth between them and left across one; it moves with their shared handle.
 */
import { describe, expect, it } from 'vitest';
import { ParticleSweep, type SweepHit } from '../../src/core/rigs/sweep';
import { COLLISION_THICKNESS } from '../../src/core/rigs/params';
import { sweptThrough } from './acceptanceMeasure';

type P = [number, number];

describe('particle sweep at a fold', () => {
  it('a drop pinched between two segments moves with their shared handle, across neither', () => {
    // Handles 0-1-2 (segments 0-1 and 1-2) at the start and the end of the frame, 1/120 s.
    const prev = new Float64Array([1128.4939, 372.4714, 1131.6333, 373.7882, 1168.4789, 364.9936]);
    const cur = new Float64Array([1120.6382, 370.5422, 1125.4897, 370.2422, 1163.4222, 363.6185]);
    const segments = [{ a: 0, b: 1 }, { a: 1, b: 2 }];
    const drop = { px: 1130.4490, py: 373.9086, radius: 2.5, bounce: 0.3 };
    // Where the engine left it, and its velocity.
    const pos = new Float64Array([1128.3838, 372.9496]);
    const vel = new Float64Array([-986.43, -258.39]);
    const dt = 1 / 120;
    let got: SweepHit | null = null;
    const n = new ParticleSweep().run(segments, prev, cur, [drop], pos, vel, 1, dt, COLLISION_THICKNESS / 2, (_, c) => (got = { ...c }));
    expect(n).toBe(1);
    expect(got).not.toBeNull();
    const hit = got as unknown as SweepHit;
    // Moved with handle 1 from where it was.
    expect(hit.x).toBeCloseTo(drop.px + cur[2] - prev[2], 9);
    expect(hit.y).toBeCloseTo(drop.py + cur[3] - prev[3], 9);
    expect(hit.vx).toBeCloseTo((cur[2] - prev[2]) / dt, 6);
    expect(hit.vy).toBeCloseTo((cur[3] - prev[3]) / dt, 6);
    const h = (k: number, a: Float64Array): P => [a[2 * k], a[2 * k + 1]];
    for (const s of segments) expect(sweptThrough([drop.px, drop.py], [hit.x, hit.y], h(s.a, prev), h(s.b, prev), h(s.a, cur), h(s.b, cur))).toBe(false);
  });
});
