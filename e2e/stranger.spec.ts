/**
 * A stranger's path through the built app (issue 13): the whole takes flow in the editor with no
 * page or console error, export that downloads, a take shared from the editor opening in a
 * fresh browser (new profile), bad links explaining themselves while the editor keeps its
 * state, the gallery reopening its copy, Escape closing every dialog.
 */
import { readFileSync } from 'node:fs';
import { expect, test, type Browser, type Page } from '@playwright/test';
import { editorReady } from './helpers/app';

/** Page errors and console errors, collected for the whole test. */
function watch(page: Page): string[] {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}\n${e.stack ?? ''}`));
  page.on('console', (m) => m.type() === 'error' && errors.push(`console error: ${m.text()}`));
  return errors;
}

const ready = (page: Page) => editorReady(page, { again: true, frames: true });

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
  // The export settings and the button are on screen together (not below the fold).
  for (const c of [page.getByLabel('Export format'), page.getByLabel('Export size'), page.getByRole('button', { name: 'Export video' })]) await expect(c).toBeInViewport({ ratio: 1 });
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

test('a link from the editor\'s Copy link plays the take in a fresh browser, as a new project named after it; opening it again finds that project', async ({ page, browser, context }) => {
  const errors = watch(page);
  await context.grantPermissions(['clipboard-read', 'clipboard-write']);
  await page.goto('./?example=airplane');
  await ready(page);
  await recordTake(page);
  await page.getByRole('button', { name: 'Copy link' }).click();
  await expect(page.getByLabel('Takes message')).toContainText('Link copied');
  const url = await page.evaluate(() => navigator.clipboard.readText());
  expect(url).toMatch(/#take=1\.[0-9a-f]{16}\./);
  await expect(page.getByRole('status', { name: 'Link size' })).toHaveCount(0); // the airplane fits

  // Someone else: a new profile, nothing stored.
  const other = await freshContext(browser);
  await other.page.goto(url);
  await ready(other.page);
  await expect(other.page.getByRole('status', { name: 'Message' })).toContainText('Opened the shared take "Take 1" as a new project "Airplane with a banner: Take 1"');
  expect(await other.page.evaluate(() => window.__sm!.doc()!.name)).toBe('Airplane with a banner: Take 1');
  await expect(other.page).toHaveURL(/\?project=p/);
  const row = other.page.getByRole('listitem', { name: /^Take Take 1/ });
  await expect(row).toBeVisible();
  // It plays: the stage shows the take's frames, and they differ from the rest pose.
  await other.page.getByRole('radio', { name: 'Perform' }).click();
  await ready(other.page);
  await other.page.evaluate(() => window.__sm!.pause(true));
  // Pixels where the plane rests: the replay flies it away from there.
  const [rx, ry] = (await other.page.evaluate(() => window.__sm!.handleClient('plane-control')))!;
  const before = await other.page.evaluate(([x, y]) => window.__sm!.pixelAt(x, y), [rx, ry]);
  await row.getByRole('button', { name: 'Play take' }).click();
  await expect(row.getByRole('button', { name: 'Stop playing' })).toBeVisible();
  await expect(row).toContainText(/frame \d+/);
  await expect.poll(() => other.page.evaluate(([x, y]) => window.__sm!.pixelAt(x, y), [rx, ry])).not.toEqual(before);
  await expect(row.getByRole('button', { name: 'Play take' })).toBeVisible({ timeout: 20_000 });
  // The same link again: the same project, no duplicate.
  const first = await other.page.evaluate(() => window.__sm!.projectId());
  await other.page.goto(url);
  await ready(other.page);
  await expect(other.page.getByRole('status', { name: 'Message' })).toContainText('opened here before');
  expect(await other.page.evaluate(() => window.__sm!.projectId())).toBe(first);
  await other.page.getByRole('button', { name: 'Projects' }).click();
  await expect(other.page.getByRole('dialog', { name: 'Projects' }).getByText('Airplane with a banner: Take 1', { exact: true })).toHaveCount(1);
  await other.page.keyboard.press('Escape');
  await expect(other.page.getByRole('dialog', { name: 'Projects' })).toBeHidden();
  expect(other.errors).toEqual([]);
  await other.context.close();
  expect(errors).toEqual([]);
});

test('every bad link shows a clear message in the editor, and the editor keeps its project', async ({ page }) => {
  const errors = watch(page);
  await page.goto('./?example=airplane');
  await ready(page);
  await recordTake(page);
  await page.getByRole('button', { name: 'Copy link' }).click();
  const url = await page.getByLabel('Share link').inputValue();
  const frag = url.split('#')[1];
  const [, checksum, data] = frag.slice('take='.length).split('.');
  const project = await page.evaluate(() => window.__sm!.projectId());
  const doc = await page.evaluate(() => JSON.stringify(window.__sm!.doc()));
  const flip = (c: string) => (c === 'A' ? 'B' : 'A');
  const cases: [string, string, RegExp][] = [
    ['garbage', 'garbage', /not a take link/],
    ['a bogus payload', 'take=hello', /not a take link/],
    ['a truncated link', frag.slice(0, frag.length - 200), /damaged/],
    ['a tampered checksum', `take=1.${checksum.slice(0, -1)}${checksum.at(-1) === '0' ? '1' : '0'}.${data}`, /checksum/],
    ['altered data', `take=1.${checksum}.${data.slice(0, 300)}${flip(data[300])}${data.slice(301)}`, /damaged/],
    ['a wrong version', `take=9.${checksum}.${data}`, /version 9/],
    ['a link too large', `take=1.0123456789abcdef.${'A'.repeat(1_500_100)}`, /too long/],
  ];
  for (const [what, hash, message] of cases) {
    await page.evaluate((h) => (location.hash = h), hash);
    const alert = page.getByRole('alert', { name: 'Error' });
    await expect(alert, what).toContainText(message);
    await expect(alert, what).toContainText(/nothing|Nothing/);
    expect(await page.evaluate(() => window.__sm!.projectId()), what).toBe(project);
    expect(await page.evaluate(() => JSON.stringify(window.__sm!.doc())), what).toBe(doc);
    await page.getByRole('button', { name: 'Dismiss message' }).click();
  }
  // Opening the app on a bad link in a new tab: the message, and the last project opens.
  await page.goto(`./#take=1.${checksum}.${data.slice(0, 100)}`);
  await ready(page);
  await expect(page.getByRole('alert', { name: 'Error' })).toContainText('damaged');
  expect(await page.evaluate(() => window.__sm!.projectId())).toBe(project);
  // The meshes and weights came from the cache this time: the status still says so.
  await expect(page.getByRole('status', { name: 'Preparation status' })).toHaveText(/^Prepared \d+ layers? \(all from the cache\)$/);
  expect(errors).toEqual([]);
});

