/**
 * Scene benchmark in headless Chromium: the same scenes and performances as bench/scenes.ts,
 * prepared in Node, run one scene and backend at a time in a page served by Vite (cross-origin
 * isolated, so box2d3 gets its SIMD build and performance.now() its 5 µs resolution; both are
 * checked and printed) and driven by Playwright. Prints per scene and backend the rig step's
 * median and p95 against the goal, the rest of the frame (deformation, and the stage's render:
 * Pixi WebGL, in software here, so render times are pessimistic; the character and particles,
 * without the editor's overlays) and the whole frame.
 *
 * Each run (scene and backend) gets a fresh page, an untimed warm-up run and then the timed one,
 * within a time limit (BENCH_SCENE_TIMEOUT seconds, default 90): a run that overruns it, throws or
 * crashes the page is reported as failed with the reason, and the next run goes on. The page's Box2D WASM heap and JS heap are printed after every run (after two runs of the
 * scene in that page, so a leak shows).
 *   npm run bench -- scenes-browser      (port: BENCH_PORT, default 5183; CHROMIUM_PATH;
 *   BENCH_SCENES=rain,ghost for some scenes only; BENCH_VERBOSE=1 for the page's console;
 *   BENCH_DEBUG=1 to get the stack of a page stuck in a script; BENCH_OVERLAYS=1 to draw the
 *   editor's overlays too; BENCH_WARMUP=0 to skip the untimed warm-up runs)
 */
import { createServer } from 'vite';
import { chromium, type Browser, type CDPSession, type Page } from '@playwright/test';
import { loadavg } from 'node:os';
import type { BackendName } from '../src/core/physics/types';
import { BACKEND_NAMES, GOAL, PAPER, goalMet, loadScenes, sceneHeader } from './scenes';
import { SCENE_FRAMES, SCENE_WARMUP } from './sceneRun';
import { summarize, table } from './stats';
import { encode } from './browser/transfer';
import type { PageInfo, PageResult } from './browser/scenes-page';
import playwrightConfig from '../playwright.config';

const PAGE = 'bench/browser/scenes.html';

interface Row {
  name: string;
  backend: BackendName;
  result?: PageResult;
  failure?: string;
}

/** Rejects after `ms` (and when the page crashes or closes) unless `work` settles first. */
function limited<T>(work: Promise<T>, ms: number, page: Page, what: string): Promise<T> {
  let timer: ReturnType<typeof setTimeout> | undefined;
  let onCrash: (() => void) | undefined;
  const stop = new Promise<never>((_, reject) => {
    timer = setTimeout(() => reject(new Error(`${what}: no result within ${ms / 1000} s`)), ms);
    onCrash = () => reject(new Error(`${what}: the page crashed`));
    page.once('crash', onCrash);
  });
  return Promise.race([work, stop]).finally(() => {
    clearTimeout(timer);
    if (onCrash) page.off('crash', onCrash);
  });
}

/** Opens the bench page until it is ready and stays (Vite may reload it once after optimizing dependencies). */
async function openPage(browser: Browser, url: string, errors: string[]): Promise<Page> {
  const page = await browser.newPage();
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
    else if (process.env.BENCH_VERBOSE) console.error(`page: ${m.text()}`);
  });
  if (process.env.BENCH_DEBUG) {
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Debugger.enable');
    debuggers.set(page, cdp);
  }
  for (let attempt = 1; ; attempt++) {
    try {
      await page.goto(url + PAGE + (process.env.BENCH_OVERLAYS ? '?overlays' : ''));
      await page.waitForFunction(() => window.sceneBenchReady === true, null, { timeout: 180_000 });
      await page.waitForTimeout(1000);
      await page.waitForFunction(() => window.sceneBenchReady === true, null, { timeout: 180_000 });
      return page;
    } catch (e) {
      if (attempt >= 3 || !/context was destroyed|navigation|Timeout/i.test((e as Error).message)) throw e;
    }
  }
}

const ms = (v: number): string => v.toFixed(3);

/** With BENCH_DEBUG=1 each page gets a debugger attached up front (slower: WASM runs in its debug tier), so a stuck page can be paused. */
const debuggers = new WeakMap<Page, CDPSession>();

