/**
 * The jump limit (RigSystem.limitJumps, docs/rigs.md "Jump limit"): it acts only on whips past the
 * issue-10 rule (2 x the largest primary motion + 60 px a frame), never on the built-in examples'
 * performances; where it acts the run stays deterministic and no handle is stopped dead.
 * (The rule itself, on every frame of every acceptance scene: acceptance.test.ts.)
 */
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { EXAMPLES_DIR, loadCharacter, loadPerformance } from '../../src/node/load';
import { Simulation } from '../../src/core/sim/simulation';
import { runTrace, type Trace } from '../../src/core/sim/trace';
import { scriptDuration } from '../../src/core/sim/performance';
import { createSecondaryMotion } from '../../src/core/rigs/index';
import type { RigSystem } from '../../src/core/rigs/system';
import type { BackendName } from '../../src/core/physics/types';
import { SCENES } from './acceptanceScenes';
import { BACKENDS } from './helpers';

async function run(name: string, backend: BackendName, fps: number): Promise<{ trace: Trace; rigs: RigSystem }> {
  const scene = SCENES.find((s) => s.name === name)!;
  const prepared = scene.build(fps);
  prepared.doc.simulation.backend = backend;
  const rigs = (await createSecondaryMotion(prepared)) as RigSystem;
  const sim = new Simulation(prepared, { secondary: rigs });
  const trace = runTrace(sim, scene.script, Math.round(scene.seconds * fps) + 1);
  sim.destroy();
  return { trace, rigs };
}

describe.each(BACKENDS)('jump limit on %s', (backend) => {
  it.each(['hair', 'octopus', 'rain', 'dragon'])('leaves the %s example untouched', async (name) => {
    const loaded = loadCharacter(name);
    loaded.prepared.doc.simulation.backend = backend;
    const perf = loadPerformance(join(EXAMPLES_DIR, name, 'performance.json'), loaded.doc);
    const rigs = (await createSecondaryMotion(loaded.prepared)) as RigSystem;
    const sim = new Simulation(loaded.prepared, { secondary: rigs });
    const trace = runTrace(sim, perf, Math.round((scriptDuration(perf) + 2) * sim.fps));
    sim.destroy();
    expect(trace.frames.length).toBeGreaterThan(48);
    expect(rigs.jumpLimited, `${name}: handle-frames the limit slowed`).toBe(0);
  });

  it('acts on the loose rope whipping at 24 FPS, deterministically, slowing but never stopping a handle', async () => {
    const name = 'loose rope 20 handles R20 S70: zig-zag 1500 px/s';
    const a = await run(name, backend, 24), b = await run(name, backend, 24);
    expect(a.rigs.jumpLimited).toBeGreaterThan(0);
    // Scaled, not frozen: the relative motion keeps a good part of itself.
    expect(a.rigs.jumpLeast).toBeGreaterThan(0.2);
    expect(b.rigs.jumpLimited).toBe(a.rigs.jumpLimited);
    for (let f = 0; f < a.trace.frames.length; f++)
      for (const id of Object.keys(a.trace.frames[f].handles)) expect(b.trace.frames[f].handles[id], `${id} at frame ${f}`).toEqual(a.trace.frames[f].handles[id]);
  });
});