test('the gallery reopens the copy you edited unless you ask for a fresh one; Escape closes it', async ({ page }) => {
  const errors = watch(page);
  await page.goto('./?example=airplane');
  await ready(page);
  await page.getByRole('button', { name: 'Gallery' }).click();
  await page.getByRole('dialog', { name: 'Gallery' }).locator('[data-example="snowman"]').click();
  await page.waitForFunction(() => window.__sm?.ready() === true && window.__sm!.layerIds().includes('scarf'), undefined, { timeout: 90_000 });
  const first = await page.evaluate(() => window.__sm!.projectId());
  await page.getByLabel('Character name').fill('My snowman');
  await page.evaluate(() => window.__sm!.saved());
  await page.getByRole('button', { name: 'Gallery' }).click();
  await page.keyboard.press('Escape');
  await expect(page.getByRole('dialog', { name: 'Gallery' })).toBeHidden();
  // Reopen from the gallery: the same project, with the edit.
  await page.getByRole('button', { name: 'Gallery' }).click();
  await page.getByRole('dialog', { name: 'Gallery' }).locator('[data-example="snowman"]').click();
  await expect(page.getByRole('status', { name: 'Message' })).toContainText('Opened your copy "My snowman"');
  expect(await page.evaluate(() => window.__sm!.projectId())).toBe(first);
  // A fresh copy when asked.
  await page.getByRole('button', { name: 'Gallery' }).click();
  await page.getByLabel('Open a fresh copy').check();
  await page.getByRole('dialog', { name: 'Gallery' }).locator('[data-example="snowman"]').click();
  await page.waitForFunction((id) => window.__sm?.ready() === true && window.__sm!.projectId() !== id, first, { timeout: 90_000 });
  expect(await page.evaluate(() => window.__sm!.doc()!.name)).not.toBe('My snowman');
  // Escape closes the help sheet and the projects dialog too.
  for (const [button, dialog] of [['Keyboard shortcuts', /Keyboard shortcuts|Help/], ['Projects', 'Projects']] as const) {
    await page.getByRole('button', { name: button }).click();
    await expect(page.getByRole('dialog', { name: dialog })).toBeVisible();
    await page.keyboard.press('Escape');
    await expect(page.getByRole('dialog', { name: dialog })).toBeHidden();
  }
  expect(errors).toEqual([]);
});

