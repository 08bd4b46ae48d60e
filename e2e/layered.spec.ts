/**
 * Layered takes in a real browser (render.html, the bunny): pass 1 with the mouse on the body,
 * pass 2 on the head while pass 1 plays back (started with the row's Record pass button), the
 * combined take moves both; muting pass 2 leaves pass 1's motion alone; Undo; reload: stored.
 */
import { expect, test } from '@playwright/test';
import { watchErrors } from './helpers/app';
import { openRenderPage, performScript } from '../src/automation/perform';
import type { Take } from '../src/core/take/types';

const BODY = { fps: 24, tracks: [{ handle: 'body-control', keys: [[0, 480, 575], [0.8, 540, 555], [1.5, 450, 590]] }] };
const HEAD = { fps: 24, tracks: [{ handle: 'head', keys: [[0, 480, 330], [0.6, 430, 300], [1.2, 530, 320], [1.8, 480, 330]] }] };

const stored = (page: import('@playwright/test').Page) => page.evaluate(() => window.__takes!.controller()!.state.takes.map((t) => t.take));

/** Positions of one control over a take's frames (null where not held). */
function track(take: Take, id: string): ([number, number] | null)[] {
  const ci = take.controls.indexOf(id);
  return take.frames.map((f) => {
    const h = f.find((x) => x[0] === ci);
    return ci >= 0 && h ? [h[1], h[2]] : null;
  });
}

const spread = (ps: ([number, number] | null)[]) => {
  const xs = ps.filter((p) => p).map((p) => p![0]);
  return Math.max(...xs) - Math.min(...xs);
};

test('record two passes, mute one, undo, reload: the passes are stored', async ({ page }) => {
  test.setTimeout(240_000);
  const errors = watchErrors(page);
  await openRenderPage(page, { example: 'bunny' });

  const first = await performScript(page, BODY);
  expect(first.controls).toEqual(['body-control']);
  expect(spread(track(first, 'body-control'))).toBeGreaterThan(60);

  // Pass 2 on the head, started from the take's row while pass 1 plays back on the stage.
  const row = page.getByRole('listitem', { name: 'Take Performed take' });
  await expect(row.getByRole('listitem', { name: 'Pass 1' })).toBeVisible();
  // What the live simulation holds after each performed frame (issued in order with the steps).
  const live: Promise<{ id: string; x: number; y: number }[]>[] = [];
  const layered = await performScript(page, HEAD, {
    record: () => row.getByRole('button', { name: 'Record pass', exact: true }).evaluate((b: HTMLButtonElement) => b.click()),
    onFrame: () => void live.push(page.evaluate(() => window.__takes!.held())),
  });
  // While pass 2 was recorded, pass 1 played back on the live stage: the body was where pass 1 had
  // it (after the step of frame f the recorder has already set pass 1's inputs for frame f + 1).
  const heldLive = await Promise.all(live);
  const bodyLive = heldLive.map((h) => h.find((c) => c.id === 'body-control'));
  const bodyFirst = track(first, 'body-control');
  const n = Math.min(bodyLive.length, first.frames.length - 2);
  expect(n).toBeGreaterThan(20);
  for (let f = 1; f <= n; f++) expect(bodyLive[f - 1] ? [bodyLive[f - 1]!.x, bodyLive[f - 1]!.y] : null).toEqual(bodyFirst[f + 1]);
  expect(layered.passes).toHaveLength(2);
  expect(layered.passes![1].controls).toEqual(['head']);
  expect([...layered.controls].sort()).toEqual(['body-control', 'head']);
  expect(layered.frames).toHaveLength(Math.max(first.frames.length, layered.passes![1].frames.length));
  // Both handles move in the combined take: the body as in pass 1, the head as performed in pass 2.
  expect(track(layered, 'body-control').slice(0, first.frames.length)).toEqual(track(first, 'body-control'));
  expect(spread(track(layered, 'head'))).toBeGreaterThan(60);
  await expect(row.getByRole('listitem', { name: 'Pass 2' })).toBeVisible();
  const both = await page.evaluate((t) => window.__takes!.replayHashes(t), layered);
  const alone = await page.evaluate((t) => window.__takes!.replayHashes(t), first);
  expect(both.primary.slice(0, alone.primary.length).filter((h, i) => h !== alone.primary[i]).length).toBeGreaterThan(20);

  // Mute pass 2: the take is pass 1 again, so its replay is pass 1's, frame for frame (the head is never held).
  await row.getByRole('listitem', { name: 'Pass 2' }).getByRole('button', { name: 'Mute pass' }).click();
  await expect(row.getByRole('listitem', { name: 'Pass 2' }).getByRole('button', { name: 'Mute pass' })).toHaveAttribute('aria-pressed', 'true');
  const muted = (await stored(page))[0];
  expect(muted.controls).toEqual(['body-control']);
  expect(track(muted, 'head').every((p) => p === null)).toBe(true);
  const mutedHashes = await page.evaluate((t) => window.__takes!.replayHashes(t), muted);
  expect(mutedHashes).toEqual(alone);

  // Undo brings pass 2 back.
  await page.getByRole('button', { name: 'Revert pass edit' }).click();
  await expect(row.getByRole('listitem', { name: 'Pass 2' }).getByRole('button', { name: 'Mute pass' })).toHaveAttribute('aria-pressed', 'false');
  const undone = (await stored(page))[0];
  expect(undone.frames).toEqual(layered.frames);
  expect(undone.passes![1].muted).toBeUndefined();
  // Redo mutes it again; undo once more.
  await page.getByRole('button', { name: 'Reapply pass edit' }).click();
  await expect(row.getByRole('listitem', { name: 'Pass 2' }).getByRole('button', { name: 'Mute pass' })).toHaveAttribute('aria-pressed', 'true');
  expect((await stored(page))[0].frames).toEqual(muted.frames);
  await page.getByRole('button', { name: 'Revert pass edit' }).click();
  await expect(row.getByRole('listitem', { name: 'Pass 2' }).getByRole('button', { name: 'Mute pass' })).toHaveAttribute('aria-pressed', 'false');

  // Stored with the project: after a reload the take has both passes, unmuted.
  await page.reload();
  await page.waitForFunction(() => window.__takes?.ready() === true && window.__takes.controller()!.state.takes.length > 0, undefined, { timeout: 90_000 });
  const again = (await stored(page))[0];
  expect(again.passes!.map((p) => [p.name, p.controls, !!p.muted])).toEqual([['Pass 1', ['body-control'], false], ['Pass 2', ['head'], false]]);
  expect(again.frames).toEqual(layered.frames);
  await expect(page.getByRole('listitem', { name: 'Take Performed take' }).getByRole('listitem', { name: 'Pass 2' })).toBeVisible();
  // A share link carries the passes.
  const link = await page.evaluate((t) => window.__takes!.shareLink(t, false), again);
  const opened = await page.evaluate((u) => window.__takes!.decodeLink(u), link);
  expect(opened.passes).toEqual(again.passes);
  expect(errors).toEqual([]);
});
