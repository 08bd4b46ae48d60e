/**
 * Export speed: a take of the airplane's scripted performance (2 s, 48 frames; BENCH_SECONDS=10 loops it) exported
 * frame-exactly in headless Chromium (software WebGL and software encoders here), at 640x480
 * and 1280x720, WebM (VP9) and MP4 (H.264), drawn in the export workers by the CPU rasteriser
 * (the default here: this WebGL is software) and by Pixi's WebGL, and with BENCH_PAGE=1 on the
 * page (the fallback). Beside each, the bare encoder: the same frames, drawn beforehand and held
 * in memory, split into the same ranges and encoded by as many export workers at once as the
 * export uses, each a VideoEncoder with the export's configuration through the same encoding
 * loop (export.ts `bareEncoderMs`), timed from the start signal to the last worker done, right
 * after each export so both see the same load (the live stage stopped for both). Columns: median
 * seconds, multiple of real time (video seconds per wall-clock second; above 1 is faster than
 * real time), export time / bare encoder time (goal ≤ 1.3), the CPU seconds of each (every
 * thread of the browser over the timed interval, from /proc: what the machine's load inflates
 * least), and in a second table where the export's time went (wall ms of the page's parts and
 * of the slowest range's setup; the rest summed over the workers). Medians of RUNS after one
 * warm-up; the load average is printed with the table.
 *   npx tsx bench/export.ts   or   npm run bench -- export
 *   (BENCH_RUNS=5, BENCH_LATENCY=realtime to try that mode, BENCH_PAGE=1 for the page rows,
 *   BENCH_DRAW=cpu or webgl for only those rows, BENCH_SECONDS=10 for a longer take,
 *   BENCH_WORKERS=n for at most n workers, export and bare encoder alike, BENCH_THREADS=1 for CPU
 *   per thread, BENCH_QUIET=0 to skip waiting for a quiet GPU before each call, BENCH_UI=0 for the exporter without the takes panel, E2E_DIST=dist-x to
 *   serve that build instead of building one)
 */
import { loadavg } from 'node:os';
import { readFileSync, readdirSync } from 'node:fs';
import { join, resolve } from 'node:path';
import type { Page } from '@playwright/test';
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
/** BENCH_WORKERS=n: at most that many export workers (the bare encoder then uses as many); default: the export's own choice. */
const WORKERS = process.env.BENCH_WORKERS ? Number(process.env.BENCH_WORKERS) : undefined;

/** Milliseconds since the epoch, on the clock the page's `wallClock` reads. */
const now = () => performance.timeOrigin + performance.now();

/** CPU seconds (user + system, all threads) of a process, from /proc; 0 once it is gone. */
function processCpu(pid: number): number {
  try {
    const stat = readFileSync(`/proc/${pid}/stat`, 'utf8');
    const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
    return (Number(f[11]) + Number(f[12])) / 100;
  } catch {
    return 0;
  }
}

/** This process's descendants (the browser and its renderer, GPU and utility processes). */
function descendants(root: number): number[] {
  const parent = new Map<number, number>();
  for (const d of readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const stat = readFileSync(`/proc/${d}/stat`, 'utf8');
      parent.set(Number(d), Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]));
    } catch {
      // gone meanwhile
    }
  }
  const out: number[] = [];
  const walk = (p: number) => {
    for (const [c, pp] of parent) if (pp === p) (out.push(c), walk(c));
  };
  walk(root);
  return out;
}

/** A process's kind from its command line: browser, renderer, gpu-process, utility:… */
function processKind(pid: number): string {
  try {
    const cmd = readFileSync(`/proc/${pid}/cmdline`, 'utf8');
    const t = /--type=([\w-]+)/.exec(cmd), u = /--utility-sub-type=([\w.]+)/.exec(cmd);
    return t ? (u ? `${t[1]}:${u[1].split('.').pop()}` : t[1]) : 'browser';
  } catch {
    return '?';
  }
}

