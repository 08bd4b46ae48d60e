/**
 * Live output (live.html) with two pages in one browser: the editor's Live button opens the
 * output page; a drag in the editor moves the character there (pixels on a chroma-key green),
 * and the latency from the editor drawing a frame to the output page drawing it is printed.
 */
import { expect, test, type Page } from '@playwright/test';
import { decode } from 'fast-png';

const GREEN = (r: number, g: number, b: number) => g > 200 && r < 60 && b < 60;

/** Centroid and count of the pixels that are not the chroma-key green, in page pixels. */
async function figure(page: Page): Promise<{ x: number; y: number; n: number }> {
  const png = decode(await page.screenshot({ clip: { x: 0, y: 0, width: 960, height: 640 } }));
  const ch = png.channels;
  let sx = 0, sy = 0, n = 0;
  for (let y = 0; y < png.height; y += 2)
    for (let x = 0; x < png.width; x += 2) {
      const i = (y * png.width + x) * ch;
      if (!GREEN(png.data[i], png.data[i + 1], png.data[i + 2])) {
        sx += x;
        sy += y;
        n++;
      }
    }
  return { x: sx / n, y: sy / n, n };
}

test('a drag in the editor moves the character in the live output page', async ({ page, context }) => {
  const errors: string[] = [];
  const watch = (p: Page) => {
    p.on('pageerror', (e) => errors.push(`${p.url()}: ${e.message}`));
    p.on('console', (m) => m.type() === 'error' && errors.push(`${p.url()}: ${m.text()}`));
  };
  watch(page);
  await page.goto('./?example=airplane');
  await page.waitForFunction(() => window.__sm?.ready() === true, undefined, { timeout: 90_000 });
  await page.getByRole('radio', { name: 'Perform' }).click();
  await page.getByRole('button', { name: 'Live window settings' }).click();
  await page.getByLabel('Live output size').selectOption('960x640');
  await page.getByLabel('Live output background').selectOption('green');
  const [live] = await Promise.all([context.waitForEvent('page'), page.getByRole('button', { name: 'Live output' }).click()]);
  watch(live);
  await live.setViewportSize({ width: 1000, height: 700 });
  expect(live.url()).toContain('live.html?size=960x640&bg=green');
  await live.waitForFunction(() => window.__live?.ready() === true && window.__live.frames() > 10, undefined, { timeout: 60_000 });

  const before = await figure(live);
  expect(before.n).toBeGreaterThan(500); // the airplane is drawn, the rest is green
  const rest = (await page.evaluate(() => window.__sm!.handle('plane-control')))!;
  const restLive = (await live.evaluate(([x, y]) => window.__live!.characterToClient(x, y), [rest[0], rest[1]] as const))!;
  // Only the character: its document's sky backdrop is not drawn, the page is green there.
  const corner = (await live.evaluate(() => window.__live!.pixelAt(5, 5)))!;
  expect(corner[3]).toBe(0); // transparent canvas over the green page

  // Drag the plane 220 px right and 90 px down in the editor, and hold it there.
  const [cx, cy] = (await page.evaluate(() => window.__sm!.handleClient('plane-control')))!;
  const scale = await page.evaluate(([x, y]) => {
    const a = window.__sm!.characterToClient(x, y)!;
    const b = window.__sm!.characterToClient(x + 100, y)!;
    return (b[0] - a[0]) / 100;
  }, [rest[0], rest[1]] as const);
  const [dx, dy] = [220, 90];
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let i = 1; i <= 12; i++) await page.mouse.move(cx + (dx * scale * i) / 12, cy + (dy * scale * i) / 12);
  await page.waitForTimeout(600);
  const held = (await page.evaluate(() => window.__sm!.handle('plane-control')))!;
  expect(held[0] - rest[0]).toBeGreaterThan(dx * 0.9);
  const after = await figure(live);
  await page.mouse.up();

  // The whole figure moved right and down; the plane body is now where the handle went.
  expect(after.x - before.x).toBeGreaterThan(dx * 0.4);
  expect(after.y - before.y).toBeGreaterThan(dy * 0.4);
  const heldLive = (await live.evaluate(([x, y]) => window.__live!.characterToClient(x, y), [held[0], held[1]] as const))!;
  const atHandle = (await live.evaluate(([x, y]) => window.__live!.pixelAt(x, y), heldLive))!;
  expect(atHandle[3]).toBeGreaterThan(200);
  expect(Math.hypot(heldLive[0] - restLive[0] - dx, heldLive[1] - restLive[1] - dy)).toBeLessThan(dx * 0.1);

  // Latency while the editor runs on its own (no screenshots stalling either page).
  await live.evaluate(() => window.__live!.resetLatency());
  await page.waitForTimeout(3000);
  // A loaded machine draws fewer frames in those 3 s: wait (bounded) until enough were measured.
  await live.waitForFunction(() => window.__live!.latency().n > 10, undefined, { timeout: 30_000 });
  const lat = await live.evaluate(() => window.__live!.latency());
  console.log(`live output latency (editor drew → output drew): median ${lat.median.toFixed(2)} ms, p95 ${lat.p95.toFixed(2)} ms, max ${lat.max.toFixed(2)} ms over ${lat.n} frames (one frame at 60 Hz: 16.67 ms)`);
  expect(lat.n).toBeGreaterThan(10);
  expect(errors).toEqual([]);
});