test('artwork too large for a link: the panel says so with the limit and offers the take file, which opens anywhere', async ({ page, browser }) => {
  const errors = watch(page);
  await page.goto('./?example=airplane');
  await ready(page);
  // Noise does not compress: a 400×400 px layer is about 850,000 characters as a data URL.
  const w = 400, h = 400;
  const data = new Uint8Array(w * h * 4);
  let seed = 7;
  for (let i = 0; i < data.length; i++) data[i] = (i & 3) === 3 ? 255 : (seed = (Math.imul(seed, 1103515245) + 12345) >>> 0) >>> 24;
  const { encode } = await import('fast-png');
  const png = Buffer.from(encode({ width: w, height: h, data, channels: 4, depth: 8 }));
  const first = await page.evaluate(() => window.__sm!.projectId());
  await page.getByRole('button', { name: 'Projects' }).click();
  await page.getByLabel('New from artwork: PNG layers, a layered PSD, or a character file').setInputFiles([{ name: 'noise.png', mimeType: 'image/png', buffer: png }]);
  await page.waitForFunction((id) => window.__sm!.projectId() !== id, first);
  await ready(page);
  // A control handle in the middle, then a take.
  await page.getByRole('button', { name: 'Control tool' }).click();
  const [cx, cy] = (await page.evaluate(() => window.__sm!.characterToClient(200, 200)))!;
  await page.mouse.click(cx, cy);
  await ready(page);
  await page.getByRole('radio', { name: 'Perform' }).click();
  await ready(page);
  await page.getByRole('button', { name: 'Record', exact: true }).click();
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let i = 1; i <= 6; i++) {
    await page.mouse.move(cx + i * 6, cy);
    await page.evaluate(() => window.__sm!.step(2));
  }
  await page.mouse.up();
  await page.getByRole('button', { name: 'Stop recording' }).click();
  await page.getByRole('button', { name: 'Copy link' }).click();
  const notice = page.getByRole('status', { name: 'Link size' });
  await expect(notice).toContainText('too large for a link');
  await expect(notice).toContainText('400,000 characters');
  const url = await page.getByLabel('Share link').inputValue();
  expect(url.length).toBeLessThan(400_000);
  const download = page.waitForEvent('download');
  await notice.getByRole('button', { name: 'Save take file with its character' }).click();
  const file = await download;
  expect(file.suggestedFilename()).toBe('Take_1.take.json');
  const text = readFileSync((await file.path())!, 'utf8');
  const saved = JSON.parse(text);
  expect(saved.document.layers[0].image).toMatch(/^data:image\/png;base64,/);

  // Elsewhere: the take-only link explains itself; the file opens the take with its character.
  const other = await freshContext(browser);
  await other.page.goto(url);
  await ready(other.page);
  await expect(other.page.getByRole('alert', { name: 'Error' })).toContainText('Ask the sender for the .take.json file');
  await other.page.getByLabel('Take file', { exact: true }).setInputFiles({ name: 'Take_1.take.json', mimeType: 'application/json', buffer: Buffer.from(text) });
  await expect(other.page.getByRole('status', { name: 'Message' })).toContainText('with its character as a new project "noise: Take 1"');
  await ready(other.page);
  expect(await other.page.evaluate(() => window.__sm!.doc()!.size)).toEqual([400, 400]);
  await expect(other.page.getByRole('listitem', { name: /^Take Take 1/ })).toBeVisible();
  expect(other.errors).toEqual([]);
  await other.context.close();
  expect(errors).toEqual([]);
});
