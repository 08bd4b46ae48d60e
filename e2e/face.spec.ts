/**
 * Face performance for real: Chromium's fake camera plays a video made here by ffmpeg from a real
 * photograph (a sample shipped in @vladmandic/face-api's package) moving and tilting along a known
 * path — x = centre + 50 px·sin(2πt/12 s), roll = base + 0.25 rad·sin(2πt/16 s), 320×240 at 10 FPS
 * (slow, because on a loaded machine without a GPU one tracked frame can take most of a second).
 * The tracker runs in the page on the app's own model files. The bunny's head handle must follow
 * (mirrored: the face moving right in the image moves the bunny left), with the amplitude the
 * gains give; its tilt handle must turn with the roll; the ears must swing (secondary motion); the
 * take recorded meanwhile holds the head's motion as ordinary tracks and exports with the camera off.
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, expect, test, type Page } from '@playwright/test';
import { editorReady, watchErrors } from './helpers/app';
import type { FaceSample } from '../src/face/controller';
import type { Take } from '../src/core/take/types';

const ROOT = new URL('..', import.meta.url).pathname;
const PHOTO = join(ROOT, 'node_modules/@vladmandic/face-api/demo/sample6.jpg');
const AMP_X = 50;
const AMP_ROLL = 0.25;
const GAIN = 40;

/** The test video: the photo's frontal face (cropped), on grey, moving and tilting. */
function makeVideo(): string {
  const out = join(mkdtempSync(join(tmpdir(), 'face-')), 'face.y4m');
  const filter = [
    `[0:v]crop=360:400:600:220,scale=126:140,format=rgba,rotate=a='${AMP_ROLL}*sin(2*PI*t/16)':c=0x808080:ow=190:oh=190[f]`,
    `[1:v][f]overlay=x='65+${AMP_X}*sin(2*PI*t/12)':y=25:shortest=1,format=yuv420p`,
  ].join(';');
  execFileSync('ffmpeg', ['-v', 'error', '-y', '-loop', '1', '-framerate', '10', '-i', PHOTO, '-f', 'lavfi', '-i', 'color=c=0x808080:s=320x240:r=10', '-filter_complex', filter, '-t', '48', out]);
  return out;
}

const pct = (xs: number[], q: number) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.max(0, Math.round(q * (s.length - 1))))];
};
const range = (xs: number[]) => pct(xs, 0.95) - pct(xs, 0.05);
/** Peak-to-peak of a sampled sinusoid from its interquartile range (robust to a few wild frames): 2A = √2·IQR. */
const sineRange = (xs: number[]) => Math.SQRT2 * (pct(xs, 0.75) - pct(xs, 0.25));
function correlation(a: number[], b: number[]): number {
  const n = a.length;
  const ma = a.reduce((s, x) => s + x, 0) / n, mb = b.reduce((s, x) => s + x, 0) / n;
  let sab = 0, saa = 0, sbb = 0;
  for (let i = 0; i < n; i++) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) ** 2;
    sbb += (b[i] - mb) ** 2;
  }
  return sab / Math.sqrt(saa * sbb);
}

const ready = (page: Page) => editorReady(page);