/** BENCH_THREADS=1: CPU time per thread too (schedstat ns), printed per process kind and thread name. */
const THREADS = process.env.BENCH_THREADS === '1';
/** Names of threads seen ("kind name"), by "pid/tid", read when first seen (a bare encoder's threads are gone by the end). */
const threadNames = new Map<string, string>();

/** CPU ms (schedstat) of every thread of these processes, by "pid/tid"; `rename`: read the names again (a new thread is renamed after it starts). */
function threadCpu(pids: number[], rename = false): Map<string, number> {
  const out = new Map<string, number>();
  for (const p of pids) {
    let tids: string[];
    try {
      tids = readdirSync(`/proc/${p}/task`);
    } catch {
      continue;
    }
    for (const t of tids) {
      const key = `${p}/${t}`;
      try {
        out.set(key, Number(readFileSync(`/proc/${p}/task/${t}/schedstat`, 'utf8').split(' ')[0]) / 1e6);
        if (rename || !threadNames.has(key)) threadNames.set(key, `${processKind(p)} ${readFileSync(`/proc/${p}/task/${t}/comm`, 'utf8').trim()}`);
      } catch {
        // gone meanwhile
      }
    }
  }
  return out;
}

/**
 * The browser's CPU time (every process and thread under this one: workers, encoder threads,
 * the page) sampled every 5 ms while a call runs, so the CPU seconds of a part of it timed on
 * the page's clock can be read off (linear between samples; /proc counts in 10 ms ticks).
 * With BENCH_THREADS=1 also per thread (`threads`: CPU ms by thread name over the part).
 * Linux only: elsewhere CPU columns read NaN.
 */
async function sampledCpu<T>(call: () => Promise<T>): Promise<{ value: T; cpu: (from: number, to: number) => number; threads: (from: number, to: number) => Map<string, number> }> {
  const linux = process.platform === 'linux';
  const pids = linux ? descendants(process.pid) : [];
  const samples: [number, number][] = [];
  const perThread: [number, Map<string, number>][] = [];
  const sample = (last = false) => {
    const t = now();
    samples.push([t, pids.reduce((s, p) => s + processCpu(p), 0)]);
    if (THREADS) perThread.push([t, threadCpu(pids, last)]);
  };
  sample();
  const timer = setInterval(() => sample(), 5);
  let value: T;
  try {
    value = await call();
  } finally {
    clearInterval(timer);
    sample(true);
  }
  /** A sampled series read at time t, linear between samples. */
  const at = (series: [number, number][], t: number) => {
    let i = series.findIndex(([ts]) => ts >= t);
    if (i < 0) i = series.length - 1;
    if (i === 0) return series[0][1];
    const [t0, c0] = series[i - 1], [t1, c1] = series[i];
    return t1 > t0 ? c0 + ((c1 - c0) * (t - t0)) / (t1 - t0) : c1;
  };
  const threads = (from: number, to: number) => {
    const out = new Map<string, number>();
    const keys = new Set(perThread.flatMap(([, m]) => [...m.keys()]));
    for (const k of keys) {
      // A thread's last reading stands after it is gone; 0 before it started.
      let last = 0;
      const series = perThread.map(([t, m]): [number, number] => [t, (last = m.get(k) ?? last)]);
      const d = at(series, to) - at(series, from);
      const name = threadNames.get(k) ?? '?';
      if (d > 0) out.set(name, (out.get(name) ?? 0) + d);
    }
    return out;
  };
  return { value, cpu: (from, to) => (linux ? at(samples, to) - at(samples, from) : NaN), threads };
}

/**
 * BENCH_UI=0: the exporter alone (`exportWithoutUi`), not through the takes panel, whose
 * progress bar repaints the page (each page frame costs this software compositor 40–60 ms of
 * CPU); the bare encoder repaints nothing.
 */
const UI = process.env.BENCH_UI !== '0';
/** BENCH_QUIET=0: call the export right after the bare encoder, with the live stage still drawing (as the benchmark used to). */
const QUIET = process.env.BENCH_QUIET !== '0';

