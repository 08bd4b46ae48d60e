/**
 * Hostile and huge input (issue 9): the cases the fuzz suite and the first report found, each
 * refused with a JSON path before work starts, or run finite.
 */
import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { encode } from 'fast-png';
import { parseCharacter } from '../../src/core/format/validate';
import { ValidationError, describe as describeValue, Checker } from '../../src/core/format/check';
import { LIMITS, coordinateBound } from '../../src/core/format/limits';
import type { CharacterDocument, LayerDef } from '../../src/core/format/types';
import { checkPrepareBudget, treeOrder } from '../../src/core/sim/prepare';
import { prepareCharacter } from '../../src/core/sim/build';
import { parsePerformance } from '../../src/core/sim/performance';
import { takeFromScript } from '../../src/core/take/record';
import { parseTake, takeDocument } from '../../src/core/take/validate';
import { loadMasks, REPO_ROOT } from '../../src/node/load';
import { ownWordsProblem, refusalProblem } from '../../src/node/fuzz/run';
import { puppetDoc } from '../helpers/puppet';

function raw(): Record<string, any> {
  return JSON.parse(JSON.stringify(puppetDoc()));
}

/** The refusal's problems as "path: message", or [] when the value is accepted. */
function refusal(f: () => unknown): string[] {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(ValidationError);
    expect(refusalProblem(e as ValidationError)).toBeNull();
    return (e as ValidationError).problems.map((p) => `${p.path}: ${p.message}`);
  }
  return [];
}

function png(w: number, h: number, alpha: (x: number, y: number) => number): Uint8Array {
  const data = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) data.set([200, 100, 50, alpha(x, y)], 4 * (y * w + x));
  return encode({ width: w, height: h, data, channels: 4, depth: 8 });
}

/** A folder with the puppet's three images (opaque squares). */
function puppetFolder(): string {
  const dir = mkdtempSync(join(tmpdir(), 'hostile-'));
  for (const n of ['body', 'hat', 'arm']) writeFileSync(join(dir, `${n}.png`), png(100, 100, () => 255));
  return dir;
}

describe('coordinates stay in a box around the stage', () => {
  const bound = coordinateBound([400, 300]);
  it('refuses a handle at -1e15 or 1e308 and a layer shifted by 1e12, with the path', () => {
    const d = raw();
    d.handles[0].x = -1e15;
    d.handles[1].y = 1e308;
    d.layers[1].x += 1e12;
    expect(refusal(() => parseCharacter(d))).toEqual([
      `layers[1].x: expected at most ${bound}, got ${30 + 1e12}`,
      `handles[0].x: expected at least ${-bound}, got -1000000000000000`,
      `handles[1].y: expected at most ${bound}, got 1e+308`,
    ]);
  });
  it('accepts coordinates at the edge of the box', () => {
    const d = raw();
    d.handles[0].x = bound;
    d.layers[0].y = -bound;
    expect(refusal(() => parseCharacter(d))).toEqual([]);
  });
  it('refuses script keys and take positions outside the box', () => {
    const doc = puppetDoc();
    const script = { fps: 24, tracks: [{ handle: 'left', keys: [[0, 20, 50], [1, 1e308, 50], [2, 20, -1e15]] }] };
    expect(refusal(() => parsePerformance(script, doc))).toEqual([`tracks[0].keys[1][1]: expected at most ${bound}, got 1e+308`, `tracks[0].keys[2][2]: expected at least ${-bound}, got -1000000000000000`]);
    const take = takeFromScript(doc, parsePerformance({ fps: 24, tracks: [{ handle: 'left', keys: [[0, 20, 50]] }] }, doc), 3);
    take.frames[2][0] = [0, 9e5, 50];
    expect(refusal(() => takeDocument(parseTake(JSON.parse(JSON.stringify(take))), doc))).toEqual([`frames[2][0]: position [900000, 50] is outside the character's coordinate box (±${bound} px)`]);
  });
  it('refuses a script key an hour and more away', () => {
    expect(refusal(() => parsePerformance({ tracks: [{ handle: 'h', keys: [[0, 1, 1], [1e308, 1, 1]] }] }))).toEqual(['tracks[0].keys[1][0]: expected at most 3600, got 1e+308']);
  });
});

