/**
 * The edit flow (docs/architecture.md): an edit carries its kind from the command through the
 * store (`lastEdit`, undo and redo included) to the follower's EditLog, and a parameters-only
 * edit reaches the running rigs through the engine's port (Simulation.setParameters) with no
 * rebuild; where no kind is known the documents are compared (changes()).
 */
import { describe, expect, it } from 'vitest';
import * as C from '../../src/editor/commands';
import { createEditorStore } from '../../src/editor/store';
import { ALL_RIGS, EDIT, EditLog, changes, covers, mergeChanges, type ChangeSet } from '../../src/editor/changes';
import { Simulation } from '../../src/core/sim/simulation';
import type { CharacterDocument, RigDef } from '../../src/core/format/types';
import { dist, drive, pos, start, stripScene, STRIP_X, STRIP_Y } from '../rigs/helpers';
import { twoLayerDoc } from './TestEditor';

/** The two-layer test document with a control, an attachment and a follow rig on the tail. */
function riggedDoc(): CharacterDocument {
  let d = twoLayerDoc();
  d = C.addHandle(d, { id: 'c', kind: 'control', layer: 'body', x: 20, y: 50 });
  d = C.setAttachment(d, 'tail', 155, 40, 'hinge', 'att');
  d = C.addRig(d, C.newRig(d, 'follow', undefined, 'f'));
  d = C.addToRig(d, 'f', 'att', true);
  d = C.addRigHandle(d, 'f', 'tail', 190, 50, false, 'r1').doc;
  return d;
}

describe('a command says what it changes, and the diff agrees', () => {
  const d = riggedDoc();
  const cases: [string, (d: CharacterDocument) => CharacterDocument, ChangeSet][] = [
    ['rig parameter', (x) => C.setRigParams(x, 'f', { followStrength: 80 }), EDIT.params(['f'])],
    ['layer visibility', (x) => C.setLayer(x, 'tail', { visible: false }), EDIT.display()],
    ['layer opacity', (x) => C.setLayer(x, 'tail', { opacity: 0.5 }), EDIT.display()],
    ['layer order', (x) => C.moveLayer(x, 'tail', 'down'), EDIT.display()],
    ['layer name', (x) => C.setLayer(x, 'tail', { name: 'Tail' }), EDIT.display()],
    ['mesh spacing', (x) => C.setLayer(x, 'tail', { mesh: { spacing: 20 } }), EDIT.layers(['tail'])],
    ['attachment type', (x) => C.setAttachType(x, 'att', 'weld'), EDIT.structure()],
    ['rig name', (x) => C.renameRig(x, 'f', 'Tail sway'), EDIT.rigs()],
    ['gravity', (x) => C.setGravity(x, { magnitude: 500, direction: 1.2 }), EDIT.rigs()],
    ['emitter', (x) => C.addEmitter(x, { a: [0, 0], b: [10, 0], direction: 0, speed: 10, rate: 1, lifetime: 1, radius: 2 }).doc, EDIT.rigs()],
    ['move a response handle', (x) => C.moveHandle(x, 'r1', 185, 45), EDIT.handles(d, ['r1'])],
    ['move the attachment', (x) => C.moveHandle(x, 'att', 150, 42), EDIT.handles(d, ['att'])],
    ['set the attachment anew', (x) => C.setAttachment(x, 'tail', 152, 44, 'weld'), EDIT.handles(d, [], ['tail'])],
    ['delete a handle', (x) => C.deleteHandles(x, ['r1']), EDIT.handles(d, ['r1'])],
    ['delete the rig with its handles', (x) => C.deleteRig(x, 'f', true), EDIT.handles(d, ['att', 'r1'])],
    ['character name', (x) => C.setName(x, 'Renamed'), EDIT.none()],
  ];
  it.each(cases)('%s', (_, command, declared) => {
    const found = changes(d, command(d));
    expect(covers(declared, found)).toBe(true);
    // Declared no wider than needed: the diff finds each kind the command names.
    if (declared.params.length) expect(found.params).toEqual(declared.params);
    expect(found.display).toBe(declared.display);
    expect(found.layers).toEqual(declared.layers);
    if (!declared.rigs) expect(found.rigs).toBe(false);
  });

  it('a parameter edit is parameters only, for that rig', () => {
    expect(changes(d, C.setRigParams(d, 'f', { followStrength: 80 }))).toEqual({ display: false, params: ['f'], rigs: false, layers: [], structure: false });
  });

  it('covers: a rig rebuild covers parameters, a parameter edit does not cover a rebuild', () => {
    expect(covers(EDIT.rigs(), EDIT.params(['f']))).toBe(true);
    expect(covers(EDIT.params(['f']), EDIT.rigs())).toBe(false);
    expect(covers(EDIT.params([ALL_RIGS]), EDIT.params(['f', 'g']))).toBe(true);
    expect(covers(EDIT.params(['f']), EDIT.params(['g']))).toBe(false);
    expect(mergeChanges(EDIT.params(['f']), EDIT.params([ALL_RIGS])).params).toEqual([ALL_RIGS]);
    expect(mergeChanges(EDIT.display(), EDIT.layers(['tail']))).toEqual({ display: true, params: [], rigs: true, layers: ['tail'], structure: true });
  });
});