/**
 * Before each timed call: the live stage stopped and the GPU process idle (no CPU tick in
 * 50 ms, at most 2 s). The export stops the live stage itself, but the frames it had in
 * flight (SwiftShader: 40–150 ms of CPU each) would then finish inside the export's timed
 * interval, while the bare encoder's own setup lets them finish before its start signal.
 */
async function quiet(page: Page): Promise<void> {
  await page.evaluate(() => window.__takes!.pauseLive());
  const gpu = descendants(process.pid).filter((p) => processKind(p) === 'gpu-process');
  const cpu = () => gpu.reduce((s, p) => s + processCpu(p), 0);
  let last = cpu();
  for (let waited = 0; waited < 2000; waited += 50) {
    await new Promise((r) => setTimeout(r, 50));
    const c = cpu();
    if (c === last) return;
    last = c;
  }
}

type Variant = { renderIn: 'worker' | 'page'; drawWith?: 'cpu' | 'webgl' };
/** BENCH_DRAW=cpu (or webgl): only the rows drawn that way in the workers. */
const DRAW = process.env.BENCH_DRAW;
const VARIANTS: Variant[] = [...(DRAW !== 'webgl' ? [{ renderIn: 'worker', drawWith: 'cpu' } as const] : []), ...(DRAW !== 'cpu' ? [{ renderIn: 'worker', drawWith: 'webgl' } as const] : []), ...(PAGE ? [{ renderIn: 'page' } as const] : [])];

