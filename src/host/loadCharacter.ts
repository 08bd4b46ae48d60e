/**
 * Browser-side loading: a character document and its layer images from URLs; meshes and weights
 * come from the prepare worker (cached), textures from the same image bytes.
 */
import { Texture } from 'pixi.js';
import { parseCharacterJson } from '../core/format/validate';
import type { CharacterDocument, LayerDef } from '../core/format/types';
import { alternativeKey } from '../core/sim/swaps';
import { assembleCharacter, layerJob, LayerPrepareError, prepareRefusal, type LayerGeometry, type PreparedCharacter } from '../core/sim/prepare';
import { browserPrepareWorker, PrepareClient } from './prepareClient';

const client = new PrepareClient(browserPrepareWorker('prepare'));

export interface LoadProgress {
  layer: string;
  index: number;
  count: number;
  fraction: number;
  cached?: boolean;
}

export interface LoadedCharacter {
  doc: CharacterDocument;
  prepared: PreparedCharacter;
  textures: Map<string, Texture>;
  /** Seconds spent preparing each layer (0 when it came from the cache). */
  timings: Record<string, { seconds: number; cached: boolean; vertices: number; minAngleDeg: number }>;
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

/** Loads a document whose images are relative to `baseUrl`. */
export async function loadCharacter(doc: CharacterDocument, baseUrl: string, onProgress?: (p: LoadProgress) => void): Promise<LoadedCharacter> {
  const geometries = new Map<string, LayerGeometry>();
  const textures = new Map<string, Texture>();
  const timings: LoadedCharacter['timings'] = {};
  let index = 0;
  for (const layer of doc.layers) {
    const url = /^data:/.test(layer.image) ? layer.image : new URL(layer.image, baseUrl).href;
    const bytes = await fetchBytes(url).catch((e: Error) => {
      throw new Error(`layer "${layer.id}": ${e.message}`);
    });
    textures.set(layer.id, await textureFromBytes(bytes, `layer "${layer.id}" (${layer.image})`));
    await alternativeTextures(layer, textures.get(layer.id)!, (ref) => fetchBytes(/^data:/.test(ref) ? ref : new URL(ref, baseUrl).href), textures);
    const i = index++;
    onProgress?.({ layer: layer.id, index: i, count: doc.layers.length, fraction: 0 });
    const t0 = performance.now();
    const result = await client.prepareLayer(layerJob(doc, layer), bytes, (fraction) => onProgress?.({ layer: layer.id, index: i, count: doc.layers.length, fraction })).catch((e: Error) => {
      throw e instanceof LayerPrepareError ? prepareRefusal(doc, [e]) : new Error(`layer "${layer.id}": ${e.message}`);
    });
    geometries.set(layer.id, result.geometry);
    timings[layer.id] = { seconds: result.cached ? 0 : (performance.now() - t0) / 1000, cached: result.cached, vertices: result.geometry.mesh.vertices.length / 2, minAngleDeg: result.geometry.stats.minAngleDeg };
    onProgress?.({ layer: layer.id, index: i, count: doc.layers.length, fraction: 1, cached: result.cached });
  }
  return { doc, prepared: assembleCharacter(doc, geometries), textures, timings };
}
