/**
 * Takes in a real browser (render.html): record through the UI with real pointer events, replay
 * deterministically, re-simulate, export frame-exactly (WebM, MP4, GIF), share links.
 */
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { exportInPage, openRenderPage, performScript, scriptFrames } from '../src/automation/perform';
import { probeMedia } from './helpers/media';
import type { Take } from '../src/core/take/types';
import { parsePerformance, sampleTrack } from '../src/core/sim/performance';

const SCRIPT = JSON.parse(readFileSync(new URL('../public/examples/airplane/performance.json', import.meta.url), 'utf8'));
/** Two seconds of the airplane script keep the tests quick. */
const SHORT = { fps: 24, tracks: SCRIPT.tracks.map((t: { handle: string; keys: number[][] }) => ({ handle: t.handle, keys: t.keys.filter((k) => k[0] <= 2) })) };

async function recordShort(page: Page): Promise<Take> {
  await openRenderPage(page, { example: 'airplane' });
  return performScript(page, SHORT);
}

test('record a take through the UI, replay it twice: identical frames', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const take = await recordShort(page);
  expect(take.frames).toHaveLength(scriptFrames(parsePerformance(SHORT)));
  expect(take.controls).toEqual(['plane-control']);
  // The recorded positions follow the script (real pointer events, 1/1000 px quantum).
  const last = take.frames[take.frames.length - 1][0];
  const want = sampleTrack(parsePerformance(SHORT).tracks[0], (take.frames.length - 1) / 24);
  expect(Math.hypot(last[1] - want[0], last[2] - want[1])).toBeLessThan(1.5);
  // The panel lists it, with the live MediaRecorder video made at the same time.
  const row = page.getByRole('listitem', { name: 'Take Performed take' });
  await expect(row).toBeVisible();
  const live = await page.evaluate(async () => (await fetch(document.querySelector<HTMLAnchorElement>('a[aria-label="Live recording"]')!.href).then((r) => r.blob())).size);
  expect(live).toBeGreaterThan(1000);
  const a = await page.evaluate((t) => window.__takes!.replayHashes(t), take);
  const b = await page.evaluate((t) => window.__takes!.replayHashes(t), take);
  expect(a.frames).toHaveLength(take.frames.length);
  expect(new Set(a.frames).size).toBeGreaterThan(take.frames.length / 2);
  expect(b).toEqual(a);
  // Playing it on the stage from the list works and returns to live.
  await page.getByRole('button', { name: 'Play take' }).click();
  await expect(page.getByRole('button', { name: 'Stop playing' })).toBeVisible();
  await expect(page.getByRole('button', { name: 'Play take' })).toBeVisible({ timeout: 10_000 });
  expect(errors).toEqual([]);
});

test('re-simulating with a changed rig parameter changes the secondary motion, not the primary', async ({ page }) => {
  const take = await recordShort(page);
  const base = await page.evaluate((t) => window.__takes!.replayHashes(t), take);
  const rigs = JSON.parse(JSON.stringify(take.rigs));
  rigs[0].params.stretchiness = 5;
  rigs[0].params.followStrength = 10;
  const changed = await page.evaluate(([t, r]) => window.__takes!.replayHashes(window.__takes!.resimulate(t, { rigs: r })), [take, rigs] as const);
  expect(changed.primary).toEqual(base.primary);
  expect(changed.frames.filter((h, i) => h !== base.frames[i]).length).toBeGreaterThan(take.frames.length / 2);
});

test('WebM and MP4 exports have the codec, size and exactly duration × FPS frames', async ({ page }) => {
  const take = await recordShort(page);
  const dir = mkdtempSync(join(tmpdir(), 'takes-'));
  const n = take.frames.length; // at the take's 24 FPS
  for (const [format, fps, codec, ffCodec] of [['webm', 24, /^vp09|^vp8/, /vp9|vp8/], ['mp4', 30, /^avc1/, /h264/]] as const) {
    const file = await exportInPage(page, take, { format, width: 640, height: 480, fps });
    const expected = Math.round((n / 24) * fps);
    expect(file.frames).toBe(expected);
    expect(file.codec).toMatch(codec);
    const probed = await page.evaluate((b) => window.__takes!.probe(b), file.base64);
    expect(probed).toMatchObject({ width: 640, height: 480, frames: expected });
    const path = join(dir, `take.${format}`);
    writeFileSync(path, file.data);
    const ff = await probeMedia(path);
    expect(ff.codec).toMatch(ffCodec);
    expect([ff.width, ff.height]).toEqual([640, 480]);
    expect(ff.frames).toBe(expected);
  }
});

test('GIF export: frame count and size; transparent background', async ({ page }) => {
  const take = await recordShort(page);
  const file = await exportInPage(page, take, { format: 'gif', width: 320, height: 240, fps: 12, background: { kind: 'transparent' } });
  const expected = Math.round((take.frames.length / 24) * 12);
  expect(file.frames).toBe(expected);
  const path = join(mkdtempSync(join(tmpdir(), 'takes-')), 'take.gif');
  writeFileSync(path, file.data);
  const ff = await probeMedia(path);
  expect([ff.width, ff.height, ff.frames]).toEqual([320, 240, expected]);
});

