/**
 * Synthetic meshes for the BBW tests and benchmark: a jittered lattice over
 * a rectangle, cells kept where a shape predicate holds at the cell centre,
 * each cell split into two triangles. Seeded, so fully reproducible.
 * Also farthest-point handle placement. Not used by the solver itself.
 */
import type { TriMesh } from '../../src/core/geometry/types';

export type ShapePredicate = (x: number, y: number) => boolean;

export const SHAPES: Record<string, ShapePredicate> = {
  square: () => true,
  /** L shape: the unit square minus its upper-right quadrant. */
  ell: (x, y) => !(x > 0.5 && y > 0.5),
  /** Annulus-like square with a square hole in the middle. */
  hole: (x, y) => !(Math.abs(x - 0.5) < 0.2 && Math.abs(y - 0.5) < 0.2),
};

/** mulberry32 PRNG in [0, 1). */
export function seededRandom(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/**
 * Jittered lattice mesh over [0,1]² with about `targetVertices` vertices
 * (before clipping to `shape`).
 */
export function latticeMesh(targetVertices: number, shape: ShapePredicate = SHAPES.square, seed = 1, jitter = 0.3): TriMesh {
  const k = Math.max(2, Math.round(Math.sqrt(targetVertices)) - 1);
  const rand = seededRandom(seed);
  const d = 1 / k;
  const pts = new Float64Array(2 * (k + 1) * (k + 1));
  for (let r = 0; r <= k; r++) {
    for (let c = 0; c <= k; c++) {
      const i = r * (k + 1) + c;
      const interior = r > 0 && r < k && c > 0 && c < k;
      pts[2 * i] = c * d + (interior ? (rand() * 2 - 1) * jitter * d : 0);
      pts[2 * i + 1] = r * d + (interior ? (rand() * 2 - 1) * jitter * d : 0);
    }
  }
  const tris: number[] = [];
  for (let r = 0; r < k; r++) {
    for (let c = 0; c < k; c++) {
      if (!shape((c + 0.5) * d, (r + 0.5) * d)) continue;
      const a = r * (k + 1) + c, b = a + 1, e = a + k + 1, f = e + 1;
      if ((r + c) % 2 === 0) tris.push(a, b, f, a, f, e);
      else tris.push(a, b, e, b, f, e);
    }
  }
  // Drop unreferenced vertices.
  const remap = new Int32Array((k + 1) * (k + 1)).fill(-1);
  let n = 0;
  for (const v of tris) if (remap[v] < 0) remap[v] = n++;
  const vertices = new Float64Array(2 * n);
  for (let i = 0; i < remap.length; i++) {
    if (remap[i] >= 0) {
      vertices[2 * remap[i]] = pts[2 * i];
      vertices[2 * remap[i] + 1] = pts[2 * i + 1];
    }
  }
  return { vertices, triangles: Uint32Array.from(tris, (v) => remap[v]) };
}

/** `count` well-spread vertex indices by farthest-point sampling from vertex 0. */
export function farthestPointHandles(mesh: TriMesh, count: number): number[] {
  const V = mesh.vertices;
  const n = V.length >> 1;
  const dist = new Float64Array(n).fill(Infinity);
  const out: number[] = [];
  let next = 0;
  for (let c = 0; c < count; c++) {
    out.push(next);
    let best = -1;
    let bestD = -1;
    for (let i = 0; i < n; i++) {
      const dx = V[2 * i] - V[2 * next];
      const dy = V[2 * i + 1] - V[2 * next + 1];
      const dd = dx * dx + dy * dy;
      if (dd < dist[i]) dist[i] = dd;
      if (dist[i] > bestD) {
        bestD = dist[i];
        best = i;
      }
    }
    next = best;
  }
  return out;
}
