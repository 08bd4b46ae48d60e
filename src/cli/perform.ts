/**
 * npm run perform -- --character <file|folder|example> --script <performance.json|folder> --out <file|folder>
 *                    [--script … --out …]… [--format webm|mp4|gif] [--size 640x480] [--fps 24]
 *                    [--background document|transparent|#rrggbb] [--trace trace.json|folder] [--realtime]
 *
 * Automated performances: builds the app (vite, into a cache folder, only when the sources
 * changed), serves it on a free loopback port, and drives headless Chromium through Playwright
 * with REAL pointer events on the stage following each script (the mouse for one track, touch
 * points for several) while the page records the take; then the page exports it frame-exactly
 * and the video (and the take's trace) is written. docs/takes.md, "Automated performances".
 */
import { createServer, type Server } from 'node:http';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { basename, dirname, extname, join, resolve, sep } from 'node:path';
import type { AddressInfo } from 'node:net';
import { chromium, type Browser } from '@playwright/test';
import { REPO_ROOT, resolveCharacterPath, EXAMPLES_DIR } from '../node/load';
import { exportInPage, openRenderPage, performScript } from '../automation/perform';
import type { ExportFormat } from '../export/export';
import type { Background } from '../export/offscreen';

const USAGE = `usage: npm run perform -- --character <file|folder|example> --script <performance.json|folder> --out <file|folder>
       [--script S --out O]… [--format webm|mp4|gif] [--size 640x480] [--fps 24]
       [--background document|transparent|#rrggbb] [--trace trace.json|folder] [--realtime] [--rebuild]
   or: npm run perform -- --examples <folder> [options]   (every built-in example, its own performance.json)`;

function usage(msg: string): never {
  process.stderr.write(`perform: ${msg}\n${USAGE}\n`);
  process.exit(2);
}

interface Job {
  /** The character of this job when it is not the run's --character (--examples). */
  character?: string;
  script: string;
  out: string;
  format: ExportFormat;
  trace: string | null;
}

interface Options {
  character: string;
  jobs: Job[];
  width: number;
  height: number;
  fps: number;
  background: Background;
  realtime: boolean;
  rebuild: boolean;
}