test('export through the panel: progress, cancel, then a download', async ({ page }) => {
  await recordShort(page);
  await page.getByLabel('Export format').selectOption('webm');
  await page.getByLabel('Export size').selectOption('1280×720');
  await page.getByRole('button', { name: 'Export video' }).click();
  await expect(page.getByLabel('Export progress')).toBeVisible();
  await page.getByRole('button', { name: 'Cancel export' }).click();
  await expect(page.getByLabel('Takes message')).toHaveText('Export cancelled');
  await page.getByLabel('Export size').selectOption('640×480');
  await page.getByRole('button', { name: 'Export video' }).click();
  const link = page.getByRole('link', { name: 'Download export' });
  await expect(link).toBeVisible({ timeout: 60_000 });
  expect(Number(await link.getAttribute('data-frames'))).toBe(scriptFrames(parsePerformance(SHORT)));
});

test('a share link opens the same take; a damaged or oversized link shows an error', async ({ page, context }) => {
  const take = await recordShort(page);
  const url = await page.evaluate((t) => window.__takes!.shareLink(t, true), take);
  expect(url).toContain('#take=1.');
  const other = await context.newPage();
  await other.goto(url);
  await other.waitForFunction(() => window.__takes?.ready() === true, undefined, { timeout: 90_000 });
  await expect(other.getByLabel('Takes message')).toContainText('Opened "Performed take" from link');
  const opened = await other.evaluate(() => window.__takes!.controller()!.state.takes.at(-1)!.take);
  expect(opened.frames).toEqual(take.frames);
  expect(await other.evaluate((t) => window.__takes!.replayHashes(t), opened)).toEqual(await page.evaluate((t) => window.__takes!.replayHashes(t), take));

  const [base, frag] = url.split('#');
  const cases: [string, RegExp][] = [
    [frag.slice(0, frag.length - 50), /damaged/],
    [frag.slice(0, -20) + (frag.at(-20) === 'A' ? 'B' : 'A') + frag.slice(-19), /damaged/],
    [`take=1.0123456789abcdef.${'A'.repeat(1_500_100)}`, /too long/],
    ['take=<script>alert(1)</script>', /not a take link/],
  ];
  for (const [fragment, message] of cases) {
    const p = await context.newPage();
    await p.goto(`${base}#${fragment}`);
    await p.waitForFunction(() => window.__takes?.ready() === true, undefined, { timeout: 90_000 });
    await expect(p.getByRole('alert')).toContainText(message);
    await p.close();
  }
});

test('a take file opens from the file picker or a drop; a malformed one is refused with its paths', async ({ page }) => {
  const take = await recordShort(page);
  const dir = mkdtempSync(join(tmpdir(), 'takes-'));
  const good = join(dir, 'good.take.json');
  writeFileSync(good, JSON.stringify({ ...take, name: 'From file' }));
  await page.getByLabel('Take file', { exact: true }).setInputFiles(good);
  await expect(page.getByRole('listitem', { name: 'Take From file' })).toBeVisible();
  const bad = join(dir, 'bad.take.json');
  writeFileSync(bad, JSON.stringify({ ...take, fps: 7, frames: [[[9, 0, 0]]] }));
  await page.getByLabel('Take file', { exact: true }).setInputFiles(bad);
  await expect(page.getByRole('alert')).toContainText('fps');
  await expect(page.getByRole('alert')).toContainText('frames[0][0][0]');
  // Dropping a take file on the panel opens it too.
  await page.evaluate((json) => {
    const dt = new DataTransfer();
    dt.items.add(new File([json], 'dropped.take.json', { type: 'application/json' }));
    document.querySelector('[data-testid="takes-panel"]')!.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, JSON.stringify({ ...take, name: 'Dropped' }));
  await expect(page.getByRole('listitem', { name: 'Take Dropped' })).toBeVisible();
});

test('takes list: rename, trim and delete persist in IndexedDB', async ({ page }) => {
  const take = await recordShort(page);
  const row = page.getByRole('listitem', { name: 'Take Performed take' });
  await row.getByLabel('Take name').fill('Loop');
  await row.getByLabel('Take name').press('Enter');
  const loop = page.getByRole('listitem', { name: 'Take Loop' });
  await expect(loop).toBeVisible();
  await loop.getByLabel('Trim start').fill('6');
  await loop.getByLabel('Trim start').blur();
  await loop.getByLabel('Trim end').fill('30');
  await loop.getByLabel('Trim end').blur();
  // Stored (the row shows the trimmed length) before the page goes away.
  await expect(loop).toContainText('1.00 s shown');
  await page.reload();
  await page.waitForFunction(() => window.__takes?.ready() === true, undefined, { timeout: 90_000 });
  await expect(page.getByRole('listitem', { name: 'Take Loop' })).toBeVisible();
  const stored = await page.evaluate(() => window.__takes!.controller()!.state.takes.find((t) => t.take.name === 'Loop')!.take);
  expect(stored.trim).toEqual([6, 30]);
  const file = await exportInPage(page, stored, { format: 'webm', width: 320, height: 240, fps: 24 });
  expect(file.frames).toBe(24);
  expect(stored.frames).toEqual(take.frames);
  await page.getByRole('listitem', { name: 'Take Loop' }).getByRole('button', { name: 'Delete take' }).click();
  await expect(page.getByRole('listitem', { name: 'Take Loop' })).toHaveCount(0);
});
