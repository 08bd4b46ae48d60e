/**
 * Runs a review scene through the same steps as `npm run simulate` (src/cli/simulate.ts): parse
 * the document, prepare it (images are data: URLs), override fps and backend, parse the script,
 * createSecondaryMotion, Simulation, runTrace.
 */
import { parseCharacterJson } from '../../src/core/format/validate';
import { prepareFromDisk } from '../../src/node/load';
import { parsePerformance } from '../../src/core/sim/performance';
import { createSecondaryMotion } from '../../src/core/rigs/index';
import { Simulation } from '../../src/core/sim/simulation';
import { runTrace, type Trace } from '../../src/core/sim/trace';
import type { CharacterDocument } from '../../src/core/format/types';
import type { PreparedCharacter } from '../../src/core/sim/prepare';
import type { Scene } from './scenes';

export type Backend = 'planck' | 'box2d3';
export type Fps = 24 | 30 | 60 | 120;
export const BACKENDS: Backend[] = ['planck', 'box2d3'];
export const RATES: Fps[] = [24, 30, 60, 120];

const prepared = new Map<string, PreparedCharacter>();

/** The scene prepared once (meshes and weights do not depend on fps or backend). */
function prepare(scene: Scene): PreparedCharacter {
  let p = prepared.get(scene.name);
  if (!p) {
    const doc = parseCharacterJson(JSON.stringify(scene.doc));
    p = prepareFromDisk(doc, process.cwd()).prepared;
    prepared.set(scene.name, p);
  }
  return p;
}

export async function runScene(scene: Scene, backend: Backend, fps: Fps): Promise<{ trace: Trace; doc: CharacterDocument }> {
  const p = prepare(scene);
  const doc = p.doc;
  doc.simulation.fps = fps;
  doc.simulation.backend = backend;
  const script = parsePerformance(scene.script, doc);
  const secondary = await createSecondaryMotion(p);
  const sim = new Simulation(p, { secondary });
  const frames = Math.round(scene.seconds * fps) + 1;
  const trace = runTrace(sim, script, frames);
  sim.destroy();
  return { trace, doc };
}
