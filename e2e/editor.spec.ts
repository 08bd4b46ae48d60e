/**
 * The editor in a real browser with real pointer events: rigging the airplane's banner from
 * scratch with clicks and measuring that it trails (and trails closer with a higher Follow
 * strength), the missing-origin warning, exact undo/redo, autosave across a reload, new
 * characters from a PSD and from PNGs, a corrupt PSD, and two fingers on two control handles.
 */
import { expect, test, type Page } from '@playwright/test';
import { editorReady } from './helpers/app';
import { writePsdUint8Array, type Layer } from 'ag-psd';
import { encode } from 'fast-png';

// Layout changes (mode, panels) refit the stage on the next frames.
const ready = (page: Page) => editorReady(page, { again: true, frames: true });

async function openExample(page: Page, name = 'airplane') {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`./?example=${name}&preserve`);
  await ready(page);
  await page.waitForURL(/project=/);
  return errors;
}

const docJson = (page: Page) => page.evaluate(() => JSON.stringify(window.__sm!.doc()));

/** Client coordinates of a character-space point. */
async function client(page: Page, x: number, y: number): Promise<[number, number]> {
  return (await page.evaluate(([a, b]) => window.__sm!.characterToClient(a, b), [x, y]))!;
}

async function clickAt(page: Page, x: number, y: number, shift = false) {
  const [cx, cy] = await client(page, x, y);
  if (shift) await page.keyboard.down('Shift');
  await page.mouse.click(cx, cy);
  if (shift) await page.keyboard.up('Shift');
}

/**
 * Drags the plane's control handle along a fixed path one simulation frame per pointer move
 * (paused and stepped, so the measurement does not depend on the machine's speed). Returns how
 * far the banner's trailing handles are, on average, from their follow references (the points on
 * the plane's path they are pulled to), and how far the last one moved.
 */
async function trailingLag(page: Page, chain: string[]): Promise<{ lag: number; tipMoved: number; offRigid: number; planeMoved: number }> {
  await page.evaluate(() => window.__sm!.pause(true));
  await page.getByRole('button', { name: 'Reset to rest' }).click();
  const tip = chain[chain.length - 1];
  const rest = (await page.evaluate((id) => window.__sm!.handle(id), tip))!;
  const control = (await page.evaluate(() => window.__sm!.handle('plane-control')))!;
  const [cx, cy] = await client(page, control[0], control[1]);
  const scale = (await page.evaluate(() => window.__sm!.characterToClient(100, 0)![0] - window.__sm!.characterToClient(0, 0)![0])) / 100;
  const dx = 220, dy = -120;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  const steps = 10;
  let lag = 0;
  for (let i = 1; i <= steps; i++) {
    await page.mouse.move(cx + (dx * scale * i) / steps, cy + (dy * scale * i) / steps);
    await page.evaluate(() => window.__sm!.step(1));
    lag += await page.evaluate((ids) => {
      let sum = 0;
      for (const id of ids) {
        const h = window.__sm!.handle(id)!, r = window.__sm!.reference(id)!;
        sum += Math.hypot(h[0] - r[0], h[1] - r[1]);
      }
      return sum / ids.length;
    }, chain);
  }
  const tipNow = (await page.evaluate((id) => window.__sm!.handle(id), tip))!;
  const planeNow = (await page.evaluate(() => window.__sm!.handle('plane-control')))!;
  await page.mouse.up();
  expect(planeNow[0] - control[0]).toBeCloseTo(dx, 0);
  expect(planeNow[1] - control[1]).toBeCloseTo(dy, 0);
  return { lag: lag / steps, tipMoved: Math.hypot(tipNow[0] - rest[0], tipNow[1] - rest[1]), offRigid: Math.hypot(tipNow[0] - rest[0] - dx, tipNow[1] - rest[1] - dy), planeMoved: Math.hypot(dx, dy) };
}