/**
 * Why a page overran its limit: how far the scene got, and whether the page's main thread is
 * stuck in a script (then it does not answer; with BENCH_DEBUG=1 the top of its stack is given)
 * or idle, waiting for something that never came.
 */
async function stuckAt(page: Page): Promise<string> {
  const within = <T>(p: Promise<T>, fallback: T): Promise<T> => Promise.race([p, new Promise<T>((resolve) => setTimeout(() => resolve(fallback), 5000))]);
  const answer = await within(page.evaluate(() => window.sceneBenchProgress).then((p) => `reached "${p}", main thread idle`), '').catch((e: Error) => `no answer (${e.message.split('\n')[0]})`);
  if (answer) return answer;
  const cdp = debuggers.get(page);
  if (!cdp) return 'main thread busy in a script (no answer within 5 s; BENCH_DEBUG=1 gives its stack)';
  const stack = new Promise<string>((resolve) =>
    cdp.once('Debugger.paused', (e) => resolve(e.callFrames.slice(0, 8).map((f) => `${f.functionName || '(anonymous)'} ${f.url.replace(/^.*\/(?=[^/]+$)/, '')}:${f.location.lineNumber + 1}`).join(' < '))),
  );
  await cdp.send('Debugger.pause');
  return `main thread busy in a script at ${await within(stack, '(did not pause)')}`;
}

