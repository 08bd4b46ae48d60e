/** Rig system: determinism, rig warnings, and stability under violent input, on both backends. */
import { describe, expect, it } from 'vitest';
import { runTrace } from '../../src/core/sim/trace';
import { rigWarnings } from '../../src/core/rigs/index';
import { BACKENDS, dist, drive, hold, pos, primaryPos, start, stripScene, squareScene, STRIP_X, STRIP_Y } from './helpers';

describe.each(BACKENDS)('rig system on %s', (backend) => {
  it('is deterministic: same input and seed, identical traces (wind gusts and particles too)', async () => {
    const scene = () => {
      const p = stripScene({ rest: { structure: 'rope', restStrength: 20, stretchiness: 60 }, forces: { wind: { speed: 80, direction: 0, randomness: 0.8 }, gravity: { magnitude: 980, direction: Math.PI / 2 } } });
      p.doc.emitters.push({ id: 'e', a: [0, 0], b: [300, 0], direction: Math.PI / 2, speed: 200, rate: 30, lifetime: 2, radius: 3 });
      return p;
    };
    const script = { fps: 24, tracks: [{ handle: 'c', keys: [[0, STRIP_X, STRIP_Y], [1, STRIP_X + 200, STRIP_Y + 50], [2, STRIP_X, STRIP_Y]] as [number, number, number][] }] };
    const traces: string[] = [];
    for (let k = 0; k < 2; k++) {
      const run = await start(scene(), backend);
      traces.push(JSON.stringify(runTrace(run.sim, script, 72)));
      run.sim.destroy();
    }
    const last = JSON.parse(traces[0]).frames.at(-1);
    console.log(`[${backend}] determinism: ${traces[0].length} bytes, ${last.particles.length} particles in the last frame`);
    expect(last.particles.length).toBeGreaterThan(0);
    expect(traces[1]).toBe(traces[0]);
  });

  it('reports a rig without an origin and leaves its handles alone', async () => {
    const p = stripScene({ follow: { followStrength: 50 } });
    (p.doc.rigs[0] as { origin: string | null }).origin = null;
    const warnings = rigWarnings(p);
    expect(warnings.map((w) => w.rig)).toEqual(['follow']);
    expect(warnings[0].message).toMatch(/origin/);
    const run = await start(p, backend);
    drive(run, 'c', (t) => [STRIP_X + 200 * t, STRIP_Y], 1);
    hold(run, 'c', 0.5);
    for (let k = 1; k <= 10; k++) expect(dist(pos(run, `r${k}`), primaryPos(run, `r${k}`))).toBeLessThan(1e-9);
  });

  it('survives a control thrown 1,000 px in one frame, and settles afterwards', async () => {
    for (const scene of [stripScene({ follow: { followStrength: 100, stretchiness: 0 } }), squareScene({ restStrength: 100, stretchiness: 0 }), squareScene({ restStrength: 1, stretchiness: 100 })]) {
      const run = await start(scene, backend);
      const c0 = primaryPos(run, 'c');
      hold(run, 'c', 0.2);
      drive(run, 'c', () => [c0[0] + 1000, c0[1]], 1 / 24);
      drive(run, 'c', () => [c0[0], c0[1]], 1 / 24);
      hold(run, 'c', 12);
      const ids = scene.doc.handles.filter((h) => h.kind === 'response').map((h) => h.id);
      // A follow chain settles on the origin's path (here the line it was thrown along), a rest
      // rig on its rest pose.
      const follow = scene.doc.rigs[0].type === 'follow';
      const worst = ids.reduce((m, id) => Math.max(m, follow ? Math.abs(pos(run, id)[1] - STRIP_Y) + Math.max(0, dist(pos(run, id), c0) - 300) : dist(pos(run, id), primaryPos(run, id))), 0);
      console.log(`[${backend}] ${scene.doc.rigs[0].type} ${JSON.stringify(scene.doc.rigs[0].params)}: 12 s after a 1,000 px jump, worst response ${worst.toFixed(2)} px from rest, ${run.rigs.recoveries} guard recoveries`);
      expect(worst).toBeLessThan(3);
    }
  });
});
