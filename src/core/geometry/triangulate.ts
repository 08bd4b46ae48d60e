/**
 * Polygon-with-holes triangulation with interior Steiner points, on top of
 * earcut (ear clipping; a single-vertex hole is treated as a Steiner point).
 * Earcut may skip vertices it finds collinear or coincident; every skipped
 * vertex is re-inserted here by splitting the triangle (or edge) containing
 * it, so every input vertex is used by the output. Output triangles have
 * positive orientation: cross(b − a, c − a) > 0.
 */

import earcut from 'earcut';
import { orient2 } from './quality';

export interface Polygon {
  outer: Float64Array;
  holes: Float64Array[];
}

export interface RawTriangulation {
  vertices: number[];
  triangles: number[];
  /** Vertices earcut dropped that had to be re-inserted. */
  reinserted: number;
  /** Triangle count of a valid triangulation (Euler): boundary + 2·interior − 2 + 2·holes. */
  expectedTriangles: number;
}

export function triangulatePolygon(poly: Polygon, steiner: ArrayLike<number>): RawTriangulation {
  const vertices: number[] = [];
  const holeIdx: number[] = [];
  for (let i = 0; i < poly.outer.length; i++) vertices.push(poly.outer[i]);
  for (const h of poly.holes) {
    holeIdx.push(vertices.length >> 1);
    for (let i = 0; i < h.length; i++) vertices.push(h[i]);
  }
  for (let i = 0; i < steiner.length; i += 2) {
    holeIdx.push(vertices.length >> 1);
    vertices.push(steiner[i], steiner[i + 1]);
  }
  const triangles = earcut(vertices, holeIdx.length ? holeIdx : null, 2);
  for (let t = 0; t < triangles.length; t += 3) {
    if (orient2(vertices, triangles[t], triangles[t + 1], triangles[t + 2]) < 0) {
      const tmp = triangles[t + 1]; triangles[t + 1] = triangles[t + 2]; triangles[t + 2] = tmp;
    }
  }
  const nv = vertices.length >> 1;
  const used = new Uint8Array(nv);
  for (const i of triangles) used[i] = 1;
  let reinserted = 0;
  for (let i = 0; i < nv; i++) {
    if (used[i]) continue;
    if (insertPoint(vertices, triangles, i)) reinserted++;
  }
  const nb = nv - (steiner.length >> 1);
  const expectedTriangles = nb + 2 * (steiner.length >> 1) - 2 + 2 * poly.holes.length;
  return { vertices, triangles, reinserted, expectedTriangles };
}

/**
 * Insert existing vertex `p` into the triangulation by splitting the triangle
 * that contains it (into 3) or, when it lies on an edge, both triangles on
 * that edge (into 2 each). Returns false if no triangle contains it.
 */
export function insertPoint(v: number[], tris: number[], p: number): boolean {
  const px = v[2 * p], py = v[2 * p + 1];
  let bestT = -1, bestMin = -Infinity;
  const nt = tris.length / 3;
  for (let t = 0; t < nt; t++) {
    const a = tris[3 * t], b = tris[3 * t + 1], c = tris[3 * t + 2];
    const area = orient2(v, a, b, c);
    if (area <= 0) continue;
    const ax = v[2 * a], ay = v[2 * a + 1], bx = v[2 * b], by = v[2 * b + 1], cx = v[2 * c], cy = v[2 * c + 1];
    if (px < Math.min(ax, bx, cx) - 1e-9 || px > Math.max(ax, bx, cx) + 1e-9) continue;
    if (py < Math.min(ay, by, cy) - 1e-9 || py > Math.max(ay, by, cy) + 1e-9) continue;
    const l0 = ((bx - px) * (cy - py) - (by - py) * (cx - px)) / area;
    const l1 = ((cx - px) * (ay - py) - (cy - py) * (ax - px)) / area;
    const l2 = 1 - l0 - l1;
    const m = Math.min(l0, l1, l2);
    if (m > bestMin) { bestMin = m; bestT = t; }
  }
  if (bestT < 0 || bestMin < -1e-7) return false;
  const t = bestT;
  const a = tris[3 * t], b = tris[3 * t + 1], c = tris[3 * t + 2];
  const eps = 1e-7;
  const l = barycentric(v, a, b, c, px, py);
  // on an edge: the barycentric of the opposite corner is ~0
  for (let k = 0; k < 3; k++) {
    if (Math.abs(l[k]) > eps) continue;
    const u = tris[3 * t + (k + 1) % 3], w = tris[3 * t + (k + 2) % 3], opp = tris[3 * t + k];
    // triangle (opp, u, w) → (opp, u, p), (opp, p, w)
    tris[3 * t] = opp; tris[3 * t + 1] = u; tris[3 * t + 2] = p;
    tris.push(opp, p, w);
    // neighbour across u–w has edge w→u
    for (let s = 0; s < nt; s++) {
      if (s === t) continue;
      for (let j = 0; j < 3; j++) {
        if (tris[3 * s + j] === w && tris[3 * s + (j + 1) % 3] === u) {
          const q = tris[3 * s + (j + 2) % 3];
          tris[3 * s] = q; tris[3 * s + 1] = w; tris[3 * s + 2] = p;
          tris.push(q, p, u);
          return true;
        }
      }
    }
    return true;
  }
  tris[3 * t + 2] = p; // (a, b, p)
  tris.push(b, c, p, c, a, p);
  return true;
}

function barycentric(v: ArrayLike<number>, a: number, b: number, c: number, px: number, py: number): [number, number, number] {
  const ax = v[2 * a], ay = v[2 * a + 1], bx = v[2 * b], by = v[2 * b + 1], cx = v[2 * c], cy = v[2 * c + 1];
  const area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  const l0 = ((bx - px) * (cy - py) - (by - py) * (cx - px)) / area;
  const l1 = ((cx - px) * (ay - py) - (cy - py) * (ax - px)) / area;
  return [l0, l1, 1 - l0 - l1];
}
