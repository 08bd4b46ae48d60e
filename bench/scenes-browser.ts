/**
 * Scene benchmark in headless Chromium: the same scenes and performances as bench/scenes.ts,
 * prepared in Node, run in a page served by Vite (cross-origin isolated, so box2d3 gets its
 * SIMD build and performance.now() is precise) and driven by Playwright. Prints per scene and
 * backend the rig step's median and p95, the deformation's, and the stage's render (Pixi
 * WebGL; headless Chromium renders in software, so render times are pessimistic).
 *   npm run bench -- scenes-browser      (port: BENCH_PORT, default 5183; CHROMIUM_PATH;
 *   BENCH_SCENES=rain,ghost for some scenes only; BENCH_VERBOSE=1 for the page's progress)
 */
import { createServer } from 'vite';
import { chromium } from '@playwright/test';
import type { BackendName } from '../src/core/physics/types';
import { BACKEND_NAMES, PAPER, goalMet, loadScenes, sceneHeader } from './scenes';
import { SCENE_FRAMES } from './sceneRun';
import { summarize, table } from './stats';
import { encode } from './browser/transfer';

export async function run(): Promise<void> {
  const only = process.env.BENCH_SCENES?.split(',').filter(Boolean);
  const scenes = loadScenes().filter((s) => !only || only.includes(s.name));
  const payload = encode(scenes.map(({ name, prepared, script }) => ({ name, doc: prepared.doc, geometries: new Map(prepared.layers.map((l) => [l.def.id, l.geometry])), script })));
  const port = Number(process.env.BENCH_PORT || 5183);
  // No file watching or HMR (edits elsewhere must not reload the page mid-run); the first load
  // may still reload once when Vite optimizes dependencies, so the page is opened until it stays.
  const server = await createServer({ logLevel: 'error', server: { host: '127.0.0.1', port, strictPort: false, hmr: false, watch: null } });
  await server.listen();
  const url = server.resolvedUrls?.local[0] ?? `http://127.0.0.1:${port}/`;
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium', args: ['--enable-precise-memory-info'] });
  try {
    const page = await browser.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => {
      if (m.type() === 'error') errors.push(m.text());
      else if (process.env.BENCH_VERBOSE) console.error(`page: ${m.text()}`);
    });
    let results;
    for (let attempt = 1; ; attempt++) {
      try {
        await page.goto(`${url}bench/browser/scenes.html`);
        await page.waitForFunction(() => window.sceneBenchReady === true, null, { timeout: 120_000 });
        await page.waitForTimeout(1500);
        await page.waitForFunction(() => window.sceneBenchReady === true, null, { timeout: 120_000 });
        // One scene and backend per call, each row printed as it comes (a slow scene still leaves the rest).
        results = [];
        for (const job of payload as unknown[])
          for (const backend of BACKEND_NAMES) {
            const [r] = await page.evaluate(([p, b]) => window.sceneBench(p, b), [[job], [backend]] as [unknown[], BackendName[]]);
            results.push(r);
            const s = summarize(r.samples.sim), d = summarize(r.samples.deform), g = summarize(r.samples.draw);
            console.log(`scenes-browser: ${r.name} ${r.backend}: sim ${s.median.toFixed(3)} / ${s.p95.toFixed(3)} ms, deform ${d.median.toFixed(3)} / ${d.p95.toFixed(3)} ms, render ${g.median.toFixed(3)} / ${g.p95.toFixed(3)} ms (median / p95)`);
          }
        break;
      } catch (e) {
        if (attempt >= 3 || !/context was destroyed|navigation/i.test((e as Error).message)) throw e;
      }
    }
    if (errors.length) console.log(`scenes-browser: page errors: ${errors.join('; ')}`);
    const rows: (string | number)[][] = [sceneHeader(['render median ms', 'render p95 ms'])];
    for (const r of results) {
      const s = summarize(r.samples.sim), d = summarize(r.samples.deform), g = summarize(r.samples.draw);
      rows.push([r.name, r.backend, s.median, s.p95, goalMet(s.median, s.p95), d.median, d.p95, g.median, g.p95, PAPER[r.name]?.sim ?? '', PAPER[r.name]?.anim ?? '']);
    }
    const version = browser.version();
    console.log(`\n## Scenes (headless Chromium ${version}): per frame over ${SCENE_FRAMES} frames of each performance; goal sim median <= 1 ms, p95 <= 3 ms`);
    console.log(table(rows));
  } finally {
    await browser.close();
    await server.close();
  }
}

if (import.meta.url === `file://${process.argv[1]}`) await run();