describe('the store records each edit with its kind', () => {
  it('a slider drag is one undo step of kind params; undo and redo carry the same kind', () => {
    const store = createEditorStore();
    const s = () => store.getState();
    s().open('p', riggedDoc());
    expect(s().lastEdit).toEqual({ from: null, to: s().doc, change: null });
    const d0 = s().doc!;
    for (const v of [60, 70, 80]) s().apply('follow strength', (d) => C.setRigParams(d, 'f', { followStrength: v }), { coalesce: 'f.followStrength', change: EDIT.params(['f']) });
    expect(s().past).toHaveLength(1);
    expect(s().lastEdit!.change).toEqual(EDIT.params(['f']));
    expect(s().past[0].change).toEqual(EDIT.params(['f']));
    const d1 = s().doc!;
    s().endGesture();
    s().apply('hide tail', (d) => C.setLayer(d, 'tail', { visible: false }), { change: EDIT.display() });
    const d2 = s().doc!;
    s().undo();
    expect(s().lastEdit).toEqual({ from: d2, to: d1, change: EDIT.display() });
    s().undo();
    // The inverse of the whole coalesced drag: back to d0, parameters of rig f.
    expect(s().lastEdit).toEqual({ from: d1, to: d0, change: EDIT.params(['f']) });
    expect(changes(d1, d0)).toEqual(EDIT.params(['f']));
    s().redo();
    expect(s().lastEdit).toEqual({ from: d0, to: d1, change: EDIT.params(['f']) });
    s().redo();
    expect(s().lastEdit).toEqual({ from: d1, to: d2, change: EDIT.display() });
  });

  it('coalescing merges the kinds of the merged edits; an edit without a kind is unknown', () => {
    const store = createEditorStore();
    const s = () => store.getState();
    s().open('p', riggedDoc());
    s().apply('a', (d) => C.setRigParams(d, 'f', { followStrength: 70 }), { coalesce: 'k', change: EDIT.params(['f']) });
    s().apply('a', (d) => C.setLayer(d, 'tail', { opacity: 0.4 }), { coalesce: 'k', change: EDIT.display() });
    expect(s().past[0].change).toEqual(mergeChanges(EDIT.params(['f']), EDIT.display()));
    s().apply('a', (d) => C.setName(d, 'x'), { coalesce: 'k' });
    expect(s().lastEdit!.change).toBeNull();
    expect(s().past[0].change).toBeNull(); // one part unknown: the whole step is
  });
});

