import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseCharacter, parseCharacterJson } from '../../src/core/format/validate';
import type { CharacterDocument } from '../../src/core/format/types';
import * as C from '../../src/editor/commands';
import { createEditorStore } from '../../src/editor/store';
import { editorWarnings, engineDocument } from '../../src/editor/warnings';
import { changes } from '../../src/editor/changes';

const airplane = (): CharacterDocument => parseCharacterJson(readFileSync('public/examples/airplane/character.json', 'utf8'));
/** The airplane without its follow rig and the rig's handles (the study's follow task). */
const bare = (): CharacterDocument => C.deleteRig(airplane(), 'banner-follow', true);
const valid = (doc: CharacterDocument) => expect(() => parseCharacter(JSON.parse(JSON.stringify(doc)))).not.toThrow();

describe('editor store: undo and redo', () => {
  it('restores the exact document, step by step, and redo replays it', () => {
    const store = createEditorStore();
    const d0 = airplane();
    store.getState().open('p1', d0);
    const s = store.getState;
    s().apply('rename', (d) => C.setName(d, 'Stunt plane'));
    const d1 = s().doc!;
    s().apply('hide pilot', (d) => C.setLayer(d, 'pilot', { visible: false }));
    const d2 = s().doc!;
    s().apply('stretch', (d) => C.setRigParams(d, 'banner-follow', { stretchiness: 10 }));
    const d3 = s().doc!;
    expect(s().past.map((e) => e.label)).toEqual(['rename', 'hide pilot', 'stretch']);
    expect(s().undo()).toBe(true);
    expect(s().doc).toBe(d2);
    s().undo();
    s().undo();
    expect(s().doc).toBe(d0);
    expect(JSON.stringify(s().doc)).toBe(JSON.stringify(airplane()));
    expect(s().undo()).toBe(false);
    s().redo();
    s().redo();
    s().redo();
    expect(s().doc).toBe(d3);
    expect(s().redo()).toBe(false);
    expect(d1.name).toBe('Stunt plane');
  });

  it('a new edit after undo drops the redo stack', () => {
    const store = createEditorStore();
    store.getState().open('p', airplane());
    const s = store.getState;
    s().apply('a', (d) => C.setName(d, 'A'));
    s().undo();
    expect(s().canRedo()).toBe(true);
    s().apply('b', (d) => C.setName(d, 'B'));
    expect(s().canRedo()).toBe(false);
    expect(s().past).toHaveLength(1);
  });

  it('coalesces a slider gesture into one undo step, and a new gesture starts a new one', () => {
    const store = createEditorStore();
    const d0 = airplane();
    store.getState().open('p', d0);
    const s = store.getState;
    for (const v of [60, 70, 80, 90]) s().apply('Follow strength', (d) => C.setRigParams(d, 'banner-follow', { followStrength: v }), { coalesce: 'fs' });
    expect(s().past).toHaveLength(1);
    s().endGesture();
    s().apply('Follow strength', (d) => C.setRigParams(d, 'banner-follow', { followStrength: 20 }), { coalesce: 'fs' });
    expect(s().past).toHaveLength(2);
    s().undo();
    expect(s().doc!.rigs[0].params.followStrength).toBe(90);
    s().undo();
    expect(s().doc).toBe(d0);
  });

  it('a failing command changes nothing and says why', () => {
    const store = createEditorStore();
    const d0 = airplane();
    store.getState().open('p', d0);
    const ok = store.getState().apply('weld plane', (d) => C.setAttachment(d, 'plane', 1, 1, 'weld'));
    expect(ok).toBe(false);
    expect(store.getState().doc).toBe(d0);
    expect(store.getState().past).toHaveLength(0);
    expect(store.getState().message?.text).toMatch(/top-level layer/);
  });

  it('an unchanged result is not an undo step; selection drops deleted ids', () => {
    const store = createEditorStore();
    store.getState().open('p', airplane());
    const s = store.getState;
    expect(s().apply('noop', (d) => d)).toBe(false);
    s().select({ handles: ['banner-trail-01', 'banner-trail-02'], rig: 'banner-follow' });
    s().apply('delete', (d) => C.deleteHandles(d, ['banner-trail-01']));
    expect(s().selection.handles).toEqual(['banner-trail-02']);
    s().apply('delete rig', (d) => C.deleteRig(d, 'banner-follow'));
    expect(s().selection.rig).toBeNull();
  });
});

