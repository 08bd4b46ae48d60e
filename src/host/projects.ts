/**
 * User projects in IndexedDB: one record per project (its character document, name, times) and
 * the layer and particle images, content-addressed, in their own store. A project's document
 * refers to its images as `asset:<hash>`; nothing in a project points at the network, so a
 * project opens offline and an example opened as a project is a copy (copy-on-open).
 *
 * Every edit saves the whole document (small: images are stored once). Writes for one project
 * are serialised and the newest wins, so a reload or a crashed tab loses at most the write in
 * flight.
 *
 * Files: `exportCharacter` writes one JSON file, the character document with every image
 * embedded as a `data:image/png;base64,` URL (docs/character-format.md allows data URLs), which
 * any copy of the app imports. `importCharacter` reads that, or a ZIP holding `character.json`
 * beside its images (the examples' folder layout, zipped).
 */
import { unzipSync } from 'fflate';
import { parseCharacterJson } from '../core/format/validate';
import type { CharacterDocument } from '../core/format/types';
import { contentHash, dataUrlBytes, isPng, pngDataUrl } from '../io/images';
import { artworkKey } from '../core/sim/prepare';
import { decodeAlphaMask } from '../core/geometry/png';
import { cacheDeletePrefixes } from './cache';
import { deleteProjectTakes } from './takes';
import { Database, type Store } from './db';

const PROJECTS = 'projects';
const IMAGES = 'images';
export const ASSET_PREFIX = 'asset:';

export interface ProjectRecord {
  id: string;
  name: string;
  created: number;
  updated: number;
  /** Where it came from (an example's name), for the list. */
  source?: string;
  doc: CharacterDocument;
}

export type ProjectSummary = Omit<ProjectRecord, 'doc'> & { layers: number; rigs: number };

/** Durable under db.ts's policy: a failure rejects saying what and where, and changes nothing. */
export const projectsDatabase = new Database({
  name: 'secondary-motion-projects',
  version: 1,
  label: 'projects',
  policy: 'durable',
  stores: { [PROJECTS]: { keyPath: 'id' }, [IMAGES]: {} },
});

const request = <T>(what: string, store: string, mode: IDBTransactionMode, body: (s: Store) => Promise<T>): Promise<T> => projectsDatabase.store(what, store, mode, body);

export function newProjectId(): string {
  return `p${Date.now().toString(36)}${Math.random().toString(36).slice(2, 8)}`;
}

/** Every image reference in a document (layers and emitters). */
export function imageRefs(doc: CharacterDocument): string[] {
  return [...doc.layers.flatMap((l) => [l.image, ...(l.alternatives ?? []).map((a) => a.image)]), ...doc.emitters.flatMap((e) => (e.image ? [e.image] : []))];
}

export function mapImages(doc: CharacterDocument, f: (ref: string) => string): CharacterDocument {
  return {
    ...doc,
    layers: doc.layers.map((l) => ({ ...l, image: f(l.image), ...(l.alternatives ? { alternatives: l.alternatives.map((a) => ({ ...a, image: f(a.image) })) } : {}) })),
    emitters: doc.emitters.map((e) => (e.image ? { ...e, image: f(e.image) } : e)),
  };
}

export async function putImage(bytes: Uint8Array): Promise<string> {
  const key = contentHash(bytes);
  await request(`storing image ${key}`, IMAGES, 'readwrite', (s) => s.put(bytes, key));
  return ASSET_PREFIX + key;
}

const imageCache = new Map<string, Uint8Array>();

/** The bytes of an image reference: `asset:`, `data:` or a URL. */
export async function getImage(ref: string): Promise<Uint8Array> {
  const hit = imageCache.get(ref);
  if (hit) return hit;
  let bytes: Uint8Array;
  if (ref.startsWith(ASSET_PREFIX)) {
    const v = await request(`reading image ${ref}`, IMAGES, 'readonly', (s) => s.get(ref.slice(ASSET_PREFIX.length)) as Promise<Uint8Array | undefined>);
    if (!v) throw new Error(`image ${ref} is missing from this browser's storage`);
    bytes = v;
  } else if (ref.startsWith('data:')) bytes = dataUrlBytes(ref);
  else {
    const res = await fetch(ref);
    if (!res.ok) throw new Error(`${ref}: HTTP ${res.status}`);
    bytes = new Uint8Array(await res.arrayBuffer());
  }
  imageCache.set(ref, bytes);
  return bytes;
}

