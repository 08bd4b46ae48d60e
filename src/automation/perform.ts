/**
 * Playwright-side performing: drive the stage with REAL pointer events following a performance
 * script (src/core/sim/performance.ts), with the render page (render.html) recording the take.
 * One track uses the mouse (page.mouse); several tracks use several touch points at once (CDP
 * Input.dispatchTouchEvent). By default the player is paused and stepped one frame per script
 * frame, so the take has exactly round(duration × fps) frames however loaded the machine is;
 * `realtime: true` instead lets the live loop run and moves the pointers on the wall clock.
 *
 *   await openRenderPage(page, { example: 'airplane' });
 *   const take = await performScript(page, script);              // recorded through the UI's recorder
 *   const file = await exportInPage(page, take, { format: 'webm', width: 640, height: 480 });
 */
import type { CDPSession, Page } from '@playwright/test';
import { parsePerformance, sampleTrack, scriptFrames, type PerformanceScript } from '../core/sim/performance';
import type { Take } from '../core/take/types';
import type { ExportOptions } from '../export/export';
import type { ExportedFile } from '../render-page/main';

export interface OpenOptions {
  example?: string;
  /** URL of a character.json (relative to the page), instead of an example. */
  character?: string;
  /** Stage size on the page, CSS px (default 960x640). */
  stage?: [number, number];
  /** Fragment to open with (e.g. a share link's `take=…`). */
  hash?: string;
  timeoutMs?: number;
}

