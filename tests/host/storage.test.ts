/**
 * src/host/db.ts's one error policy, in IndexedDB (fake-indexeddb in Node): projects and takes
 * fail loudly (what, where, why) and keep what was saved; the mesh cache degrades to "no cache"
 * with one warning; another tab's newer version, a blocked upgrade and a connection closed
 * under us are handled.
 */
import 'fake-indexeddb/auto';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { openDB } from 'idb';
import { Database, StorageError, type DatabaseSpec } from '../../src/host/db';
import { createProject, loadProject, saveProject } from '../../src/host/projects';
import { addTake, listTakes, renameTake } from '../../src/host/takes';
import { cacheDatabase, cacheGet, cachePut } from '../../src/host/cache';
import { emptyDocument } from '../../src/editor/commands';
import type { CharacterDocument } from '../../src/core/format/types';
import type { Take } from '../../src/core/take/types';

const fakeTake = (name: string): Take => ({ name, fps: 24, frames: [[]], trim: [0, 1] }) as unknown as Take;
let serial = 0;
const spec = (policy: DatabaseSpec['policy'], version = 1, name = `test-${++serial}`): DatabaseSpec => ({
  name,
  version,
  label: policy === 'cache' ? 'the test cache' : 'test records',
  policy,
  stores: { s: {} },
});
const put = (db: Database, key: string, value: unknown, fallback?: unknown) => db.store(`storing ${key}`, 's', 'readwrite', (s) => s.put(value, key), fallback as IDBValidKey);
const get = (db: Database, key: string) => db.store(`reading ${key}`, 's', 'readonly', (s) => s.get(key), 'miss');

/** Makes IDBObjectStore.put fail like a full disk (the transaction aborts with QuotaExceededError). */
function diskFull() {
  return vi.spyOn(IDBObjectStore.prototype, 'put').mockImplementation(() => {
    throw new DOMException('The quota has been exceeded.', 'QuotaExceededError');
  });
}

afterEach(() => vi.restoreAllMocks());

describe('durable stores (projects, takes)', () => {
  it('a write that cannot be stored rejects naming what and where, and the saved version stays', async () => {
    const doc = emptyDocument('Kept', [64, 64], []);
    const id = await createProject(doc, new Map());
    const bad = { ...doc, name: 'Broken', notCloneable: () => 1 } as unknown as CharacterDocument;
    const err = await saveProject(id, bad).catch((e: unknown) => e);
    expect(err).toBeInstanceOf(StorageError);
    expect((err as Error).message).toMatch(new RegExp(`^projects: saving project ${id} \\("Broken"\\) failed in IndexedDB database "secondary-motion-projects" \\(store "projects"\\): the value cannot be stored`));
    expect((await loadProject(id))!.doc.name).toBe('Kept');
  });

  it('a full disk: the take is refused with the reason, the takes saved before are all there', async () => {
    await addTake('proj', fakeTake('first'), new Blob([new Uint8Array(300)]));
    diskFull();
    const err = await addTake('proj', fakeTake('second')).catch((e: unknown) => e);
    expect((err as Error).message).toMatch(/^takes: saving take "second" of project proj failed in IndexedDB database "secondary-motion-takes" \(store "takes"\): the browser's storage for this site is full/);
    vi.restoreAllMocks();
    const takes = await listTakes('proj');
    expect(takes.map((t) => t.take.name)).toEqual(['first']);
    expect(takes[0].video?.size).toBe(300);
    await expect(renameTake('no-such-id', 'x')).rejects.toThrow(/no stored take no-such-id/);
  });

  it('without IndexedDB: a clear error, not a crash', async () => {
    const saved = globalThis.indexedDB;
    // @ts-expect-error: a browser without IndexedDB (some private windows)
    delete globalThis.indexedDB;
    try {
      await expect(put(new Database(spec('durable')), 'k', 1)).rejects.toThrow(/^test records: this browser offers no IndexedDB here/);
    } finally {
      globalThis.indexedDB = saved;
    }
  });
});

describe('the mesh cache degrades to no cache', () => {
  it('a full disk: the write is dropped with one warning, reads still work', async () => {
    await cachePut('a/1', { v: 1 });
    const warn = vi.spyOn(console, 'warn').mockImplementation(() => {});
    diskFull();
    await expect(cachePut('b/1', { v: 2 })).resolves.toBeUndefined();
    await expect(cachePut('b/2', { v: 3 })).resolves.toBeUndefined();
    expect(warn).toHaveBeenCalledTimes(1);
    expect(String(warn.mock.calls[0][0])).toMatch(/the mesh cache: storing "b\/1" failed .*storage for this site is full.*continuing without it/);
    vi.mocked(IDBObjectStore.prototype.put).mockRestore();
    expect(await cacheGet('a/1')).toEqual({ v: 1 });
    expect(await cacheGet('b/1')).toBeNull();
  });

  it('without IndexedDB every read is a miss and every write a no-op, with one warning', async () => {
    await cacheDatabase.close();
    const saved = globalThis.indexedDB;
    const warn = vi.spyOn(console, 'warn').mockImplementation(() => {});
    // @ts-expect-error: a browser without IndexedDB
    delete globalThis.indexedDB;
    try {
      expect(await cacheGet('a/1')).toBeNull();
      await cachePut('a/2', 1);
      expect(await cacheGet('a/2')).toBeNull();
      expect(warn).toHaveBeenCalledTimes(1);
      expect(String(warn.mock.calls[0][0])).toMatch(/the mesh cache: this browser offers no IndexedDB/);
    } finally {
      globalThis.indexedDB = saved;
    }
    expect(await cacheGet('a/1')).toEqual({ v: 1 });
  });
});

describe('tabs and connections', () => {
  it('another tab opening a newer version is not blocked; this tab then says to reload (durable) or misses (cache)', async () => {
    const durable = new Database(spec('durable'));
    const cache = new Database(spec('cache'));
    await put(durable, 'k', 1);
    await put(cache, 'k', 1);
    for (const name of [durable.spec.name, cache.spec.name]) {
      const newer = await openDB(name, 2, { blocked: () => { throw new Error('blocked by the older tab'); } });
      expect(newer.version).toBe(2);
      newer.close();
    }
    await expect(get(durable, 'k')).rejects.toThrow(/test records: IndexedDB database "test-\d+" could not be opened: a newer version of this app has changed the database: reload the page/);
    const warn = vi.spyOn(console, 'warn').mockImplementation(() => {});
    expect(await get(cache, 'k')).toBe('miss');
    expect(warn).toHaveBeenCalledTimes(1);
  });

  it('an upgrade blocked by an older tab that keeps its connection: a clear error, and it works once that tab is gone', async () => {
    const name = `test-${++serial}`;
    const old = await new Promise<IDBDatabase>((resolve) => {
      const req = indexedDB.open(name, 1);
      req.onupgradeneeded = () => req.result.createObjectStore('s');
      req.onsuccess = () => resolve(req.result);
    });
    const db = new Database(spec('durable', 2, name));
    await expect(put(db, 'k', 1)).rejects.toThrow(/test records: another tab of this app still has an older version of IndexedDB database "test-\d+" open; close the other tabs and try again/);
    old.close();
    await new Promise((r) => setTimeout(r, 20));
    await put(db, 'k', 7);
    expect(await get(db, 'k')).toBe(7);
  });

  it('a connection closed under us (the browser, another tab) is reopened on the next use', async () => {
    const db = new Database(spec('durable'));
    await put(db, 'k', 1);
    (await db.open()).close();
    expect(await get(db, 'k')).toBe(1);
  });
});
