/**
 * Deleting a project deletes everything it owns, in IndexedDB (fake-indexeddb in Node): the
 * project, its takes and their live videos, the images no other project uses, and the cached
 * meshes and weights of those images (every version of the handles) — and nothing of another
 * project, nor the cache of an image another project still uses.
 */
import 'fake-indexeddb/auto';
import { describe, expect, it } from 'vitest';
import { encode } from 'fast-png';
import { createProject, deleteProject, listProjects, loadProject } from '../../src/host/projects';
import { addTake, listTakes } from '../../src/host/takes';
import { cacheGet, cachePut } from '../../src/host/cache';
import { emptyDocument } from '../../src/editor/commands';
import { decodeAlphaMask } from '../../src/core/geometry/png';
import { layerJob, layerJobKey } from '../../src/core/sim/prepare';
import type { CharacterDocument, LayerDef } from '../../src/core/format/types';
import type { Take } from '../../src/core/take/types';

/** A small PNG whose alpha is a disc of radius r (distinct r, distinct artwork). */
function disc(r: number): Uint8Array {
  const n = 32;
  const data = new Uint8Array(n * n * 4);
  for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) data.set([200, 80, 40, (x - 16) ** 2 + (y - 16) ** 2 < r * r ? 255 : 0], 4 * (y * n + x));
  return encode({ width: n, height: n, data, channels: 4 });
}

const layer = (id: string, image: string): LayerDef => ({ id, image, x: 0, y: 0, parent: null, order: 0 });

async function storedKeys(doc: CharacterDocument, images: Map<string, Uint8Array>, layerId: string, moves: number[]): Promise<string[]> {
  const l = doc.layers.find((x) => x.id === layerId)!;
  const mask = decodeAlphaMask(images.get(l.image)!);
  // The same artwork cached under several versions of the document (a handle moved around).
  const keys = moves.map((dx) => layerJobKey(layerJob({ ...doc, layers: doc.layers.map((x) => (x.id === layerId ? { ...x, x: dx } : x)) }, { ...l, x: dx }), mask));
  for (const k of keys) await cachePut(k, { geometry: k });
  return keys;
}

const fakeTake = (name: string): Take => ({ name, fps: 24, frames: [[]], trim: [0, 1] }) as unknown as Take;

describe('deleteProject', () => {
  it('takes the project, its takes, videos, unshared images and their cached geometry with it; leaves the rest', async () => {
    const [own, shared, other] = [disc(6), disc(10), disc(14)];
    const imagesA = new Map([['own.png', own], ['shared.png', shared]]);
    const imagesB = new Map([['shared.png', shared], ['other.png', other]]);
    const docA = emptyDocument('A', [64, 64], [layer('own', 'own.png'), layer('shared', 'shared.png')]);
    const docB = emptyDocument('B', [64, 64], [layer('shared', 'shared.png'), layer('other', 'other.png')]);
    const a = await createProject(docA, imagesA);
    const b = await createProject(docB, imagesB);

    const ownKeys = await storedKeys(docA, imagesA, 'own', [0, 3, 7]);
    const sharedKeys = await storedKeys(docA, imagesA, 'shared', [0]);
    const otherKeys = await storedKeys(docB, imagesB, 'other', [0, 5]);
    await addTake(a, fakeTake('a1'), new Blob([new Uint8Array(1000)], { type: 'video/webm' }));
    await addTake(a, fakeTake('a2'));
    await addTake(b, fakeTake('b1'), new Blob([new Uint8Array(500)], { type: 'video/webm' }));
    expect(await listTakes(a)).toHaveLength(2);
    for (const k of [...ownKeys, ...sharedKeys, ...otherKeys]) expect(await cacheGet(k)).toEqual({ geometry: k });

    await deleteProject(a);

    expect(await loadProject(a)).toBeNull();
    expect(await listTakes(a)).toEqual([]);
    for (const k of ownKeys) expect(await cacheGet(k)).toBeNull();
    // What project B still uses is all there.
    expect((await listProjects()).map((p) => p.id)).toEqual([b]);
    const takesB = await listTakes(b);
    expect(takesB.map((t) => t.take.name)).toEqual(['b1']);
    expect(takesB[0].video?.size).toBe(500);
    for (const k of [...sharedKeys, ...otherKeys]) expect(await cacheGet(k)).toEqual({ geometry: k });
    const recB = await loadProject(b);
    expect(recB!.doc.layers.map((l) => l.image.startsWith('asset:'))).toEqual([true, true]);

    // Deleting B too leaves nothing behind.
    await deleteProject(b);
    expect(await listTakes(b)).toEqual([]);
    for (const k of [...sharedKeys, ...otherKeys]) expect(await cacheGet(k)).toBeNull();
  });
});