test('rig the airplane banner from scratch with clicks: it trails the plane, and closer with a higher Follow strength', async ({ page }) => {
  const errors = await openExample(page);
  // Start from the airplane with its follow rig (and the rig's handles) removed.
  await page.getByRole('radio', { name: 'Rig' }).click();
  await page.getByRole('button', { name: 'Select rig Banner follow' }).click();
  await page.getByRole('button', { name: 'Delete rig and its handles' }).click();
  let doc = await page.evaluate(() => window.__sm!.doc()!);
  expect(doc.rigs).toEqual([]);
  expect(doc.handles.filter((h) => h.kind === 'response' || h.kind === 'origin')).toEqual([]);
  await ready(page);

  await page.getByRole('button', { name: 'Follow tool' }).click();
  // Shift-click: the origin, on the tow rope just behind the hook; then clicks along the banner.
  await clickAt(page, 390, 290, true);
  const xs = [366, 336, 306, 276, 246, 216, 186, 156, 126, 96];
  for (const x of xs) await clickAt(page, x, 290);
  await ready(page);
  doc = await page.evaluate(() => window.__sm!.doc()!);
  expect(doc.rigs).toHaveLength(1);
  const rig = doc.rigs[0];
  expect(rig.type).toBe('follow');
  if (rig.type !== 'follow') return;
  const byId = new Map(doc.handles.map((h) => [h.id, h]));
  expect(byId.get(rig.origin!)).toMatchObject({ kind: 'origin', layer: 'banner', x: 390, y: 290 });
  // Chain order is click order, every handle a trailing response on the banner.
  expect(rig.handles.map((id) => byId.get(id)!.x)).toEqual(xs);
  expect(rig.handles.every((id) => byId.get(id)!.layer === 'banner' && byId.get(id)!.tags!.includes('trailing'))).toBe(true);
  expect(await page.evaluate(() => window.__sm!.warnings())).toEqual([]);
  await page.screenshot({ path: '/tmp/editor-rigged.png' });

  // Perform: drag the plane; the banner's far end trails behind.
  await page.getByRole('radio', { name: 'Perform' }).click();
  const loose = await trailingLag(page, rig.handles);
  // The far end moves with the plane, but not rigidly: it trails behind along the path.
  expect(loose.tipMoved).toBeGreaterThan(20);
  expect(loose.offRigid).toBeGreaterThan(20);
  expect(loose.lag).toBeGreaterThan(1);

  // Raise Follow strength: live (the rig system takes it on the next frame, no rebuild).
  const version = await page.evaluate(() => window.__sm!.version());
  const before = (await page.evaluate((id) => window.__sm!.runningRigParams(id), rig.id))!;
  expect(before.followStrength).toBeUndefined();
  await page.getByLabel('Follow strength value').fill('100');
  await page.getByLabel('Follow strength value').blur();
  await expect.poll(() => page.evaluate((id) => window.__sm!.runningRigParams(id)?.followStrength, rig.id)).toBe(100);
  expect(await page.evaluate(() => window.__sm!.version())).toBe(version + 1);
  const tight = await trailingLag(page, rig.handles);
  expect(tight.lag).toBeLessThan(loose.lag * 0.8);
  console.log(`follow lag: strength 50 → ${loose.lag.toFixed(2)} px, strength 100 → ${tight.lag.toFixed(2)} px; tip ${loose.offRigid.toFixed(1)} px off a rigid carry`);
  expect(errors).toEqual([]);
});

