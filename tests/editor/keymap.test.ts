import { describe, expect, it } from 'vitest';
import { TestEditor } from './TestEditor';
import { KEYMAP, shortcutRows, toolKey } from '../../src/editor/keymap';
import type { Tool } from '../../src/editor/store';

/** Two control handles and a follow rig, three undo steps. */
function rigged(): TestEditor {
  return new TestEditor().setTool('control').click(40, 50).click(60, 50).setTool('select');
}

describe('keymap: undo and redo', () => {
  it('Ctrl/⌘ Z undoes, Shift Ctrl Z and Ctrl Y redo, and the default is stopped', () => {
    const ed = rigged();
    const [d0, d2] = [ed.state.past[0].doc, ed.doc];
    ed.keyDown('z', { ctrl: true });
    expect(ed.lastPrevented).toBe(true);
    expect(ed.doc.handles).toHaveLength(1);
    ed.keyDown('z', { meta: true });
    expect(ed.doc).toBe(d0);
    ed.keyDown('Z', { ctrl: true, shift: true });
    expect(ed.doc.handles).toHaveLength(1);
    ed.keyDown('y', { ctrl: true });
    expect(ed.doc).toBe(d2);
    expect(ed.state.future).toEqual([]);
  });

  it('does nothing while typing in a field, or with z alone', () => {
    const ed = rigged();
    const before = ed.doc;
    ed.keyDown('z', { ctrl: true, typing: true });
    expect(ed.lastPrevented).toBe(false);
    ed.keyDown('z');
    expect(ed.doc).toBe(before);
  });
});

describe('keymap: selection and editing', () => {
  it('Ctrl A selects every handle, Ctrl G groups them in one undo step, Esc clears and picks Select', () => {
    const ed = rigged();
    ed.keyDown('a', { ctrl: true });
    expect(ed.selection.handles).toEqual(ed.doc.handles.map((h) => h.id));
    ed.keyDown('g', { ctrl: true });
    expect(ed.doc.groups).toHaveLength(1);
    expect(ed.doc.groups[0]).toMatchObject({ id: ed.selection.group, name: 'Group 1', handles: ed.doc.handles.map((h) => h.id) });
    expect(ed.undoLabels.at(-1)).toBe('group handles');
    ed.setTool('wind').keyDown('Escape');
    expect(ed.selection.handles).toEqual([]);
    expect(ed.state.tool).toBe('select');
    // Ctrl G with nothing selected adds no group.
    ed.keyDown('g', { ctrl: true });
    expect(ed.doc.groups).toHaveLength(1);
  });

  it('Delete and Backspace delete the selected handles; with none selected the key is left to the browser', () => {
    const ed = rigged();
    const [a, b] = ed.doc.handles.map((h) => h.id);
    ed.state.select({ handles: [a] });
    ed.keyDown('Delete');
    expect(ed.doc.handles.map((h) => h.id)).toEqual([b]);
    expect(ed.undoLabels.at(-1)).toBe('delete handle');
    ed.state.select({ handles: [b] });
    ed.keyDown('Backspace');
    expect(ed.doc.handles).toEqual([]);
    expect(ed.lastPrevented).toBe(true);
    ed.keyDown('Backspace');
    expect(ed.lastPrevented).toBe(false);
    expect(ed.undoLabels).toEqual(['add control handle', 'add control handle', 'delete handle', 'delete handle']);
  });

  it('M switches between rig and perform mode; a tool key goes back to rig mode', () => {
    const ed = new TestEditor();
    ed.keyDown('m');
    expect(ed.state.mode).toBe('perform');
    ed.expectToBeIn('disabled');
    ed.keyDown('f');
    expect(ed.state.mode).toBe('rig');
    ed.expectToBeIn('rig.idle');
    ed.keyDown('M');
    expect(ed.state.mode).toBe('perform');
  });
});

