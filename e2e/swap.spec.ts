/**
 * Swap sets and triggers in the browser (the blink example, docs/swaps.md): a key swaps the eyes
 * and toggles the sweat drop on the live stage (pixels change and change back); a take recorded
 * with triggers stores them at the frames they showed in, and its frame-exact export shows the
 * same artwork at the same frames as the live stage did.
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { watchErrors } from './helpers/app';
import { exportInPage, openRenderPage } from '../src/automation/perform';

/** A point on the left eye's pupil (open) that the closed eye leaves face-coloured, and one inside the sweat drop. */
const EYE: [number, number] = [438, 292];
const SWEAT: [number, number] = [578, 236];

type Rgba = [number, number, number, number];
const luma = (p: readonly number[]) => 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
/** What the pixel shows: the dark pupil, the blue drop, or the light face/background. */
function kind(p: readonly number[]): 'dark' | 'blue' | 'light' {
  if (luma(p) < 90) return 'dark';
  if (p[2] > p[0] + 40) return 'blue';
  return 'light';
}

type Box = [number, number, number, number];
/** Where a point of a layer at rest (its box `from`) is when the layer's box is `to` (the layers here move nearly rigidly). */
function follow(from: Box, to: Box, p: [number, number]): [number, number] {
  const u = (p[0] - from[0]) / (from[2] - from[0]), v = (p[1] - from[1]) / (from[3] - from[1]);
  return [to[0] + u * (to[2] - to[0]), to[1] + v * (to[3] - to[1])];
}

/** The live stage's pixel at a point of a layer (given at rest, followed to where the layer is now). */
async function pixel(page: Page, at: [number, number], layer?: { id: string; rest: Box }): Promise<Rgba> {
  const now = layer ? ((await page.evaluate((id) => window.__sm!.layerBounds(id), layer.id)) as Box) : null;
  const q = layer && now ? follow(layer.rest, now, at) : at;
  const c = await page.evaluate(([x, y]) => window.__sm!.characterToClient(x, y), q);
  const p = await page.evaluate(([x, y]) => window.__sm!.pixelAt(x, y), c!);
  return p!;
}

test('a key swaps the eyes and toggles the sweat drop; a recorded take replays them at the same frames, in the export too', async ({ page }) => {
  const errors = watchErrors(page);
  await openRenderPage(page, { example: 'blink' });
  expect(await page.evaluate(() => window.__takes!.error())).toBeNull();
  await page.evaluate(() => window.__sm!.pause(true));
  await page.locator('[data-testid="stage"]').click({ position: { x: 5, y: 5 } });

  // Live: B held closes the eyes, let go opens them; S (latched) shows the drop until pressed again.
  expect(kind(await pixel(page, EYE))).toBe('dark');
  expect(kind(await pixel(page, SWEAT))).not.toBe('blue');
  await page.keyboard.down('b');
  expect(kind(await pixel(page, EYE))).toBe('light');
  await page.keyboard.up('b');
  expect(kind(await pixel(page, EYE))).toBe('dark');
  await page.keyboard.press('s');
  expect(kind(await pixel(page, SWEAT))).toBe('blue');
  await page.keyboard.press('s');
  expect(kind(await pixel(page, SWEAT))).not.toBe('blue');

  // Record, stepping frame by frame: the head moves (so the rigs swing) while the keys are used.
  await page.evaluate(() => window.__takes!.record());
  const head = await page.evaluate(() => window.__sm!.handleClient('head'));
  await page.mouse.move(head![0], head![1]);
  await page.mouse.down();
  const eyesRest = (await page.evaluate(() => window.__sm!.layerBounds('eyes'))) as Box;
  const sweatRest = (await page.evaluate(() => window.__sm!.layerBounds('sweat'))) as Box;
  const live: { eye: string; sweat: string }[] = [];
  const look = async () => live.push({ eye: kind(await pixel(page, EYE, { id: 'eyes', rest: eyesRest })), sweat: kind(await pixel(page, SWEAT, { id: 'sweat', rest: sweatRest })) });
  await look(); // frame 0
  for (let f = 1; f < 24; f++) {
    if (f === 6) await page.keyboard.down('b');
    if (f === 11) await page.keyboard.up('b');
    if (f === 15) await page.keyboard.press('s');
    await page.mouse.move(head![0] + f, head![1]);
    await page.evaluate(() => window.__sm!.step(1));
    await look();
  }
  await page.mouse.up();
  const take = await page.evaluate(() => window.__takes!.stop());
  expect(take).not.toBeNull();
  expect(take!.frames).toHaveLength(24);
  expect(take!.triggers).toEqual([[6, 'blink', 'down'], [11, 'blink', 'up'], [15, 'sweat', 'down'], [15, 'sweat', 'up']]);
  expect(live.map((l) => l.eye)).toEqual(live.map((_, f) => (f >= 6 && f < 11 ? 'light' : 'dark')));
  expect(live.map((l) => l.sweat === 'blue')).toEqual(live.map((_, f) => f >= 15));

  // Replays are deterministic (the simulation) and the export draws the same artwork at the same frames.
  const a = await page.evaluate((t) => window.__takes!.replayHashes(t), take!);
  const b = await page.evaluate((t) => window.__takes!.replayHashes(t), take!);
  expect(b).toEqual(a);
  const doc = await page.evaluate(() => window.__takes!.doc());
  const [W, H] = [480, 320];
  const scale = Math.min(W / doc!.size[0], H / doc!.size[1]);
  const file = await exportInPage(page, take!, { format: 'gif', width: W, height: H, fps: 24 });
  expect(file.frames).toBe(24);
  const dir = mkdtempSync(join(tmpdir(), 'swap-'));
  const path = join(dir, 'take.gif');
  writeFileSync(path, file.data);
  const raw = execFileSync('ffmpeg', ['-v', 'error', '-i', path, '-f', 'rawvideo', '-pix_fmt', 'rgb24', '-'], { maxBuffer: 1 << 28 });
  expect(raw.length).toBe(24 * W * H * 3);
  // Where a layer's point lands in frame f of the export (the replay's layer boxes say where the layers are).
  const trace = await page.evaluate((t) => window.__takes!.trace(t), take!);
  const at = (f: number, p: [number, number], id: string, rest: Box) => {
    const q = follow(rest, trace.frames[f].layers[id] as Box, p);
    const x = Math.round(q[0] * scale + (W - doc!.size[0] * scale) / 2);
    const y = Math.round(q[1] * scale + (H - doc!.size[1] * scale) / 2);
    const o = (f * W * H + y * W + x) * 3;
    return [raw[o], raw[o + 1], raw[o + 2]];
  };
  const exported = live.map((_, f) => ({ eye: kind(at(f, EYE, 'eyes', eyesRest)), sweat: kind(at(f, SWEAT, 'sweat', sweatRest)) }));
  // The ears swung: secondary motion ran through the swaps.
  const tip = trace.frames.map((fr) => fr.handles['ear-left-04']);
  expect(Math.hypot(tip[23][0] - tip[0][0], tip[23][1] - tip[0][1])).toBeGreaterThan(5);
  expect(exported.map((e) => e.eye)).toEqual(live.map((l) => l.eye));
  expect(exported.map((e) => e.sweat === 'blue')).toEqual(live.map((l) => l.sweat === 'blue'));
  expect(errors).toEqual([]);
});