export function parseArgs(args: string[]): Options {
  let character: string | undefined, format: ExportFormat | undefined, size = '640x480', fps = 24, trace: string | undefined, bg = 'document';
  let realtime = false, rebuild = false, examples: string | undefined;
  const scripts: string[] = [], outs: string[] = [];
  for (let i = 0; i < args.length; i++) {
    const a = args[i];
    const val = () => (i + 1 < args.length ? args[++i] : usage(`${a} needs a value`));
    if (a === '--character') character = val();
    else if (a === '--script') scripts.push(val());
    else if (a === '--out') outs.push(val());
    else if (a === '--format') format = val() as ExportFormat;
    else if (a === '--size') size = val();
    else if (a === '--fps') fps = Number(val());
    else if (a === '--trace') trace = val();
    else if (a === '--background') bg = val();
    else if (a === '--realtime') realtime = true;
    else if (a === '--rebuild') rebuild = true;
    else if (a === '--examples') examples = val();
    else usage(`unexpected argument ${a}`);
  }
  if (examples !== undefined) {
    if (character || scripts.length || outs.length) usage('--examples goes without --character, --script and --out');
  } else {
    if (!character) usage('no --character given');
    if (scripts.length === 0) usage('no --script given');
  }
  if (outs.length !== scripts.length) usage(`each --script needs its --out (${scripts.length} scripts, ${outs.length} outputs)`);
  if (format && !['webm', 'mp4', 'gif'].includes(format)) usage('--format must be webm, mp4 or gif');
  const m = /^(\d+)x(\d+)$/.exec(size);
  if (!m) usage('--size must be WIDTHxHEIGHT, e.g. 640x480');
  if (!Number.isFinite(fps) || fps < 1 || fps > 120) usage('--fps must be from 1 to 120');
  const background: Background = bg === 'document' ? { kind: 'document' } : bg === 'transparent' ? { kind: 'transparent' } : /^#[0-9a-f]{6}$/i.test(bg) ? { kind: 'colour', colour: bg } : usage('--background must be document, transparent or #rrggbb');
  const jobs: Job[] = [];
  if (examples !== undefined) {
    // Every example in the gallery's order, each with its own performance.
    const list = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'index.json'), 'utf8')) as { name: string }[];
    mkdirSync(examples, { recursive: true });
    if (trace) mkdirSync(trace, { recursive: true });
    for (const { name } of list) {
      const fmt = format ?? 'webm';
      jobs.push({ character: name, script: join(EXAMPLES_DIR, name, 'performance.json'), out: join(examples, `${name}.${fmt}`), format: fmt, trace: trace ? join(trace, `${name}.trace.json`) : null });
    }
  }
  scripts.forEach((s, k) => {
    const out = outs[k];
    // --format for every output; else each output's extension; else WebM.
    const fmtOf = (p: string) => format ?? ((['webm', 'mp4', 'gif'].includes(extname(p).slice(1)) ? extname(p).slice(1) : 'webm') as ExportFormat);
    if (existsSync(s) && statSync(s).isDirectory()) {
      const files = readdirSync(s).filter((f) => f.endsWith('.json')).sort();
      if (files.length === 0) usage(`no .json scripts in ${s}`);
      mkdirSync(out, { recursive: true });
      if (trace) mkdirSync(trace, { recursive: true });
      for (const f of files) {
        const name = basename(f, '.json');
        jobs.push({ script: join(s, f), out: join(out, `${name}.${format ?? 'webm'}`), format: format ?? 'webm', trace: trace ? join(trace, `${name}.trace.json`) : null });
      }
    } else {
      if (!existsSync(s)) usage(`no script at ${s}`);
      jobs.push({ script: s, out, format: fmtOf(out), trace: trace ? (scripts.length > 1 ? join(trace, `${basename(s, '.json')}.trace.json`) : trace) : null });
      if (trace && scripts.length > 1) mkdirSync(trace, { recursive: true });
    }
  });
  return { character: character ?? jobs[0].character!, jobs, width: Number(m[1]), height: Number(m[2]), fps, background, realtime, rebuild };
}

// ---- build (cached) ------------------------------------------------------------------------

const CACHE = join(REPO_ROOT, 'node_modules', '.cache', 'secondary-motion-perform');
const BUILD_INPUTS = ['src', 'public', 'index.html', 'render.html', 'vite.config.ts', 'package-lock.json'];

function sourceStamp(): string {
  const h = createHash('sha256');
  const walk = (p: string) => {
    const st = statSync(p);
    if (st.isDirectory()) for (const f of readdirSync(p).sort()) walk(join(p, f));
    else h.update(`${p}:${st.size}:${st.mtimeMs}\n`);
  };
  for (const i of BUILD_INPUTS) if (existsSync(join(REPO_ROOT, i))) walk(join(REPO_ROOT, i));
  return h.digest('hex');
}

export async function ensureBuild(force = false): Promise<string> {
  const dist = join(CACHE, 'dist');
  const stampFile = join(CACHE, 'stamp');
  const stamp = sourceStamp();
  if (!force && existsSync(stampFile) && readFileSync(stampFile, 'utf8') === stamp && existsSync(join(dist, 'render.html'))) return dist;
  process.stderr.write('perform: building the app…\n');
  const { build } = await import('vite');
  await build({ root: REPO_ROOT, logLevel: 'error', build: { outDir: dist, emptyOutDir: true } });
  mkdirSync(CACHE, { recursive: true });
  writeFileSync(stampFile, stamp);
  return dist;
}

// ---- static server -----------------------------------------------------------------------

const TYPES: Record<string, string> = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript',
  '.mjs': 'text/javascript',
  '.css': 'text/css',
  '.json': 'application/json',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.wasm': 'application/wasm',
};