describe('editor commands', () => {
  it('rigging the banner from scratch: origin by shift-click, chain in click order', () => {
    let doc = bare();
    expect(doc.rigs).toEqual([]);
    expect(doc.handles.some((h) => h.kind === 'response' || h.kind === 'origin')).toBe(false);
    const rig = C.newRig(doc, 'follow');
    doc = C.addRig(doc, rig);
    expect(editorWarnings(doc).map((w) => w.message).join()).toMatch(/no response handles/);
    const xs = [370, 320, 270, 220];
    for (const x of xs) doc = C.addRigHandle(doc, rig.id, 'banner', x, 290, false).doc;
    expect(editorWarnings(doc).map((w) => w.message).join()).toMatch(/no origin handle/);
    expect(engineDocument(doc).rigs).toEqual([]);
    const r = C.addRigHandle(doc, rig.id, 'banner', 402, 290, true);
    doc = r.doc;
    expect(editorWarnings(doc)).toEqual([]);
    expect(engineDocument(doc)).toBe(doc);
    const f = doc.rigs[0];
    expect(f.type === 'follow' && f.origin).toBe(r.id);
    expect(f.handles.map((id) => doc.handles.find((h) => h.id === id)!.x)).toEqual(xs);
    expect(f.handles.every((id) => doc.handles.find((h) => h.id === id)!.tags!.includes('trailing'))).toBe(true);
    valid(doc);
  });

  it('an existing attachment can be a rig origin; a response cannot', () => {
    let doc = C.addRig(bare(), C.newRig(bare(), 'rest-lattice', undefined, 'tutu'));
    doc = C.addToRig(doc, 'tutu', 'banner-hinge', true);
    expect(doc.rigs[0].type === 'rest' && doc.rigs[0].origins).toEqual(['banner-hinge']);
    doc = C.addRigHandle(doc, 'tutu', 'banner', 200, 290, false).doc;
    const resp = doc.rigs[0].handles[0];
    expect(() => C.addToRig(doc, 'tutu', resp, true)).toThrow(/response handle/);
    expect(() => C.addToRig(doc, 'tutu', 'plane-control', false)).toThrow(/only response handles/);
    valid(doc);
  });

  it('deleting handles removes them from rigs and groups', () => {
    let doc = airplane();
    doc = C.addGroup(doc, ['banner-trail-09', 'banner-trail-10'], 'cloth').doc;
    doc = C.deleteHandles(doc, ['banner-origin', 'banner-trail-10']);
    const f = doc.rigs[0];
    expect(f.type === 'follow' && f.origin).toBeNull();
    expect(f.handles).not.toContain('banner-trail-10');
    expect(doc.groups[0].handles).toEqual(['banner-trail-09']);
    valid(doc);
  });

  it('deleting a rig with its handles keeps handles other rigs use, and their tags', () => {
    let doc = airplane();
    doc = C.addRig(doc, C.newRig(doc, 'rest-rope', undefined, 'rope'));
    doc = C.addToRig(doc, 'rope', 'banner-trail-05', false);
    doc = C.addToRig(doc, 'rope', 'banner-hinge', true);
    doc = C.setGroupOverride(C.addGroup(doc, ['banner-trail-01'], 'g', 'g').doc, 'g', 'banner-follow', { stretchiness: 5 });
    doc = C.deleteRig(doc, 'banner-follow', true);
    expect(doc.handles.find((h) => h.id === 'banner-trail-05')!.tags).toEqual(['rest']);
    expect(doc.handles.some((h) => h.id === 'banner-trail-01')).toBe(false);
    expect(doc.handles.some((h) => h.id === 'banner-origin')).toBe(false);
    expect(doc.handles.some((h) => h.id === 'banner-hinge')).toBe(true);
    expect(doc.groups[0].overrides).toEqual({});
    valid(doc);
  });

  it('layers: draw order, parent (no loops), attachment by click', () => {
    let doc = airplane();
    doc = C.moveLayer(doc, 'banner', 'up');
    expect(C.drawOrder(doc).map((l) => l.id)).toEqual(['pilot', 'banner', 'propeller', 'plane']);
    expect(() => C.setParent(doc, 'plane', 'banner')).toThrow(/loop/);
    doc = C.setAttachment(doc, 'banner', 420, 292, 'weld');
    expect(doc.handles.filter((h) => h.layer === 'banner' && h.kind === 'attachment')).toEqual([{ id: 'banner-hinge', kind: 'attachment', layer: 'banner', x: 420, y: 292, attach: 'weld', name: 'Tow hook' }]);
    doc = C.setParent(doc, 'banner', null);
    expect(doc.handles.some((h) => h.id === 'banner-hinge')).toBe(false);
    valid(doc);
    doc = C.setParent(doc, 'banner', 'plane');
    doc = C.setAttachment(doc, 'banner', 414, 290, 'hinge');
    expect(doc.handles.find((h) => h.layer === 'banner' && h.kind === 'attachment')!.attach).toBe('hinge');
    valid(doc);
  });

  it('group overrides per rig and for every rig; clearing removes the entry', () => {
    let doc = airplane();
    const g = C.addGroup(doc, ['banner-trail-01', 'banner-trail-02'], 'rope');
    doc = C.setGroupOverride(g.doc, g.id, 'banner-follow', { stretchiness: 2 });
    doc = C.setGroupOverride(doc, g.id, '*', { followStrength: 90 });
    expect(doc.groups[0].overrides).toEqual({ 'banner-follow': { stretchiness: 2 }, '*': { followStrength: 90 } });
    valid(doc);
    doc = C.setGroupOverride(doc, g.id, 'banner-follow', { stretchiness: undefined });
    expect(doc.groups[0].overrides).toEqual({ '*': { followStrength: 90 } });
  });

  it('follow return duration: a number of frames or null for ∞; params can be cleared', () => {
    let doc = C.setRigParams(airplane(), 'banner-follow', { followReturnDuration: 12 });
    expect(doc.rigs[0].params.followReturnDuration).toBe(12);
    doc = C.setRigParams(doc, 'banner-follow', { followReturnDuration: null });
    expect(doc.rigs[0].params.followReturnDuration).toBeNull();
    valid(doc);
    doc = C.setRigParams(doc, 'banner-follow', { followReturnDuration: undefined, stretchiness: undefined });
    expect('followReturnDuration' in doc.rigs[0].params).toBe(false);
    expect('stretchiness' in doc.rigs[0].params).toBe(false);
  });

  it('forces and emitters', () => {
    let doc = C.setWind(airplane(), { speed: 100, direction: 0, randomness: 0.3 });
    doc = C.setGravity(doc, { magnitude: 980, direction: Math.PI / 2 });
    const e = C.addEmitter(doc, { a: [0, 0], b: [100, 0], direction: Math.PI / 2, speed: 50, rate: 10, lifetime: 3, radius: 4 });
    doc = C.updateEmitter(e.doc, e.id, { bounce: 0.5, friction: 0.2 });
    valid(doc);
    expect(doc.emitters[0]).toMatchObject({ id: 'emitter-1', bounce: 0.5, friction: 0.2 });
    doc = C.setWind(C.deleteEmitter(doc, e.id), null);
    expect(doc.forces).toEqual({ gravity: { magnitude: 980, direction: Math.PI / 2 } });
  });

  it('collision rigs being built are switched off for the engine until complete', () => {
    let doc = C.addRig(bare(), C.newRig(bare(), 'collision-closed', undefined, 'edge'));
    doc = C.addRigHandle(doc, 'edge', 'banner', 100, 280, false).doc;
    doc = C.addRigHandle(doc, 'edge', 'banner', 200, 280, false).doc;
    expect(editorWarnings(doc)[0].message).toMatch(/at least 3/);
    valid(engineDocument(doc));
    doc = C.addRigHandle(doc, 'edge', 'banner', 150, 320, false).doc;
    expect(editorWarnings(doc)).toEqual([]);
    valid(doc);
  });
});

describe('what an edit invalidates', () => {
  it('a parameter is live; a tag or group rebuilds rigs; a handle rebuilds its layer only; visibility is display only', () => {
    const d0 = airplane();
    const p = changes(d0, C.setRigParams(d0, 'banner-follow', { followStrength: 99 }));
    expect(p).toEqual({ display: false, params: ['banner-follow'], rigs: false, layers: [], structure: false });
    const g = changes(d0, C.addGroup(d0, ['banner-trail-01']).doc);
    expect(g).toMatchObject({ rigs: true, layers: [], structure: false });
    const m = changes(d0, C.moveHandle(d0, 'banner-trail-03', 316, 295));
    expect(m).toMatchObject({ layers: ['banner'], structure: true, rigs: true });
    const v = changes(d0, C.setLayer(d0, 'pilot', { visible: false }));
    expect(v).toEqual({ display: true, params: [], rigs: false, layers: [], structure: false });
    expect(changes(null, d0).layers).toHaveLength(4);
  });
});