describe('EditLog: what changed between the running document and a newer one', () => {
  function follow(): { store: ReturnType<typeof createEditorStore>; log: EditLog } {
    const store = createEditorStore();
    const log = new EditLog();
    store.subscribe((st, prev) => st.doc && st.doc !== prev.doc && log.record(st.doc, st.lastEdit));
    store.getState().open('p', riggedDoc());
    return { store, log };
  }

  it('merges the edits that lead there, through undo; consume forgets those used', () => {
    const { store, log } = follow();
    const s = () => store.getState();
    const d0 = s().doc!;
    s().apply('p', (d) => C.setRigParams(d, 'f', { followStrength: 70 }), { change: EDIT.params(['f']) });
    s().apply('v', (d) => C.setLayer(d, 'tail', { visible: false }), { change: EDIT.display() });
    s().undo();
    s().apply('m', (d) => C.setLayer(d, 'tail', { mesh: { spacing: 20 } }), { change: EDIT.layers(['tail']) });
    const d3 = s().doc!;
    const got = log.between(d0, d3)!;
    expect(got.change).toEqual({ display: true, params: ['f'], rigs: true, layers: ['tail'], structure: true });
    expect(covers(got.change, changes(d0, d3))).toBe(true);
    expect(got.used).toBe(4);
    log.consume(got.used);
    expect(log.size).toBe(0);
    expect(log.between(d3, d3)!.change).toEqual(EDIT.none());
  });

  it('an edit without a kind, or a document opened whole, breaks the chain: compare then', () => {
    const { store, log } = follow();
    const s = () => store.getState();
    const d0 = s().doc!;
    s().apply('p', (d) => C.setRigParams(d, 'f', { followStrength: 70 }), { change: EDIT.params(['f']) });
    const d1 = s().doc!;
    s().apply('raw', (d) => ({ ...d, name: 'edited by hand' }));
    expect(log.between(d0, d1)!.change).toEqual(EDIT.params(['f']));
    expect(log.between(d0, s().doc!)).toBeNull();
    s().open('q', riggedDoc());
    expect(log.between(d1, s().doc!)).toBeNull();
    expect(log.between(null, s().doc!)).toBeNull();
  });
});

describe('the slider to physics: a parameters-only edit through the port', () => {
  const drag = (run: Awaited<ReturnType<typeof start>>) => drive(run, 'c', (t) => [STRIP_X + 250 * t, STRIP_Y + 80 * t], 1);

  it('setParameters reaches the running rig in place: the motion is that of the new parameters', async () => {
    const weak = await start(stripScene({ follow: { followStrength: 5 } }), 'planck');
    const strong = await start(stripScene({ follow: { followStrength: 95 } }), 'planck');
    const edited = await start(stripScene({ follow: { followStrength: 5 } }), 'planck');
    const sys = edited.sim.secondaryMotion;
    const def = edited.prepared.doc.rigs[0];
    const result = edited.sim.setParameters([{ ...def, params: { ...def.params, followStrength: 95 } } as RigDef]);
    expect(result).toEqual({ applied: [def.id], rebuild: [] });
    expect(edited.sim.secondaryMotion).toBe(sys); // nothing was rebuilt
    expect(sys!.describe!().rigs[0].params.followStrength).toBe(95);
    for (const run of [weak, strong, edited]) drag(run);
    const tip = (run: typeof weak) => pos(run, 'r10');
    const toStrong = dist(tip(edited), tip(strong));
    const toWeak = dist(tip(edited), tip(weak));
    console.log(`tip after 1 s: edited→strong ${toStrong.toFixed(3)} px, edited→weak ${toWeak.toFixed(3)} px, weak→strong ${dist(tip(weak), tip(strong)).toFixed(3)} px`);
    expect(toWeak).toBeGreaterThan(1);
    expect(toStrong).toBeLessThan(0.1 * toWeak);
    for (const run of [weak, strong, edited]) run.sim.destroy();
  });

  it('says which rigs it could not change in place', async () => {
    const run = await start(stripScene({ follow: { followStrength: 50 } }), 'planck');
    const def = run.prepared.doc.rigs[0];
    const other: RigDef = { id: 'new', type: 'follow', origin: 'c', handles: ['r1'], params: {} };
    const off: RigDef = { ...other, id: 'off', enabled: false };
    const retyped = { id: def.id, type: 'rest', structure: 'rope', origins: ['c'], handles: def.handles, params: {} } as RigDef;
    expect(run.sim.setParameters([other, off])).toEqual({ applied: [], rebuild: ['new'] });
    expect(run.sim.setParameters([retyped])).toEqual({ applied: [], rebuild: [def.id] });
    run.sim.destroy();
    const bare = new Simulation(stripScene({ follow: { followStrength: 50 } }));
    expect(bare.setParameters([def, off])).toEqual({ applied: [], rebuild: [def.id] });
  });
});
