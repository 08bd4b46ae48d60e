/**
 * Export speed: a take of the airplane's scripted performance (2 s, 48 frames; BENCH_SECONDS=10 loops it) exported
 * frame-exactly in headless Chromium (software WebGL and software encoders here), at 640x480
 * and 1280x720, WebM (VP9) and MP4 (H.264), drawn in the export workers by the CPU rasteriser
 * (the default here: this WebGL is software) and by Pixi's WebGL, and with BENCH_PAGE=1 on the
 * page (the fallback). Beside each, the bare encoder: the same frames, drawn beforehand and held
 * in memory, split into the same ranges and encoded by as many export workers at once as the
 * export uses, each a VideoEncoder with the export's configuration through the same encoding
 * loop (export.ts `bareEncoderMs`), timed from the start signal to the last worker done, right
 * after each export so both see the same load. Columns: median seconds, multiple of real time
 * (video seconds per wall-clock second; above 1 is faster than real time), export time / bare
 * encoder time (goal ≤ 1.3), and where the time went (summed over the workers). Medians of RUNS
 * after one warm-up; the load average is printed with the table.
 *   npx tsx bench/export.ts   or   npm run bench -- export
 *   (BENCH_RUNS=5, BENCH_LATENCY=realtime to try that mode, BENCH_PAGE=1 for the page rows)
 */
import { loadavg } from 'node:os';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ensureBuild, launchBrowser, serve } from '../src/cli/perform';
import { REPO_ROOT } from '../src/node/load';
import { openRenderPage } from '../src/automation/perform';
import { summarize, table } from './stats';

const RUNS = Number(process.env.BENCH_RUNS ?? 3);
const LATENCY = (process.env.BENCH_LATENCY ?? 'quality') as LatencyMode;
/** BENCH_SECONDS=10: the airplane's 2-second performance played back to back to that length (a longer take amortises an export's fixed costs). */
const SECONDS = Number(process.env.BENCH_SECONDS ?? 2);
const FRAMES = Math.round(SECONDS * 24);

/** The script's keys repeated end to end until `seconds` (each repeat starts where the script's keys start). */
function looped(script: { tracks: { keys: number[][] }[] }, seconds: number) {
  const length = Math.max(...script.tracks.map((t) => t.keys[t.keys.length - 1][0])) + 1 / 24;
  return {
    ...script,
    tracks: script.tracks.map((t) => {
      const keys: number[][] = [];
      for (let k = 0; k * length < seconds; k++) for (const key of t.keys) if (key[0] + k * length < seconds) keys.push([Math.round((key[0] + k * length) * 1e6) / 1e6, ...key.slice(1)]);
      return { ...t, keys };
    }),
  };
}
const PAGE = process.env.BENCH_PAGE === '1';
type Variant = { renderIn: 'worker' | 'page'; drawWith?: 'cpu' | 'webgl' };
const VARIANTS: Variant[] = [{ renderIn: 'worker', drawWith: 'cpu' }, { renderIn: 'worker', drawWith: 'webgl' }, ...(PAGE ? [{ renderIn: 'page' } as const] : [])];

export async function run(): Promise<void> {
  const dist = await ensureBuild();
  const { server, url } = await serve(dist, null);
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage({ baseURL: url, viewport: { width: 1400, height: 900 } });
    await openRenderPage(page, { example: 'airplane' });
    const script = looped(JSON.parse(readFileSync(join(REPO_ROOT, 'public/examples/airplane/performance.json'), 'utf8')), SECONDS);
    const take = await page.evaluate(([s, n]) => window.__takes!.takeFromScript(s, n), [script, FRAMES] as const);
    const load0 = loadavg()[0];
    const rows: (string | number)[][] = [['format', 'size', 'drawn in', 'by', 'workers', 'median s', 'x real time', 'bare encoder s', 'export / bare', 'setup ms', 'sim ms/f', 'draw ms/f', 'capture ms/f', 'encode wait ms/f']];
    for (const [w, h] of [[640, 480], [1280, 720]] as const) {
      for (const format of ['webm', 'mp4'] as const) {
        for (const { renderIn, drawWith } of VARIANTS) {
          const runs = [];
          const bare: number[] = [];
          const options = { format, width: w, height: h, fps: 24, renderIn, latencyMode: LATENCY, ...(drawWith ? { drawWith } : {}) };
          for (let i = 0; i <= RUNS; i++) {
            const r = await page.evaluate(([t, o]) => window.__takes!.export(t, o).then(({ base64: _b, ...m }) => m), [take, options] as const);
            if (r.frames !== FRAMES) throw new Error(`export gave ${r.frames} frames, expected ${FRAMES}`);
            if (renderIn === 'worker' && r.drawnWith !== drawWith) throw new Error(`export drew with ${r.drawnWith}, asked for ${drawWith}`);
            // The bare encoder right after each export, so both see the same machine load.
            const b = await page.evaluate(([t, o]) => window.__takes!.bareEncoder(t, o), [take, options] as const);
            if (i > 0) {
              runs.push(r);
              bare.push(b.ms / 1000);
            }
          }
          const s = summarize(runs.map((r) => r.seconds));
          const b = summarize(bare);
          const med = runs.find((r) => r.seconds === s.median)!;
          const video = FRAMES / 24;
          rows.push([format, `${w}x${h}`, med.renderer ?? renderIn, med.drawnWith ?? 'webgl', med.workers ?? 1, s.median, video / s.median, b.median, s.median / b.median, med.timing.setupMs, med.timing.simulateMs / FRAMES, med.timing.drawMs / FRAMES, med.timing.captureMs / FRAMES, med.timing.encodeWaitMs / FRAMES]);
        }
      }
    }
    const load1 = loadavg()[0];
    console.log(`\n## export (headless Chromium, software WebGL, airplane take of ${FRAMES} frames at 24 FPS, latency mode ${LATENCY}; medians of ${RUNS}; 1-minute load average ${load0.toFixed(2)} at the start, ${load1.toFixed(2)} at the end)\n`);
    console.log(table(rows));
  } finally {
    await browser.close();
    server.close();
  }
}

const invoked = typeof process !== 'undefined' && process.argv[1] !== undefined && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (invoked) await run();