test('the head follows a real face on the fake camera, with secondary motion, recorded as ordinary tracks', async ({}, testInfo) => {
  test.setTimeout(600_000);
  const video = makeVideo();
  const base = testInfo.project.use.launchOptions!;
  const browser = await chromium.launch({ ...base, args: [...(base.args ?? []), '--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-video-capture=${video}`] });
  try {
    const context = await browser.newContext({ baseURL: testInfo.project.use.baseURL, viewport: { width: 1280, height: 860 }, acceptDownloads: true });
    await context.grantPermissions(['camera']);
    const page = await context.newPage();
    const errors = watchErrors(page);
    page.on('console', (m) => m.type() === 'warning' && console.log(`[page warning] ${m.text()}`));
    // Every model file comes from the app itself.
    const modelRequests: string[] = [];
    page.on('request', (r) => /model|\.bin$/.test(r.url()) && modelRequests.push(r.url()));
    await page.goto('./?example=bunny');
    await ready(page);
    await page.getByRole('radio', { name: 'Perform' }).click();

    await page.getByRole('button', { name: 'Face performance' }).click();
    const panel = page.getByRole('region', { name: 'Face performance' });
    // Default bindings from the handle names; gains for the test.
    await expect(panel.getByLabel('Face drives head', { exact: true })).toHaveValue('position');
    await expect(panel.getByLabel('Face drives head-tilt')).toHaveValue('tilt');
    await panel.getByLabel('Gain X').fill(String(GAIN));
    await panel.getByLabel('Gain Y').fill(String(GAIN));
    await panel.getByRole('button', { name: 'Start camera' }).click();
    await expect(panel.getByRole('status', { name: 'Camera on' })).toBeVisible({ timeout: 120_000 });
    await page.waitForFunction(() => (window.__face?.samples().filter((s) => s.raw).length ?? 0) >= 5, undefined, { timeout: 180_000 });

    // Record a take while the face moves; meanwhile poll the running simulation.
    await page.getByRole('button', { name: 'Record', exact: true }).click();
    const t0 = Date.now();
    const polled: { head: number[]; tilt: number[]; ear: number }[] = [];
    // At least 24 s (two periods of the sideways motion) and 24 tracked frames: a loaded machine without a GPU can track slowly.
    const trackedNow = () => page.evaluate(() => window.__face!.samples().filter((s) => s.raw).length);
    const before = await trackedNow();
    while (Date.now() - t0 < 24_000 || ((await trackedNow()) - before < 24 && Date.now() - t0 < 200_000)) {
      polled.push(
        await page.evaluate(() => {
          const sm = window.__sm!;
          let ear = 0;
          for (const id of ['ear-left-04', 'ear-right-04']) {
            const h = sm.handle(id), r = sm.reference(id);
            if (h && r) ear = Math.max(ear, Math.hypot(h[0] - r[0], h[1] - r[1]));
          }
          return { head: sm.handle('head')!.slice(0, 2), tilt: sm.handle('head-tilt')!.slice(0, 2), ear };
        }),
      );
      await page.waitForTimeout(100);
    }
    // The mouse keeps working on another handle meanwhile: drag the body while the face drives the head.
    const body0 = (await page.evaluate(() => window.__sm!.handle('body-control')))!;
    const [bx, by] = (await page.evaluate(() => window.__sm!.handleClient('body-control')))!;
    const samplesBefore = await trackedNow();
    await page.mouse.move(bx, by);
    await page.mouse.down();
    for (let i = 1; i <= 10; i++) await page.mouse.move(bx + 6 * i, by);
    await page.waitForFunction((n) => window.__face!.samples().filter((s) => s.raw).length >= n + 2, samplesBefore, { timeout: 120_000 });
    const held = await page.evaluate(() => window.__sm!.held().map((h) => h.id).sort());
    const body1 = (await page.evaluate(() => window.__sm!.handle('body-control')))!;
    await page.mouse.up();
    expect(held).toEqual(['body-control', 'head', 'head-tilt']);
    expect(body1[0] - body0[0]).toBeGreaterThan(40);
    // A face-driven handle cannot be grabbed by the mouse.
    const [hx, hy] = (await page.evaluate(() => window.__sm!.handleClient('head')))!;
    await page.mouse.move(hx, hy);
    await page.mouse.down();
    await page.mouse.move(hx + 30, hy + 30);
    await page.waitForTimeout(200);
    // Grabbed, it would sit under the pointer; the face still has it.
    const head = (await page.evaluate(() => window.__sm!.handleClient('head')))!;
    expect(Math.hypot(head[0] - hx - 30, head[1] - hy - 30)).toBeGreaterThan(10);
    expect(await page.evaluate(() => window.__sm!.held().filter((h) => h.id === 'body-control').length)).toBe(0);
    await page.mouse.up();
    await page.getByRole('button', { name: 'Stop recording' }).click();
    await page.keyboard.press('u');
    await expect(page.getByRole('status', { name: 'Frame timing' })).toContainText('face tracking', { timeout: 10_000 });

    const samples = (await page.evaluate(() => window.__face!.samples())) as FaceSample[];
    const state = await page.evaluate(() => window.__face!.state());
    const seen = samples;
    const tracked = seen.filter((s) => s.raw && s.filtered && s.targets.head);
    const ms = seen.filter((s) => !s.detected).map((s) => s.ms);
    const det = seen.filter((s) => s.detected).map((s) => s.ms);
    console.log(`face tracker (${state.backend}): ${tracked.length}/${seen.length} frames with a face; landmarks in the tracked box: median ${pct(ms, 0.5).toFixed(1)} ms, p95 ${pct(ms, 0.95).toFixed(1)} ms; with the detector (${det.length} frames): median ${pct(det, 0.5).toFixed(1)} ms`);
    expect(tracked.length / seen.length).toBeGreaterThan(0.6);
    expect(tracked.length).toBeGreaterThan(20);

    // Accuracy against the known path: the raw pose spans the video's motion.
    const rawX = tracked.map((s) => s.raw!.x);
    const rawRoll = tracked.map((s) => s.raw!.roll);
    const eyes = pct(tracked.map((s) => s.raw!.eyeDistance), 0.5);
    console.log(`face path: x range ${range(rawX).toFixed(1)} px (video: ${2 * AMP_X} px less the ends' share), roll range ${range(rawRoll).toFixed(3)} rad, from the interquartile range ${sineRange(rawRoll).toFixed(3)} rad (video: ${2 * AMP_ROLL}), eye distance ${eyes.toFixed(1)} px`);
    expect(range(rawX)).toBeGreaterThan(2 * AMP_X * 0.7);
    expect(range(rawX)).toBeLessThan(2 * AMP_X * 1.25);
    expect(sineRange(rawRoll)).toBeGreaterThan(2 * AMP_ROLL * 0.6);
    expect(sineRange(rawRoll)).toBeLessThan(2 * AMP_ROLL * 1.4);

    // The head handle follows, mirrored, with the gain's amplitude (eye distances × gain).
    const headX = tracked.map((s) => s.targets.head[0]);
    expect(correlation(tracked.map((s) => s.filtered!.x), headX)).toBeLessThan(-0.99);
    const expected = (GAIN * range(rawX)) / eyes;
    expect(range(headX)).toBeGreaterThan(expected * 0.6);
    expect(range(headX)).toBeLessThan(expected * 1.3);
    // The tilt handle turns about the head handle with the (mirrored) roll.
    const angle = tracked.map((s) => Math.atan2(s.targets['head-tilt'][0] - s.targets.head[0], -(s.targets['head-tilt'][1] - s.targets.head[1])));
    expect(correlation(tracked.map((s) => s.filtered!.roll), angle)).toBeLessThan(-0.9);
    expect(range(angle)).toBeGreaterThan(2 * AMP_ROLL * 0.5);

    // The running simulation's handle moved that much too, and the ears swung.
    const simX = polled.map((p) => p.head[0]);
    console.log(`simulation: head x range ${range(simX).toFixed(1)} px (targets ${range(headX).toFixed(1)} px), ears up to ${Math.max(...polled.map((p) => p.ear)).toFixed(1)} px from their references`);
    expect(range(simX)).toBeGreaterThan(expected * 0.5);
    expect(Math.max(...polled.map((p) => p.ear))).toBeGreaterThan(4);

    // Closing the panel stops the camera and lets go of the handles.
    await page.evaluate(() => ((window as unknown as { __stream: MediaStream }).__stream = window.__face!.controller().video.srcObject as MediaStream));
    await panel.getByRole('button', { name: 'Close face panel' }).click();
    await expect(page.getByRole('status', { name: 'Camera on' })).toHaveCount(0);
    expect(await page.evaluate(() => (window as unknown as { __stream: MediaStream }).__stream.getVideoTracks().map((t) => t.readyState))).toEqual(['ended']);
    expect(await page.evaluate(() => window.__sm!.held().map((h) => h.id))).toEqual([]);

    // The take: ordinary tracks for both head handles, moving like the face; it exports with the camera off.
    const row = page.getByRole('listitem', { name: /^Take / }).first();
    await expect(row).toBeVisible();
    const [download] = await Promise.all([page.waitForEvent('download'), row.getByRole('button', { name: 'Save take file' }).click()]);
    const take = JSON.parse(readFileSync((await download.path())!, 'utf8')) as Take;
    expect(take.controls).toEqual(expect.arrayContaining(['head', 'head-tilt']));
    const hi = take.controls.indexOf('head');
    const takeX = take.frames.map((f) => f.find((h) => h[0] === hi)?.[1]).filter((x): x is number => x !== undefined);
    expect(takeX.length).toBeGreaterThan(take.frames.length * 0.8);
    expect(range(takeX)).toBeGreaterThan(expected * 0.5);
    await row.getByRole('button', { name: 'Export video' }).click();
    const link = page.getByRole('link', { name: 'Download export' });
    await expect(link).toBeVisible({ timeout: 180_000 });
    expect(Number(await link.getAttribute('data-frames'))).toBeGreaterThan(24);

    expect(modelRequests.length).toBeGreaterThan(0);
    for (const u of modelRequests) expect(new URL(u).origin).toBe(new URL(page.url()).origin);
    expect(errors).toEqual([]);
    await context.close();
  } finally {
    await browser.close();
  }
});

/** A still of the same face: turned by `angle` (radians, clockwise) with its centre at (160 + dx, 120) on 320×240 grey. */
function still(angle: number, dx: number): string {
  const out = join(mkdtempSync(join(tmpdir(), 'face-still-')), 'still.png');
  const filter = `[0:v]crop=360:400:600:220,scale=126:140,format=rgba,rotate=a=${angle}:c=0x808080:ow=190:oh=190[f];[1:v][f]overlay=x=${65 + dx}:y=25`;
  execFileSync('ffmpeg', ['-v', 'error', '-y', '-i', PHOTO, '-f', 'lavfi', '-i', 'color=c=0x808080:s=320x240', '-filter_complex', filter, '-frames:v', '1', out]);
  return `data:image/png;base64,${readFileSync(out).toString('base64')}`;
}

test('face tracker speed and accuracy per configuration (printed; the default must be accurate)', async ({ page }) => {
  test.setTimeout(600_000);
  const images = { base: still(0, 0), left: still(-0.25, 0), right: still(0.25, 0), shifted: still(0, 40) };
  await page.goto('./?example=bunny');
  await ready(page);
  await page.getByRole('button', { name: 'Face performance' }).click();
  const configs = [
    { backend: 'cpu', landmarks: 'tiny' },
    { backend: 'cpu', landmarks: 'full' },
    { backend: 'webgl', landmarks: 'tiny' },
  ] as const;
  const rows: { name: string; detectMs: number; trackMs: number; rollError: number; shiftError: number }[] = [];
  for (const config of configs) {
    const r = await page.evaluate(
      async ({ config, images }) => {
        const tracker = await window.__face!.tracker(config);
        const load = async (src: string) => {
          const img = new Image();
          img.src = src;
          await img.decode();
          return img;
        };
        const poses: Record<string, { x: number; roll: number }> = {};
        let detectMs = 0;
        const tracked: number[] = [];
        for (const [name, src] of Object.entries(images)) {
          const img = await load(src);
          tracker.reset();
          const first = await tracker.track(img);
          if (!first.pose) throw new Error(`${config.backend}/${config.landmarks}: no face in the ${name} still`);
          detectMs = Math.max(detectMs, first.ms);
          let last = first;
          for (let i = 0; i < 3; i++) {
            last = await tracker.track(img);
            tracked.push(last.ms);
          }
          poses[name] = last.pose ?? first.pose;
        }
        tracked.sort((a, b) => a - b);
        return {
          name: `${tracker.backend}/${tracker.landmarks}`,
          detectMs,
          trackMs: tracked[tracked.length >> 1],
          rollError: (Math.abs(poses.right.roll - poses.base.roll - 0.25) + Math.abs(poses.left.roll - poses.base.roll + 0.25)) / 2,
          shiftError: Math.abs(poses.shifted.x - poses.base.x - 40),
        };
      },
      { config, images },
    );
    rows.push(r);
    console.log(`face tracker ${r.name}: detector + landmarks ${r.detectMs.toFixed(0)} ms, landmarks in the tracked box ${r.trackMs.toFixed(0)} ms (median); roll error ${r.rollError.toFixed(3)} rad for ±0.25 rad turns, shift error ${r.shiftError.toFixed(1)} px for a 40 px move`);
  }
  const def = rows[0];
  expect(def.rollError).toBeLessThan(0.08);
  expect(def.shiftError).toBeLessThan(6);
});