export async function run(): Promise<void> {
  // E2E_DIST: a build of one's own (npm run build -- --outDir …), e.g. to run two builds alternately.
  const dist = process.env.E2E_DIST ? resolve(REPO_ROOT, process.env.E2E_DIST) : await ensureBuild();
  const { server, url } = await serve(dist, null);
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage({ baseURL: url, viewport: { width: 1400, height: 900 } });
    await openRenderPage(page, { example: 'airplane' });
    const script = looped(JSON.parse(readFileSync(join(REPO_ROOT, 'public/examples/airplane/performance.json'), 'utf8')), SECONDS);
    const take = await page.evaluate(([s, n]) => window.__takes!.takeFromScript(s, n), [script, FRAMES] as const);
    const load0 = loadavg()[0];
    const rows: (string | number)[][] = [['format', 'size', 'drawn in', 'by', 'workers', 'median s', 'x real time', 'bare encoder s', 'export / bare', 'CPU s', 'bare CPU s', 'CPU / bare']];
    const threadRows: (string | number)[][] = [['format', 'size', 'process, thread', 'export CPU ms', 'bare CPU ms']];
    const where: (string | number)[][] = [['format', 'size', 'by', 'prepare ms', 'setup ms', 'clone ms', 'replay ms', 'textures ms', 'seek ms', 'sim ms/f', 'draw ms/f', 'capture ms/f', 'encode wait ms/f', 'flush ms', 'return ms', 'mux ms']];
    for (const [w, h] of [[640, 480], [1280, 720]] as const) {
      for (const format of ['webm', 'mp4'] as const) {
        for (const { renderIn, drawWith } of VARIANTS) {
          const runs = [];
          const bare: { s: number; cpu: number }[] = [];
          const options = { format, width: w, height: h, fps: 24, renderIn, latencyMode: LATENCY, ...(WORKERS ? { workers: WORKERS } : {}), ...(drawWith ? { drawWith } : {}) };
          const ex = new Map<string, number>(), bt = new Map<string, number>();
          for (let i = 0; i <= RUNS; i++) {
            if (QUIET) await quiet(page);
            const { value: r, cpu, threads } = await sampledCpu(() =>
              UI ? page.evaluate(([t, o]) => window.__takes!.export(t, o).then(({ base64: _b, ...m }) => m), [take, options] as const) : page.evaluate(([t, o]) => window.__takes!.exportWithoutUi(t, o), [take, options] as const),
            );
            if (r.frames !== FRAMES) throw new Error(`export gave ${r.frames} frames, expected ${FRAMES}`);
            if (renderIn === 'worker' && r.drawnWith !== drawWith) throw new Error(`export drew with ${r.drawnWith}, asked for ${drawWith}`);
            // The bare encoder right after each export, so both see the same machine load.
            if (QUIET) await quiet(page);
            const { value: b, cpu: bareCpu, threads: bareThreads } = await sampledCpu(() => page.evaluate(([t, o]) => window.__takes!.bareEncoder(t, o), [take, options] as const));
            if (i > 0) {
              runs.push({ ...r, cpu: cpu(r.startedAt, r.startedAt + r.seconds * 1000) });
              bare.push({ s: b.ms / 1000, cpu: bareCpu(b.startedAt, b.startedAt + b.ms) });
              if (THREADS) {
                for (const [k, v] of threads(r.startedAt, r.startedAt + r.seconds * 1000)) ex.set(k, (ex.get(k) ?? 0) + v / RUNS);
                for (const [k, v] of bareThreads(b.startedAt, b.startedAt + b.ms)) bt.set(k, (bt.get(k) ?? 0) + v / RUNS);
              }
            }
          }
          const s = summarize(runs.map((r) => r.seconds));
          const b = summarize(bare.map((x) => x.s));
          const med = runs.find((r) => r.seconds === s.median)!;
          const video = FRAMES / 24;
          const cpu = summarize(runs.map((r) => r.cpu)).median, bareCpu = summarize(bare.map((x) => x.cpu)).median;
          rows.push([format, `${w}x${h}`, med.renderer ?? renderIn, med.drawnWith ?? 'webgl', med.workers ?? 1, s.median, video / s.median, b.median, s.median / b.median, cpu, bareCpu, cpu / bareCpu]);
          if (THREADS) {
            const names = [...new Set([...ex.keys(), ...bt.keys()])].filter((k) => (ex.get(k) ?? 0) >= 0.5 || (bt.get(k) ?? 0) >= 0.5).sort((a, b) => (ex.get(b) ?? 0) - (ex.get(a) ?? 0));
            for (const k of names) threadRows.push([format, `${w}x${h}`, k, ex.get(k) ?? 0, bt.get(k) ?? 0]);
            threadRows.push([format, `${w}x${h}`, 'all threads', [...ex.values()].reduce((a, b) => a + b, 0), [...bt.values()].reduce((a, b) => a + b, 0)]);
          }
          const t = med.timing;
          where.push([format, `${w}x${h}`, med.drawnWith ?? 'webgl', t.prepareMs, t.setupMs, t.startMs, t.replayMs, t.texturesMs, t.seekMs, t.simulateMs / FRAMES, t.drawMs / FRAMES, t.captureMs / FRAMES, t.encodeWaitMs / FRAMES, t.flushMs, t.returnMs, t.muxMs]);
        }
      }
    }
    const load1 = loadavg()[0];
    console.log(`\n## export (headless Chromium, software WebGL, airplane take of ${FRAMES} frames at 24 FPS, latency mode ${LATENCY}; ${UI ? 'exported through the takes panel' : 'the exporter alone, no UI'}, ${QUIET ? 'each call on a quiet GPU' : 'export right after the bare encoder'}; medians of ${RUNS}; 1-minute load average ${load0.toFixed(2)} at the start, ${load1.toFixed(2)} at the end)\n`);
    console.log(table(rows));
    console.log('\nWhere the time went (the median run; wall ms: prepare, setup (the slowest range), return, mux; the rest summed over the workers):\n');
    console.log(table(where));
    if (THREADS) {
      console.log('\nCPU ms per run by thread (schedstat, mean of the runs; named as at the end, or when first seen if gone by then):\n');
      console.log(table(threadRows));
    }
  } finally {
    await browser.close();
    server.close();
  }
}

const invoked = typeof process !== 'undefined' && process.argv[1] !== undefined && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (invoked) await run();
