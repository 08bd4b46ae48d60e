/**
 * Installable and offline (docs/offline.md): after one visit the app opens, performs, records and
 * exports with the network off, cross-origin isolated as online; a new version waits for the
 * next visit with a visible notice, and restarting into it keeps the autosaved work.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { editorReady } from './helpers/app';

const DIST = join(new URL('..', import.meta.url).pathname, process.env.E2E_DIST || 'dist');

function watchErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => m.type() === 'error' && errors.push(`${m.text()} (${m.location().url})`));
  return errors;
}

const ready = (page: Page) => editorReady(page);

/** First visit: the app loads and its service worker has precached everything. */
async function firstVisit(page: Page) {
  await page.goto('./?example=airplane');
  await ready(page);
  await page.waitForURL(/project=/);
  await page.waitForFunction(() => navigator.serviceWorker.controller !== null, undefined, { timeout: 60_000 });
}

test('after one visit the app opens, performs, records and exports with the network off', async ({ page, context }) => {
  test.setTimeout(240_000);
  const errors = watchErrors(page);
  await firstVisit(page);
  const manifest = await page.evaluate(async () => (await fetch(document.querySelector<HTMLLinkElement>('link[rel=manifest]')!.href)).json());
  expect(manifest.icons.map((i: { sizes: string }) => i.sizes)).toEqual(expect.arrayContaining(['192x192', '512x512']));

  await context.setOffline(true);
  // The network is really off for the page: a file that is not precached cannot be had.
  expect(await page.evaluate(() => fetch('https://example.com/').then(() => 'online', () => 'offline'))).toBe('offline');
  await page.reload();
  await ready(page);
  expect(await page.evaluate(() => crossOriginIsolated)).toBe(true);
  expect(await page.evaluate(() => window.__sm!.doc()!.name)).toBe('Airplane with a banner');

  // Perform and record: drag the plane while recording.
  await page.getByRole('radio', { name: 'Perform' }).click();
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const rest = (await page.evaluate(() => window.__sm!.handle('plane-control')))!;
  const [cx, cy] = (await page.evaluate(() => window.__sm!.handleClient('plane-control')))!;
  await page.getByRole('button', { name: 'Record', exact: true }).click();
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let i = 1; i <= 20; i++) {
    await page.mouse.move(cx + 6 * i, cy + 2 * i);
    await page.waitForTimeout(40);
  }
  const moved = (await page.evaluate(() => window.__sm!.handle('plane-control')))!;
  expect(moved[0] - rest[0]).toBeGreaterThan(60);
  await page.mouse.up();
  await page.waitForTimeout(300);
  await page.getByRole('button', { name: 'Stop recording' }).click();
  const row = page.getByRole('listitem', { name: /^Take / }).first();
  await expect(row).toBeVisible();

  // Export it (WebM) offline.
  await row.getByRole('button', { name: 'Export video' }).click();
  const link = page.getByRole('link', { name: 'Download export' });
  await expect(link).toBeVisible({ timeout: 120_000 });
  expect(Number(await link.getAttribute('data-frames'))).toBeGreaterThan(5);
  const bytes = await page.evaluate(async () => (await (await fetch(document.querySelector<HTMLAnchorElement>('a[aria-label="Download export"]')!.href)).blob()).size);
  expect(bytes).toBeGreaterThan(1000);

  // Another scene of the gallery opens offline too.
  await page.getByRole('button', { name: 'Gallery' }).click();
  await page.locator('[data-example=ghost]').click();
  await page.waitForFunction(() => window.__sm?.doc()?.name.includes('Ghost') === true, undefined, { timeout: 60_000 });
  await ready(page);
  // The one failed load allowed is the probe above that showed the network was off.
  expect(errors.filter((e) => !e.includes('(https://example.com/)'))).toEqual([]);
  expect(errors).toHaveLength(1);
});

test('a new version waits for the next visit with a notice; restarting into it keeps autosaved work', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchErrors(page);
  const swPath = join(DIST, 'sw.js');
  const original = readFileSync(swPath, 'utf8');
  try {
    await firstVisit(page);
    const v1 = await page.evaluate(() => localStorage.getItem('secondary-motion:app-version'));
    expect(v1).toMatch(/^\d+\.\d+\.\d+\+[0-9a-f]{12}$/);
    // Work that must survive: rename the character (autosaved).
    await page.getByLabel('Character name').fill('Kept across the update');
    await page.getByLabel('Character name').blur();
    await page.evaluate(() => window.__sm!.saved());
    // A new build is deployed (same files, another version), and the browser looks for updates.
    writeFileSync(swPath, original.replace(/const VERSION = "([^"]+)";/, 'const VERSION = "$1-next";'));
    await page.evaluate(async () => (await navigator.serviceWorker.getRegistration())!.update());
    await expect(page.getByRole('status', { name: 'Update ready' })).toBeVisible({ timeout: 60_000 });
    // Still the old version until the next visit.
    expect(await page.evaluate(() => window.__sm!.doc()!.name)).toBe('Kept across the update');
    await Promise.all([page.waitForEvent('load'), page.getByRole('button', { name: 'Restart now' }).click()]);
    await ready(page);
    await expect(page.getByRole('status', { name: 'App updated' })).toBeVisible({ timeout: 30_000 });
    expect(await page.evaluate(() => localStorage.getItem('secondary-motion:app-version'))).toBe(`${v1}-next`);
    expect(await page.evaluate(() => window.__sm!.doc()!.name)).toBe('Kept across the update');
  } finally {
    writeFileSync(swPath, original);
  }
  expect(errors).toEqual([]);
});
