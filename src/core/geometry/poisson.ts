/**
 * Poisson-disk sampling inside a layer's opaque region (Bridson 2007), for
 * automatic response-handle placement (paper: "automatically distribute the
 * response handles in a uniform Poisson distribution according to a
 * user-specified target density (low, medium or high)").
 *
 * Density presets set the minimum distance from the opaque area A (px²):
 * radius = sqrt(A / k) with k = 6 (low), 15 (medium), 40 (high), which gives
 * roughly that many points on compact shapes; `{radius}` sets it directly.
 * Points keep a margin of min(radius/2, 0.25·local max inset) from transparent
 * pixels, are at least `radius` apart, and are deterministic for a seed.
 * Huge masks are sampled on an AND-pooled grid (a cell counts only if all of
 * its pixels are opaque), so points stay inside.
 */

import { Random } from '../util/random';
import { squaredDistanceTransform } from './distance';
import { MeshError } from './errors';
import { validateMask } from './mask';
import type { AlphaMask } from './types';

export type PoissonDensity = 'low' | 'medium' | 'high' | { radius: number };

const PRESET = { low: 6, medium: 15, high: 40 } as const;
const MAX_CELLS = 2048 * 2048;

export function poissonDiskInMask(
  mask: AlphaMask, originX: number, originY: number, density: PoissonDensity, seed: number, alphaThreshold = 8,
): [number, number][] {
  validateMask(mask);
  if (!Number.isFinite(originX) || !Number.isFinite(originY)) throw new MeshError('originX/originY must be finite numbers');
  const { width: W, height: H, data } = mask;
  const f = W * H <= MAX_CELLS ? 1 : Math.ceil(Math.sqrt((W * H) / MAX_CELLS));
  const w = Math.ceil(W / f), h = Math.ceil(H / f);
  const solid = new Uint8Array(w * h).fill(1);
  let area = 0;
  for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) {
    const on = data[y * W + x] >= alphaThreshold;
    if (on) area++;
    else solid[((y / f) | 0) * w + ((x / f) | 0)] = 0;
  }
  // partial cells at the right/bottom edge extend past the image: not solid
  if (W % f) for (let y = 0; y < h; y++) solid[y * w + w - 1] = 0;
  if (H % f) for (let x = 0; x < w; x++) solid[(h - 1) * w + x] = 0;
  if (area === 0) return [];
  let radius: number;
  if (typeof density === 'string') {
    if (!(density in PRESET)) throw new MeshError(`density must be 'low', 'medium', 'high' or {radius} (got ${density})`);
    radius = Math.sqrt(area / PRESET[density]);
  } else {
    radius = density?.radius as number;
    if (!Number.isFinite(radius) || radius <= 0) throw new MeshError(`density.radius must be a positive number (got ${radius})`);
  }
  const rG = radius / f;
  // inset: distance (cells) from each solid cell centre to the nearest non-solid cell centre
  // (outside the grid counts as non-solid)
  const pw = w + 2, ph = h + 2;
  const inset2 = squaredDistanceTransform(pw, ph, (i) => {
    const x = (i % pw) - 1, y = ((i / pw) | 0) - 1;
    return x < 0 || y < 0 || x >= w || y >= h || solid[y * w + x] === 0;
  });
  let maxInset = 0;
  for (let i = 0; i < inset2.length; i++) if (inset2[i] < 1e19 && inset2[i] > maxInset) maxInset = inset2[i];
  maxInset = Math.sqrt(maxInset);
  const margin = Math.max(0.5, Math.min(rG / 2, 0.25 * maxInset));
  const ok = (x: number, y: number): boolean => {
    const cx = Math.floor(x), cy = Math.floor(y);
    if (cx < 0 || cy < 0 || cx >= w || cy >= h) return false;
    const v = inset2[(cy + 1) * pw + cx + 1];
    return Math.sqrt(v) - 0.5 >= margin;
  };
  const eligible: number[] = [];
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) if (ok(x + 0.5, y + 0.5)) eligible.push(y * w + x);
  if (eligible.length === 0) return [];

  const rng = new Random(seed);
  const cs = rG / Math.SQRT2;
  const gc = Math.ceil(w / cs) + 1, gr = Math.ceil(h / cs) + 1;
  const bg = new Int32Array(gc * gr).fill(-1);
  const px: number[] = [], py: number[] = [];
  const far = (x: number, y: number): boolean => {
    const i = Math.floor(x / cs), j = Math.floor(y / cs);
    for (let b = Math.max(0, j - 2); b <= Math.min(gr - 1, j + 2); b++)
      for (let a = Math.max(0, i - 2); a <= Math.min(gc - 1, i + 2); a++) {
        const k = bg[b * gc + a];
        if (k >= 0 && (px[k] - x) ** 2 + (py[k] - y) ** 2 < rG * rG) return false;
      }
    return true;
  };
  const add = (x: number, y: number): void => {
    bg[Math.floor(y / cs) * gc + Math.floor(x / cs)] = px.length;
    px.push(x); py.push(y);
  };
  const grow = (): void => {
    const active = [px.length - 1];
    while (active.length) {
      const ai = rng.int(active.length);
      const k = active[ai];
      let placed = false;
      for (let tries = 0; tries < 30; tries++) {
        const ang = rng.next() * 2 * Math.PI, rad = rG * (1 + rng.next());
        const x = px[k] + rad * Math.cos(ang), y = py[k] + rad * Math.sin(ang);
        if (ok(x, y) && far(x, y)) { add(x, y); active.push(px.length - 1); placed = true; break; }
      }
      if (!placed) { active[ai] = active[active.length - 1]; active.pop(); }
    }
  };
  const first = eligible[rng.int(eligible.length)];
  add((first % w) + 0.5, Math.floor(first / w) + 0.5);
  grow();
  // other islands / unreached pockets: seed from eligible cells far from all points, in a seeded order
  const order = eligible.slice();
  for (let i = order.length - 1; i > 0; i--) { const j = rng.int(i + 1); const t = order[i]; order[i] = order[j]; order[j] = t; }
  for (const c of order) {
    const x = (c % w) + 0.5, y = Math.floor(c / w) + 0.5;
    if (far(x, y)) { add(x, y); grow(); }
  }
  return px.map((x, i) => [originX + x * f, originY + py[i] * f] as [number, number]);
}
