/**
 * Polygon-with-holes triangulation with interior Steiner points. The outline
 * (outer ring + holes) is ear-clipped by earcut, made constrained-Delaunay by
 * Lawson flips, and then the Steiner points are inserted incrementally (walk
 * to the containing triangle, split it, re-legalize), which scales to tens of
 * thousands of points (earcut's own single-vertex-hole Steiner support bridges
 * every point to the ring, far slower, and mishandles collinear points).
 * Earcut may skip boundary vertices it finds collinear or coincident; those
 * are re-inserted by splitting the triangle or edge containing them, so every
 * input vertex is used. Output triangles have positive orientation:
 * cross(b − a, c − a) > 0.
 */

import earcut from 'earcut';
import { buildOpposites, delaunayFlips, legalizeEdges, orient2 } from './quality';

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
  const triangles = earcut(vertices, holeIdx.length ? holeIdx : null, 2);
  const nOutline = vertices.length >> 1;
  for (let i = 0; i < steiner.length; i++) vertices.push(steiner[i]);
  for (let t = 0; t < triangles.length; t += 3) {
    if (orient2(vertices, triangles[t], triangles[t + 1], triangles[t + 2]) < 0) {
      const tmp = triangles[t + 1]; triangles[t + 1] = triangles[t + 2]; triangles[t + 2] = tmp;
    }
  }
  const nv = vertices.length >> 1;
  const used = new Uint8Array(nv);
  for (const i of triangles) used[i] = 1;
  let reinserted = 0;
  for (let i = 0; i < nOutline; i++) {
    if (used[i]) continue;
    if (insertPoint(vertices, triangles, i)) reinserted++;
  }
  if (triangles.length > 0) insertSteinerPoints(vertices, triangles, nOutline);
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

/**
 * Incremental insertion of vertices nFirst.. (already in `v`) into a
 * triangulation, with Lawson legalization after each split. Points are
 * located by a visibility walk from the previous insertion (serpentine input
 * order keeps walks short), falling back to a scan when the walk is blocked by
 * the boundary. Points outside every triangle or on an existing vertex are
 * left out.
 */
export function insertSteinerPoints(v: number[], tris: number[], nFirst: number): void {
  const nv = v.length >> 1;
  let opp = buildOpposites(tris, nv);
  delaunayFlips(v, tris, opp);
  const grow = (): void => {
    if (opp.length >= tris.length) return;
    const n = new Int32Array(Math.max(tris.length, opp.length * 2));
    n.set(opp);
    opp = n;
  };
  let last = 0;
  const scale = 1e-12;
  for (let p = nFirst; p < nv; p++) {
    const px = v[2 * p], py = v[2 * p + 1];
    let t = walk(v, tris, opp, last, px, py);
    if (t < 0) t = scan(v, tris, px, py);
    if (t < 0) continue;
    const a = tris[t], b = tris[t + 1], c = tris[t + 2];
    const area = orient2(v, a, b, c);
    const o0 = orientP(v, a, b, px, py), o1 = orientP(v, b, c, px, py), o2 = orientP(v, c, a, px, py);
    const tol = scale * Math.max(area, 1e-300);
    if ((v[2 * a] === px && v[2 * a + 1] === py) || (v[2 * b] === px && v[2 * b + 1] === py) || (v[2 * c] === px && v[2 * c + 1] === py)) continue;
    if (o0 <= tol || o1 <= tol || o2 <= tol) {
      // on (or numerically at) an edge: generic split and rebuild adjacency (rare)
      insertPoint(v, tris, p);
      opp = buildOpposites(tris, nv);
      delaunayFlips(v, tris, opp);
      last = t;
      continue;
    }
    const t1 = tris.length, t2 = t1 + 3;
    tris.push(b, c, p, c, a, p);
    tris[t + 2] = p; // (a, b, p)
    grow();
    const obc = opp[t + 1], oca = opp[t + 2];
    const link = (x: number, y: number): void => { opp[x] = y; if (y >= 0) opp[y] = x; };
    // t: a→b (kept), b→p, p→a ; t1: b→c, c→p, p→b ; t2: c→a, a→p, p→c
    link(t1, obc); link(t2, oca);
    link(t + 1, t1 + 2); link(t1 + 1, t2 + 2); link(t2 + 1, t + 2);
    legalizeEdges(v, tris, opp, [t, t1, t2]);
    last = t;
  }
}

function orientP(v: ArrayLike<number>, a: number, b: number, px: number, py: number): number {
  return (v[2 * b] - v[2 * a]) * (py - v[2 * a + 1]) - (v[2 * b + 1] - v[2 * a + 1]) * (px - v[2 * a]);
}

/** Visibility walk; returns the triangle's first index (3t) or −1 if blocked. */
function walk(v: ArrayLike<number>, tris: number[], opp: Int32Array, start: number, px: number, py: number): number {
  let t = start - (start % 3);
  const maxSteps = 4 * Math.sqrt(tris.length) + 1000;
  let rot = 0;
  for (let step = 0; step < maxSteps; step++) {
    let moved = false;
    for (let q = 0; q < 3; q++) {
      const k = (q + rot) % 3;
      const a = tris[t + k], b = tris[t + (k + 1) % 3];
      if (orientP(v, a, b, px, py) < 0) {
        const o = opp[t + k];
        if (o < 0) return -1;
        t = o - (o % 3);
        moved = true;
        break;
      }
    }
    if (!moved) return t;
    rot = (rot + 1) % 3;
  }
  return -1;
}

function scan(v: ArrayLike<number>, tris: number[], px: number, py: number): number {
  let best = -1, bestMin = -Infinity;
  for (let t = 0; t < tris.length; t += 3) {
    const a = tris[t], b = tris[t + 1], c = tris[t + 2];
    const area = orient2(v, a, b, c);
    if (area <= 0) continue;
    const m = Math.min(orientP(v, a, b, px, py), orientP(v, b, c, px, py), orientP(v, c, a, px, py)) / area;
    if (m > bestMin) { bestMin = m; best = t; }
  }
  return bestMin >= -1e-9 ? best : -1;
}
