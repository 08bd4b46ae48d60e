/**
 * Export off the main thread: the export workers draw the same pixels as the page does, the
 * ranges they encode in parallel join into one frame-exact file (WebM, MP4, GIF), and the
 * result says how it was made.
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { watchErrors } from './helpers/app';
import { readFileSync } from 'node:fs';
import { exportInPage, openRenderPage } from '../src/automation/perform';
import { probeMedia } from './helpers/media';
import type { Take } from '../src/core/take/types';

const SCRIPT = JSON.parse(readFileSync(new URL('../public/examples/airplane/performance.json', import.meta.url), 'utf8'));
const [W, H] = [320, 240];

/** The decoded frames of a file as RGB24, one Buffer per frame. */
function decode(path: string): Buffer[] {
  const raw = execFileSync('ffmpeg', ['-v', 'error', '-i', path, '-f', 'rawvideo', '-pix_fmt', 'rgb24', '-'], { maxBuffer: 1 << 28 });
  const size = W * H * 3;
  return Array.from({ length: raw.length / size }, (_, i) => raw.subarray(i * size, (i + 1) * size));
}

const meanDiff = (a: Buffer, b: Buffer) => {
  let s = 0;
  for (let i = 0; i < a.length; i++) s += Math.abs(a[i] - b[i]);
  return s / a.length;
};

async function scriptedTake(page: Page, frames: number): Promise<Take> {
  await openRenderPage(page, { example: 'airplane' });
  return page.evaluate(([s, n]) => window.__takes!.takeFromScript(s, n), [SCRIPT, frames] as const);
}

/**
 * The CPU rasteriser against the Pixi stage, frame by frame in straight RGBA: the airplane
 * (letterboxed document background: its edges fall inside pixels), the rain (particles) and the
 * blink bunny with triggers (an alternative image and a toggled layer).
 */
test('the CPU rasteriser draws the Pixi stage’s frames: mean difference ≤ 0.5/255, under 2 % of pixels off by more than 8', async ({ page }) => {
  const cases: { example: string; frames: number; ks: number[]; triggers?: [number, string, 'down' | 'up'][] }[] = [
    { example: 'airplane', frames: 48, ks: [0, 20, 47] },
    { example: 'rain', frames: 48, ks: [30, 47] },
    { example: 'blink', frames: 30, ks: [0, 8, 20], triggers: [[6, 'blink', 'down'], [11, 'blink', 'up'], [15, 'sweat', 'down'], [16, 'sweat', 'up']] },
  ];
  for (const c of cases) {
    await openRenderPage(page, { example: c.example });
    const script = JSON.parse(readFileSync(new URL(`../public/examples/${c.example}/performance.json`, import.meta.url), 'utf8'));
    const take = await page.evaluate(([s, n]) => window.__takes!.takeFromScript(s, n), [script, c.frames] as const);
    const withTriggers = c.triggers ? { ...take, triggers: c.triggers } : take;
    const r = await page.evaluate(([t, ks, w, h]) => window.__takes!.rasterAgainstStage(t, { format: 'webm', width: w, height: h, fps: 24 }, ks), [withTriggers, c.ks, W, H] as const);
    expect(r.frames, c.example).toBe(c.ks.length);
    expect(r.meanDiff, c.example).toBeLessThanOrEqual(0.5);
    // Off by more than 8/255 only along the meshes' outer edges (WebGL multisamples them).
    expect(r.over8, c.example).toBeLessThan(0.02);
    expect(r.firstToLast, c.example).toBeGreaterThan(4 * r.meanDiff);
    console.log(`${c.example}: mean ${r.meanDiff.toFixed(3)}/255, max ${r.maxDiff}, ${(100 * r.over8).toFixed(2)} % of pixels off by > 8, first-to-last ${r.firstToLast.toFixed(2)}`);
  }
});

test('workers and the page export the same pixels; parallel ranges join frame-exactly', async ({ page }) => {
  const errors = watchErrors(page);
  const take = await scriptedTake(page, 48);
  const dir = mkdtempSync(join(tmpdir(), 'export-'));
  // The document's background (letterboxed: its edges fall inside pixels) and a chosen colour;
  // workers drawing with the CPU rasteriser, and with WebGL (Pixi, as the page: same pixels).
  const cases = [
    ['webm', { kind: 'document' }, 'cpu'],
    ['gif', { kind: 'document' }, 'cpu'],
    ['gif', { kind: 'colour', colour: '#336699' }, 'cpu'],
    ['gif', { kind: 'document' }, 'webgl'],
  ] as const;
  for (const [format, background, drawWith] of cases) {
    // Two workers asked for (the default on 2 cores is one), so the ranges are joined.
    const inWorkers = await exportInPage(page, take, { format, width: W, height: H, fps: 24, background, drawWith, workers: 2 });
    const onPage = await exportInPage(page, take, { format, width: W, height: H, fps: 24, background, renderIn: 'page' });
    expect(inWorkers.renderer).toBe('worker');
    expect(inWorkers.drawnWith).toBe(drawWith);
    expect(inWorkers.workers).toBe(2);
    expect(onPage.renderer).toBe('page');
    const paths = [inWorkers, onPage].map((f, i) => {
      const p = join(dir, `${i}-${background.kind}-${drawWith}.${format}`);
      writeFileSync(p, f.data);
      return p;
    });
    for (const p of paths) expect(await probeMedia(p)).toMatchObject({ width: W, height: H, frames: 48 });
    const [a, b] = paths.map(decode);
    expect(a).toHaveLength(48);
    expect(b).toHaveLength(48);
    // Same pictures (up to the encoder's noise; a GIF's palette follows each frame's colours, so
    // the rasteriser's ~0.1/255 difference moves it a little), and the comparison can tell frames apart.
    const diffs = a.map((f, i) => meanDiff(f, b[i]));
    expect(Math.max(...diffs), `${format} ${background.kind} ${drawWith}`).toBeLessThan(format === 'webm' ? 2 : drawWith === 'cpu' ? 0.5 : 0.1);
    expect(meanDiff(a[0], a[47])).toBeGreaterThan(4 * Math.max(...diffs, 0.25));
  }
  expect(errors).toEqual([]);
});

test('MP4 from parallel workers: H.264 with exactly duration × FPS frames, progress reaches the total', async ({ page }) => {
  const take = await scriptedTake(page, 40);
  const file = await exportInPage(page, take, { format: 'mp4', width: W, height: H, fps: 30, workers: 2 });
  expect(file.frames).toBe(50);
  // Two H.264 encoders with one configuration write the same parameter sets, so the ranges join.
  expect(file.workers).toBe(2);
  const path = join(mkdtempSync(join(tmpdir(), 'export-')), 'take.mp4');
  writeFileSync(path, file.data);
  expect(await probeMedia(path)).toEqual({ codec: 'h264', width: W, height: H, frames: 50 });
  // Progress comes from all workers together, with a time estimate.
  const seen = await page.evaluate(async (t) => {
    const ctl = window.__takes!.controller()!;
    const states: { done: number; total: number; eta?: number }[] = [];
    const off = ctl.subscribe(() => ctl.state.exporting && states.push(ctl.state.exporting));
    await ctl.export(t, { format: 'webm', width: 160, height: 120, fps: 24 });
    off();
    return states;
  }, take);
  expect(seen.at(-1)).toMatchObject({ done: 40, total: 40 });
  expect(seen.some((s) => s.eta !== undefined && s.eta >= 0)).toBe(true);
});
