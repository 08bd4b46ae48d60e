/**
 * The gallery: a thumbnail per scene, drawn by the app from the scene's layers, with its rigs and
 * parameters; opening one loads it ready to perform.
 */
import { expect, test } from '@playwright/test';

test('the gallery shows every scene with its rigs and opens one ready to perform', async ({ page }) => {
  await page.goto('./?example=airplane');
  await page.waitForFunction(() => window.__sm?.ready() === true, undefined, { timeout: 90_000 });
  const index = (await page.evaluate(async () => (await fetch('examples/index.json')).json())) as { name: string; title: string; figure: string }[];
  expect(index.length).toBeGreaterThanOrEqual(14);
  await page.getByRole('button', { name: 'Gallery' }).click();
  const dialog = page.getByRole('dialog', { name: 'Gallery' });
  await expect(dialog).toBeVisible();
  await expect(dialog.locator('.gallery-card')).toHaveCount(index.length);
  // Every thumbnail is drawn (an image with real content, not a blank canvas).
  await expect(dialog.locator('.gallery-card img')).toHaveCount(index.length, { timeout: 60_000 });
  const blank = await dialog.locator('.gallery-card img').evaluateAll((imgs) =>
    imgs.filter((img) => {
      const c = document.createElement('canvas');
      const el = img as HTMLImageElement;
      c.width = el.naturalWidth;
      c.height = el.naturalHeight;
      const ctx = c.getContext('2d')!;
      ctx.drawImage(el, 0, 0);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      const colours = new Set<number>();
      for (let i = 0; i < d.length; i += 4 * 97) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      return colours.size < 4;
    }).length,
  );
  expect(blank).toBe(0);
  // Captions name the paper's parameters, e.g. the airplane's follow rig.
  const airplane = dialog.locator('.gallery-card', { has: page.locator('[data-example="airplane"]') });
  await expect(airplane).toContainText('Follow rig: Stretchiness 80, Follow strength 100');
  const ghost = dialog.locator('.gallery-card', { has: page.locator('[data-example="ghost"]') });
  await expect(ghost).toContainText('Rest pose rig (lattice): Stretchiness 97, Rest strength 22');
  // Open the snowman: it loads, with its rope rig, ready to drag.
  await dialog.locator('[data-example="snowman"]').click();
  await expect(dialog).toBeHidden();
  await page.waitForFunction(() => window.__sm?.ready() === true && window.__sm!.layerIds().includes('scarf'), undefined, { timeout: 90_000 });
  expect(await page.evaluate(() => window.__sm!.handle('body-control'))).not.toBeNull();
});