test('a rig without an origin is marked on the canvas and in the panel with what to do', async ({ page }) => {
  await openExample(page);
  await page.getByRole('radio', { name: 'Rig' }).click();
  await page.getByRole('button', { name: 'Select rig Banner follow' }).click();
  await page.getByRole('button', { name: 'Delete rig and its handles' }).click();
  await page.getByRole('button', { name: 'Rest rope tool' }).click();
  await clickAt(page, 204, 290);
  await clickAt(page, 140, 290);
  const warnings = await page.evaluate(() => window.__sm!.warnings());
  expect(warnings).toHaveLength(1);
  expect(warnings[0].message).toMatch(/no origin handle.*shift-click/);
  await expect(page.getByRole('alert', { name: 'Rig warnings' })).toContainText('no origin handle');
  await expect(page.locator('.rigs .warning')).toContainText('shift-click where the part is held');
  const markers = await page.evaluate(() => window.__sm!.warningMarkers());
  expect(markers).toHaveLength(1);
  expect(markers[0]![0]).toBeCloseTo(172, 0);
  await page.screenshot({ path: '/tmp/editor-warning.png' });
  // The rig cannot silently do nothing: the engine leaves it out until it has an origin.
  await ready(page);
  expect((await page.evaluate(() => window.__sm!.runningDoc()!)).rigs).toEqual([]);
  await clickAt(page, 300, 290, true);
  expect(await page.evaluate(() => window.__sm!.warnings())).toEqual([]);
  await expect(page.getByRole('alert', { name: 'Rig warnings' })).toHaveCount(0);
  await ready(page);
  expect((await page.evaluate(() => window.__sm!.runningDoc()!)).rigs).toHaveLength(1);
});

test('undo and redo restore the exact document (keyboard and buttons)', async ({ page }) => {
  await openExample(page);
  await page.getByRole('radio', { name: 'Rig' }).click();
  const d0 = await docJson(page);
  await page.getByLabel('Show layer Pilot').uncheck();
  const d1 = await docJson(page);
  await page.getByRole('button', { name: 'Select rig Banner follow' }).click();
  await page.getByLabel('Stretchiness value').fill('12');
  await page.getByLabel('Stretchiness value').blur();
  const d2 = await docJson(page);
  await page.getByRole('button', { name: 'Control tool' }).click();
  await clickAt(page, 300, 300);
  const d3 = await docJson(page);
  expect(new Set([d0, d1, d2, d3]).size).toBe(4);
  expect(JSON.parse(d3).handles.some((h: { id: string }) => h.id === 'banner-control-1')).toBe(true);
  await page.locator('body').click({ position: { x: 5, y: 795 } }).catch(() => {});
  await page.keyboard.press('Control+z');
  expect(await docJson(page)).toBe(d2);
  await page.keyboard.press('Control+z');
  expect(await docJson(page)).toBe(d1);
  await page.getByRole('button', { name: 'Undo' }).click();
  expect(await docJson(page)).toBe(d0);
  await expect(page.getByRole('button', { name: 'Undo' })).toBeDisabled();
  await page.keyboard.press('Control+Shift+z');
  expect(await docJson(page)).toBe(d1);
  await page.getByRole('button', { name: 'Redo' }).click();
  await page.getByRole('button', { name: 'Redo' }).click();
  expect(await docJson(page)).toBe(d3);
  await ready(page);
  expect(JSON.stringify(await page.evaluate(() => window.__sm!.runningDoc()))).toBe(d3);
});

test('a reload restores the autosaved project', async ({ page }) => {
  await openExample(page);
  const id = await page.evaluate(() => window.__sm!.projectId());
  await page.getByLabel('Character name').fill('My stunt plane');
  await page.getByRole('button', { name: 'Select rig Banner follow' }).click();
  await page.getByLabel('Follow strength value').fill('77');
  await page.getByRole('radio', { name: 'Rig' }).click();
  await page.getByRole('button', { name: 'Control tool' }).click();
  await clickAt(page, 250, 300);
  const before = await docJson(page);
  await page.evaluate(() => window.__sm!.saved());
  await page.reload();
  await ready(page);
  expect(await page.evaluate(() => window.__sm!.projectId())).toBe(id);
  expect(await docJson(page)).toBe(before);
  expect(JSON.parse(before).name).toBe('My stunt plane');
  await expect(page.getByLabel('Character name')).toHaveValue('My stunt plane');
  // The project list has it; the example was a copy.
  await page.getByRole('button', { name: 'Projects' }).click();
  await expect(page.getByRole('button', { name: 'Open project My stunt plane' })).toBeVisible();
});

