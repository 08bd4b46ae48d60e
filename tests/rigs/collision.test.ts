/**
 * Collision rig (paper, Collision Rig) and particles, on both physics backends: closed rigs
 * driven into each other do not interpenetrate; a shower of particles onto an open rig (an
 * umbrella) never passes through it.
 */
import { describe, expect, it } from 'vitest';
import { BACKENDS, buildScene, drive, hold, overlapArea, polygonArea, pos, primaryPos, ring, start } from './helpers';

/** Two round layers (two top-level characters), each with a control and a closed collision ring. */
function twoRings(restStrength: number, stretchiness: number) {
  const layers = [
    { id: 'a', x: 100, y: 200, w: 160, h: 160, cols: 16, rows: 16 },
    { id: 'b', x: 500, y: 200, w: 160, h: 160, cols: 16, rows: 16 },
  ];
  const handles: Record<string, unknown>[] = [];
  const rigs: Record<string, unknown>[] = [];
  for (const [id, cx] of [['a', 180], ['b', 580]] as const) {
    handles.push({ id: `${id}-c`, kind: 'control', layer: id, x: cx, y: 280 });
    const pts = ring(cx, 280, 70, 16);
    const ids = pts.map((_, k) => `${id}${k}`);
    pts.forEach(([x, y], k) => handles.push({ id: ids[k], kind: 'response', layer: id, x, y, tags: ['collision'] }));
    rigs.push({ id: `${id}-ring`, type: 'collision', closed: true, origins: [`${id}-c`], handles: ids, params: { restStrength, stretchiness } });
  }
  return buildScene({ size: [800, 600], layers, handles, rigs });
}

describe.each(BACKENDS)('collision rig on %s', (backend) => {
  it('two closed rigs driven into each other never overlap by more than a small area', async () => {
    const run = await start(twoRings(40, 90), backend);
    const poly = (id: string) => Array.from({ length: 16 }, (_, k) => pos(run, `${id}${k}`));
    const area = polygonArea(poly('a'));
    let worst = 0, closest = Infinity;
    // Push a towards b until their controls are 100 px apart (rings of radius 70 must squash),
    // hold, then pull back.
    drive(run, ['a-c', 'b-c'], (t, k) => (k === 0 ? [180 + Math.min(300, 150 * t), 280] : [580, 280]), 3, () => {
      worst = Math.max(worst, overlapArea(poly('a'), poly('b'), 1));
      closest = Math.min(closest, pos(run, 'b-c')[0] - pos(run, 'a-c')[0]);
    });
    // Held pressed together: the squashed rings stay apart (and the guard leaves them alone).
    hold(run, ['a-c', 'b-c'], 3, () => (worst = Math.max(worst, overlapArea(poly('a'), poly('b'), 1))));
    expect(run.rigs.recoveries).toBe(0);
    // Without collision the two discs would overlap by about the area of a lens 40 px deep.
    const lensIfPassingThrough = 2 * 70 * 70 * Math.acos(50 / 70) - 50 * 2 * Math.sqrt(70 * 70 - 50 * 50);
    console.log(`[${backend}] collision: controls ${closest.toFixed(0)} px apart; worst overlap ${worst.toFixed(1)} px² (${((100 * worst) / area).toFixed(2)} % of a ring; passing through would be ${lensIfPassingThrough.toFixed(0)} px²)`);
    expect(closest).toBeLessThanOrEqual(100.5);
    expect(worst).toBeLessThan(0.02 * area);
    expect(worst).toBeLessThan(0.05 * lensIfPassingThrough);
    // The rings squashed instead: a's rightmost handle is left of where it would be unhindered.
    expect(pos(run, 'a0')[0]).toBeLessThan(primaryPos(run, 'a0')[0] - 10);
  });

  it('a shower of particles onto an open rig (an umbrella) never passes through it', async () => {
    // An umbrella canopy: an open arc of 13 handles over a layer, the rig rigid (R 99).
    const cx = 400, cy = 400, r = 150;
    const arc = Array.from({ length: 13 }, (_, k) => {
      const a = Math.PI + (Math.PI * k) / 12; // from the left, over the top, to the right
      return [Math.round((cx + r * Math.cos(a)) * 1e6) / 1e6, Math.round((cy + r * Math.sin(a)) * 1e6) / 1e6] as [number, number];
    });
    const ids = arc.map((_, k) => `u${k}`);
    const prepared = buildScene({
      size: [800, 600],
      layers: [{ id: 'umbrella', x: 240, y: 240, w: 320, h: 170, cols: 16, rows: 9 }],
      handles: [
        { id: 'hold', kind: 'control', layer: 'umbrella', x: 400, y: 400 },
        ...arc.map(([x, y], k) => ({ id: ids[k], kind: 'response', layer: 'umbrella', x, y, tags: ['collision'] })),
      ],
      rigs: [{ id: 'canopy', type: 'collision', closed: false, origins: ['hold'], handles: ids, params: { restStrength: 99, stretchiness: 50 } }],
      forces: { gravity: { magnitude: 980, direction: Math.PI / 2 } },
      emitters: [{ id: 'rain', a: [280, 0], b: [520, 0], direction: Math.PI / 2, speed: 400, rate: 120, lifetime: 3, radius: 3, bounce: 0.3, friction: 0.2 }],
    });
    const run = await start(prepared, backend);
    let through = 0, seen = 0, hits = 0;
    // Walk a little under the rain, so the canopy moves too.
    drive(run, 'hold', (t) => [400 + 40 * Math.sin(2 * t), 400], 4, () => {
      const ps = run.sim.particles();
      seen = Math.max(seen, ps.length);
      // Under the canopy: inside the arc's circle, below its top, within its span.
      const [hx, hy] = pos(run, 'hold');
      for (const [x, y] of ps) {
        const dx = x - hx, dy = y - hy;
        if (Math.abs(dx) < r * 0.9 && dy < -5 && Math.hypot(dx, dy) < r - 8) through++;
        if (Math.abs(dx) < r && Math.abs(Math.hypot(dx, dy) - r) < 8) hits++;
      }
    });
    console.log(`[${backend}] umbrella (recoveries ${run.rigs.recoveries}): up to ${seen} particles alive, ${hits} particle-frames on the canopy, ${through} under it`);
    expect(seen).toBeGreaterThan(100);
    expect(hits).toBeGreaterThan(50);
    expect(through).toBe(0);
  });
});
