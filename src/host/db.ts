/**
 * The app's one way into IndexedDB (through the `idb` library), with one error policy:
 *
 * - What the user made (projects, takes) is kept or refused loudly. Every failure rejects with a
 *   StorageError that says what was being done, where (database and store) and why ("the
 *   browser's storage is full", "another tab ..."). A write is one transaction, so a failed write
 *   changes nothing: what was saved before is still there.
 * - What can be recomputed (the mesh and weights cache) degrades to "no cache": a failure logs
 *   one warning per database and cause and reads as a miss; writes are dropped.
 * - Tabs: when another tab opens a newer version of a database, this tab closes its connection
 *   (so that upgrade is not blocked) and reopens on its next use; an older-versioned database
 *   the newer code cannot use ("reload the page") and an upgrade blocked by another tab still
 *   holding the old version open ("close the other tabs") are StorageErrors. A connection the
 *   browser closes is reopened on the next use.
 */
import { openDB, type IDBPDatabase, type IDBPObjectStore, type IDBPTransaction } from 'idb';

export class StorageError extends Error {
  constructor(message: string, options?: { cause?: unknown }) {
    super(message, options);
    this.name = 'StorageError';
  }
}

export interface DatabaseSpec {
  name: string;
  version: number;
  /** What it holds, for messages ("projects", "takes", "the mesh cache"). */
  label: string;
  /** The object stores, created when missing: an in-line key path (else keys are given) and indexes on fields. */
  stores: Record<string, { keyPath?: string; indexes?: string[] }>;
  /** Migrations beyond creating missing stores, from `oldVersion` up to `version`. */
  upgrade?(db: IDBPDatabase, oldVersion: number): void;
  /** 'durable': failures reject (projects, takes); 'cache': failures warn and read as a miss. */
  policy: 'durable' | 'cache';
}

/** A transaction (typed as read-write so every method is callable; the mode given to `run` is what applies). */
export type Tx = IDBPTransaction<unknown, string[], 'readwrite'>;
export type Store = IDBPObjectStore<unknown, string[], string, 'readwrite'>;

/** Why an IndexedDB operation failed, in words a user can act on. */
function reason(e: unknown): string {
  const name = (e as { name?: string } | null)?.name;
  const message = (e as { message?: string } | null)?.message ?? String(e);
  if (name === 'QuotaExceededError') return "the browser's storage for this site is full (free some space or delete old projects or takes)";
  if (name === 'VersionError') return 'a newer version of this app has changed the database: reload the page';
  if (name === 'DataCloneError') return `the value cannot be stored (${message})`;
  return name && !message.includes(name) ? `${name}: ${message}` : message;
}

export class Database {
  private connection: Promise<IDBPDatabase> | null = null;
  private readonly warned = new Set<string>();

  constructor(readonly spec: DatabaseSpec) {}

  /** The open connection (opened on first use, reopened after another tab or the browser closed it). */
  open(): Promise<IDBPDatabase> {
    if (this.connection) return this.connection;
    const { name, version, label } = this.spec;
    const where = `IndexedDB database "${name}"`;
    const opening = new Promise<IDBPDatabase>((resolve, reject) => {
      if (typeof indexedDB === 'undefined') {
        reject(new StorageError(`${label}: this browser offers no IndexedDB here (a private window?), so nothing can be stored in ${where}`));
        return;
      }
      let abandoned = false;
      const forget = (): void => {
        if (this.connection === opening) this.connection = null;
      };
      openDB(name, version, {
        upgrade: (db, oldVersion) => {
          for (const [store, { keyPath, indexes = [] }] of Object.entries(this.spec.stores)) {
            if (db.objectStoreNames.contains(store)) continue;
            const created = db.createObjectStore(store, keyPath ? { keyPath } : undefined);
            for (const field of indexes) created.createIndex(field, field);
          }
          this.spec.upgrade?.(db, oldVersion);
        },
        blocked: () => {
          abandoned = true;
          reject(new StorageError(`${label}: another tab of this app still has an older version of ${where} open; close the other tabs and try again`));
        },
        // Another tab wants a newer version: step aside at once (so it is not blocked), reopen on the next use.
        blocking: (_current, _wanted, event) => {
          (event.target as IDBDatabase).close();
          forget();
        },
        terminated: forget,
      }).then(
        (db) => {
          if (abandoned) db.close();
          else resolve(db);
        },
        (e) => reject(new StorageError(`${label}: ${where} could not be opened: ${reason(e)}`, { cause: e })),
      );
    });
    this.connection = opening;
    opening.catch(() => {
      if (this.connection === opening) this.connection = null;
    });
    return opening;
  }

  /**
   * Runs `body` in one transaction over `stores` and waits until it is committed. `what` says
   * what was being done ("saving project p1"), for the error. Durable databases reject with a
   * StorageError; a cache warns once and resolves to `fallback`.
   */
  async run<T>(what: string, stores: string | string[], mode: IDBTransactionMode, body: (tx: Tx) => Promise<T> | T, fallback?: T): Promise<T> {
    const names = typeof stores === 'string' ? [stores] : stores;
    try {
      return await this.attempt(names, mode, body);
    } catch (e) {
      const error = e instanceof StorageError ? e : new StorageError(`${this.spec.label}: ${what} failed in IndexedDB database "${this.spec.name}" (store ${names.map((s) => `"${s}"`).join(', ')}): ${reason(e)}`, { cause: e });
      if (this.spec.policy === 'durable') throw error;
      // One warning per cause, not per key.
      const key = e instanceof StorageError ? e.message : reason(e);
      if (!this.warned.has(key)) {
        this.warned.add(key);
        console.warn(`${error.message} — continuing without it`);
      }
      return fallback as T;
    }
  }

  /** `run` over one store, handing `body` the store. */
  store<T>(what: string, store: string, mode: IDBTransactionMode, body: (s: Store) => Promise<T> | T, fallback?: T): Promise<T> {
    return this.run(what, store, mode, (tx) => body(tx.objectStore(store)), fallback);
  }

  private async attempt<T>(stores: string[], mode: IDBTransactionMode, body: (tx: Tx) => Promise<T> | T): Promise<T> {
    for (let tries = 0; ; tries++) {
      const db = await this.open();
      let tx: Tx;
      try {
        tx = db.transaction(stores, mode) as unknown as Tx;
      } catch (e) {
        // The connection closed under us (another tab's upgrade, the browser): reopen once.
        if ((e as { name?: string }).name === 'InvalidStateError' && tries === 0) {
          if (this.connection) this.connection = null;
          continue;
        }
        throw e;
      }
      const done = tx.done;
      try {
        const result = await body(tx);
        await done;
        return result;
      } catch (e) {
        done.catch(() => {});
        try {
          tx.abort();
        } catch {
          // already finished or aborted
        }
        throw e;
      }
    }
  }

  /** Closes the connection (tests; a later use reopens it). */
  async close(): Promise<void> {
    const c = this.connection;
    this.connection = null;
    if (c) (await c.catch(() => null))?.close();
  }
}