describe('keymap: tools', () => {
  const expected: [string, boolean, Tool][] = [
    ['v', false, 'select'],
    ['c', false, 'control'],
    ['h', false, 'hinge'],
    ['j', false, 'weld'],
    ['f', false, 'follow'],
    ['l', false, 'rest-lattice'],
    ['o', false, 'rest-rope'],
    ['k', false, 'collision-open'],
    ['K', true, 'collision-closed'],
    ['w', false, 'wind'],
    ['g', false, 'gravity'],
    ['e', false, 'emitter'],
  ];
  for (const [key, shift, tool] of expected) {
    it(`${shift ? 'Shift ' : ''}${key.toUpperCase()} picks ${tool}, not with Ctrl, Alt or while typing`, () => {
      const ed = new TestEditor().setTool(tool === 'select' ? 'control' : 'select');
      const before = ed.state.tool;
      ed.keyDown(key, { shift, alt: true });
      ed.keyDown(key, { shift, typing: true });
      if (key !== 'g') ed.keyDown(key, { shift, ctrl: true });
      expect(ed.state.tool).toBe(before);
      ed.keyDown(key, { shift });
      expect(ed.state.tool).toBe(tool);
      expect(ed.doc.handles).toEqual([]);
    });
  }

  it('every tool has exactly one key, shown on its button', () => {
    const tools = KEYMAP.filter((b) => b.action.startsWith('tool:')).map((b) => b.action);
    expect(new Set(tools).size).toBe(tools.length);
    expect(expected.map(([, , t]) => toolKey(t))).toEqual(['V', 'C', 'H', 'J', 'F', 'L', 'O', 'K', '⇧K', 'W', 'G', 'E']);
  });
});

describe('keymap: app actions', () => {
  it('Space, ., 0, U, ? and 1–6 run the app actions, in that order, and only when not typing', () => {
    const ed = new TestEditor();
    for (const k of [' ', '.', '0', 'u', '?', '1', '2', '3', '4', '5', '6', '7']) ed.keyDown(k, k === '?' ? { shift: true } : {});
    ed.keyDown(' ', { typing: true });
    ed.keyDown('1', { ctrl: true });
    expect(ed.appActions).toEqual(['pause', 'step', 'rest', 'hud', 'help', 'overlay:0', 'overlay:1', 'overlay:2', 'overlay:3', 'overlay:4', 'overlay:5']);
  });

  it('Escape closes a question first, then open dialogs (even while typing), then clears the selection', () => {
    const ed = rigged();
    ed.state.select({ handles: [ed.doc.handles[0].id] });
    ed.questionOpen = true;
    ed.dialogOpen = true;
    ed.keyDown('Escape', { typing: true });
    expect(ed.appActions).toEqual(['dismiss-question']);
    ed.keyDown('Escape', { typing: true });
    expect(ed.appActions).toEqual(['dismiss-question', 'close-dialogs']);
    ed.keyDown('Escape', { typing: true });
    expect(ed.selection.handles).toHaveLength(1);
    ed.keyDown('Escape');
    expect(ed.selection.handles).toEqual([]);
  });

  it('the shortcuts list is made from the keymap', () => {
    const rows = new Map(shortcutRows());
    expect(rows.get('Ctrl/⌘ Z')).toBe('Undo');
    expect(rows.get('Shift Ctrl/⌘ Z, Ctrl/⌘ Y')).toBe('Redo');
    expect(rows.get('K / Shift K')).toBe('Collision rig: open / closed');
    expect(rows.get('Delete, Backspace')).toBe('Delete the selected handles');
    expect(rows.get('Space')).toMatch(/Pause/);
    expect(rows.get('Esc')).toMatch(/Clear the selection/);
    // Every binding the user can press is in the list.
    const listed = shortcutRows().map(([k]) => k).join(' | ');
    for (const b of KEYMAP) if (!['dismiss-question', 'close-dialogs'].includes(b.action) && !b.action.startsWith('overlay:')) expect(listed).toContain(b.keys[0] === ' ' ? 'Space' : b.keys[0] === 'Escape' ? 'Esc' : b.keys[0].length === 1 ? b.keys[0].toUpperCase() : b.keys[0]);
  });
});