export async function run(): Promise<void> {
  const started = Date.now();
  const only = process.env.BENCH_SCENES?.split(',').filter(Boolean);
  const limitMs = 1000 * Number(process.env.BENCH_SCENE_TIMEOUT || 90);
  const scenes = loadScenes().filter((s) => !only || only.includes(s.name));
  if (only) for (const n of only) if (!scenes.some((s) => s.name === n)) console.log(`scenes-browser: no scene "${n}"`);
  const port = Number(process.env.BENCH_PORT || 5183);
  // No file watching or HMR (edits elsewhere must not reload the page mid-run); dependencies are
  // crawled from the bench page before it is served, so Vite need not reload it to optimize them.
  const server = await createServer({
    logLevel: 'error',
    server: { host: '127.0.0.1', port, strictPort: false, hmr: false, watch: null },
    optimizeDeps: { entries: [PAGE] },
  });
  await server.listen();
  const url = server.resolvedUrls?.local[0] ?? `http://127.0.0.1:${port}/`;
  // The same Chromium flags as the browser tests (software WebGL through SwiftShader, no sandbox).
  const args = [...(playwrightConfig.use?.launchOptions?.args ?? []), '--enable-precise-memory-info'];
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium', args });
  const rows: Row[] = [];
  const errors: string[] = [];
  try {
    const payloadOf = ({ name, prepared, script }: (typeof scenes)[number]) => encode({ name, doc: prepared.doc, geometries: new Map(prepared.layers.map((l) => [l.def.id, l.geometry])), script });
    const first = await openPage(browser, url, errors);
    const info: PageInfo = await first.evaluate(() => window.sceneBenchInfo());
    await first.close();
    console.log(`scenes-browser: Chromium ${browser.version()}, cross-origin isolated ${info.crossOriginIsolated}, performance.now() resolution ${(info.timerResolutionMs * 1000).toFixed(1)} µs, box2d3 build ${info.box2d3Build}; ${scenes.length} scenes x ${BACKEND_NAMES.length} backends, ${SCENE_FRAMES} frames each, ${limitMs / 1000} s limit per run`);
    if (!info.crossOriginIsolated) console.log('scenes-browser: WARNING the page is not cross-origin isolated (COOP/COEP headers missing): coarse timer, box2d3 compat build');
    for (const scene of scenes) {
      const { name } = scene;
      // Sent as JSON-safe data (typed arrays included), decoded in the page.
      const payload = payloadOf(scene);
      for (const backend of BACKEND_NAMES) {
        const what = `${name} ${backend}`;
        // Every run in a fresh page: nothing (Pixi's renderer state, the WASM heap, JIT state)
        // carries over from the run before, as when the app opens a character. Runs sharing one
        // page stalled in the page's render after some sequences (fishbowl/box2d3 after rain).
        const page = await openPage(browser, url, errors);
        try {
          const job = () => limited(page.evaluate(([p, b]) => window.sceneBench(p, b), [payload, backend] as [unknown, BackendName]), limitMs, page, what);
          // One untimed run first, so the timed one does not pay for compiling the engine's JS
          // and tiering up Box2D's WASM (more than its warm-up frames cover).
          if (process.env.BENCH_WARMUP !== '0') await job();
          const result = await job();
          rows.push({ name, backend, result });
          const s = summarize(result.samples.sim), d = summarize(result.samples.deform), g = summarize(result.samples.draw);
          console.log(`scenes-browser: ${what}: sim ${ms(s.median)} / ${ms(s.p95)} ms (${goalMet(s.median, s.p95)}), deform ${ms(d.median)} / ${ms(d.p95)} ms, render ${ms(g.median)} / ${ms(g.p95)} ms (median / p95); run ${(result.runMs / 1000).toFixed(1)} s; step allocates ${Math.round(result.alloc.median)} B/frame (median); WASM heap ${result.wasmAllocated} B allocated, JS heap ${(result.jsHeapUsed / 1e6).toFixed(1)} MB`);
        } catch (e) {
          const failure = (e as Error).message.split('\n')[0];
          rows.push({ name, backend, failure });
          console.log(`scenes-browser: ${what}: FAILED (${failure}); ${await stuckAt(page)}`);
        } finally {
          await page.close().catch(() => undefined);
        }
      }
    }
  } finally {
    await browser.close();
    await server.close();
  }
  if (errors.length) console.log(`scenes-browser: page errors: ${[...new Set(errors)].join('; ')}`);

  const header = sceneHeader(['render median ms', 'render p95 ms', 'frame median ms', 'frame p95 ms', 'sim alloc median B/frame', 'sim alloc mean B/frame']);
  const out: (string | number)[][] = [header];
  for (const r of rows) {
    const paper = [PAPER[r.name]?.sim ?? '', PAPER[r.name]?.anim ?? ''];
    if (!r.result) {
      out.push([r.name, r.backend, '-', '-', 'FAILED', '-', '-', '-', '-', '-', '-', '-', '-', ...paper]);
      continue;
    }
    const { sim, deform, draw } = r.result.samples;
    const s = summarize(sim), d = summarize(deform), g = summarize(draw), f = summarize(sim.map((t, i) => t + deform[i] + draw[i]));
    out.push([r.name, r.backend, s.median, s.p95, goalMet(s.median, s.p95), d.median, d.p95, g.median, g.p95, f.median, f.p95, Math.round(r.result.alloc.median), Math.round(r.result.alloc.mean), ...paper]);
  }
  const load = loadavg().map((x) => x.toFixed(1)).join(' ');
  console.log(`\n## Scenes (headless Chromium ${browser.version()}): per frame over ${SCENE_FRAMES} frames of each performance (the first ${SCENE_WARMUP} dropped); goal sim median <= ${GOAL.median} ms, p95 <= ${GOAL.p95} ms; frame = sim + deform + render; load average ${load}; ${((Date.now() - started) / 1000).toFixed(0)} s`);
  console.log(table(out));
  const failed = rows.filter((r) => r.failure);
  const missed = rows.filter((r) => r.result && goalMet(summarize(r.result.samples.sim).median, summarize(r.result.samples.sim).p95) !== 'met');
  console.log(`\nscenes-browser: ${rows.length - failed.length}/${rows.length} runs finished${failed.length ? `; failed: ${failed.map((r) => `${r.name} ${r.backend} (${r.failure})`).join(', ')}` : ''}; sim goal missed: ${missed.length ? missed.map((r) => `${r.name} ${r.backend}`).join(', ') : 'none'}`);
  const heaps = rows.filter((r) => r.result).map((r) => r.result!.wasmAllocated);
  if (heaps.length > 1) console.log(`scenes-browser: Box2D WASM heap allocated after each run: first ${heaps[0]} B, last ${heaps[heaps.length - 1]} B, max ${Math.max(...heaps)} B`);
  if (failed.length) process.exitCode = 1;
}

if (import.meta.url === `file://${process.argv[1]}`) await run();
