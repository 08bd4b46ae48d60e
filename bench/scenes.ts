/**
 * Scene benchmark: every example in public/examples/index.json played from its performance.json,
 * per backend. Per frame: simulation = the rig step (SecondaryMotion.step: physics and rigs),
 * deformation = the rest of Simulation.step (primary pose, LBS of every layer). Printed beside
 * the paper's times (24 FPS, 2.5 GHz laptop, JavaScript Box2D): simulation 1.03 ms (ghost) to
 * 5.97 ms (frog), animation 4.83 ms (snowman) to 17.16 ms (swinging girl).
 *   npx tsx bench/scenes.ts      (or npm run bench -- scenes)
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { EXAMPLES_DIR, loadCharacter, loadPerformance } from '../src/node/load';
import { Simulation, type SecondaryMotion } from '../src/core/sim/simulation';
import { applyScript } from '../src/core/sim/trace';
import { createSecondaryMotion } from '../src/core/rigs/index';
import type { BackendName } from '../src/core/physics/types';
import { summarize, table } from './stats';

/** The paper's reported per-frame times (ms) where it names the scene. */
const PAPER: Record<string, { sim?: number; anim?: number }> = { ghost: { sim: 1.03 }, frog: { sim: 5.97 }, snowman: { anim: 4.83 } };
const FRAMES = 240;

/** Wraps a SecondaryMotion so each step's wall time is recorded. */
function timed(inner: SecondaryMotion, out: number[]): SecondaryMotion {
  return {
    step(frame, poses) {
      const t0 = performance.now();
      inner.step(frame, poses);
      out.push(performance.now() - t0);
    },
    reset: (f) => inner.reset(f),
    references: () => inner.references(),
    particles: () => inner.particles(),
    destroy: () => inner.destroy(),
  };
}

export async function run(): Promise<void> {
  const index = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'index.json'), 'utf8')) as { name: string }[];
  const rows: (string | number)[][] = [['scene', 'backend', 'sim median ms', 'sim p95 ms', 'deform median ms', 'total median ms', 'paper sim ms', 'paper anim ms']];
  for (const { name } of index) {
    let loaded;
    try {
      loaded = loadCharacter(name);
    } catch (e) {
      console.log(`scenes: ${name}: ${(e as Error).message}`);
      continue;
    }
    const script = loadPerformance(join(EXAMPLES_DIR, name, 'performance.json'), loaded.doc);
    for (const backend of ['planck', 'box2d3'] as BackendName[]) {
      const simMs: number[] = [];
      const totalMs: number[] = [];
      loaded.prepared.doc.simulation.backend = backend;
      const inner = await createSecondaryMotion(loaded.prepared, { backend });
      const sim = new Simulation(loaded.prepared, { secondary: inner ? timed(inner, simMs) : null });
      sim.reset();
      for (let f = 0; f < FRAMES; f++) {
        applyScript(sim, script, f);
        if (f === 0) {
          sim.reset(true);
          continue;
        }
        const t0 = performance.now();
        sim.step();
        totalMs.push(performance.now() - t0);
      }
      sim.destroy();
      // Drop the first frames (JIT warm-up).
      const warm = 24;
      const s = inner ? summarize(simMs.slice(warm)) : { median: 0, p95: 0 };
      const deform = summarize(totalMs.slice(warm).map((t, i) => t - (inner ? simMs[warm + i] : 0)));
      const tot = summarize(totalMs.slice(warm));
      rows.push([name, backend, s.median, s.p95, deform.median, tot.median, PAPER[name]?.sim ?? '', PAPER[name]?.anim ?? '']);
    }
  }
  console.log(`\n## Scenes: per frame over ${FRAMES} frames of each performance (paper: sim 1.03 ghost .. 5.97 frog; animation 4.83 snowman .. 17.16 swinging girl)`);
  console.log(table(rows));
}

if (import.meta.url === `file://${process.argv[1]}`) await run();