test('the editor: Rig mode lists the swap set and adds a latched trigger with its key; Perform mode fires it by key and by button', async ({ page }) => {
  const errors = watchErrors(page);
  const ready = async () => {
    await page.waitForFunction(() => window.__sm?.ready() === true, undefined, { timeout: 90_000 });
    await page.evaluate(() => window.__sm!.settled());
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  };
  await page.goto('./?example=blink&preserve');
  await ready();
  await page.getByRole('radio', { name: 'Rig' }).click();
  await page.getByRole('button', { name: 'Select layer Muzzle' }).click();
  const panel = page.getByRole('region', { name: 'Swap set and triggers' });
  await expect(panel.getByLabel('Alternatives of Muzzle')).toContainText('Mouth open');
  await expect(panel.getByLabel('Triggers of this layer')).toContainText('shows Mouth open (momentary)');
  await panel.getByLabel('Trigger action').selectOption('swap:open');
  await panel.getByLabel('Trigger key').click();
  await page.keyboard.press('k');
  await panel.getByLabel('Trigger mode').selectOption('latched');
  await panel.getByRole('button', { name: 'Add trigger' }).click();
  await expect(panel.getByLabel('Triggers of this layer')).toContainText('K shows Mouth open (latched)');
  // The same key again is refused with a message.
  await panel.getByLabel('Trigger key').click();
  await page.keyboard.press('K');
  await panel.getByRole('button', { name: 'Add trigger' }).click();
  await expect(page.getByText(/the key "K" already fires the trigger "Mouth open"/)).toBeVisible();
  expect((await page.evaluate(() => window.__sm!.doc()))!.triggers!.map((t) => `${t.key}:${t.mode}`)).toEqual(['b:momentary', 'o:momentary', 's:latched', 'k:latched']);

  await page.getByRole('radio', { name: 'Perform' }).click();
  await ready();
  await page.evaluate(() => window.__sm!.pause(true));
  const look = async (layer: string, rest: Box, p: [number, number]) => {
    const now = (await page.evaluate((id) => window.__sm!.layerBounds(id), layer)) as Box;
    const q = follow(rest, now, p);
    const c = await page.evaluate(([x, y]) => window.__sm!.characterToClient(x, y), q);
    return kind((await page.evaluate(([x, y]) => window.__sm!.pixelAt(x, y), c!))!);
  };
  const muzzleRest = (await page.evaluate(() => window.__sm!.layerBounds('muzzle'))) as Box;
  const eyesRest = (await page.evaluate(() => window.__sm!.layerBounds('eyes'))) as Box;
  const MOUTH: [number, number] = [480, 350];
  expect(await look('muzzle', muzzleRest, MOUTH)).toBe('light');
  await page.locator('[data-testid="stage"]').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('k');
  expect(await look('muzzle', muzzleRest, MOUTH)).toBe('dark');
  await page.keyboard.press('k');
  expect(await look('muzzle', muzzleRest, MOUTH)).toBe('light');
  // The on-screen button: held, the eyes close; let go, they open.
  const blink = page.getByRole('group', { name: 'Triggers' }).getByRole('button', { name: /Blink/ });
  await blink.hover();
  await page.mouse.down();
  await expect(blink).toHaveAttribute('aria-pressed', 'true');
  expect(await look('eyes', eyesRest, EYE)).toBe('light');
  await page.mouse.up();
  await expect(blink).toHaveAttribute('aria-pressed', 'false');
  expect(await look('eyes', eyesRest, EYE)).toBe('dark');
  expect(errors).toEqual([]);
});
