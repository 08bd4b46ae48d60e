/**
 * Layouts for touch (issue 13): on a phone in portrait and landscape and on a tablet, Perform
 * mode gives the stage most of the screen (the panels fold into a sheet), messages never cover
 * a control (checked with elementFromPoint at every control's centre and by rectangles), touch
 * targets are at least 44 px, and Rig mode keeps its layers and parameters on a tablet.
 */
import { expect, test, type Page } from '@playwright/test';
import { editorReady, watchErrors } from './helpers/app';

const VIEWPORTS: [string, number, number][] = [
  ['phone portrait', 390, 844],
  ['phone landscape', 844, 390],
  ['tablet portrait', 820, 1180],
];

const ready = (page: Page) => editorReady(page, { frames: true });

/** Share of the viewport the stage's canvas box takes. */
function stageShare(page: Page): Promise<number> {
  return page.evaluate(() => {
    const r = document.querySelector('[data-testid="stage"]')!.getBoundingClientRect();
    return (r.width * r.height) / (innerWidth * innerHeight);
  });
}

interface Problem {
  control: string;
  problem: string;
}

/**
 * Every visible control (buttons, inputs, selects, links, overlay toggles) that is on screen:
 * its centre must hit the control itself (elementFromPoint), no floating message may overlap it,
 * and it must be at least `min` px in both directions.
 */
function controlProblems(page: Page, min: number): Promise<{ checked: number; problems: Problem[] }> {
  return page.evaluate((minSize) => {
    const problems: { control: string; problem: string }[] = [];
    const name = (el: Element) => el.getAttribute('aria-label') || (el.textContent ?? '').trim().slice(0, 30) || el.tagName;
    const floats = [...document.querySelectorAll('.toasts > *, .tool-hint, .hud')].map((e) => e.getBoundingClientRect());
    const controls = [...document.querySelectorAll('button, select, input:not([type="hidden"]):not([hidden]), a[href], label.toggle')].filter((el) => {
      if (el.closest('.toasts')) return false; // a message's own dismiss button
      if (el.matches('label.toggle input')) return false; // the label is the target
      const h = el as HTMLElement;
      if (!h.checkVisibility({ checkOpacity: true, checkVisibilityCSS: true })) return false;
      const r = h.getBoundingClientRect();
      if (r.width === 0 || r.height === 0) return false;
      // Only what is on screen now (inside the viewport and every scrolling ancestor).
      let box = { l: 0, t: 0, r: innerWidth, b: innerHeight };
      for (let p = h.parentElement; p; p = p.parentElement) {
        const st = getComputedStyle(p);
        if (/(auto|scroll|hidden)/.test(st.overflow + st.overflowX + st.overflowY)) {
          const pr = p.getBoundingClientRect();
          box = { l: Math.max(box.l, pr.left), t: Math.max(box.t, pr.top), r: Math.min(box.r, pr.right), b: Math.min(box.b, pr.bottom) };
        }
      }
      const cx = r.left + r.width / 2, cy = r.top + r.height / 2;
      return cx > box.l && cx < box.r && cy > box.t && cy < box.b;
    });
    for (const el of controls) {
      const r = el.getBoundingClientRect();
      const cx = r.left + r.width / 2, cy = r.top + r.height / 2;
      const hit = document.elementFromPoint(cx, cy);
      if (!hit || !(hit === el || el.contains(hit) || (el as HTMLElement).closest('label') === hit.closest('label') && hit.closest('label'))) problems.push({ control: name(el), problem: `covered by ${hit ? `${hit.tagName}.${hit.className}` : 'nothing'}` });
      for (const f of floats) if (f.left < r.right && f.right > r.left && f.top < r.bottom && f.bottom > r.top) problems.push({ control: name(el), problem: 'a floating message or hint overlaps it' });
      if (r.width < minSize - 0.5 || r.height < minSize - 0.5) problems.push({ control: name(el), problem: `${r.width.toFixed(0)}×${r.height.toFixed(0)} px` });
    }
    return { checked: controls.length, problems };
  }, min);
}