function rgba(w: number, h: number, rgb: [number, number, number]): Uint8ClampedArray {
  const data = new Uint8ClampedArray(w * h * 4);
  for (let y = 0; y < h; y++)
    for (let x = 0; x < w; x++) {
      // A rounded blob, so the mesher has an outline to follow.
      const inside = ((x - w / 2) / (w / 2)) ** 2 + ((y - h / 2) / (h / 2)) ** 2 <= 1;
      data.set(inside ? [...rgb, 255] : [0, 0, 0, 0], 4 * (y * w + x));
    }
  return data;
}

function psdLayer(name: string, left: number, top: number, w: number, h: number, extra: Partial<Layer> = {}): Layer {
  return { name, left, top, right: left + w, bottom: top + h, imageData: { width: w, height: h, data: rgba(w, h, [60, 120, 200]) }, ...extra };
}

function testPsd(): Buffer {
  const bytes = writePsdUint8Array({
    width: 400,
    height: 300,
    children: [
      psdLayer('Glow', 20, 20, 120, 60, { blendMode: 'screen', opacity: 0.6 }),
      { name: 'Figure', opened: true, children: [psdLayer('Body', 140, 80, 120, 160), psdLayer('Arm', 240, 110, 90, 40), psdLayer('Hat', 160, 40, 80, 50, { hidden: true })] },
    ],
  });
  return Buffer.from(bytes);
}

async function openFile(page: Page, files: { name: string; mimeType: string; buffer: Buffer }[]) {
  await page.getByRole('button', { name: 'Projects' }).click();
  await page.getByLabel('New from artwork: PNG layers, a layered PSD, or a character file').setInputFiles(files);
}

test('import a layered PSD: groups become the tree, hidden stays hidden, opacity and blend kept', async ({ page }) => {
  await openExample(page);
  const first = await page.evaluate(() => window.__sm!.projectId());
  await openFile(page, [{ name: 'figure.psd', mimeType: 'image/vnd.adobe.photoshop', buffer: testPsd() }]);
  await page.waitForFunction((id) => window.__sm!.projectId() !== id, first);
  await ready(page);
  const doc = await page.evaluate(() => window.__sm!.doc()!);
  const by = Object.fromEntries(doc.layers.map((l) => [l.id, l]));
  expect(Object.keys(by).sort()).toEqual(['arm', 'body', 'glow', 'hat']);
  expect(by.arm.parent).toBe('body');
  expect(by.hat.parent).toBe('body');
  expect(by.hat.visible).toBe(false);
  expect(by.glow).toMatchObject({ blend: 'screen', opacity: 0.6, parent: null });
  expect(by.arm).toMatchObject({ x: 240, y: 110 });
  expect(doc.size).toEqual([400, 300]);
  expect((await page.evaluate(() => window.__sm!.layerIds())).sort()).toEqual(['arm', 'body', 'glow', 'hat']);
  await expect(page.getByRole('treeitem')).toHaveCount(4);
  await expect(page.getByLabel('Show layer Hat')).not.toBeChecked();
  // New artwork opens for rigging.
  expect(await page.evaluate(() => window.__sm!.mode())).toBe('rig');
  await page.screenshot({ path: '/tmp/editor-psd.png' });
});

