/**
 * Hostile input in the browser: a character file whose one layer image is a corrupt PNG (a real
 * PNG header, then garbage) is imported; the editor says which layer's image (its JSON path) and
 * what is wrong, no page or console error is raised, and the project open before is unchanged.
 */
import { expect, test, type Page } from '@playwright/test';
import { editorReady, watchErrors } from './helpers/app';

const ready = (page: Page) => editorReady(page);

const docJson = (page: Page) => page.evaluate(() => JSON.stringify(window.__sm!.doc()));

test('a character file with a corrupt layer image is refused with the layer image path; the open project is unchanged', async ({ page }) => {
  const errors = watchErrors(page);
  await page.goto('./?example=airplane&preserve');
  await ready(page);
  await page.waitForURL(/project=/);
  const id = await page.evaluate(() => window.__sm!.projectId());
  const before = await docJson(page);

  // The airplane example as one file with its images embedded, the third layer's image corrupted.
  const doc = (await (await page.request.get('examples/airplane/character.json')).json()) as { layers: { image: string }[] };
  const corrupt = 2;
  for (const [i, layer] of doc.layers.entries()) {
    let bytes = Buffer.from(await (await page.request.get(`examples/airplane/${layer.image}`)).body());
    if (i === corrupt) bytes = Buffer.concat([bytes.subarray(0, 41), Buffer.alloc(300, 0x5a)]);
    layer.image = `data:image/png;base64,${bytes.toString('base64')}`;
  }
  await page.getByRole('button', { name: 'Projects' }).click();
  await page
    .getByLabel('New from artwork: PNG layers, a layered PSD, or a character file')
    .setInputFiles([{ name: 'broken.character.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(doc)) }]);

  const alert = page.getByRole('alert', { name: 'Preparation error' });
  await expect(alert).toContainText(`layers[${corrupt}].image`, { timeout: 60_000 });
  await expect(alert).toContainText('could not be decoded');
  await expect(alert).not.toContainText('undefined');
  // Only the broken layer is named.
  expect((await alert.textContent())!.match(/layers\[\d+\]/g)).toEqual([`layers[${corrupt}]`]);

  // The project that was open before is as it was.
  await page.goto(`./?project=${encodeURIComponent(id!)}`);
  await ready(page);
  expect(await page.evaluate(() => window.__sm!.projectId())).toBe(id);
  expect(await docJson(page)).toBe(before);
  await expect(page.getByRole('alert', { name: 'Preparation error' })).toHaveCount(0);
  expect(errors).toEqual([]);
});
