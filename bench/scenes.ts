/**
 * Scene benchmark: every example in public/examples/index.json played from its performance.json,
 * per backend. Per frame: simulation = the rig step (SecondaryMotion.step: physics and rigs),
 * deformation = the rest of Simulation.step (primary pose, LBS of every layer). Printed beside
 * the paper's times (24 FPS, 2.5 GHz laptop, JavaScript Box2D): simulation 1.03 ms (ghost) to
 * 5.97 ms (frog), animation 4.83 ms (snowman) to 17.16 ms (swinging girl).
 *   npx tsx bench/scenes.ts      (or npm run bench -- scenes); in Chromium: npm run bench -- scenes-browser
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { EXAMPLES_DIR, loadCharacter, loadPerformance } from '../src/node/load';
import type { BackendName } from '../src/core/physics/types';
import { SCENE_FRAMES, timeScene } from './sceneRun';
import { summarize, table } from './stats';

/** The paper's reported per-frame times (ms) where it names the scene. */
export const PAPER: Record<string, { sim?: number; anim?: number }> = { ghost: { sim: 1.03 }, frog: { sim: 5.97 }, snowman: { anim: 4.83 } };
export const BACKEND_NAMES: BackendName[] = ['planck', 'box2d3'];
/** Goals (issue 10): per 24-FPS frame, the rig step's median and 95th percentile. */
export const GOAL = { median: 1, p95: 3 };

/** The examples with their performances, prepared in Node. */
export function loadScenes() {
  const index = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'index.json'), 'utf8')) as { name: string }[];
  const out = [];
  for (const { name } of index) {
    try {
      const loaded = loadCharacter(name);
      out.push({ name, prepared: loaded.prepared, script: loadPerformance(join(EXAMPLES_DIR, name, 'performance.json'), loaded.doc) });
    } catch (e) {
      console.log(`scenes: ${name}: ${(e as Error).message}`);
    }
  }
  return out;
}

export function sceneHeader(extra: string[] = []): string[] {
  return ['scene', 'backend', 'sim median ms', 'sim p95 ms', 'goal', 'deform median ms', 'deform p95 ms', ...extra, 'paper sim ms', 'paper anim ms'];
}

export function goalMet(median: number, p95: number): string {
  return median <= GOAL.median && p95 <= GOAL.p95 ? 'met' : 'MISSED';
}

/** Process CPU time in ms (user + system; includes GC helper threads). */
const cpuMs = (): number => {
  const u = process.cpuUsage();
  return (u.user + u.system) / 1000;
};

export async function run(): Promise<void> {
  const rows: (string | number)[][] = [sceneHeader(['sim cpu median ms', 'sim cpu p95 ms'])];
  for (const { name, prepared, script } of loadScenes()) {
    for (const backend of BACKEND_NAMES) {
      const r = await timeScene(prepared, script, backend, undefined, undefined, cpuMs);
      const s = summarize(r.sim), d = summarize(r.deform), c = summarize(r.simCpu);
      rows.push([name, backend, s.median, s.p95, goalMet(s.median, s.p95), d.median, d.p95, c.median, c.p95, PAPER[name]?.sim ?? '', PAPER[name]?.anim ?? '']);
    }
  }
  console.log(`(load average ${(await import('node:os')).loadavg().map((x) => x.toFixed(1)).join(' ')} on ${(await import('node:os')).cpus().length} CPUs: wall-time p95s include time other processes held the CPU; the cpu columns do not)`);
  console.log(`\n## Scenes (Node): per frame over ${SCENE_FRAMES} frames of each performance; goal sim median <= 1 ms, p95 <= 3 ms (paper: sim 1.03 ghost .. 5.97 frog; animation 4.83 snowman .. 17.16 swinging girl). Render: see scenes-browser.`);
  console.log(table(rows));
}

if (import.meta.url === `file://${process.argv[1]}`) await run();
