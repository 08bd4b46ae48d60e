/**
 * The CPU rasteriser of export frames (src/export/raster.ts, rasterStage.ts) in Node: scenes of
 * the examples replayed on their scripted performance (48 frames), each frame drawn as an export
 * worker draws it, at 640x480 and 1280x720, after a warm-up pass: each frame redrawn whole ('full')
 * and redrawn only where something changed (the export's way, RasterStage.incremental). Prints CPU
 * milliseconds per frame (process CPU time, which the machine's load does not inflate the way it
 * inflates wall time), the wall median, the share of the frame's pixels redrawn and the
 * simulation's CPU time per frame.
 *   npx tsx bench/raster.ts [example…]      or   npm run bench -- raster   (BENCH_PASSES=n: n timed passes, medians)
 */
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { dirname, join } from 'node:path';
import { loadCharacter, resolveCharacterPath } from '../src/node/load';
import { TakeReplay } from '../src/core/take/replay';
import { takeFromScript } from '../src/core/take/record';
import { RasterStage } from '../src/export/rasterStage';
import { documentTextures } from '../src/node/textures';
import { summarize, table } from './stats';

const FRAMES = 48;
/** BENCH_PASSES=n: each way timed n times over the take, medians printed (the load makes one pass noisy). */
const PASSES = Math.max(1, Number(process.env.BENCH_PASSES ?? 1));

export async function run(names = process.argv.slice(2).filter((a) => !a.startsWith('-') && a !== 'raster')): Promise<void> {
  const examples = names.length ? names : ['airplane', 'rain', 'blink', 'dancer'];
  const rows: (string | number)[][] = [['example', 'size', 'triangles', 'full CPU ms/f', 'full wall ms/f', 'CPU ms/f', 'wall ms/f', 'redrawn %', 'sim CPU ms/f']];
  for (const name of examples) {
    const c = loadCharacter(name);
    const base = dirname(resolveCharacterPath(name));
    const textures = documentTextures(c.doc, base);
    const script = JSON.parse(readFileSync(join(base, 'performance.json'), 'utf8'));
    const take = takeFromScript(c.doc, script, FRAMES);
    const triangles = c.prepared.layers.reduce((s, l) => s + l.geometry.mesh.triangles.length / 3, 0);
    for (const [w, h] of [[640, 480], [1280, 720]] as const) {
      /** One pass over the take: every frame redrawn whole, or only what changed (the export's way). */
      const pass = async (incremental: boolean) => {
        const replay = await TakeReplay.create(c.prepared, take, {});
        const stage = new RasterStage(replay.sim, textures, w, h, { kind: 'document' });
        stage.swaps = replay.swaps;
        stage.incremental = incremental;
        const wall: number[] = [];
        let drawCpu = 0, simCpu = 0, redrawn = 0;
        for (let f = 0; f < FRAMES; f++) {
          const s0 = process.cpuUsage();
          replay.seek(f);
          const s1 = process.cpuUsage(s0);
          const d0 = process.cpuUsage();
          const t0 = performance.now();
          stage.draw();
          wall.push(performance.now() - t0);
          const d1 = process.cpuUsage(d0);
          simCpu += (s1.user + s1.system) / 1000;
          drawCpu += (d1.user + d1.system) / 1000;
          redrawn += stage.redrawnPixels;
        }
        replay.destroy();
        return { cpu: drawCpu / FRAMES, wall: summarize(wall).median, sim: simCpu / FRAMES, redrawn: (100 * redrawn) / (FRAMES * w * h) };
      };
      // A warm-up pass first (the rasteriser's code compiled), then each way, PASSES times (medians).
      await pass(true);
      const fulls = [], incs = [];
      for (let i = 0; i < PASSES; i++) {
        fulls.push(await pass(false));
        incs.push(await pass(true));
      }
      const med = (xs: { cpu: number; wall: number; sim: number }[], k: 'cpu' | 'wall' | 'sim') => summarize(xs.map((x) => x[k])).median;
      rows.push([name, `${w}x${h}`, triangles, med(fulls, 'cpu'), med(fulls, 'wall'), med(incs, 'cpu'), med(incs, 'wall'), incs[0].redrawn, med(incs, 'sim')]);
    }
  }
  console.log(`\n## raster (export frames on the CPU in Node, ${FRAMES} frames of each example's performance, document background; 1-minute load average ${loadavg()[0].toFixed(2)})\n`);
  console.log(table(rows));
}

const invoked = typeof process !== 'undefined' && process.argv[1] !== undefined && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (invoked) await run();
