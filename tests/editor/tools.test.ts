import { describe, expect, it } from 'vitest';
import { TestEditor } from './TestEditor';
import { RIG_TOOLS } from '../../src/editor/tools';
import type { Tool } from '../../src/editor/store';

/** A control handle on the body at (40, 50), as the Control tool would add it. */
function withControl(): TestEditor {
  const ed = new TestEditor().setTool('control').click(40, 50);
  return ed;
}

describe('tools: select', () => {
  it('starts idle in rig mode and is disabled in perform mode', () => {
    const ed = new TestEditor().expectToBeIn('select.idle');
    ed.setMode('perform').expectToBeIn('disabled');
    ed.pointerDown(40, 50).expectToBeIn('disabled');
    ed.pointerUp();
    expect(ed.undoLabels).toEqual([]);
  });

  it('a press on a handle selects it, a drag past the slop moves it in one undo step', () => {
    const ed = withControl().setTool('select');
    ed.state.select({ handles: [] });
    ed.pointerDown(41, 50).expectToBeIn('select.pointing');
    expect(ed.selection.handles).toEqual(['body-control-1']);
    // 1 character px at scale 2 is 2 canvas px: inside the 4 px click slop, still a click.
    ed.pointerMove(42, 50).expectToBeIn('select.pointing');
    expect(ed.preview.dragging).toBeNull();
    ed.pointerMove(61.04, 70).expectToBeIn('select.dragging');
    // The grab offset is kept: the handle was 1 px left of the press.
    expect(ed.preview.dragging?.id).toBe('body-control-1');
    expect(ed.preview.dragging?.x).toBeCloseTo(60.04, 9);
    expect(ed.preview.dragging?.y).toBeCloseTo(70, 9);
    ed.pointerUp().expectToBeIn('select.idle');
    expect(ed.handle('body-control-1')).toMatchObject({ x: 60, y: 70 });
    expect(ed.preview.dragging).toBeNull();
    expect(ed.undoLabels).toEqual(['add control handle', 'move handle']);
    ed.undo();
    expect(ed.handle('body-control-1')).toMatchObject({ x: 40, y: 50 });
  });

  it('a click on a handle without moving changes nothing', () => {
    const ed = withControl().setTool('select');
    const before = ed.doc;
    ed.click(40, 50);
    expect(ed.doc).toBe(before);
  });

  it('shift-click toggles a handle in the selection; a click on empty artwork clears it and selects the layer', () => {
    const ed = withControl().setTool('control').click(170, 40).setTool('select');
    const [a, b] = ed.doc.handles.map((h) => h.id);
    ed.click(40, 50);
    expect(ed.selection.handles).toEqual([a]);
    ed.click(170, 40, { shift: true });
    expect(ed.selection.handles).toEqual([a, b]);
    ed.click(40, 50, { ctrl: true });
    expect(ed.selection.handles).toEqual([b]);
    ed.click(100, 90);
    expect(ed.selection).toMatchObject({ handles: [], layer: 'body' });
    // Where layers overlap, the selected one is kept; with none selected, the topmost (the tail) is picked.
    ed.click(160, 30);
    expect(ed.selection.layer).toBe('body');
    ed.state.select({ layer: null });
    ed.click(160, 30);
    expect(ed.selection.layer).toBe('tail');
  });

  it('a box selects the handles inside it; shift adds to the selection', () => {
    const ed = withControl().setTool('control').click(170, 40).click(10, 10).setTool('select');
    const [a, b, c] = ed.doc.handles.map((h) => h.id);
    ed.state.select({ handles: [] });
    ed.pointerDown(30, 40).pointerMove(100, 60).expectToBeIn('select.brushing');
    expect(ed.preview.marquee).toEqual([30, 40, 100, 60]);
    ed.pointerUp();
    expect(ed.selection.handles).toEqual([a]);
    expect(ed.preview.marquee).toBeNull();
    ed.drag([160, 30], [190, 50], { shift: true });
    expect(ed.selection.handles).toEqual([a, b]);
    ed.drag([20, 20], [0, 0]);
    expect(ed.selection.handles).toEqual([c]);
    expect(ed.undoLabels).toEqual(['add control handle', 'add control handle', 'add control handle']);
  });

  it('a cancelled pointer ends the gesture with no edit; a second pointer is ignored while one is down', () => {
    const ed = withControl().setTool('select');
    const before = ed.doc;
    ed.pointerDown(40, 50, { id: 1 }).pointerMove(80, 80, { id: 1 }).expectToBeIn('select.dragging');
    ed.pointerDown(150, 90, { id: 2 }).expectToBeIn('select.dragging');
    ed.pointerCancel(1).expectToBeIn('select.idle');
    expect(ed.preview.dragging).toBeNull();
    ed.pointerUp(80, 80, { id: 1 });
    expect(ed.doc).toBe(before);
  });

  it('the same pointer pressing again (its release was lost) starts a new gesture', () => {
    const ed = withControl().setTool('select');
    ed.pointerDown(40, 50).pointerMove(80, 80).expectToBeIn('select.dragging');
    ed.pointerDown(120, 90).expectToBeIn('select.brushing');
    ed.pointerUp();
    expect(ed.handle('body-control-1')).toMatchObject({ x: 40, y: 50 });
  });

  it('a mouse press with another button than the primary is not a tool gesture', () => {
    const ed = new TestEditor().setTool('control');
    ed.pointerDown(40, 50, { mouse: true, button: 2 }).expectToBeIn('control.idle');
    ed.pointerUp();
    expect(ed.doc.handles).toEqual([]);
  });
});