for (const [label, width, height] of VIEWPORTS) {
  test(`${label} ${width}×${height}: the stage takes most of the screen in Perform mode, no control is covered, targets ≥ 44 px`, async ({ browser }) => {
    const context = await browser.newContext({ viewport: { width, height }, hasTouch: true, isMobile: true });
    const page = await context.newPage();
    const errors = watchErrors(page);
    await page.goto('./?example=airplane');
    await ready(page);
    await page.getByRole('radio', { name: 'Perform' }).tap();
    await ready(page);
    // A message is up (as after any action): it must not cover anything.
    await page.evaluate(() => (location.hash = 'garbage'));
    await expect(page.getByRole('alert')).toContainText('not a take link');
    const share = await stageShare(page);
    console.log(`${label}: stage ${(share * 100).toFixed(1)} % of the screen in Perform mode`);
    expect(share).toBeGreaterThanOrEqual(0.7);
    const closed = await controlProblems(page, 44);
    expect(closed.checked).toBeGreaterThan(4);
    expect(closed.problems).toEqual([]);
    await page.screenshot({ path: `test-results/touch-${width}x${height}-perform.png` });
    // Recording from the header, with the panels folded: the take lands in the list.
    await page.getByRole('button', { name: 'Record a take' }).tap();
    await page.evaluate(() => window.__sm!.step(12));
    await page.getByRole('button', { name: 'Stop recording the take' }).tap();
    await expect(page.getByRole('button', { name: 'Record a take' })).toBeVisible();
    // The panels open as a sheet beside or below the stage, with the takes first; nothing covered either.
    await page.getByRole('button', { name: 'Show panels' }).tap();
    const sheet = page.getByRole('region', { name: 'Panels' });
    await expect(sheet).toBeVisible();
    await expect(sheet.getByRole('button', { name: 'Record', exact: true })).toBeInViewport();
    await expect(sheet.getByRole('listitem', { name: /^Take Take 1/ })).toBeVisible();
    const open = await controlProblems(page, 44);
    expect(open.problems).toEqual([]);
    expect(await stageShare(page)).toBeGreaterThan(0.3);
    // Fold it again: the stage gets its space back.
    await page.getByRole('button', { name: 'Hide panels' }).tap();
    await expect(sheet).toBeHidden();
    await expect.poll(() => stageShare(page)).toBeGreaterThanOrEqual(0.7);
    expect(errors).toEqual([]);
    await context.close();
  });
}

test('tablet portrait 820×1180: Rig mode shows the stage, the layers and the rig parameters at once, and a tap rigs', async ({ browser }) => {
  const context = await browser.newContext({ viewport: { width: 820, height: 1180 }, hasTouch: true, isMobile: true });
  const page = await context.newPage();
  await page.goto('./?example=airplane');
  await ready(page);
  await page.getByRole('radio', { name: 'Rig' }).tap();
  await ready(page);
  await expect(page.getByRole('complementary', { name: 'Layers' })).toBeInViewport();
  await expect(page.getByRole('complementary', { name: 'Rig parameters' })).toBeInViewport();
  const share = await stageShare(page);
  console.log(`tablet rig mode: stage ${(share * 100).toFixed(1)} % of the screen`);
  expect(share).toBeGreaterThan(0.3);
  const { problems } = await controlProblems(page, 44);
  expect(problems).toEqual([]);
  // A control handle added with a tap lands where tapped.
  await page.getByRole('button', { name: 'Control tool' }).tap();
  const before = (await page.evaluate(() => window.__sm!.doc()!.handles.length));
  // A point on the plane's body as far from every handle as the layer allows.
  const [px, py] = await page.evaluate(() => {
    const [x0, y0, x1, y1] = window.__sm!.layerBounds('plane')!;
    const hs = window.__sm!.doc()!.handles;
    let best: [number, number] = [x0, y0], far = -1;
    for (let x = x0 + 0.3 * (x1 - x0); x <= x0 + 0.7 * (x1 - x0); x += 2)
      for (let y = y0 + 0.3 * (y1 - y0); y <= y0 + 0.7 * (y1 - y0); y += 2) {
        const d = Math.min(...hs.map((h) => Math.hypot(h.x - x, h.y - y)));
        if (d > far) (far = d), (best = [Math.round(x), Math.round(y)]);
      }
    return best;
  });
  const [x, y] = (await page.evaluate(([a, b]) => window.__sm!.characterToClient(a, b), [px, py]))!;
  await page.touchscreen.tap(x, y);
  await expect.poll(() => page.evaluate(() => window.__sm!.doc()!.handles.length)).toBe(before + 1);
  const added = await page.evaluate(() => window.__sm!.doc()!.handles.at(-1)!);
  expect(Math.hypot(added.x - px, added.y - py)).toBeLessThan(3);
  await page.screenshot({ path: 'test-results/touch-820x1180-rig.png' });
  await context.close();
});
