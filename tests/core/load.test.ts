/**
 * The one loader (src/core/sim/load.ts): the same steps run by a synchronous source (Node's files)
 * and an asynchronous one (the browser's shape: every answer a promise) give the same character
 * and the same refusals with the same JSON paths; a source that stops is not a refusal.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { parseCharacterJson } from '../../src/core/format/validate';
import { ValidationError } from '../../src/core/format/check';
import type { AlphaMask } from '../../src/core/geometry/types';
import { PrepareCancelled, type LayerGeometry } from '../../src/core/sim/prepare';
import { checkImages, prepareDocument, runAsync, runSync, type LayerSource } from '../../src/core/sim/load';
import { startCharacter } from '../../src/core/sim/start';
import { runTrace } from '../../src/core/sim/trace';
import { EXAMPLES_DIR, fileSource, loadCharacter } from '../../src/node/load';

const dir = join(EXAMPLES_DIR, 'airplane');
const doc = () => parseCharacterJson(readFileSync(join(dir, 'character.json'), 'utf8'));

/** The same source, answering later (as the browser's IndexedDB and worker do). */
function later<I, D>(s: LayerSource<I, D>): LayerSource<I, D> {
  const wait = <T>(f: () => T) => new Promise<T>((resolve, reject) => setTimeout(() => { try { resolve(f()); } catch (e) { reject(e); } }, 0));
  return { read: (l) => wait(() => s.read(l) as I), size: s.size, decode: (l, i) => wait(() => s.decode(l, i) as D), geometry: (l, j, i, d) => wait(() => s.geometry(l, j, i, d) as Awaited<ReturnType<typeof s.geometry>>) };
}

function paths(e: unknown): string[] {
  if (!(e instanceof ValidationError)) throw e;
  return e.problems.map((p) => `${p.path}: ${p.message}`);
}

describe('one loader, a synchronous and an asynchronous source', () => {
  const cache = new Map<string, LayerGeometry>();

  it('the same prepared character and the same motion either way (geometry computed twice); a cache answers the third time', async () => {
    const sync = runSync(prepareDocument(doc(), fileSource(dir, undefined, undefined, cache)));
    const async_ = await runAsync(prepareDocument(doc(), later(fileSource(dir))));
    const again = runSync(prepareDocument(doc(), fileSource(dir, undefined, undefined, cache)));
    expect(Object.values(sync.timings).every((t) => !t.cached && t.seconds > 0)).toBe(true);
    expect(Object.values(again.timings).every((t) => t.cached && t.seconds === 0)).toBe(true);
    expect(again.prepared.layers[0].geometry).toBe(sync.prepared.layers[0].geometry);
    expect(async_.prepared.layers[0].geometry).not.toBe(sync.prepared.layers[0].geometry);
    expect(async_.prepared.layers.map((l) => l.def.id)).toEqual(sync.prepared.layers.map((l) => l.def.id));
    const script = { fps: 24, tracks: [{ handle: sync.prepared.doc.handles.find((h) => h.kind === 'control')!.id, keys: [[0, 400, 300], [1, 600, 250]] as [number, number, number][] }] };
    const a = await startCharacter(sync.prepared);
    const b = await startCharacter(async_.prepared);
    const ta = JSON.stringify(runTrace(a, script, 24));
    expect(JSON.stringify(runTrace(b, script, 24))).toBe(ta);
    a.destroy();
    b.destroy();
    // And the CLIs' entry runs the same steps.
    expect(loadCharacter(dir).prepared.layers.map((l) => l.geometry.mesh.vertices.length)).toEqual(sync.prepared.layers.map((l) => l.geometry.mesh.vertices.length));
  });

  it('every image problem is named with its JSON path, the same from either source', async () => {
    const d = doc();
    d.layers[0].image = 'gone.png';
    d.layers[2].image = 'character.json';
    const base = fileSource(dir);
    const expected = ['layers[0].image: layer "plane": image "gone.png" not found', 'layers[2].image: layer "pilot": not a PNG file'];
    let sync: string[] = [];
    try {
      runSync(checkImages(d, base));
    } catch (e) {
      sync = paths(e);
    }
    expect(sync.map((p) => p.replace(/ \(looked in .*\)$/, ''))).toEqual(expected);
    const async_ = await runAsync(checkImages(d, later(base))).then(() => [], paths);
    expect(async_).toEqual(sync);
  });

  it('an image that does not decode is refused after the budgets, naming only that layer', async () => {
    const base = fileSource(dir);
    const broken: LayerSource<Uint8Array, AlphaMask> = { ...base, decode: (l, png) => (l.id === 'pilot' ? Promise.reject(new Error('the image could not be decoded')) : base.decode(l, png)) };
    const got = await runAsync(prepareDocument(doc(), broken)).then(() => [], paths);
    expect(got).toEqual(['layers[2].image: layer "pilot": the image could not be decoded']);
  });

  it('a source that stops is not a refusal: PrepareCancelled comes through; a sync run refuses a late source', async () => {
    const base = fileSource(dir);
    const stopping: LayerSource<Uint8Array, AlphaMask> = { ...base, geometry: () => Promise.reject(new PrepareCancelled()) };
    await expect(runAsync(prepareDocument(doc(), stopping))).rejects.toBeInstanceOf(PrepareCancelled);
    expect(() => runSync(prepareDocument(doc(), later(base)))).toThrow(/synchronous load was given a source that answers later/);
  });
});