/** Serves `root` (and `extra` under /__character/) on a free loopback port. */
export function serve(root: string, extra: string | null): Promise<{ server: Server; url: string }> {
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    const [base, rel] = extra && path.startsWith('/__character/') ? [extra, path.slice('/__character/'.length)] : [root, path.slice(1) || 'index.html'];
    const file = resolve(base, rel);
    if (!file.startsWith(resolve(base) + sep) || !existsSync(file) || !statSync(file).isFile()) {
      res.writeHead(404).end('not found');
      return;
    }
    res.writeHead(200, {
      'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream',
      'Cross-Origin-Opener-Policy': 'same-origin',
      'Cross-Origin-Embedder-Policy': 'require-corp',
      'Cache-Control': 'no-store',
    });
    res.end(readFileSync(file));
  });
  return new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(0, '127.0.0.1', () => ok({ server, url: `http://127.0.0.1:${(server.address() as AddressInfo).port}/` }));
  });
}

// ---- browser ---------------------------------------------------------------------------------

/** The same Chromium and flags as the Playwright tests (playwright.config.ts). */
export async function launchBrowser(): Promise<Browser> {
  const config = (await import('../../playwright.config')).default;
  const launch = config.use?.launchOptions ?? {};
  return chromium.launch({ ...launch, headless: true });
}

function characterLocation(arg: string): { example?: string; character?: string; folder: string | null } {
  const path = resolveCharacterPath(arg);
  const folder = dirname(path);
  if (dirname(folder) === EXAMPLES_DIR && basename(path) === 'character.json') return { example: basename(folder), folder: null };
  return { character: `__character/${basename(path)}`, folder };
}

export async function main(argv: string[]): Promise<void> {
  const o = parseArgs(argv);
  const where = characterLocation(o.character);
  const dist = await ensureBuild(o.rebuild);
  const { server, url } = await serve(dist, where.folder);
  const browser = await launchBrowser();
  try {
    for (const job of o.jobs) {
      // A fresh context per job, so a long run (every example) does not pile up GPU and worker memory.
      const context = await browser.newContext({ baseURL: url, viewport: { width: 1400, height: 900 }, hasTouch: true });
      const page = await context.newPage();
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(e.message));
      const at = job.character ? characterLocation(job.character) : where;
      await openRenderPage(page, { example: at.example, character: at.character });
      let script: unknown;
      try {
        script = JSON.parse(readFileSync(job.script, 'utf8'));
      } catch (e) {
        throw new Error(`${job.script}: not valid JSON: ${(e as Error).message}`);
      }
      const t0 = Date.now();
      const take = await performScript(page, script, { realtime: o.realtime }).catch((e: Error) => {
        throw new Error(`${job.script}: ${e.message}`);
      });
      const t1 = Date.now();
      const file = await exportInPage(page, take, { format: job.format, width: o.width, height: o.height, fps: o.fps, background: o.background });
      mkdirSync(dirname(resolve(job.out)), { recursive: true });
      writeFileSync(job.out, file.data);
      if (job.trace) writeFileSync(job.trace, JSON.stringify(await page.evaluate((t) => window.__takes!.trace(t), take)) + '\n');
      process.stdout.write(
        `${job.out}: ${file.frames} frames, ${file.width}x${file.height} @ ${file.fps} FPS, ${file.codec}, ${(file.bytes / 1024).toFixed(0)} KB ` +
          `(performed ${take.frames.length} frames in ${((t1 - t0) / 1000).toFixed(1)} s, exported in ${file.seconds.toFixed(1)} s)${job.trace ? `; trace ${job.trace}` : ''}\n`,
      );
      if (errors.length) process.stderr.write(`perform: page errors: ${errors.join('; ')}\n`);
      await page.close();
      await context.close();
    }
  } finally {
    await browser.close();
    server.close();
  }
}

const invoked = process.argv[1] && resolve(process.argv[1]) === resolve(REPO_ROOT, 'src/cli/perform.ts');
if (invoked) {
  main(process.argv.slice(2)).catch((e) => {
    process.stderr.write(`perform: ${(e as Error).message}\n`);
    process.exit(1);
  });
}
