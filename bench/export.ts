/**
 * Export speed: a take of the airplane's scripted performance (2 s, 48 frames) exported
 * frame-exactly in headless Chromium (software WebGL and software encoders here), at 640x480
 * and 1280x720, WebM (VP9) and MP4 (H.264), drawn in the export workers (the default) and on
 * the page (the fallback). Beside each, the bare encoder: the same frames, drawn beforehand and
 * held in memory, through one VideoEncoder with the same configuration and nothing else running.
 * Columns: median seconds, multiple of real time (video seconds per wall-clock second; above 1
 * is faster than real time), export time / bare encoder time, and where the time went (summed
 * over the workers). Medians of RUNS after one warm-up.
 *   npx tsx bench/export.ts      (BENCH_RUNS=5, BENCH_LATENCY=realtime to try that mode)
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ensureBuild, launchBrowser, serve } from '../src/cli/perform';
import { REPO_ROOT } from '../src/node/load';
import { openRenderPage } from '../src/automation/perform';
import { summarize, table } from './stats';

const RUNS = Number(process.env.BENCH_RUNS ?? 3);
const LATENCY = (process.env.BENCH_LATENCY ?? 'quality') as LatencyMode;
const FRAMES = 48;

export async function run(): Promise<void> {
  const dist = await ensureBuild();
  const { server, url } = await serve(dist, null);
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage({ baseURL: url, viewport: { width: 1400, height: 900 } });
    await openRenderPage(page, { example: 'airplane' });
    const script = JSON.parse(readFileSync(join(REPO_ROOT, 'public/examples/airplane/performance.json'), 'utf8'));
    const take = await page.evaluate(([s, n]) => window.__takes!.takeFromScript(s, n), [script, FRAMES] as const);
    const rows: (string | number)[][] = [['format', 'size', 'drawn in', 'workers', 'median s', 'x real time', 'bare encoder s', 'export / bare', 'setup ms', 'sim ms/f', 'draw ms/f', 'capture ms/f', 'encode wait ms/f']];
    for (const [w, h] of [[640, 480], [1280, 720]] as const) {
      for (const format of ['webm', 'mp4'] as const) {
        for (const renderIn of ['worker', 'page'] as const) {
          const runs = [];
          const bare: number[] = [];
          const options = { format, width: w, height: h, fps: 24, renderIn, latencyMode: LATENCY };
          for (let i = 0; i <= RUNS; i++) {
            const r = await page.evaluate(([t, o]) => window.__takes!.export(t, o).then(({ base64: _b, ...m }) => m), [take, options] as const);
            if (r.frames !== FRAMES) throw new Error(`export gave ${r.frames} frames, expected ${FRAMES}`);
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
          rows.push([format, `${w}x${h}`, med.renderer ?? renderIn, med.workers ?? 1, s.median, video / s.median, b.median, s.median / b.median, med.timing.setupMs, med.timing.simulateMs / FRAMES, med.timing.drawMs / FRAMES, med.timing.captureMs / FRAMES, med.timing.encodeWaitMs / FRAMES]);
        }
      }
    }
    console.log(`\n## export (headless Chromium, software WebGL, airplane take of ${FRAMES} frames at 24 FPS, latency mode ${LATENCY}; medians of ${RUNS})\n`);
    console.log(table(rows));
  } finally {
    await browser.close();
    server.close();
  }
}

const invoked = typeof process !== 'undefined' && process.argv[1] !== undefined && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (invoked) await run();