export async function listProjects(): Promise<ProjectSummary[]> {
  const all = await request('listing the projects', PROJECTS, 'readonly', (s) => s.getAll() as Promise<ProjectRecord[]>);
  return all
    .map(({ doc, ...rest }) => ({ ...rest, layers: doc.layers.length, rigs: doc.rigs.length }))
    .sort((a, b) => b.updated - a.updated);
}

export async function loadProject(id: string): Promise<ProjectRecord | null> {
  return (await request(`opening project ${id}`, PROJECTS, 'readonly', (s) => s.get(id) as Promise<ProjectRecord | undefined>)) ?? null;
}

const pending = new Map<string, { doc: CharacterDocument; name?: string }>();
const writing = new Map<string, Promise<void>>();

/** Saves a project's document; returns when this (or a newer) version is on disk. */
export function saveProject(id: string, doc: CharacterDocument): Promise<void> {
  pending.set(id, { doc });
  const run = async (): Promise<void> => {
    while (pending.has(id)) {
      const { doc: d } = pending.get(id)!;
      pending.delete(id);
      await request(`saving project ${id} ("${d.name}")`, PROJECTS, 'readwrite', async (s) => {
        const old = (await s.get(id)) as ProjectRecord | undefined;
        const now = Date.now();
        const rec: ProjectRecord = { ...(old ?? { id, created: now }), id, name: d.name, updated: now, doc: d } as ProjectRecord;
        await s.put(rec);
      });
    }
  };
  const prev = writing.get(id) ?? Promise.resolve();
  const next = prev.then(run, run).finally(() => {
    if (writing.get(id) === next) writing.delete(id);
  });
  writing.set(id, next);
  return next;
}

/** Resolves when every save in flight is done. */
export async function flushSaves(): Promise<void> {
  await Promise.all([...writing.values()]);
}

/**
 * A new project from a document and its images (keyed by the document's image strings): the
 * images go to storage and the document refers to them as assets.
 */
export async function createProject(doc: CharacterDocument, images: Map<string, Uint8Array>, source?: string): Promise<string> {
  const refs = new Map<string, string>();
  for (const ref of new Set(imageRefs(doc))) {
    if (ref.startsWith(ASSET_PREFIX)) continue;
    const bytes = images.get(ref) ?? (ref.startsWith('data:') ? dataUrlBytes(ref) : null);
    if (!bytes) throw new Error(`no image data for "${ref}"`);
    refs.set(ref, await putImage(bytes));
  }
  const stored = mapImages(doc, (r) => refs.get(r) ?? r);
  const id = newProjectId();
  const now = Date.now();
  await request(`creating project "${stored.name}"`, PROJECTS, 'readwrite', (s) => s.put({ id, name: stored.name, created: now, updated: now, ...(source ? { source } : {}), doc: stored } satisfies ProjectRecord));
  return id;
}

export async function duplicateProject(id: string): Promise<string> {
  await flushSaves();
  const rec = await loadProject(id);
  if (!rec) throw new Error('that project no longer exists');
  const copy = { ...rec.doc, name: `${rec.name} copy` };
  return createProject(copy, new Map(), rec.source);
}

export async function renameProject(id: string, name: string): Promise<void> {
  await flushSaves();
  await request(`renaming project ${id}`, PROJECTS, 'readwrite', async (s) => {
    const rec = (await s.get(id)) as ProjectRecord | undefined;
    if (rec) await s.put({ ...rec, name, doc: { ...rec.doc, name }, updated: Date.now() });
  });
}

/**
 * Deletes a project and everything it owns: its takes (with their live videos), every stored
 * image no other project uses, and the cached meshes and weights of those images. The project
 * record goes last, with its images in one transaction, so a failure part way (a StorageError)
 * leaves the project listed and the delete can be repeated.
 */
