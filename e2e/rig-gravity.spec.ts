/**
 * The rig's Gravity control (issue 10): in the editor, a rest rig (the rain scene's hat) switched to "Sags (drawn
 * weightless)" stores `"gravity": "sag"` and the running part hangs below its drawn pose; back to
 * "Drawn as it hangs" the field is gone and the part returns to its drawn pose.
 */
import { expect, test, type Page } from '@playwright/test';
import { editorReady, watchErrors } from './helpers/app';

const ready = (page: Page) => editorReady(page, { again: true });

/** Mean vertical offset (px, down positive) of the rig's responses from their drawn positions after `frames` frames. */
async function sag(page: Page, frames: number): Promise<number> {
  return page.evaluate((n) => {
    const sm = window.__sm!;
    sm.pause(true);
    sm.step(n);
    const doc = sm.runningDoc()!;
    const ids = doc.rigs[0].handles;
    let s = 0;
    for (const id of ids) {
      const h = doc.handles.find((x) => x.id === id)!;
      s += sm.handle(id)![1] - h.y;
    }
    return s / ids.length;
  }, frames);
}

test('a rest rig set to sag hangs under gravity; set back to drawn it keeps its drawn pose', async ({ page }) => {
  const errors = watchErrors(page);
  await page.goto('./?example=rain&preserve');
  await ready(page);
  await page.getByRole('radio', { name: 'Rig' }).click();
  await page.getByRole('button', { name: 'Select rig Hat jiggle' }).click();
  const control = page.getByRole('combobox', { name: 'Rig gravity' });
  await expect(control).toHaveValue('drawn');
  await control.selectOption('sag');
  await ready(page);
  expect((await page.evaluate(() => window.__sm!.doc()!.rigs[0])).gravity).toBe('sag');
  await page.getByRole('radio', { name: 'Perform' }).click();
  await ready(page);
  const sagged = await sag(page, 96);
  await page.getByRole('radio', { name: 'Rig' }).click();
  await page.getByRole('button', { name: 'Select rig Hat jiggle' }).click();
  await page.getByRole('combobox', { name: 'Rig gravity' }).selectOption('drawn');
  await ready(page);
  expect('gravity' in (await page.evaluate(() => window.__sm!.doc()!.rigs[0]))).toBe(false);
  await page.getByRole('radio', { name: 'Perform' }).click();
  await ready(page);
  const drawn = await sag(page, 96);
  console.log(`rain hat jiggle: responses ${sagged.toFixed(1)} px below their drawn pose with "sag", ${drawn.toFixed(2)} px with "drawn"`);
  // The hat is held by stiff neighbour springs to its origins, so it sags a few px, not a rope's hundred.
  expect(sagged).toBeGreaterThan(2);
  expect(sagged).toBeGreaterThan(20 * Math.abs(drawn));
  expect(Math.abs(drawn)).toBeLessThan(1);
  expect(errors).toEqual([]);
});
