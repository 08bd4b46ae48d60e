/**
 * The stage in a real browser: WebGL draws the character where it should be, and a real mouse
 * drag on a control handle moves the character and its attached children by the drag.
 */
import { expect, test, type Page } from '@playwright/test';

async function openExample(page: Page, name: string) {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`./?example=${name}&preserve`);
  await page.waitForFunction(() => window.__sm?.ready() === true, undefined, { timeout: 90_000 });
  expect(errors).toEqual([]);
}

test('the airplane draws with WebGL at the expected places', async ({ page }) => {
  await openExample(page, 'airplane');
  expect(await page.evaluate(() => window.__sm!.rendererName())).toBe('webgl');
  const ids = await page.evaluate(() => window.__sm!.layerIds());
  expect(ids).toEqual(expect.arrayContaining(['plane', 'propeller', 'banner']));
  // Hide the handle overlay so pixels show artwork only.
  await page.getByLabel('Show handles').uncheck();
  // A point high in the sky shows the document's background colour; the plane's body (its
  // control handle sits on the fuselage) shows artwork, clearly not the sky.
  const bg = await page.evaluate(async () => {
    const doc = await (await fetch('examples/airplane/character.json')).json();
    const hex = parseInt(doc.background.slice(1), 16);
    return [(hex >> 16) & 255, (hex >> 8) & 255, hex & 255];
  });
  const [sx, sy] = (await page.evaluate(() => window.__sm!.characterToClient(480, 20)))!;
  const sky = (await page.evaluate(([x, y]) => window.__sm!.pixelAt(x, y), [sx, sy]))!;
  for (let i = 0; i < 3; i++) expect(Math.abs(sky[i] - bg[i]), `sky channel ${i}`).toBeLessThanOrEqual(3);
  const [cx, cy] = (await page.evaluate(() => window.__sm!.handleClient('plane-control')))!;
  const onPlane = (await page.evaluate(([x, y]) => window.__sm!.pixelAt(x, y), [cx, cy]))!;
  const diff = Math.abs(onPlane[0] - bg[0]) + Math.abs(onPlane[1] - bg[1]) + Math.abs(onPlane[2] - bg[2]);
  expect(diff).toBeGreaterThan(60);
});

test('dragging the control handle moves the plane and its attached children', async ({ page }) => {
  await openExample(page, 'airplane');
  const before = await page.evaluate(() => ({
    plane: window.__sm!.layerBounds('plane')!,
    propeller: window.__sm!.layerBounds('propeller')!,
    pilot: window.__sm!.layerBounds('pilot')!,
    hinge: window.__sm!.handle('banner-hinge')!,
  }));
  const [cx, cy] = (await page.evaluate(() => window.__sm!.handleClient('plane-control')))!;
  const scale = await page.evaluate(() => {
    const a = window.__sm!.characterToClient(0, 0)!;
    const b = window.__sm!.characterToClient(100, 0)!;
    return (b[0] - a[0]) / 100;
  });
  // Drag by (-120, +80) character px, in screen px.
  const dx = -120 * scale, dy = 80 * scale;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let i = 1; i <= 10; i++) await page.mouse.move(cx + (dx * i) / 10, cy + (dy * i) / 10);
  await page.waitForTimeout(400);
  const during = await page.evaluate(() => ({
    plane: window.__sm!.layerBounds('plane')!,
    propeller: window.__sm!.layerBounds('propeller')!,
    pilot: window.__sm!.layerBounds('pilot')!,
    hinge: window.__sm!.handle('banner-hinge')!,
  }));
  await page.mouse.up();
  for (const id of ['plane', 'propeller', 'pilot'] as const) {
    expect(during[id][0] - before[id][0], `${id} x`).toBeCloseTo(-120, 0);
    expect(during[id][1] - before[id][1], `${id} y`).toBeCloseTo(80, 0);
  }
  expect(during.hinge[0] - before.hinge[0]).toBeCloseTo(-120, 0);
  expect(during.hinge[1] - before.hinge[1]).toBeCloseTo(80, 0);
  // The pixels moved too: the plane's new centre is opaque.
  await page.getByLabel('Show handles').uncheck();
  const [nx, ny] = (await page.evaluate(() => window.__sm!.handleClient('plane-control')))!;
  expect(Math.hypot(nx - (cx + dx), ny - (cy + dy))).toBeLessThan(3);
  const px = (await page.evaluate(([x, y]) => window.__sm!.pixelAt(x, y), [nx, ny]))!;
  const sky = (await page.evaluate(([x, y]) => window.__sm!.pixelAt(x, y), [cx, cy]))!;
  // Where the plane was is sky now, and the plane is drawn where it went.
  expect(Math.abs(px[0] - sky[0]) + Math.abs(px[1] - sky[1]) + Math.abs(px[2] - sky[2])).toBeGreaterThan(60);
});