describe('tools: control and attachments', () => {
  it('control: a click on the artwork adds a control handle on the layer under it, rounded to 0.1 px', () => {
    const ed = new TestEditor().setTool('control');
    ed.pointerDown(40.04, 50.06).expectToBeIn('control.placing').pointerUp().expectToBeIn('control.idle');
    expect(ed.doc.handles).toEqual([{ id: 'body-control-1', kind: 'control', layer: 'body', x: 40, y: 50.1 }]);
    expect(ed.selection).toMatchObject({ handles: ['body-control-1'], layer: 'body' });
  });

  it('control: a click off the artwork says so and changes nothing', () => {
    const ed = new TestEditor().setTool('control');
    const before = ed.doc;
    ed.click(280, 180);
    expect(ed.doc).toBe(before);
    expect(ed.state.message).toEqual({ text: 'Click on the artwork to add a control handle', kind: 'error' });
  });

  it('hits layers by their rest mesh when one is prepared', () => {
    // A triangle covering only the body's lower-left half.
    const ed = new TestEditor().mesh('body', { vertices: [0, 0, 0, 100, 200, 100], triangles: [0, 1, 2] }).setTool('control');
    ed.click(190, 10);
    expect(ed.doc.handles).toEqual([]);
    ed.click(20, 80);
    expect(ed.doc.handles.map((h) => h.layer)).toEqual(['body']);
  });

  for (const tool of ['hinge', 'weld'] as const) {
    it(`${tool}: a click sets the child layer's attachment; a top-level layer is refused`, () => {
      const ed = new TestEditor().setTool(tool);
      ed.pointerDown(160, 30).expectToBeIn('attach.placing').pointerUp();
      const att = ed.doc.handles.find((h) => h.kind === 'attachment')!;
      expect(att).toMatchObject({ layer: 'tail', x: 160, y: 30, attach: tool });
      expect(ed.selection).toMatchObject({ handles: [att.id], layer: 'tail' });
      // A second click moves the one attachment.
      ed.click(165, 35);
      expect(ed.doc.handles.filter((h) => h.kind === 'attachment')).toHaveLength(1);
      expect(ed.handle(att.id)).toMatchObject({ x: 165, y: 35 });
      const before = ed.doc;
      ed.state.select({ layer: 'body' });
      ed.click(20, 20);
      expect(ed.doc).toBe(before);
      expect(ed.state.message?.kind).toBe('error');
    });
  }
});

