/** What most editor specs start with: collecting page and console errors, waiting for the editor. */
import type { Page } from '@playwright/test';

/** Page errors and console errors from now on (a test ends with `expect(errors).toEqual([])`). */
export function watchErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  return errors;
}

/**
 * The editor has loaded its character and every preparation has settled. `again`: ready once
 * more after settling (a preparation the settle started); `frames`: two more frames drawn, so a
 * layout change has refitted the stage.
 */
export async function editorReady(page: Page, options: { again?: boolean; frames?: boolean } = {}): Promise<void> {
  const isReady = () => page.waitForFunction(() => window.__sm?.ready() === true, undefined, { timeout: 90_000 });
  await isReady();
  await page.evaluate(() => window.__sm!.settled());
  if (options.again) await isReady();
  if (options.frames) await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}
