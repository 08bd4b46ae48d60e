/**
 * The takes list, per project, in IndexedDB (database "secondary-motion-takes", store "takes").
 * Until projects exist a project key is the example name or the character's document hash.
 * A stored take keeps the take itself (plain JSON) and, when it was recorded live, the WebM
 * MediaRecorder made of the canvas at the same time.
 */
import type { Take } from '../core/take/types';

const DB_NAME = 'secondary-motion-takes';
const DB_VERSION = 1;
const STORE = 'takes';

export interface StoredTake {
  id: string;
  project: string;
  /** Milliseconds since 1970, for ordering. */
  savedAt: number;
  take: Take;
  /** The live recording of the canvas (MediaRecorder), if any. */
  video?: Blob;
}

let dbPromise: Promise<IDBDatabase> | null = null;

function open(): Promise<IDBDatabase> {
  if (!dbPromise) {
    dbPromise = new Promise((resolve, reject) => {
      const req = indexedDB.open(DB_NAME, DB_VERSION);
      req.onupgradeneeded = () => {
        const db = req.result;
        if (!db.objectStoreNames.contains(STORE)) {
          const s = db.createObjectStore(STORE, { keyPath: 'id' });
          s.createIndex('project', 'project');
        }
      };
      req.onsuccess = () => resolve(req.result);
      req.onerror = () => {
        dbPromise = null;
        reject(new Error(`IndexedDB: ${req.error?.message ?? 'could not open the takes database'}`));
      };
    });
  }
  return dbPromise;
}

function run<T>(mode: IDBTransactionMode, fn: (s: IDBObjectStore) => IDBRequest<T>): Promise<T> {
  return open().then(
    (db) =>
      new Promise<T>((resolve, reject) => {
        const tx = db.transaction(STORE, mode);
        const req = fn(tx.objectStore(STORE));
        tx.oncomplete = () => resolve(req.result);
        tx.onerror = () => reject(new Error(`IndexedDB: ${tx.error?.message ?? 'transaction failed'}`));
        tx.onabort = () => reject(new Error(`IndexedDB: ${tx.error?.message ?? 'transaction aborted'}`));
      }),
  );
}

function newId(): string {
  return typeof crypto !== 'undefined' && 'randomUUID' in crypto ? crypto.randomUUID() : `${Date.now().toString(36)}-${Math.random().toString(36).slice(2)}`;
}

export async function listTakes(project: string): Promise<StoredTake[]> {
  const all = await run<StoredTake[]>('readonly', (s) => s.index('project').getAll(IDBKeyRange.only(project)));
  return all.sort((a, b) => a.savedAt - b.savedAt);
}

export async function getTake(id: string): Promise<StoredTake | undefined> {
  return run<StoredTake | undefined>('readonly', (s) => s.get(id));
}

export async function addTake(project: string, take: Take, video?: Blob): Promise<StoredTake> {
  const rec: StoredTake = { id: newId(), project, savedAt: Date.now(), take, ...(video ? { video } : {}) };
  await run('readwrite', (s) => s.put(rec));
  return rec;
}

export async function updateTake(id: string, change: (t: Take) => Take): Promise<StoredTake> {
  const rec = await getTake(id);
  if (!rec) throw new Error(`no stored take ${id}`);
  const next = { ...rec, take: change(rec.take) };
  await run('readwrite', (s) => s.put(next));
  return next;
}

export function renameTake(id: string, name: string): Promise<StoredTake> {
  const clean = name.trim().slice(0, 200) || 'Take';
  return updateTake(id, (t) => ({ ...t, name: clean }));
}

/**
 * Trims the frames shown and exported to [start, end) (clamped; the simulation still runs from
 * frame 0). A side left out keeps its stored value.
 */
export function trimTake(id: string, trim: { start?: number; end?: number }): Promise<StoredTake> {
  return updateTake(id, (t) => {
    const n = t.frames.length;
    const s = Math.max(0, Math.min(n - 1, Math.round(trim.start ?? t.trim[0])));
    const e = Math.max(s + 1, Math.min(n, Math.round(trim.end ?? t.trim[1])));
    return { ...t, trim: [s, e] };
  });
}

export async function deleteTake(id: string): Promise<void> {
  await run('readwrite', (s) => s.delete(id));
}

/** Deletes every take of a project (and with them their live videos); how many there were. */
export async function deleteProjectTakes(project: string): Promise<number> {
  const keys = await run<IDBValidKey[]>('readonly', (s) => s.index('project').getAllKeys(IDBKeyRange.only(project)));
  if (keys.length)
    await run('readwrite', (s) => {
      for (const k of keys.slice(1)) s.delete(k);
      return s.delete(keys[0]);
    });
  return keys.length;
}
