/**
 * PNG → AlphaMask (one alpha byte per pixel) with fast-png. Handles RGBA,
 * grey+alpha, RGB/grey (opaque, or transparent where the tRNS colour key
 * matches), palette images (alpha from tRNS) and 1–16-bit depths (16-bit
 * alpha keeps the high byte). Corrupt or truncated files raise MeshError.
 */

import { decode, convertIndexedToRgb } from 'fast-png';
import { MeshError } from './errors';
import type { AlphaMask } from './types';

const SIGNATURE = [137, 80, 78, 71, 13, 10, 26, 10];

export function decodeAlphaMask(bytes: Uint8Array): AlphaMask {
  if (!(bytes instanceof Uint8Array)) throw new MeshError('decodeAlphaMask expects a Uint8Array of PNG bytes');
  if (bytes.length < 8 || SIGNATURE.some((b, i) => bytes[i] !== b)) throw new MeshError('not a PNG file (bad signature)');
  let png: ReturnType<typeof decode>;
  try {
    png = decode(bytes, { checkCrc: true });
  } catch (e) {
    throw new MeshError(`corrupt or truncated PNG: ${(e as Error).message}`);
  }
  const { width, height, channels, depth } = png;
  const n = width * height;
  if (!Number.isInteger(width) || !Number.isInteger(height) || width <= 0 || height <= 0)
    throw new MeshError(`PNG has invalid size ${width}×${height}`);
  const out = new Uint8Array(n);
  const src = png.data;
  const expected = png.palette ? 0 : n * channels;
  if (!png.palette && depth >= 8 && src.length < expected)
    throw new MeshError(`corrupt or truncated PNG: ${src.length} samples for ${width}×${height}×${channels}`);

  if (png.palette) {
    let rgb: Uint8Array;
    try {
      rgb = convertIndexedToRgb(png);
    } catch (e) {
      throw new MeshError(`corrupt palette PNG: ${(e as Error).message}`);
    }
    const c = png.palette[0]?.length ?? 3;
    if (c === 4) for (let i = 0; i < n; i++) out[i] = rgb[4 * i + 3];
    else out.fill(255);
    return { width, height, data: out };
  }
  const hi = (v: number): number => (depth === 16 ? v >> 8 : v);
  if (channels === 4 || channels === 2) {
    for (let i = 0; i < n; i++) out[i] = hi(src[i * channels + channels - 1]);
    return { width, height, data: out };
  }
  out.fill(255);
  const key = png.transparency;
  if (key && key.length >= channels) {
    if (depth >= 8) {
      for (let i = 0; i < n; i++) {
        let match = true;
        for (let c = 0; c < channels; c++) if (src[i * channels + c] !== key[c]) { match = false; break; }
        if (match) out[i] = 0;
      }
    } else if (channels === 1) {
      // packed low-depth grey: rows are byte aligned
      const rowBytes = Math.ceil((width * depth) / 8);
      const mask = (1 << depth) - 1;
      for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) {
        const bit = x * depth;
        const byte = src[y * rowBytes + (bit >> 3)];
        const v = (byte >> (8 - depth - (bit & 7))) & mask;
        if (v === key[0]) out[y * width + x] = 0;
      }
    }
  }
  return { width, height, data: out };
}
