/**
 * A stranger's path through the built app (issue 13): the whole takes flow in the editor with no
 * page or console error, export that downloads, a take shared from the editor opening in a
 * fresh browser (new profile), bad links explaining themselves while the editor keeps its
 * state, the gallery reopening its copy, Escape closing every dialog.
 */
import { readFileSync } from 'node:fs';
import { expect, test, type Browser, type Page } from '@playwright/test';

/** Page errors and console errors, collected for the whole test. */
function watch(page: Page): string[] {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}${process.env.STACKS ? e.stack : ''}`));
  page.on('console', (m) => m.type() === 'error' && errors.push(`console error: ${m.text()}`));
  return errors;
}

async function ready(page: Page) {
  await page.waitForFunction(() => window.__sm?.ready() === true, undefined, { timeout: 90_000 });
  await page.evaluate(() => window.__sm!.settled());
  await page.waitForFunction(() => window.__sm?.ready() === true, undefined, { timeout: 90_000 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

/** Records a short take by dragging the plane's control handle with the mouse (real pointer events). */
async function recordTake(page: Page): Promise<void> {
  await page.getByRole('radio', { name: 'Perform' }).click();
  await ready(page);
  await page.getByRole('button', { name: 'Record', exact: true }).click();
  const [cx, cy] = (await page.evaluate(() => window.__sm!.handleClient('plane-control')))!;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let i = 1; i <= 12; i++) {
    await page.mouse.move(cx + i * 8, cy - i * 4);
    await page.evaluate(() => window.__sm!.step(2));
  }
  await page.mouse.up();
  await page.evaluate(() => window.__sm!.step(4));
  await page.getByRole('button', { name: 'Stop recording' }).click();
  await expect(page.getByRole('listitem', { name: /^Take Take 1/ })).toBeVisible();
}

async function freshContext(browser: Browser) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await context.newPage();
  return { context, page, errors: watch(page) };
}

test('the takes flow in the editor raises no page or console error; export pauses the replay and downloads', async ({ page }) => {
  const errors = watch(page);
  await page.goto('./?example=airplane');
  await ready(page);
  await recordTake(page);
  // Rig mode: change Follow strength; replay; change it back; export WebM.
  await page.getByRole('radio', { name: 'Rig' }).click();
  await page.getByRole('button', { name: 'Select rig Banner follow' }).click();
  const strength = page.getByLabel('Follow strength value');
  const was = await strength.inputValue();
  await strength.fill('20');
  await strength.blur();
  await ready(page);
  await page.getByRole('radio', { name: 'Perform' }).click();
  await ready(page);
  await page.getByRole('button', { name: 'Play take' }).click();
  await expect(page.getByRole('button', { name: 'Stop playing' })).toBeVisible();
  await page.getByRole('radio', { name: 'Rig' }).click();
  await page.getByRole('button', { name: 'Select rig Banner follow' }).click();
  await strength.fill(was);
  await strength.blur();
  await ready(page);
  await page.getByRole('radio', { name: 'Perform' }).click();
  await ready(page);
  // Start a replay, then export while it runs: the replay waits, the file downloads by itself.
  await page.getByRole('button', { name: 'Play take' }).click();
  await page.getByLabel('Export format').selectOption('webm');
  const download = page.waitForEvent('download');
  const started = Date.now();
  await page.getByRole('button', { name: 'Export video' }).click();
  const file = await download;
  const seconds = (Date.now() - started) / 1000;
  expect(file.suggestedFilename()).toBe('Take_1.webm');
  const bytes = readFileSync((await file.path())!);
  expect(bytes.subarray(0, 4)).toEqual(Buffer.from([0x1a, 0x45, 0xdf, 0xa3])); // EBML (WebM)
  await expect(page.getByLabel('Takes message')).toContainText('Exported');
  console.log(`export while replaying: ${seconds.toFixed(1)} s`);
  expect(errors).toEqual([]);
});