describe('tools: rigs', () => {
  for (const tool of RIG_TOOLS) {
    it(`${tool}: shift-click places the origin, clicks add response handles in order to one rig`, () => {
      const ed = new TestEditor().setTool(tool as Tool);
      ed.pointerDown(20, 50, { shift: true }).expectToBeIn('rig.placing').pointerUp().expectToBeIn('rig.idle');
      ed.click(60, 50).click(100, 50);
      expect(ed.doc.rigs).toHaveLength(1);
      const rig = ed.doc.rigs[0];
      const origins = rig.type === 'follow' ? [rig.origin] : rig.origins;
      expect(origins.map((id) => ed.handle(id!)?.kind)).toEqual(['origin']);
      expect(rig.handles.map((id) => [ed.handle(id)!.x, ed.handle(id)!.kind])).toEqual([
        [60, 'response'],
        [100, 'response'],
      ]);
      expect(ed.selection.rig).toBe(rig.id);
      expect(ed.undoLabels).toEqual([`new ${tool} rig`, 'add origin', 'add response handle', 'add response handle']);
      // One undo takes back the last click only.
      ed.undo();
      expect(ed.doc.rigs[0].handles).toHaveLength(1);
    });
  }

  it('shift-click on a control handle makes it the origin instead of adding one', () => {
    const ed = withControl().setTool('follow');
    ed.click(41, 50, { shift: true }).click(80, 50);
    const rig = ed.doc.rigs[0];
    expect(rig.type === 'follow' && rig.origin).toBe('body-control-1');
    expect(ed.doc.handles.filter((h) => h.kind === 'origin')).toEqual([]);
  });

  it('a second rig tool of another kind starts a new rig; a click off the artwork is refused', () => {
    const ed = new TestEditor().setTool('follow').click(60, 50).setTool('rest-lattice').click(70, 50);
    expect(ed.doc.rigs.map((r) => r.type)).toEqual(['follow', 'rest']);
    const before = ed.doc;
    ed.click(290, 190);
    ed.click(290, 190, { shift: true });
    expect(ed.doc).toBe(before);
    expect(ed.state.message?.text).toMatch(/Shift-click on the artwork/);
  });
});

describe('tools: forces and emitters', () => {
  it('wind: the drag sets direction and strength (2 × length px/s); a click keeps the wind', () => {
    const ed = new TestEditor().setTool('wind');
    ed.pointerDown(10, 10).pointerMove(40, 50).expectToBeIn('force.aiming');
    expect(ed.preview.arrow).toEqual({ from: [10, 10], to: [40, 50], kind: 'wind' });
    ed.pointerUp();
    expect(ed.doc.forces.wind).toEqual({ speed: 100, direction: Math.round(Math.atan2(40, 30) * 1000) / 1000, randomness: 0.3 });
    expect(ed.preview.arrow).toBeNull();
    ed.click(50, 50);
    expect(ed.doc.forces.wind?.speed).toBe(100);
  });

  it('gravity: the drag sets direction and magnitude (4 × length px/s²); a click sets normal gravity', () => {
    const ed = new TestEditor().setTool('gravity');
    ed.drag([0, 0], [-50, 0]);
    expect(ed.doc.forces.gravity).toEqual({ magnitude: 200, direction: Math.round(Math.PI * 1000) / 1000 });
    ed.click(10, 10);
    expect(ed.doc.forces.gravity).toEqual({ magnitude: 980, direction: Math.PI / 2 });
  });

  it('emitter: the drag is the spawn segment, emitting at right angles to it; a click makes an 80 px one', () => {
    const ed = new TestEditor().setTool('emitter');
    ed.pointerDown(10.4, 20).pointerMove(60, 20).expectToBeIn('emitter.aiming').pointerUp();
    expect(ed.doc.emitters).toHaveLength(1);
    expect(ed.doc.emitters[0]).toMatchObject({ a: [10, 20], b: [60, 20], direction: Math.round((Math.PI / 2) * 1000) / 1000 });
    expect(ed.selection.emitter).toBe(ed.doc.emitters[0].id);
    ed.click(100, 100);
    expect(ed.doc.emitters[1]).toMatchObject({ a: [100, 100], b: [180, 100] });
  });
});
