/**
 * Meshes and weights are computed in the worker once, then cached: a reload reuses them.
 */
import { expect, test } from '@playwright/test';

test('a reload reuses the cached meshes and weights', async ({ page }) => {
  await page.goto('./?example=ghost');
  await page.waitForFunction(() => window.__sm?.ready() === true, undefined, { timeout: 90_000 });
  const first = (await page.evaluate(() => window.__sm!.timings()))!;
  expect(Object.keys(first).length).toBeGreaterThanOrEqual(3);
  for (const [id, t] of Object.entries(first)) {
    expect(t.cached, id).toBe(false);
    expect(t.vertices, id).toBeGreaterThan(3);
  }
  const bounds = await page.evaluate(() => window.__sm!.layerBounds('body'));
  await page.reload();
  await page.waitForFunction(() => window.__sm?.ready() === true, undefined, { timeout: 90_000 });
  const second = (await page.evaluate(() => window.__sm!.timings()))!;
  for (const [id, t] of Object.entries(second)) {
    expect(t.cached, id).toBe(true);
    expect(t.vertices, id).toBe(first[id].vertices);
  }
  // The cached geometry is the same geometry.
  expect(await page.evaluate(() => window.__sm!.layerBounds('body'))).toEqual(bounds);
});
