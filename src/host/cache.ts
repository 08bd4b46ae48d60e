/**
 * A small IndexedDB cache of prepared layer geometry (meshes and weights). It holds only what
 * can be recomputed, so under db.ts's policy it degrades to "no cache": without IndexedDB
 * (private mode, tests), with the storage full or the database blocked, a read is a miss and a
 * write is dropped, with one warning in the console.
 */
import { Database } from './db';

const STORE = 'layers';

const cache = new Database({
  name: 'secondary-motion-cache',
  version: 1,
  label: 'the mesh cache',
  policy: 'cache',
  stores: { [STORE]: {} },
});

export async function cacheGet<T>(key: string): Promise<T | null> {
  return cache.store(`reading "${key}"`, STORE, 'readonly', async (s) => ((await s.get(key)) as T | undefined) ?? null, null);
}

export async function cachePut(key: string, value: unknown): Promise<void> {
  await cache.store(`storing "${key}"`, STORE, 'readwrite', (s) => s.put(value, key), undefined);
}

/** Deletes every entry whose key starts with `<prefix>/` for one of `prefixes` (an artwork's geometry, all its versions). */
export async function cacheDeletePrefixes(prefixes: string[]): Promise<void> {
  if (prefixes.length === 0) return;
  await cache.store('deleting cached geometry', STORE, 'readwrite', (s) => Promise.all(prefixes.map((p) => s.delete(IDBKeyRange.bound(`${p}/`, `${p}/\uffff`)))), undefined);
}

/** The cache's database (tests close it to simulate another tab or a lost connection). */
export const cacheDatabase = cache;
