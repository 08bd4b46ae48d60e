/**
 * The CPU rasteriser of export frames (src/export/raster.ts, rasterStage.ts) in Node: scenes of
 * the examples replayed on their scripted performance (48 frames), each frame drawn as an export
 * worker draws it, at 640x480 and 1280x720. Prints CPU milliseconds per frame (process CPU time,
 * which the machine's load does not inflate the way it inflates wall time), the wall median, the
 * triangles and the pixels blended per frame.
 *   npx tsx bench/raster.ts [example…]      or   npm run bench -- raster
 */
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { decode } from 'fast-png';
import { loadCharacter, resolveCharacterPath } from '../src/node/load';
import { TakeReplay } from '../src/core/take/replay';
import { takeFromScript } from '../src/core/take/record';
import { RasterStage } from '../src/export/rasterStage';
import { premultiply, type RasterTexture } from '../src/export/raster';
import { alternativeKey } from '../src/core/sim/swaps';
import { summarize, table } from './stats';

const FRAMES = 48;

/** A PNG's pixels as premultiplied RGBA (8-bit RGBA, RGB, grey and grey+alpha). */
function pngTexture(path: string): RasterTexture {
  const png = decode(readFileSync(path));
  if (png.depth !== 8 || png.palette) throw new Error(`${path}: the raster bench reads 8-bit, non-palette PNGs only`);
  const n = png.width * png.height, c = png.channels, src = png.data;
  const rgba = new Uint8Array(n * 4);
  for (let i = 0; i < n; i++) {
    const g = src[i * c];
    rgba[4 * i] = g;
    rgba[4 * i + 1] = c >= 3 ? src[i * c + 1] : g;
    rgba[4 * i + 2] = c >= 3 ? src[i * c + 2] : g;
    rgba[4 * i + 3] = c === 4 ? src[i * c + 3] : c === 2 ? src[i * c + 1] : 255;
  }
  return premultiply(rgba, png.width, png.height);
}

export async function run(names = process.argv.slice(2).filter((a) => !a.startsWith('-') && a !== 'raster')): Promise<void> {
  const examples = names.length ? names : ['airplane', 'rain', 'blink', 'dancer'];
  const rows: (string | number)[][] = [['example', 'size', 'triangles', 'CPU ms/frame', 'wall ms/frame (median)', 'sim CPU ms/frame']];
  for (const name of examples) {
    const c = loadCharacter(name);
    const base = dirname(resolveCharacterPath(name));
    const textures = new Map<string, RasterTexture>();
    for (const l of c.doc.layers) {
      textures.set(l.id, pngTexture(join(base, l.image)));
      for (const alt of l.alternatives ?? []) textures.set(alternativeKey(l.id, alt.id), pngTexture(join(base, alt.image)));
    }
    const script = JSON.parse(readFileSync(join(base, 'performance.json'), 'utf8'));
    const take = takeFromScript(c.doc, script, FRAMES);
    const triangles = c.prepared.layers.reduce((s, l) => s + l.geometry.mesh.triangles.length / 3, 0);
    for (const [w, h] of [[640, 480], [1280, 720]] as const) {
      const replay = await TakeReplay.create(c.prepared, take, {});
      const stage = new RasterStage(replay.sim, textures, w, h, { kind: 'document' });
      stage.swaps = replay.swaps;
      const wall: number[] = [];
      let drawCpu = 0, simCpu = 0;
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
      }
      replay.destroy();
      rows.push([name, `${w}x${h}`, triangles, drawCpu / FRAMES, summarize(wall).median, simCpu / FRAMES]);
    }
  }
  console.log(`\n## raster (export frames on the CPU in Node, ${FRAMES} frames of each example's performance, document background)\n`);
  console.log(table(rows));
}

const invoked = typeof process !== 'undefined' && process.argv[1] !== undefined && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (invoked) await run();
