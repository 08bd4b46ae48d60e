/**
 * Alpha mask preparation: validation, thresholding, cropping to the opaque
 * bounding box (plus a margin for dilation) and — for huge images — OR-pooled
 * downsampling so tracing runs on at most `maxCells` cells. OR pooling keeps
 * coverage: a coarse cell is opaque if any of its pixels is.
 */

import { MeshError } from './errors';
import type { AlphaMask } from './types';

export function validateMask(mask: AlphaMask): void {
  if (!mask || typeof mask !== 'object') throw new MeshError('mask must be an AlphaMask {width, height, data}');
  const { width, height, data } = mask;
  if (!Number.isInteger(width) || width <= 0) throw new MeshError(`mask.width must be a positive integer (got ${width})`);
  if (!Number.isInteger(height) || height <= 0) throw new MeshError(`mask.height must be a positive integer (got ${height})`);
  if (!(data instanceof Uint8Array)) throw new MeshError('mask.data must be a Uint8Array (one alpha byte per pixel)');
  if (data.length !== width * height)
    throw new MeshError(`mask.data has length ${data.length} but width × height = ${width} × ${height} = ${width * height}`);
}

export interface WorkGrid {
  /** Grid size in cells. */
  w: number;
  h: number;
  /** Image pixels per cell side (1 unless downsampled). */
  f: number;
  /** Image-pixel position of the grid's top-left corner. */
  x0: number;
  y0: number;
  /** Contour clamp rectangle in cells (the image edge). */
  clampW: number;
  clampH: number;
  /** 1 where the cell holds at least one pixel with alpha ≥ threshold. */
  bin: Uint8Array;
  opaquePixels: number;
  /** Opaque bounding box in image pixels: [x0, y0, x1, y1) */
  bbox: [number, number, number, number];
}

/** Returns null when no pixel reaches the threshold. `margin` is in image pixels. */
export function buildWorkGrid(mask: AlphaMask, threshold: number, margin: number, marginCells: number, maxCells: number): WorkGrid | null {
  const { width: W, height: H, data } = mask;
  let bx0 = W, by0 = H, bx1 = -1, by1 = -1, count = 0;
  for (let y = 0; y < H; y++) {
    const row = y * W;
    let first = -1, last = -1;
    for (let x = 0; x < W; x++) {
      if (data[row + x] >= threshold) { if (first < 0) first = x; last = x; count++; }
    }
    if (first >= 0) {
      if (first < bx0) bx0 = first;
      if (last > bx1) bx1 = last;
      if (y < by0) by0 = y;
      by1 = y;
    }
  }
  if (count === 0) return null;
  const bw = bx1 - bx0 + 1 + 2 * margin, bh = by1 - by0 + 1 + 2 * margin;
  const f = bw * bh <= maxCells ? 1 : Math.ceil(Math.sqrt((bw * bh) / maxCells));
  const m = margin + marginCells * f;
  const x0 = Math.max(0, bx0 - m), y0 = Math.max(0, by0 - m);
  const x1 = Math.min(W, bx1 + 1 + m), y1 = Math.min(H, by1 + 1 + m);
  const cw = x1 - x0, ch = y1 - y0;
  const w = Math.ceil(cw / f), h = Math.ceil(ch / f);
  const bin = new Uint8Array(w * h);
  for (let y = y0; y < y1; y++) {
    const row = y * W;
    const gy = ((y - y0) / f) | 0;
    for (let x = x0; x < x1; x++) {
      if (data[row + x] >= threshold) bin[gy * w + (((x - x0) / f) | 0)] = 1;
    }
  }
  return { w, h, f, x0, y0, clampW: cw / f, clampH: ch / f, bin, opaquePixels: count, bbox: [bx0, by0, bx1 + 1, by1 + 1] };
}