describe('counts are bounded, and a list over its limit is one problem', () => {
  it('20,000 layers, 100,000 handles, 100,000 handles in one rig', () => {
    const d = raw();
    for (let i = 0; i < 20_000; i++) d.layers.push({ id: `l${i}`, image: 'p.png', x: 0, y: 0, parent: null });
    expect(refusal(() => parseCharacter(d))).toEqual([`layers: expected at most ${LIMITS.layers} layers, got 20003`]);
    const h = raw();
    const rig = { id: 'r', type: 'rest', structure: 'lattice', origins: ['left'], handles: [] as string[], params: {} };
    for (let i = 0; i < 100_000; i++) {
      h.handles.push({ id: `h${i}`, kind: 'response', layer: 'body', x: 10 + (i % 80), y: 10, tags: ['rest'] });
      rig.handles.push(`h${i}`);
    }
    h.rigs = [rig];
    expect(refusal(() => parseCharacter(h))).toEqual([`handles: expected at most ${LIMITS.handles} handles, got 100005`]);
    h.handles.splice(LIMITS.handles - 5);
    rig.handles.splice(LIMITS.handles - 10);
    const p = refusal(() => parseCharacter(h));
    expect(p).toContain(`rigs[0].handles: expected at most ${LIMITS.handlesPerRig} handles, got ${LIMITS.handles - 10}`);
    // body has 2 handles of its own, so the 513th is the 511th added (handles[5 + 510]).
    expect(p).toContain(`handles[${5 + LIMITS.handlesPerLayer - 2}].layer: layer "body" has more than ${LIMITS.handlesPerLayer} handles`);
  });
  it('a chain of 12,000 layers is refused by count, and the tree walk has no recursion', () => {
    const d = raw();
    for (let i = 0; i < 12_000; i++) d.layers.push({ id: `c${i}`, image: 'p.png', x: 0, y: 0, parent: i === 0 ? 'arm' : `c${i - 1}` });
    expect(refusal(() => parseCharacter(d))).toEqual(['layers: expected at most 256 layers, got 12003']);
    // treeOrder on a chain far deeper than any call stack (a document built in code, not read).
    const layers: LayerDef[] = Array.from({ length: 200_000 }, (_, i) => ({ id: `c${i}`, image: 'p.png', x: 0, y: 0, parent: i === 0 ? null : `c${i - 1}`, order: i }));
    const order = treeOrder({ ...puppetDoc(), layers: [...layers].reverse() } as CharacterDocument);
    expect(order).toHaveLength(200_000);
    expect(order[199_999]).toEqual({ layer: layers[199_999], depth: 199_999 });
    expect(order.every((o, i) => o.layer.id === `c${i}`)).toBe(true);
  });
  it('keeps the document order of siblings in the iterative walk', () => {
    const doc = puppetDoc();
    expect(treeOrder(doc).map((o) => `${o.layer.id}@${o.depth}`)).toEqual(['body@0', 'hat@1', 'arm@1']);
  });
});

describe('messages are for people', () => {
  it('never says undefined or a bare NaN, and cuts long strings', () => {
    expect(describeValue(undefined)).toBe('nothing');
    expect(describeValue(Number.NaN)).toBe('the non-finite number NaN');
    const d = raw();
    d.format = undefined;
    d.layers[0].id = 'x'.repeat(100_000);
    d.rigs = [{ id: 'r', type: 'follow', origin: 'y'.repeat(100_000), handles: [], params: {} }];
    const e = (() => {
      try {
        parseCharacter(d);
      } catch (err) {
        return err as ValidationError;
      }
      throw new Error('accepted');
    })();
    expect(e.message).not.toMatch(/undefined/);
    expect(e.message.length).toBeLessThan(2000);
    expect(e.message).toContain('format: expected "secondary-motion/character", got nothing');
    expect(e.message).toContain('layers[0].id: expected at most 200 characters, got 100000');
  });
  it('lists 20 problems, then "and N more", counting past what it keeps', () => {
    const c = new Checker();
    for (let i = 0; i < 5000; i++) c.fail(`a[${i}]`, 'wrong');
    expect(c.problems.length).toBeLessThan(5000);
    expect(() => c.throwIfAny('Thing')).toThrow(/Thing is invalid \(5000 problems\):[\s\S]*a\[19\]: wrong\n {2}… and 4980 more$/);
  });
});

