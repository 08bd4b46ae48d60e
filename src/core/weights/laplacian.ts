/**
 * Discrete Laplace operators of BBW (Jacobson et al. 2011, §3, eq. 4-5):
 * the cotangent stiffness matrix L and the Voronoi lumped mass matrix M.
 *
 * Conventions match libigl's cotmatrix / massmatrix(MASSMATRIX_TYPE_VORONOI):
 *   L_ij = ½ (cot α_ij + cot β_ij) for an edge ij, L_ii = −Σ_j L_ij,
 * so L is symmetric negative semi-definite with zero row sums, and
 *   M_ii = Σ over incident triangles of the Voronoi area of vertex i inside
 * the triangle (circumcentric split, Meyer et al. 2003; for an obtuse triangle
 * the obtuse corner takes half the area and the others a quarter each).
 *
 * Degenerate triangles (repeated vertices or |area| ≤ 1e-12 · longest edge²)
 * are skipped: their cotangents are unbounded. Callers decide what to do with
 * vertices that are left without any valid triangle (see bbw.ts).
 */
import type { TriMesh } from '../geometry/types';
import { type CsrMatrix, TripletList, csrFromTriplets } from './sparse';

/** Relative area below which a triangle counts as degenerate. */
export const DEGENERATE_RELATIVE_AREA = 1e-12;

/**
 * Indices of the triangles usable for the operators (non-degenerate), in
 * input order.
 */
export function validTriangles(mesh: TriMesh): Int32Array {
  const { vertices: V, triangles: T } = mesh;
  const m = (T.length / 3) | 0;
  const keep: number[] = [];
  for (let f = 0; f < m; f++) {
    const a = T[3 * f];
    const b = T[3 * f + 1];
    const c = T[3 * f + 2];
    if (a === b || b === c || a === c) continue;
    const e1x = V[2 * b] - V[2 * a];
    const e1y = V[2 * b + 1] - V[2 * a + 1];
    const e2x = V[2 * c] - V[2 * a];
    const e2y = V[2 * c + 1] - V[2 * a + 1];
    const e3x = V[2 * c] - V[2 * b];
    const e3y = V[2 * c + 1] - V[2 * b + 1];
    const longest = Math.max(e1x * e1x + e1y * e1y, e2x * e2x + e2y * e2y, e3x * e3x + e3y * e3y);
    const dblA = Math.abs(e1x * e2y - e1y * e2x);
    if (!(dblA > DEGENERATE_RELATIVE_AREA * longest)) continue;
    keep.push(f);
  }
  return Int32Array.from(keep);
}

/** Corner k of a triangle: its vertex and the squared lengths around it. */
interface TriangleGeometry {
  /** |cross| = twice the triangle area. */
  dblA: number;
  /** Squared length of the edge opposite corner k. */
  l2: [number, number, number];
  /** Dot product of the two edges leaving corner k (= |e||f| cos θ_k). */
  dot: [number, number, number];
}

function triangleGeometry(V: Float64Array, a: number, b: number, c: number, out: TriangleGeometry): void {
  const ax = V[2 * a], ay = V[2 * a + 1];
  const bx = V[2 * b], by = V[2 * b + 1];
  const cx = V[2 * c], cy = V[2 * c + 1];
  // Edge vectors opposite each corner: e0 = c - b, e1 = a - c, e2 = b - a.
  const e0x = cx - bx, e0y = cy - by;
  const e1x = ax - cx, e1y = ay - cy;
  const e2x = bx - ax, e2y = by - ay;
  out.dblA = Math.abs(e2x * -e1y - e2y * -e1x);
  out.l2[0] = e0x * e0x + e0y * e0y;
  out.l2[1] = e1x * e1x + e1y * e1y;
  out.l2[2] = e2x * e2x + e2y * e2y;
  // Angle at a lies between (b - a) = e2 and (c - a) = -e1, and so on.
  out.dot[0] = -(e2x * e1x + e2y * e1y);
  out.dot[1] = -(e0x * e2x + e0y * e2y);
  out.dot[2] = -(e1x * e0x + e1y * e0y);
}

function newGeometry(): TriangleGeometry {
  return { dblA: 0, l2: [0, 0, 0], dot: [0, 0, 0] };
}

/**
 * Cotangent Laplacian over the given triangles: symmetric, zero row sums
 * (the diagonal is set to minus the sum of the row's off-diagonal entries).
 */
export function cotangentLaplacian(mesh: TriMesh, triangles: Int32Array = validTriangles(mesh)): CsrMatrix {
  const n = mesh.vertices.length >> 1;
  const T = mesh.triangles;
  const g = newGeometry();
  const t = new TripletList(triangles.length * 6 + n);
  for (let q = 0; q < triangles.length; q++) {
    const f = triangles[q];
    const v = [T[3 * f], T[3 * f + 1], T[3 * f + 2]];
    triangleGeometry(mesh.vertices, v[0], v[1], v[2], g);
    for (let k = 0; k < 3; k++) {
      // ½ cot θ_k = ½ (e·f) / |e×f| couples the two other corners.
      const w = (0.5 * g.dot[k]) / g.dblA;
      const i = v[(k + 1) % 3];
      const j = v[(k + 2) % 3];
      t.push(i, j, w);
      t.push(j, i, w);
    }
  }
  for (let i = 0; i < n; i++) t.push(i, i, 0);
  const L = csrFromTriplets(n, n, t);
  for (let i = 0; i < n; i++) {
    let diag = -1;
    let sum = 0;
    for (let p = L.rowPtr[i]; p < L.rowPtr[i + 1]; p++) {
      if (L.colIdx[p] === i) diag = p;
      else sum += L.values[p];
    }
    L.values[diag] = -sum;
  }
  return L;
}

/** Diagonal of the Voronoi mass matrix (libigl MASSMATRIX_TYPE_VORONOI). */
export function voronoiMass(mesh: TriMesh, triangles: Int32Array = validTriangles(mesh)): Float64Array {
  const n = mesh.vertices.length >> 1;
  const T = mesh.triangles;
  const mass = new Float64Array(n);
  const g = newGeometry();
  const quad = [0, 0, 0];
  for (let q = 0; q < triangles.length; q++) {
    const f = triangles[q];
    const v0 = T[3 * f], v1 = T[3 * f + 1], v2 = T[3 * f + 2];
    triangleGeometry(mesh.vertices, v0, v1, v2, g);
    const area = 0.5 * g.dblA;
    const obtuse = g.dot[0] < 0 ? 0 : g.dot[1] < 0 ? 1 : g.dot[2] < 0 ? 2 : -1;
    if (obtuse >= 0) {
      for (let k = 0; k < 3; k++) quad[k] = k === obtuse ? 0.5 * area : 0.25 * area;
    } else {
      // Barycentric coordinates of the circumcenter are ∝ l_k² cot θ_k ∝ l_k cos θ_k · l_k;
      // sub-triangle k (circumcenter + edge k) has area area·β_k, shared by the edge's two ends.
      const b0 = g.l2[0] * g.dot[0];
      const b1 = g.l2[1] * g.dot[1];
      const b2 = g.l2[2] * g.dot[2];
      const s = b0 + b1 + b2;
      const p0 = (area * b0) / s, p1 = (area * b1) / s, p2 = (area * b2) / s;
      quad[0] = 0.5 * (p1 + p2);
      quad[1] = 0.5 * (p2 + p0);
      quad[2] = 0.5 * (p0 + p1);
    }
    mass[v0] += quad[0];
    mass[v1] += quad[1];
    mass[v2] += quad[2];
  }
  return mass;
}
