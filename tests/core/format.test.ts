import { describe, expect, it } from 'vitest';
import { parseCharacter, parseCharacterJson } from '../../src/core/format/validate';
import { ValidationError } from '../../src/core/format/check';
import { puppetDoc } from '../helpers/puppet';

function base(): Record<string, any> {
  return JSON.parse(JSON.stringify(puppetDoc()));
}

function problems(doc: unknown): string[] {
  try {
    parseCharacter(doc);
  } catch (e) {
    expect(e).toBeInstanceOf(ValidationError);
    return (e as ValidationError).problems.map((p) => `${p.path}: ${p.message}`);
  }
  return [];
}

describe('character document validation', () => {
  it('accepts a valid document and fills defaults', () => {
    const doc = parseCharacter(base());
    expect(doc.simulation).toEqual({ fps: 24, substeps: 4, seed: 1, backend: 'planck' });
    expect(doc.rigs).toEqual([]);
    expect(doc.layers.map((l) => l.id)).toEqual(['body', 'hat', 'arm']);
  });

  it('round-trips: parsing its own output gives the same document', () => {
    const doc = parseCharacter(base());
    expect(parseCharacter(JSON.parse(JSON.stringify(doc)))).toEqual(doc);
  });

  it('names the path and what was expected for a missing parent', () => {
    const d = base();
    d.layers[2].parent = 'torso';
    expect(problems(d)).toContain('layers[2].parent: no layer "torso"');
  });

  it('reports every problem at once, not just the first', () => {
    const d = base();
    d.layers[1].x = 'left';
    d.handles[0].kind = 'grip';
    d.handles[3].layer = 'leg';
    d.simulation = { fps: 25 };
    const p = problems(d);
    expect(p).toContain('layers[1].x: expected a finite number, got "left"');
    expect(p.some((s) => s.startsWith('handles[0].kind: expected one of'))).toBe(true);
    expect(p).toContain('handles[3].layer: no layer "leg"');
    expect(p.some((s) => s.startsWith('simulation.fps: expected one of 24, 30, 60'))).toBe(true);
    expect(p.length).toBeGreaterThanOrEqual(4);
  });

  it('hangs top-level layers from the stage and refuses parent cycles', () => {
    const two = base();
    two.layers[1].parent = null;
    expect(problems(two)).toEqual(['handles[2].layer: attachment on the top-level layer "hat": attachments tie a child layer to its parent layer']);
    two.handles.splice(2, 1);
    expect(problems(two)).toEqual([]);
    const cycle = base();
    cycle.layers[0].parent = 'arm';
    cycle.layers[2].parent = 'hat';
    cycle.layers[1].parent = 'body';
    const p = problems(cycle);
    expect(p.some((s) => s.includes('no top-level layer'))).toBe(true);
    expect(p.some((s) => s.includes('parent cycle'))).toBe(true);
  });

  it('rejects duplicate ids, attachments on the root, two attachments on a layer', () => {
    const d = base();
    d.handles.push({ id: 'left', kind: 'control', layer: 'body', x: 1, y: 1 });
    d.handles.push({ id: 'rootAttach', kind: 'attachment', layer: 'body', x: 1, y: 1, attach: 'weld' });
    d.handles.push({ id: 'hat2', kind: 'attachment', layer: 'hat', x: 40, y: 0, attach: 'hinge' });
    const p = problems(d);
    expect(p).toContain('handles[5].id: duplicate handle id "left" (also handles[0])');
    expect(p.some((s) => s.startsWith('handles[6].layer: attachment on the top-level layer'))).toBe(true);
    expect(p.some((s) => s.startsWith('handles[7]: layer "hat" already has an attachment'))).toBe(true);
  });

  it('checks rigs: handle kinds, tags and parameter ranges from the paper', () => {
    const d = base();
    d.handles.push({ id: 'r1', kind: 'response', layer: 'arm', x: 150, y: 50, tags: ['rest'] });
    d.rigs = [
      { id: 'f', type: 'follow', origin: 'r1', handles: ['r1', 'ghost'], params: { stretchiness: 120, followStrength: 0 } },
      { id: 'r', type: 'rest', structure: 'lattice', origins: ['hand'], handles: ['r1'], params: { restStrength: 50 } },
    ];
    const p = problems(d);
    expect(p).toContain('rigs[0].origin[0]: handle "r1" is a response handle; an origin must be an origin, control or attachment handle');
    expect(p).toContain('rigs[0].handles[0]: response handle "r1" is not tagged "trailing"');
    expect(p).toContain('rigs[0].handles[1]: no handle "ghost"');
    expect(p).toContain('rigs[0].params.stretchiness: expected at most 100, got 120');
    expect(p).toContain('rigs[0].params.followStrength: expected at least 1, got 0');
    expect(p.some((s) => s.startsWith('rigs[1]'))).toBe(false);
  });

  it('allows a rig without an origin (the editor warns about it)', () => {
    const d = base();
    d.handles.push({ id: 'r1', kind: 'response', layer: 'arm', x: 150, y: 50, tags: ['trailing'] });
    d.rigs = [{ id: 'f', type: 'follow', origin: null, handles: ['r1'], params: {} }];
    expect(problems(d)).toEqual([]);
  });

  it('refuses documents from a newer app, unknown fields and bad JSON', () => {
    const d = base();
    d.version = 99;
    d.layers[0].colour = 'red';
    const p = problems(d);
    expect(p.some((s) => s.startsWith('version: this app reads versions up to 1'))).toBe(true);
    expect(p.some((s) => s.startsWith('layers[0].colour: unknown field'))).toBe(true);
    expect(() => parseCharacterJson('{"format": ')).toThrow(/not valid JSON/);
    expect(() => parseCharacterJson('[]')).toThrow(/\(root\): expected an object/);
  });
});