describe('problems found while preparing name the layer or handle', () => {
  it('missing, a folder, not a PNG, corrupt: each layer image with its path', () => {
    const dir = puppetFolder();
    const d = raw();
    d.layers[0].image = 'gone.png';
    mkdirSync(join(dir, 'dir.png'));
    d.layers[1].image = 'dir.png';
    writeFileSync(join(dir, 'arm.png'), new TextEncoder().encode('<svg/>'));
    const doc = parseCharacter(d);
    const p = refusal(() => loadMasks(doc, dir));
    expect(p).toHaveLength(3);
    expect(p[0]).toMatch(/^layers\[0\]\.image: layer "body": image "gone\.png" not found/);
    expect(p[1]).toMatch(/^layers\[1\]\.image: layer "hat": image "dir\.png" is not a file/);
    expect(p[2]).toBe('layers[2].image: layer "arm": not a PNG file');
    const bytes = png(100, 100, () => 255);
    writeFileSync(join(dir, 'arm.png'), bytes.subarray(0, bytes.length - 20));
    writeFileSync(join(dir, 'gone.png'), bytes);
    writeFileSync(join(dir, 'hat.png'), bytes);
    const q = refusal(() => loadMasks(parseCharacter({ ...d, layers: d.layers.map((l: any, i: number) => (i === 1 ? { ...l, image: 'hat.png' } : l)) }), dir));
    expect(q).toHaveLength(1);
    expect(q[0]).toMatch(/^layers\[2\]\.image: layer "arm": corrupt or truncated PNG/);
  });
  it('two handles on one vertex name the handle', () => {
    const dir = puppetFolder();
    const d = raw();
    d.handles[1].x = d.handles[0].x;
    d.handles[1].y = d.handles[0].y;
    const doc = parseCharacter(d);
    expect(refusal(() => prepareCharacter(doc, loadMasks(doc, dir)))).toEqual([
      'handles[1]: layer "body": handle "right" falls on the same mesh vertex as handle "left"; move them apart or use a denser mesh',
    ]);
  });
  it('an image whose header claims 40000×1 px is refused before it is decoded', () => {
    const dir = puppetFolder();
    const bytes = png(100, 100, () => 255);
    new DataView(bytes.buffer).setUint32(16, 40000);
    writeFileSync(join(dir, 'hat.png'), bytes);
    const doc = puppetDoc();
    expect(refusal(() => loadMasks(doc, dir))).toEqual([`layers[1].image: layer "hat": the image is 40000×100 px; at most ${LIMITS.imageSide} px a side and 16 M pixels`]);
  });
  it('a mesh spacing of 2 px on a 2000×2000 image is over the vertex budget; the spacing it suggests fits', () => {
    const d = raw();
    d.layers[0].mesh = { spacing: 2 };
    const doc = parseCharacter(d);
    const sizes = new Map(doc.layers.map((l) => [l.id, { width: 100, height: 100 }]));
    sizes.set('body', { width: 2000, height: 2000 });
    const [e] = checkPrepareBudget(doc, sizes);
    expect(e.where.field).toBe('mesh.spacing');
    const suggested = Number(/use a spacing of (\d+) px/.exec(e.detail)![1]);
    d.layers[0].mesh = { spacing: suggested };
    expect(checkPrepareBudget(parseCharacter(d), sizes)).toEqual([]);
    d.layers[0].mesh = { spacing: suggested - 1 };
    expect(checkPrepareBudget(parseCharacter(d), sizes)).toHaveLength(1);
  });
  it('a mesh spacing of 1000 px on a 960×150 image is refused before meshing (fuzz seed 1, cases 3631 and 3660: over 30 s)', () => {
    const d = raw();
    d.layers[0].mesh = { spacing: 1000 };
    const sizes = new Map<string, { width: number; height: number }>(d.layers.map((l: LayerDef) => [l.id, { width: 100, height: 100 }]));
    sizes.set('body', { width: 960, height: 150 });
    const [e, more] = checkPrepareBudget(parseCharacter(d), sizes);
    expect(more).toBeUndefined();
    expect(e.where.field).toBe('mesh.spacing');
    expect(e.detail).toBe('a mesh spacing of 1000 px is coarser than the 960×150 px image allows; at most 75 px (half its smaller side)');
    d.layers[0].mesh = { spacing: 75 };
    expect(checkPrepareBudget(parseCharacter(d), sizes)).toEqual([]);
  });
  it('100 copies of a 960×500 layer are over the pixel budget of the character', () => {
    const d = raw();
    for (let i = 0; i < 100; i++) d.layers.push({ id: `copy${i}`, image: 'big.png', x: 0, y: 0, parent: i === 0 ? 'arm' : `copy${i - 1}` });
    const doc = parseCharacter(d);
    const sizes = new Map(doc.layers.map((l) => [l.id, { width: 960, height: 500 }]));
    const p = checkPrepareBudget(doc, sizes);
    expect(p).toHaveLength(1);
    // 960×500 = 480,000 px: the 70th image (layers[69]) is the one that crosses 32 M.
    expect(p[0].layerId).toBe(doc.layers[Math.ceil((32 * 1048576) / 480_000) - 1].id);
    expect(p[0].where.field).toBe('image');
  });
});

