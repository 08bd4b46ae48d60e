/**
 * One source for defaults (src/core/format/defaults.ts): an emitter that omits bounce and friction
 * moves its particles exactly as one that states EMITTER_OMITTED's values, on both backends, and
 * the editor's new forces and emitters start from the same constants.
 */
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCharacter, loadPerformance, REPO_ROOT } from '../../src/node/load';
import { Simulation } from '../../src/core/sim/simulation';
import { runTrace } from '../../src/core/sim/trace';
import { createSecondaryMotion } from '../../src/core/rigs/index';
import { DEFAULT_GRAVITY, DEFAULT_WIND, EMITTER_OMITTED, NEW_EMITTER } from '../../src/core/format/defaults';
import type { CharacterDocument, EmitterDef } from '../../src/core/format/types';
import { TestEditor } from '../editor/TestEditor';

async function rainTrace(backend: 'planck' | 'box2d3', emitter: (e: EmitterDef) => EmitterDef, frames = 60) {
  const loaded = loadCharacter('rain');
  const doc: CharacterDocument = { ...loaded.prepared.doc, emitters: loaded.prepared.doc.emitters.map(emitter), simulation: { ...loaded.prepared.doc.simulation, backend } };
  const prepared = { ...loaded.prepared, doc };
  const perf = loadPerformance(join(REPO_ROOT, 'public', 'examples', 'rain', 'performance.json'), doc);
  const sim = new Simulation(prepared, { secondary: await createSecondaryMotion(prepared) });
  const t = runTrace(sim, perf, frames);
  sim.destroy();
  return t;
}

describe('defaults', () => {
  it.each(['planck', 'box2d3'] as const)('an emitter without bounce and friction behaves as one with EMITTER_OMITTED (%s)', async (backend) => {
    const omitted = await rainTrace(backend, ({ bounce: _b, friction: _f, ...e }) => e);
    const stated = await rainTrace(backend, ({ bounce: _b, friction: _f, ...e }) => ({ ...e, ...EMITTER_OMITTED }));
    const other = await rainTrace(backend, ({ bounce: _b, friction: _f, ...e }) => ({ ...e, bounce: 0.9, friction: 0.9 }));
    const particles = (t: typeof omitted) => JSON.stringify(t.frames.map((f) => f.particles));
    expect(omitted.frames.some((f) => (f.particles?.length ?? 0) > 0)).toBe(true);
    expect(particles(omitted)).toBe(particles(stated));
    // The comparison can tell: other values move the drops differently.
    expect(particles(other)).not.toBe(particles(omitted));
  }, 120_000);

  it("the editor's gravity, wind and emitter tools start from the shared defaults", () => {
    const ed = new TestEditor();
    ed.setTool('gravity').click(50, 50);
    expect(ed.doc.forces.gravity).toEqual(DEFAULT_GRAVITY);
    ed.setTool('wind').click(50, 50);
    expect(ed.doc.forces.wind).toEqual(DEFAULT_WIND);
    ed.setTool('emitter').click(50, 50);
    const e = ed.doc.emitters[ed.doc.emitters.length - 1];
    expect({ speed: e.speed, rate: e.rate, lifetime: e.lifetime, radius: e.radius, bounce: e.bounce, friction: e.friction }).toEqual(NEW_EMITTER);
  });
});
