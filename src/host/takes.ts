/**
 * The takes list, per project, in IndexedDB (database "secondary-motion-takes", store "takes").
 * Until projects exist a project key is the example name or the character's document hash.
 * A stored take keeps the take itself (plain JSON) and, when it was recorded live, the WebM
 * MediaRecorder made of the canvas at the same time.
 */
import type { Take } from '../core/take/types';
import { Database, StorageError, type Store } from './db';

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

/** Durable under db.ts's policy: a failure rejects saying what and where, and changes nothing. */
export const takesDatabase = new Database({
  name: 'secondary-motion-takes',
  version: 1,
  label: 'takes',
  policy: 'durable',
  stores: { [STORE]: { keyPath: 'id', indexes: ['project'] } },
});

function run<T>(what: string, mode: IDBTransactionMode, body: (s: Store) => Promise<T>): Promise<T> {
  return takesDatabase.store(what, STORE, mode, body);
}

function newId(): string {
  return typeof crypto !== 'undefined' && 'randomUUID' in crypto ? crypto.randomUUID() : `${Date.now().toString(36)}-${Math.random().toString(36).slice(2)}`;
}

export async function listTakes(project: string): Promise<StoredTake[]> {
  const all = await run(`listing the takes of project ${project}`, 'readonly', (s) => s.index('project').getAll(IDBKeyRange.only(project)) as Promise<StoredTake[]>);
  return all.sort((a, b) => a.savedAt - b.savedAt);
}

export async function getTake(id: string): Promise<StoredTake | undefined> {
  return run(`reading take ${id}`, 'readonly', (s) => s.get(id) as Promise<StoredTake | undefined>);
}

export async function addTake(project: string, take: Take, video?: Blob): Promise<StoredTake> {
  const rec: StoredTake = { id: newId(), project, savedAt: Date.now(), take, ...(video ? { video } : {}) };
  await run(`saving take "${take.name}" of project ${project}`, 'readwrite', (s) => s.put(rec));
  return rec;
}

/** Changes a stored take in one transaction (read and write together, so no other change is lost). */
export async function updateTake(id: string, change: (t: Take) => Take): Promise<StoredTake> {
  return run(`changing take ${id}`, 'readwrite', async (s) => {
    const rec = (await s.get(id)) as StoredTake | undefined;
    if (!rec) throw new StorageError(`takes: there is no stored take ${id} (deleted in another tab?)`);
    const next = { ...rec, take: change(rec.take) };
    await s.put(next);
    return next;
  });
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
  await run(`deleting take ${id}`, 'readwrite', (s) => s.delete(id));
}

/** Deletes every take of a project (and with them their live videos); how many there were. */
export async function deleteProjectTakes(project: string): Promise<number> {
  return run(`deleting the takes of project ${project}`, 'readwrite', async (s) => {
    const keys = await s.index('project').getAllKeys(IDBKeyRange.only(project));
    await Promise.all(keys.map((k) => s.delete(k)));
    return keys.length;
  });
}
