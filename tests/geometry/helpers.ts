// Synthetic alpha masks and mesh checks shared by the geometry tests.
import { expect } from 'vitest';
import type { AlphaMask, TriMesh } from '../../src/core/geometry/types';
import { MeshLocator } from '../../src/core/geometry/locate';
import { Random } from '../../src/core/util/random';

export function maskFrom(w: number, h: number, inside: (x: number, y: number) => boolean): AlphaMask {
  const data = new Uint8Array(w * h);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) if (inside(x + 0.5, y + 0.5)) data[y * w + x] = 255;
  return { width: w, height: h, data };
}

export const disc = (w: number, h: number, cx: number, cy: number, r: number): AlphaMask =>
  maskFrom(w, h, (x, y) => Math.hypot(x - cx, y - cy) <= r);

export const ring = (w: number, cx: number, r0: number, r1: number): AlphaMask =>
  maskFrom(w, w, (x, y) => { const d = Math.hypot(x - cx, y - cx); return d <= r1 && d >= r0; });

export const lShape = (): AlphaMask =>
  maskFrom(200, 200, (x, y) => x >= 20 && x < 180 && y >= 20 && y < 180 && (x < 80 || y >= 120));

export function noisyDisc(seed: number): AlphaMask {
  const rng = new Random(seed);
  const noise = Array.from({ length: 360 }, () => rng.range(-4, 4));
  const m = maskFrom(256, 256, (x, y) => {
    const a = Math.floor(((Math.atan2(y - 128, x - 128) + Math.PI) / (2 * Math.PI)) * 360) % 360;
    return Math.hypot(x - 128, y - 128) <= 90 + noise[a];
  });
  // speckles near the boundary
  for (let i = 0; i < 200; i++) {
    const a = rng.next() * 2 * Math.PI, r = 90 + rng.range(-6, 6);
    const x = Math.floor(128 + r * Math.cos(a)), y = Math.floor(128 + r * Math.sin(a));
    m.data[y * 256 + x] = 255;
  }
  return m;
}

/** Positive-area triangles, each directed edge at most once, every vertex used. */
export function expectValidMesh(mesh: TriMesh): void {
  const v = mesh.vertices, t = mesh.triangles;
  const nv = v.length / 2;
  expect(t.length % 3).toBe(0);
  expect(t.length).toBeGreaterThan(0);
  const used = new Uint8Array(nv);
  const edges = new Set<number>();
  let minArea = Infinity;
  for (let i = 0; i < t.length; i += 3) {
    const a = t[i], b = t[i + 1], c = t[i + 2];
    used[a] = used[b] = used[c] = 1;
    const area = ((v[2 * b] - v[2 * a]) * (v[2 * c + 1] - v[2 * a + 1]) - (v[2 * b + 1] - v[2 * a + 1]) * (v[2 * c] - v[2 * a])) / 2;
    minArea = Math.min(minArea, area);
    for (const [p, q] of [[a, b], [b, c], [c, a]]) {
      const key = p * nv + q;
      expect(edges.has(key), `directed edge ${p}->${q} used twice (overlap)`).toBe(false);
      edges.add(key);
    }
  }
  expect(minArea).toBeGreaterThan(1e-6);
  expect(used.every((u) => u === 1), 'every vertex used by a triangle').toBe(true);
  for (let i = 0; i < v.length; i++) expect(Number.isFinite(v[i])).toBe(true);
}

/** Number of opaque pixel centres (alpha ≥ threshold) not covered by the mesh. */
export function uncovered(mask: AlphaMask, mesh: TriMesh, originX: number, originY: number, threshold = 8): number {
  const loc = new MeshLocator(mesh);
  let miss = 0;
  for (let y = 0; y < mask.height; y++) for (let x = 0; x < mask.width; x++) {
    if (mask.data[y * mask.width + x] < threshold) continue;
    const r = loc.locate(originX + x + 0.5, originY + y + 0.5);
    if (!r || !r.inside) miss++;
  }
  return miss;
}
