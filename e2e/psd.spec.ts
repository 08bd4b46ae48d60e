/**
 * PSDs from artists' tools in the built app (issue 13): a GIMP 16-bit PSD with a group, a hidden
 * layer, opacity, multiply and a layer mask, and an ImageMagick 16-bit PSD, dropped on the
 * editor: the right tree, the tail's mesh the same as from the PNG, pixels on the stage. A very
 * large PNG is offered a downscale with what it costs.
 */
import { readFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { editorReady, watchErrors } from './helpers/app';
import { encode } from 'fast-png';

const fixture = (f: string) => readFileSync(new URL(`../tests/fixtures/psd/${f}`, import.meta.url));

const ready = (page: Page) => editorReady(page, { again: true });

/** Drops files on the editor as a user would (a DataTransfer with File objects). */
async function drop(page: Page, files: { name: string; type: string; data: Buffer }[]) {
  await page.evaluate(async (fs) => {
    const dt = new DataTransfer();
    for (const f of fs) dt.items.add(new File([Uint8Array.from(atob(f.b64), (c) => c.charCodeAt(0))], f.name, { type: f.type }));
    const target = document.querySelector('.app')!;
    target.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
    target.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, files.map((f) => ({ name: f.name, type: f.type, b64: f.data.toString('base64') })));
}

const watch = watchErrors;

test('GIMP and ImageMagick 16-bit PSDs open with their tree, and the tail meshes as from the PNG', async ({ page }) => {
  const errors = watch(page);
  await page.goto('./?example=airplane');
  await ready(page);
  const vertices: Record<string, number> = {};
  for (const f of ['tail-layer.png', 'gimp-16bit.psd', 'imagemagick-16bit.psd']) {
    const before = await page.evaluate(() => window.__sm!.projectId());
    await drop(page, [{ name: f, type: f.endsWith('.png') ? 'image/png' : 'image/vnd.adobe.photoshop', data: fixture(f) }]);
    await page.waitForFunction((id) => window.__sm!.projectId() !== id, before);
    await ready(page);
    await expect(page.getByRole('status', { name: 'Message' })).toContainText(`Opened ${f} as a new project`);
    const id = f.endsWith('.png') ? 'tail-layer' : 'tail';
    vertices[f] = (await page.evaluate((l) => window.__sm!.timings()![l].vertices, id))!;
    if (f === 'gimp-16bit.psd') {
      const doc = await page.evaluate(() => window.__sm!.doc()!);
      const by = Object.fromEntries(doc.layers.map((l) => [l.id, l]));
      expect(by.tail.parent).toBe('body');
      expect(by.fin).toMatchObject({ parent: 'body', opacity: 0.5, x: 70, y: 14 });
      expect(by.shadow.blend).toBe('multiply');
      await expect(page.getByLabel('Show layer Bubble')).not.toBeChecked();
      await expect(page.getByRole('treeitem')).toHaveCount(6);
      await expect(page.getByRole('status', { name: 'Import notes' })).toContainText('"Half bubble": its layer mask is applied');
      // The body's orange is on the stage where the body is.
      const [x, y] = (await page.evaluate(() => window.__sm!.characterToClient(70, 58)))!;
      const px = (await page.evaluate(([a, b]) => window.__sm!.pixelAt(a, b), [x, y]))!;
      expect(Math.abs(px[0] - 0xd9) + Math.abs(px[1] - 0x62) + Math.abs(px[2] - 0x2b)).toBeLessThan(12);
    }
  }
  console.log('tail vertices in the browser:', JSON.stringify(vertices));
  const n = Object.values(vertices);
  expect(Math.max(...n) - Math.min(...n)).toBeLessThanOrEqual(3);
  expect(errors).toEqual([]);
});

test('a PNG too large for a comfortable mesh is offered a downscale that says what full size costs', async ({ page }) => {
  const errors = watch(page);
  await page.goto('./?example=airplane');
  await ready(page);
  // 4096×3072: a disc of paint on transparency.
  const w = 4096, h = 3072;
  const data = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++)
    for (let x = 0; x < w; x++) if ((x - 2048) ** 2 + (y - 1536) ** 2 < 1400 ** 2) data.set([40, 90, 200, 255], 4 * (y * w + x));
  const png = Buffer.from(encode({ width: w, height: h, data, channels: 4, depth: 8 }));
  const before = await page.evaluate(() => window.__sm!.projectId());
  await drop(page, [{ name: 'huge.png', type: 'image/png', data: png }]);
  const dialog = page.getByRole('dialog', { name: 'Large artwork' });
  await expect(dialog).toContainText('"huge" 4096×3072 px');
  await expect(dialog).toContainText('48 MB');
  // Escape: nothing opens.
  await page.keyboard.press('Escape');
  await expect(dialog).toBeHidden();
  await expect(page.getByRole('status', { name: 'Message' })).toContainText('Did not open huge.png');
  expect(await page.evaluate(() => window.__sm!.projectId())).toBe(before);
  // Again, and downscale: the character is 2048 px on its long side.
  await drop(page, [{ name: 'huge.png', type: 'image/png', data: png }]);
  await dialog.getByRole('button', { name: /Downscale to 50 %/ }).click();
  await page.waitForFunction((id) => window.__sm!.projectId() !== id, before);
  await ready(page);
  const doc = await page.evaluate(() => window.__sm!.doc()!);
  expect(doc.size).toEqual([2048, 1536]);
  const [x0, y0, x1, y1] = (await page.evaluate(() => window.__sm!.layerBounds('huge')))!;
  expect(Math.abs((x1 - x0) / 2 - 700)).toBeLessThan(8);
  expect(Math.abs((y1 - y0) / 2 - 700)).toBeLessThan(8);
  expect(errors).toEqual([]);
});