test('a set of PNG layers dropped on the page becomes a new character', async ({ page }) => {
  await openExample(page);
  const first = await page.evaluate(() => window.__sm!.projectId());
  const png = (w: number, h: number, rgb: [number, number, number]) => Buffer.from(encode({ width: w, height: h, data: new Uint8Array(rgba(w, h, rgb).buffer), channels: 4, depth: 8 })).toString('base64');
  const files = [
    { name: 'tail.png', b64: png(200, 120, [220, 90, 40]) },
    { name: 'body.png', b64: png(320, 240, [40, 160, 90]) },
  ];
  await page.evaluate((fs) => {
    const dt = new DataTransfer();
    for (const f of fs) dt.items.add(new File([Uint8Array.from(atob(f.b64), (c) => c.charCodeAt(0))], f.name, { type: 'image/png' }));
    const app = document.querySelector('.app')!;
    app.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
    app.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, files);
  await page.waitForFunction((id) => window.__sm!.projectId() !== id, first);
  await ready(page);
  const doc = await page.evaluate(() => window.__sm!.doc()!);
  expect(doc.layers.map((l) => [l.id, l.order, l.parent])).toEqual([['body', 0, null], ['tail', 1, null]]);
  expect(doc.size).toEqual([320, 240]);
  expect(doc.layers.every((l) => l.image.startsWith('asset:'))).toBe(true);
  // Give the tail a parent in the layer panel: the tree follows.
  await page.getByRole('button', { name: 'Select layer tail' }).click();
  await page.getByLabel('Parent layer').selectOption('body');
  await ready(page);
  expect((await page.evaluate(() => window.__sm!.doc()!)).layers.find((l) => l.id === 'tail')!.parent).toBe('body');
});

test('a corrupt PSD shows a clear error and changes nothing', async ({ page }) => {
  await openExample(page);
  const id = await page.evaluate(() => window.__sm!.projectId());
  const before = await docJson(page);
  const bad = Buffer.concat([testPsd().subarray(0, 80), Buffer.alloc(40, 7)]);
  await openFile(page, [{ name: 'broken.psd', mimeType: 'image/vnd.adobe.photoshop', buffer: bad }]);
  await expect(page.getByRole('alert', { name: 'Error' })).toContainText('broken.psd could not be read');
  expect(await page.evaluate(() => window.__sm!.projectId())).toBe(id);
  expect(await docJson(page)).toBe(before);
  await page.screenshot({ path: '/tmp/editor-corrupt.png' });
});

test.describe('on a touch screen', () => {
test.use({ hasTouch: true });
test('two simultaneous touches move two control handles', async ({ page }) => {
  await openExample(page);
  // A second control handle, on the banner's cloth.
  await page.getByRole('radio', { name: 'Rig' }).click();
  await page.getByRole('button', { name: 'Control tool' }).click();
  await clickAt(page, 172, 300);
  await ready(page);
  const second = (await page.evaluate(() => window.__sm!.doc()!)).handles.find((h) => h.kind === 'control' && h.layer === 'banner')!.id;
  await page.getByRole('radio', { name: 'Perform' }).click();
  await ready(page);
  const a = (await page.evaluate(() => window.__sm!.handleClient('plane-control')))!;
  const b = (await page.evaluate((id) => window.__sm!.handleClient(id), second))!;
  const cdp = await page.context().newCDPSession(page);
  const touch = (type: 'touchStart' | 'touchMove' | 'touchEnd', pts: [number, number][]) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: pts.map(([x, y], i) => ({ x, y, id: i + 1, radiusX: 4, radiusY: 4, force: 1 })) });
  await touch('touchStart', [a, b]);
  const moveA: [number, number] = [60, -50], moveB: [number, number] = [-30, 70];
  for (let i = 1; i <= 8; i++) {
    await touch('touchMove', [
      [a[0] + (moveA[0] * i) / 8, a[1] + (moveA[1] * i) / 8],
      [b[0] + (moveB[0] * i) / 8, b[1] + (moveB[1] * i) / 8],
    ]);
  }
  // Hold still at the end (the last move of a gesture can wait for the next one).
  await touch('touchMove', [
    [a[0] + moveA[0], a[1] + moveA[1]],
    [b[0] + moveB[0], b[1] + moveB[1]],
  ]);
  // Both handles reach their fingers while the fingers hold still (polled: on a loaded machine
  // the last move can land a few frames late; a move that never lands fails here).
  const off = (id: string, p: [number, number], m: [number, number]) =>
    page.evaluate((h) => window.__sm!.handleClient(h), id).then((q) => (q ? Math.hypot(q[0] - (p[0] + m[0]), q[1] - (p[1] + m[1])) : Infinity));
  await expect.poll(() => off('plane-control', a, moveA), { timeout: 5000 }).toBeLessThan(2);
  await expect.poll(() => off(second, b, moveB), { timeout: 5000 }).toBeLessThan(2);
  const held = await page.evaluate(() => window.__sm!.held().map((h) => h.id).sort());
  expect(held).toEqual([second, 'plane-control'].sort());
  await touch('touchEnd', []);
});
});
