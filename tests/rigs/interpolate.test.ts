/**
 * The live stage's display-rate interpolation (src/render/interpolate.ts) on a real simulation:
 * between two captured frames it blends layer vertices and particles (by id); whenever the
 * simulation was not captured frame by frame (reset, stepped on its own) it draws it as it is.
 */
import { describe, expect, it } from 'vitest';
import { PoseInterpolator } from '../../src/render/interpolate';
import { start, squareScene, umbrellaScene, UMBRELLA_HOLD } from './helpers';

describe('display-rate interpolation', () => {
  it('blends layer vertices between the last two frames, and only then', async () => {
    const run = await start(squareScene({ restStrength: 20 }), 'planck');
    const ids = ['sq'];
    const ip = new PoseInterpolator();
    const out = new Float32Array(run.sim.layerVertices('sq').length);
    ip.capture(run.sim, ids);
    let moved = 0;
    for (let f = 1; f <= 12; f++) {
      const before = Float64Array.from(run.sim.layerVertices('sq'));
      run.sim.setControl('c', 160 + 15 * f, 100);
      run.sim.step();
      ip.capture(run.sim, ids);
      const after = run.sim.layerVertices('sq');
      for (const a of [0, 0.25, 0.5, 0.9]) {
        ip.setAlpha(a);
        expect(ip.active(run.sim, ids)).toBe(true);
        ip.layerInto(0, out);
        for (let i = 0; i < out.length; i++) {
          expect(Math.abs(out[i] - (before[i] + (after[i] - before[i]) * a))).toBeLessThan(1e-3);
          moved = Math.max(moved, Math.abs(after[i] - before[i]));
        }
      }
    }
    expect(moved).toBeGreaterThan(5);
    // Alpha 1 is the simulation as it is; a step without a capture, or a reset, stops blending.
    ip.setAlpha(1);
    expect(ip.active(run.sim, ids)).toBe(false);
    ip.setAlpha(0.5);
    run.sim.step();
    expect(ip.active(run.sim, ids)).toBe(false);
    ip.capture(run.sim, ids);
    run.sim.reset();
    expect(ip.active(run.sim, ids)).toBe(false);
    // After a fresh capture there is nothing older to blend from: frame drawn as simulated.
    ip.capture(run.sim, ids);
    ip.layerInto(0, out);
    const v = run.sim.layerVertices('sq');
    for (let i = 0; i < out.length; i++) expect(Math.abs(out[i] - v[i])).toBeLessThan(1e-3);
  });

  it('blends each particle from where the same particle was a frame before', async () => {
    const run = await start(umbrellaScene({ rate: 80 }), 'planck');
    const ip = new PoseInterpolator();
    const ids = ['umbrella'];
    ip.capture(run.sim, ids);
    let checked = 0;
    for (let f = 1; f <= 30; f++) {
      const before = new Map(run.sim.particleIds().map((id, i) => [id, [...run.sim.particles()[i]]]));
      run.sim.setControl('hold', UMBRELLA_HOLD[0] + 4 * f, UMBRELLA_HOLD[1]);
      run.sim.step();
      ip.capture(run.sim, ids);
      ip.setAlpha(0.5);
      const blended = ip.particles(run.sim);
      const now = run.sim.particles(), pids = run.sim.particleIds();
      expect(blended.length).toBe(now.length);
      pids.forEach((id, i) => {
        const b = before.get(id);
        const want = b ? [(b[0] + now[i][0]) / 2, (b[1] + now[i][1]) / 2] : now[i];
        expect(Math.abs(blended[i][0] - want[0]) + Math.abs(blended[i][1] - want[1])).toBeLessThan(1e-9);
        if (b) checked++;
      });
    }
    expect(checked).toBeGreaterThan(200);
  });
});