export async function deleteProject(id: string): Promise<void> {
  await flushSaves();
  const unusedImages = (projects: ProjectRecord[], keys: IDBValidKey[]): IDBValidKey[] => {
    const used = new Set(projects.filter((p) => p.id !== id).flatMap((p) => imageRefs(p.doc)).filter((r) => r.startsWith(ASSET_PREFIX)).map((r) => r.slice(ASSET_PREFIX.length)));
    return keys.filter((k) => !used.has(String(k)));
  };
  const what = `deleting project ${id}`;
  const unused = await projectsDatabase.run(what, [PROJECTS, IMAGES], 'readonly', async (tx) => unusedImages(await tx.objectStore(PROJECTS).getAll(), await tx.objectStore(IMAGES).getAllKeys()));
  const artwork = await artworkKeys(unused.map((k) => ASSET_PREFIX + String(k)));
  await deleteProjectTakes(id);
  await cacheDeletePrefixes(artwork);
  // Checked again inside the deleting transaction: another tab may have made a project with these images since.
  const deleted = await projectsDatabase.run(what, [PROJECTS, IMAGES], 'readwrite', async (tx) => {
    const images = tx.objectStore(IMAGES);
    const still = unusedImages(await tx.objectStore(PROJECTS).getAll(), await images.getAllKeys());
    await Promise.all([tx.objectStore(PROJECTS).delete(id), ...still.map((k) => images.delete(k))]);
    return still;
  });
  for (const k of deleted) imageCache.delete(ASSET_PREFIX + String(k));
}

/** The geometry cache's artwork keys of stored images (those that are not PNGs have none). */
async function artworkKeys(refs: string[]): Promise<string[]> {
  const out: string[] = [];
  for (const ref of refs) {
    const bytes = await getImage(ref).catch(() => null);
    try {
      if (bytes && isPng(bytes)) out.push(artworkKey(decodeAlphaMask(bytes)));
    } catch {
      // An image that does not decode was never meshed: nothing cached for it.
    }
  }
  return out;
}

/** Copy-on-open: an example (or any character folder on the web) as a new project. */
export async function projectFromUrl(characterUrl: string, source?: string): Promise<string> {
  const res = await fetch(characterUrl);
  if (!res.ok) throw new Error(`${characterUrl}: HTTP ${res.status}`);
  const doc = parseCharacterJson(await res.text());
  const images = new Map<string, Uint8Array>();
  for (const ref of new Set(imageRefs(doc))) {
    if (ref.startsWith('data:')) continue;
    images.set(ref, await getImage(new URL(ref, characterUrl).href));
  }
  return createProject(doc, images, source);
}

/** One JSON file: the document with every image embedded as a data URL. */
export async function exportCharacter(doc: CharacterDocument): Promise<string> {
  const urls = new Map<string, string>();
  for (const ref of new Set(imageRefs(doc))) urls.set(ref, ref.startsWith('data:') ? ref : pngDataUrl(await getImage(ref)));
  return JSON.stringify(mapImages(doc, (r) => urls.get(r)!), null, 1);
}

/** A character file: our JSON (data URLs), or a ZIP with character.json and its images. */
export function importCharacter(bytes: Uint8Array, fileName: string): { doc: CharacterDocument; images: Map<string, Uint8Array> } {
  const isZip = bytes[0] === 0x50 && bytes[1] === 0x4b;
  if (isZip) {
    let files: Record<string, Uint8Array>;
    try {
      files = unzipSync(bytes);
    } catch (e) {
      throw new Error(`${fileName}: not a readable ZIP file (${(e as Error).message})`);
    }
    const main = Object.keys(files).filter((f) => /(^|\/)character\.json$/.test(f)).sort((a, b) => a.length - b.length)[0];
    if (!main) throw new Error(`${fileName}: the ZIP has no character.json`);
    const dir = main.slice(0, main.length - 'character.json'.length);
    const doc = parseCharacterJson(new TextDecoder().decode(files[main]));
    const images = new Map<string, Uint8Array>();
    for (const ref of imageRefs(doc)) {
      if (ref.startsWith('data:')) continue;
      const f = files[dir + ref.replace(/^\.\//, '')];
      if (!f) throw new Error(`${fileName}: the ZIP has no image "${ref}" (needed by the character)`);
      if (!isPng(f)) throw new Error(`${fileName}: "${ref}" is not a PNG image`);
      images.set(ref, f);
    }
    return { doc, images };
  }
  const text = new TextDecoder().decode(bytes);
  let doc: CharacterDocument;
  try {
    doc = parseCharacterJson(text);
  } catch (e) {
    throw new Error(`${fileName}: ${(e as Error).message}`);
  }
  const missing = imageRefs(doc).filter((r) => !r.startsWith('data:'));
  if (missing.length) throw new Error(`${fileName}: images ${missing.slice(0, 3).join(', ')} are not embedded; import the character as a ZIP with its images, or export it from this app (images embedded)`);
  return { doc, images: new Map() };
}