describe('a preparation can be stopped', () => {
  it('npm run simulate --time-limit exits with a message naming the layer it stopped at', () => {
    const r = spawnSync(join(REPO_ROOT, 'node_modules/.bin/tsx'), ['src/cli/simulate.ts', 'octopus', '--script', 'public/examples/octopus/performance.json', '--frames', '2', '--time-limit', '0.001'], { cwd: REPO_ROOT, encoding: 'utf8', timeout: 120_000 });
    expect(r.status).toBe(1);
    expect(r.stdout).toBe('');
    expect(r.stderr).toMatch(/layers\[\d+\]: layer "[\w-]+": preparation took longer than 0\.001 s \(--time-limit\); stopped while preparing this layer/);
  });
  it('a signal set before the work stops it before any meshing', () => {
    const dir = puppetFolder();
    const doc = puppetDoc();
    const masks = loadMasks(doc, dir);
    expect(refusal(() => prepareCharacter(doc, masks, { aborted: true, reason: 'cancelled by the test' }))).toEqual(['layers[0]: layer "body": cancelled by the test while preparing this layer']);
  });
});

describe("the fuzz suite's judge of refusals", () => {
  const judge = (path: string, message: string) => refusalProblem(new ValidationError('X', [{ path, message }]));
  it('accepts paths with words, and quoted user values', () => {
    expect(judge('layers[0].x', 'expected a finite number, got "NaN"')).toBeNull();
    expect(judge('handles[2].layer', 'no layer "undefined"')).toBeNull();
    expect(judge('(root)', 'not valid JSON: Unexpected token N, "NaN" is not valid JSON')).toBeNull();
    // fuzz seed 1, case 5116: a link whose take quotes the user's "secondary-motion/taNaNke".
    expect(ownWordsProblem('the take in the link is invalid: format: expected "secondary-motion/take", got "secondary-motion/taNaNke"')).toBeNull();
    expect(ownWordsProblem('the link holds NaN')).toMatch(/bare "NaN"/);
  });
  it('refuses "(root)" for a problem inside, our own "undefined" or bare NaN, and floods', () => {
    expect(judge('(root)', 'layer "a": image not found')).toMatch(/only "\(root\)"/);
    expect(judge('a', 'expected a number, got undefined')).toMatch(/"undefined"/);
    expect(judge('a', 'position is NaN')).toMatch(/bare "NaN"/);
    expect(refusalProblem(new ValidationError('X', [{ path: 'a', message: 'x'.repeat(20_000) }]))).toMatch(/message of/);
  });
});
