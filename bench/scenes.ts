/**
 * Scene benchmark: every example in public/examples/index.json played from its performance.json,
 * per backend. Per frame: simulation = the rig step (SecondaryMotion.step: physics and rigs),
 * deformation = the rest of Simulation.step (primary pose, LBS of every layer). Printed beside
 * the paper's times (24 FPS, 2.5 GHz laptop, JavaScript Box2D): simulation 1.03 ms (ghost) to
 * 5.97 ms (frog), animation 4.83 ms (snowman) to 17.16 ms (swinging girl).
 *   npx tsx bench/scenes.ts      (or npm run bench -- scenes; BENCH_SCENES=rain,frog BENCH_BACKENDS=planck to narrow;
 *   BENCH_WARMUP=0 to time the first play only);
 *   in Chromium: npm run bench -- scenes-browser
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { PerformanceObserver } from 'node:perf_hooks';
import { getHeapStatistics } from 'node:v8';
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

/** Bytes on the JS heap now (getHeapStatistics itself allocates a little: see allocations()). */
const heapBytes = (): number => getHeapStatistics().used_heap_size;

/**
 * What the rig step allocates, a measure load does not distort: a second run of the scene with
 * the heap's size as the "clock" around each step, so the per-frame deltas are bytes allocated
 * by the step (less the probe's own allocation, measured alongside). Frames during which a
 * garbage collection ran (the heap shrank) are left out. `gcs` counts the collections V8
 * reported over the whole run (step and deformation), as minor (scavenge) / major.
 */
async function allocations(prepared: Parameters<typeof timeScene>[0], script: Parameters<typeof timeScene>[1], backend: BackendName): Promise<{ median: number; mean: number; minor: number; major: number }> {
  const probe: number[] = [];
  for (let i = 0; i < 64; i++) {
    const a = heapBytes();
    probe.push(heapBytes() - a);
  }
  const overhead = summarize(probe.filter((x) => x >= 0)).median;
  let minor = 0, major = 0;
  const obs = new PerformanceObserver((list) => {
    for (const e of list.getEntries()) {
      const kind = (e as unknown as { detail?: { kind?: number } }).detail?.kind;
      if (kind === 1) minor++; // NODE_PERFORMANCE_GC_MINOR
      else major++;
    }
  });
  obs.observe({ entryTypes: ['gc'] });
  const r = await timeScene(prepared, script, backend, undefined, undefined, heapBytes);
  await new Promise((done) => setTimeout(done, 20));
  obs.disconnect();
  const bytes = r.simCpu.filter((x) => x >= 0).map((x) => Math.max(0, x - overhead));
  const mean = bytes.reduce((a, b) => a + b, 0) / Math.max(1, bytes.length);
  return { median: summarize(bytes).median, mean, minor, major };
}

export async function run(): Promise<void> {
  const rows: (string | number)[][] = [sceneHeader(['sim cpu median ms', 'sim cpu p95 ms', 'cold sim median ms', 'cold sim p95 ms', 'sim alloc median B/frame', 'sim alloc mean B/frame', 'GCs minor/major'])];
  // Each scene and backend is played once untimed first (as the browser bench does), so the timed
  // run is the steady state a performer meets after the first seconds of a session; the cold
  // columns are that first play (V8 still compiling the scene's paths). BENCH_WARMUP=0 skips it.
  const warm = process.env.BENCH_WARMUP !== '0';
  // BENCH_SCENES=rain,frog and BENCH_BACKENDS=planck narrow the run (as in scenes-browser).
  const only = process.env.BENCH_SCENES?.split(',').filter(Boolean);
  const backends = process.env.BENCH_BACKENDS?.split(',').filter(Boolean) ?? BACKEND_NAMES;
  for (const { name, prepared, script } of loadScenes().filter((s) => !only || only.includes(s.name))) {
    for (const backend of BACKEND_NAMES.filter((b) => backends.includes(b))) {
      const cold = warm ? summarize((await timeScene(prepared, script, backend, undefined, undefined, cpuMs)).sim) : null;
      const r = await timeScene(prepared, script, backend, undefined, undefined, cpuMs);
      const s = summarize(r.sim), d = summarize(r.deform), c = summarize(r.simCpu);
      const a = await allocations(prepared, script, backend);
      rows.push([name, backend, s.median, s.p95, goalMet(s.median, s.p95), d.median, d.p95, c.median, c.p95, cold?.median ?? '', cold?.p95 ?? '', Math.round(a.median), Math.round(a.mean), `${a.minor}/${a.major}`, PAPER[name]?.sim ?? '', PAPER[name]?.anim ?? '']);
    }
  }
  console.log(`(load average ${(await import('node:os')).loadavg().map((x) => x.toFixed(1)).join(' ')} on ${(await import('node:os')).cpus().length} CPUs: wall-time p95s include time other processes held the CPU; the cpu columns do not)`);
  console.log(`\n## Scenes (Node): per frame over ${SCENE_FRAMES} frames of each performance, after one untimed play of it (cold = that first play); goal sim median <= 1 ms, p95 <= 3 ms (paper: sim 1.03 ghost .. 5.97 frog; animation 4.83 snowman .. 17.16 swinging girl). Render: see scenes-browser. Allocation: bytes the rig step allocates per frame (JS heap; WASM memory not included), GCs over the whole run.`);
  console.log(table(rows));
}

if (import.meta.url === `file://${process.argv[1]}`) await run();
