/**
 * The browser's side of the one loader (src/core/sim/load.ts): image bytes from URLs or IndexedDB,
 * meshes and weights from the prepare worker (cached in IndexedDB), textures from the same bytes.
 * The render page loads through `loadCharacter`; the editor's session through `browserSource`
 * with its own geometry in memory.
 */
import { Texture } from 'pixi.js';
import { parseCharacterJson } from '../core/format/validate';
import type { CharacterDocument, LayerDef } from '../core/format/types';
import { alternativeKey } from '../core/sim/swaps';
import { pngSize, type PreparedCharacter } from '../core/sim/prepare';
import { prepareDocument, runAsync, type GeometrySource, type LayerSource, type LayerTimings } from '../core/sim/load';
import { browserPrepareWorker, PrepareClient } from './prepareClient';

const client = new PrepareClient(browserPrepareWorker('prepare'));

export interface LoadedCharacter {
  doc: CharacterDocument;
  prepared: PreparedCharacter;
  textures: Map<string, Texture>;
  /** Seconds spent preparing each layer (0 when it came from the cache). */
  timings: LayerTimings;
}

async function fetchBytes(url: string): Promise<Uint8Array> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
  return new Uint8Array(await res.arrayBuffer());
}

export async function fetchDocument(url: string): Promise<CharacterDocument> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
  try {
    return parseCharacterJson(await res.text());
  } catch (e) {
    throw new Error(`${url}: ${(e as Error).message}`);
  }
}

export async function textureFromBytes(bytes: Uint8Array, label: string): Promise<Texture> {
  const blob = new Blob([bytes as Uint8Array<ArrayBuffer>], { type: 'image/png' });
  let bitmap: ImageBitmap;
  try {
    bitmap = await createImageBitmap(blob, { premultiplyAlpha: 'premultiply' });
  } catch {
    throw new Error(`${label}: the image could not be decoded`);
  }
  return Texture.from(bitmap);
}

/**
 * The textures of a layer's swap set, keyed by `alternativeKey`, all loaded ahead (a swap is then
 * only a texture change). Each must have the size of the layer's own image (`base`): they share
 * its mesh.
 */
export async function alternativeTextures(layer: LayerDef, base: Texture, bytesOf: (ref: string) => Promise<Uint8Array>, into: Map<string, Texture>): Promise<void> {
  for (const [j, alt] of (layer.alternatives ?? []).entries()) {
    const where = `layer "${layer.id}" alternative "${alt.id}" (layers[…].alternatives[${j}].image)`;
    const bytes = await bytesOf(alt.image).catch((e: Error) => {
      throw new Error(`${where}: ${e.message}`);
    });
    const t = await textureFromBytes(bytes, where);
    if (t.width !== base.width || t.height !== base.height) {
      throw new Error(`${where}: the image is ${t.width}×${t.height} px; every image of a swap set has the size of the layer's own image (${base.width}×${base.height} px), since they share its mesh`);
    }
    into.set(alternativeKey(layer.id, alt.id), t);
  }
}

/** A layer's geometry from the prepare worker (computed there, or read from its IndexedDB cache). */
export function workerGeometry(client: PrepareClient, onProgress?: (layer: LayerDef, fraction: number) => void): GeometrySource<Uint8Array, Texture> {
  return async (layer, job, png) => {
    const r = await client.prepareLayer(job, png, onProgress && ((f) => onProgress(layer, f)));
    return { geometry: r.geometry, cached: r.cached };
  };
}

/**
 * Images by reference (`bytes`: a URL's, a stored image's), each decoded into a texture once
 * (`textures`, by image reference, kept by the caller across loads), geometry as given.
 */
export function browserSource(bytes: (ref: string) => Promise<Uint8Array>, geometry: GeometrySource<Uint8Array, Texture>, textures = new Map<string, Texture>()): LayerSource<Uint8Array, Texture> {
  return {
    read: (layer) => bytes(layer.image),
    size: pngSize,
    async decode(layer, png) {
      const known = textures.get(layer.image);
      if (known) return known;
      let t: Texture;
      try {
        t = await textureFromBytes(png, '');
      } catch {
        throw new Error('the image could not be decoded (a corrupt or truncated PNG)');
      }
      textures.set(layer.image, t);
      return t;
    },
    geometry,
  };
}

/**
 * Prepares a document through a browser source: the prepared character, each layer's texture
 * (by layer id) and its swap sets' textures (by alternativeKey), and the layers' timings.
 */
export async function loadWithSource(doc: CharacterDocument, source: LayerSource<Uint8Array, Texture>, bytes: (ref: string) => Promise<Uint8Array>): Promise<LoadedCharacter> {
  const { prepared, timings, images } = await runAsync(prepareDocument(doc, source));
  const textures = new Map(doc.layers.map((l) => [l.id, images.get(l.id)!.decoded]));
  for (const l of doc.layers) await alternativeTextures(l, textures.get(l.id)!, bytes, textures);
  return { doc, prepared, textures, timings };
}

/** Loads a document whose images are relative to `baseUrl` (the render page). */
export function loadCharacter(doc: CharacterDocument, baseUrl: string, onProgress?: (layer: LayerDef, fraction: number) => void): Promise<LoadedCharacter> {
  const bytes = (ref: string) => fetchBytes(/^data:/.test(ref) ? ref : new URL(ref, baseUrl).href);
  return loadWithSource(doc, browserSource(bytes, workerGeometry(client, onProgress)), bytes);
}
