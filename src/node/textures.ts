/**
 * Node only (the raster bench and the tests): a character's layer images, and the alternatives
 * of its swap sets, read from their PNG files as the premultiplied textures the CPU rasteriser
 * draws (what an export worker makes of the page's images).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { decode } from 'fast-png';
import type { CharacterDocument } from '../core/format/types';
import { alternativeKey } from '../core/sim/swaps';
import { premultiply, type RasterTexture } from '../export/raster';

/** A PNG's pixels as premultiplied RGBA (8-bit RGBA, RGB, grey and grey+alpha). */
export function pngTexture(path: string): RasterTexture {
  const png = decode(readFileSync(path));
  if (png.depth !== 8 || png.palette) throw new Error(`${path}: only 8-bit, non-palette PNGs are read here`);
  const n = png.width * png.height, c = png.channels, src = png.data;
  const rgba = new Uint8Array(n * 4);
  for (let i = 0; i < n; i++) {
    const g = src[i * c];
    rgba[4 * i] = g;
    rgba[4 * i + 1] = c >= 3 ? src[i * c + 1] : g;
    rgba[4 * i + 2] = c >= 3 ? src[i * c + 2] : g;
    rgba[4 * i + 3] = c === 4 ? src[i * c + 3] : c === 2 ? src[i * c + 1] : 255;
  }
  return premultiply(rgba, png.width, png.height);
}

/** Layer id (or alternativeKey) -> texture, for a document whose images are relative to `folder`. */
export function documentTextures(doc: CharacterDocument, folder: string): Map<string, RasterTexture> {
  const textures = new Map<string, RasterTexture>();
  for (const l of doc.layers) {
    textures.set(l.id, pngTexture(join(folder, l.image)));
    for (const alt of l.alternatives ?? []) textures.set(alternativeKey(l.id, alt.id), pngTexture(join(folder, alt.image)));
  }
  return textures;
}