/** Opens render.html and waits until the character is loaded and the takes panel is ready. */
export async function openRenderPage(page: Page, o: OpenOptions = {}): Promise<void> {
  const q = new URLSearchParams();
  if (o.example) q.set('example', o.example);
  if (o.character) q.set('character', o.character);
  if (o.stage) q.set('stage', `${o.stage[0]}x${o.stage[1]}`);
  await page.goto(`./render.html?${q}${o.hash ? `#${o.hash}` : ''}`);
  await page.waitForFunction(() => window.__takes?.ready() === true || !!window.__takes?.error(), undefined, { timeout: o.timeoutMs ?? 90_000 });
  const err = await page.evaluate(() => window.__takes!.error());
  if (err) throw new Error(`render page: ${err}`);
}

export interface PerformOptions {
  /** Frames to perform (default: round(script duration × fps), at least 1). */
  frames?: number;
  /** Move on the wall clock with the live loop running (frame count then varies with load). */
  realtime?: boolean;
  /** Use touch points even for one track. */
  touch?: boolean;
  /** Starts the recording (default: a new take, `window.__takes.record()`). */
  record?: () => Promise<unknown>;
  /** Called after each performed frame. */
  onFrame?: (frame: number, frames: number) => void;
}

type Point = [number, number];

async function toClient(page: Page, x: number, y: number): Promise<Point> {
  const p = await page.evaluate(([a, b]) => window.__sm!.characterToClient(a, b), [x, y] as const);
  if (!p) throw new Error('the stage is not ready');
  return p;
}

export { scriptFrames };

interface Pointers {
  down(at: Point[]): Promise<void>;
  move(at: Point[]): Promise<void>;
  up(at: Point[]): Promise<void>;
}

function mousePointers(page: Page): Pointers {
  return {
    down: async ([p]) => {
      await page.mouse.move(p[0], p[1]);
      await page.mouse.down();
    },
    move: async ([p]) => page.mouse.move(p[0], p[1]),
    up: async () => page.mouse.up(),
  };
}

async function touchPointers(page: Page): Promise<Pointers> {
  const cdp: CDPSession = await page.context().newCDPSession(page);
  const send = async (type: 'touchStart' | 'touchMove' | 'touchEnd', at: Point[]): Promise<void> => {
    await cdp.send('Input.dispatchTouchEvent', { type, touchPoints: type === 'touchEnd' ? [] : at.map(([x, y], i) => ({ x, y, id: i + 1, radiusX: 1, radiusY: 1, force: 1 })) });
  };
  return {
    // CDP presses changed points one by one, so each finger grabs the nearest free handle.
    down: (at) => send('touchStart', at),
    move: (at) => send('touchMove', at),
    up: () => send('touchEnd', []),
  };
}

/** Where each track's handle is now, on screen. */
async function handleClients(page: Page, script: PerformanceScript): Promise<Point[]> {
  const out: Point[] = [];
  for (const t of script.tracks) {
    const p = await page.evaluate((id) => window.__sm!.handleClient(id), t.handle);
    if (!p) throw new Error(`no control handle "${t.handle}" on the stage`);
    out.push(p);
  }
  return out;
}

async function scriptClients(page: Page, script: PerformanceScript, t: number): Promise<Point[]> {
  const xy: [number, number] = [0, 0];
  const out: Point[] = [];
  for (const tr of script.tracks) {
    sampleTrack(tr, t, xy);
    out.push(await toClient(page, xy[0], xy[1]));
  }
  return out;
}

/** Waits (briefly) until the simulation holds each track's handle where the script says. */
async function settle(page: Page, script: PerformanceScript, t: number): Promise<void> {
  const expected = script.tracks.map((tr) => [tr.handle, ...sampleTrack(tr, t, [0, 0])] as [string, number, number]);
  await page
    .waitForFunction(
      (exp) => {
        const held = window.__takes!.held();
        return exp.every(([id, x, y]) => held.some((h) => h.id === id && Math.abs(h.x - x) < 1.5 && Math.abs(h.y - y) < 1.5));
      },
      expected,
      { timeout: 2000, polling: 'raf' },
    )
    .catch(() => {
      throw new Error(`the stage did not take the pointer to ${JSON.stringify(expected)} (is another handle in the way?)`);
    });
}

/**
 * Performs `script` on the render page with real pointer events while the takes recorder runs;
 * returns the recorded take (also stored in the page's takes list).
 */
export async function performScript(page: Page, input: PerformanceScript | unknown, o: PerformOptions = {}): Promise<Take> {
  const doc = await page.evaluate(() => window.__takes!.doc());
  const script = parsePerformance(input, doc ?? undefined);
  if (doc && script.fpsGiven && script.fps !== doc.simulation.fps) throw new Error(`the script is at ${script.fps} FPS but the character animates at ${doc.simulation.fps} FPS`);
  if (script.tracks.length === 0) throw new Error('the script has no tracks');
  const fps = doc && !script.fpsGiven ? doc.simulation.fps : script.fps;
  const frames = o.frames ?? scriptFrames(script, fps);
  const pointers = script.tracks.length > 1 || o.touch ? await touchPointers(page) : mousePointers(page);
  if (!o.realtime) await page.evaluate(() => window.__sm!.pause(true));
  // Grab each handle where it is, then bring it to the script's first position.
  await pointers.down(await handleClients(page, script));
  await pointers.move(await scriptClients(page, script, 0));
  await settle(page, script, 0);
  await (o.record ? o.record() : page.evaluate(() => window.__takes!.record()));
  if (o.realtime) {
    const t0 = Date.now();
    for (;;) {
      const t = (Date.now() - t0) / 1000;
      if (t >= frames / fps) break;
      await pointers.move(await scriptClients(page, script, t));
      await page.waitForTimeout(1000 / fps / 2);
    }
  } else {
    for (let f = 1; f < frames; f++) {
      await pointers.move(await scriptClients(page, script, f / fps));
      await settle(page, script, f / fps);
      await page.evaluate(() => window.__sm!.step(1));
      o.onFrame?.(f, frames);
    }
  }
  const take = await page.evaluate(() => window.__takes!.stop());
  await pointers.up([]);
  if (!o.realtime) await page.evaluate(() => window.__sm!.pause(false));
  if (!take) throw new Error('the page recorded no take');
  return take;
}

/** Exports a take in the page (frame-exact) and returns the file's bytes and what the exporter says. */
export async function exportInPage(page: Page, take: Take, options: Omit<ExportOptions, 'onProgress' | 'signal'>): Promise<ExportedFile & { data: Buffer }> {
  const r = await page.evaluate(([t, opt]) => window.__takes!.export(t, opt), [take, options] as const);
  return { ...r, data: Buffer.from(r.base64, 'base64') };
}
