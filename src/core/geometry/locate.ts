/**
 * Point location in a triangle mesh: which triangle contains (x, y) and the
 * barycentric coordinates there. Outside the mesh it returns the nearest
 * triangle with extrapolated barycentrics (still reproducing the point:
 * b0·A + b1·B + b2·C = P). A uniform grid over triangle bounding boxes keeps
 * each query local; use `MeshLocator` for many queries on one mesh.
 */

import type { TriMesh } from './types';

export interface PointLocation {
  triangle: number;
  /** Barycentric weights of the triangle's three corners (sum 1). */
  bary: [number, number, number];
  /** True if the point is inside (or on the edge of) the triangle. */
  inside: boolean;
  /** Distance from the point to the triangle (0 when inside). */
  distance: number;
}

const EPS = 1e-9;

export class MeshLocator {
  private readonly v: Float64Array;
  private readonly t: Uint32Array;
  private readonly x0: number;
  private readonly y0: number;
  private readonly cell: number;
  private readonly cols: number;
  private readonly rows: number;
  private readonly start: Int32Array;
  private readonly items: Int32Array;

  constructor(mesh: TriMesh) {
    this.v = mesh.vertices;
    this.t = mesh.triangles;
    const nt = (this.t.length / 3) | 0;
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let i = 0; i < this.v.length; i += 2) {
      x0 = Math.min(x0, this.v[i]); x1 = Math.max(x1, this.v[i]);
      y0 = Math.min(y0, this.v[i + 1]); y1 = Math.max(y1, this.v[i + 1]);
    }
    if (!Number.isFinite(x0)) { x0 = y0 = 0; x1 = y1 = 1; }
    const area = Math.max(x1 - x0, 1e-9) * Math.max(y1 - y0, 1e-9);
    this.cell = Math.max(Math.sqrt(area / Math.max(1, nt)), 1e-9);
    this.x0 = x0; this.y0 = y0;
    this.cols = Math.min(4096, Math.floor((x1 - x0) / this.cell) + 1);
    this.rows = Math.min(4096, Math.floor((y1 - y0) / this.cell) + 1);
    const counts = new Int32Array(this.cols * this.rows + 1);
    const range = (tri: number): [number, number, number, number] => {
      const a = this.t[3 * tri], b = this.t[3 * tri + 1], c = this.t[3 * tri + 2];
      const v = this.v;
      return [
        this.cx(Math.min(v[2 * a], v[2 * b], v[2 * c])), this.cy(Math.min(v[2 * a + 1], v[2 * b + 1], v[2 * c + 1])),
        this.cx(Math.max(v[2 * a], v[2 * b], v[2 * c])), this.cy(Math.max(v[2 * a + 1], v[2 * b + 1], v[2 * c + 1])),
      ];
    };
    for (let tri = 0; tri < nt; tri++) {
      const [i0, j0, i1, j1] = range(tri);
      for (let j = j0; j <= j1; j++) for (let i = i0; i <= i1; i++) counts[j * this.cols + i + 1]++;
    }
    for (let k = 0; k < this.cols * this.rows; k++) counts[k + 1] += counts[k];
    this.start = counts;
    this.items = new Int32Array(counts[this.cols * this.rows]);
    const fill = counts.slice(0, this.cols * this.rows);
    for (let tri = 0; tri < nt; tri++) {
      const [i0, j0, i1, j1] = range(tri);
      for (let j = j0; j <= j1; j++) for (let i = i0; i <= i1; i++) this.items[fill[j * this.cols + i]++] = tri;
    }
  }

  private cx(x: number): number { return Math.min(this.cols - 1, Math.max(0, Math.floor((x - this.x0) / this.cell))); }
  private cy(y: number): number { return Math.min(this.rows - 1, Math.max(0, Math.floor((y - this.y0) / this.cell))); }

  /** Barycentrics of (x, y) in triangle `tri` (extrapolated outside). */
  barycentric(tri: number, x: number, y: number): [number, number, number] {
    const v = this.v, a = this.t[3 * tri], b = this.t[3 * tri + 1], c = this.t[3 * tri + 2];
    const ax = v[2 * a], ay = v[2 * a + 1], bx = v[2 * b], by = v[2 * b + 1], cx = v[2 * c], cy = v[2 * c + 1];
    const det = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (det === 0) return [1, 0, 0];
    const l1 = ((x - ax) * (cy - ay) - (y - ay) * (cx - ax)) / det;
    const l2 = ((bx - ax) * (y - ay) - (by - ay) * (x - ax)) / det;
    return [1 - l1 - l2, l1, l2];
  }

  private distanceTo(tri: number, x: number, y: number): number {
    const [l0, l1, l2] = this.barycentric(tri, x, y);
    if (l0 >= -EPS && l1 >= -EPS && l2 >= -EPS) return 0;
    const v = this.v;
    let best = Infinity;
    for (let k = 0; k < 3; k++) {
      const p = this.t[3 * tri + k], q = this.t[3 * tri + (k + 1) % 3];
      const ax = v[2 * p], ay = v[2 * p + 1], dx = v[2 * q] - ax, dy = v[2 * q + 1] - ay;
      const l2s = dx * dx + dy * dy;
      let s = l2s > 0 ? ((x - ax) * dx + (y - ay) * dy) / l2s : 0;
      s = s < 0 ? 0 : s > 1 ? 1 : s;
      best = Math.min(best, Math.hypot(x - ax - s * dx, y - ay - s * dy));
    }
    return best;
  }

  /** Containing triangle, else the nearest one; null only for a mesh without triangles. */
  locate(x: number, y: number): PointLocation | null {
    const nt = (this.t.length / 3) | 0;
    if (nt === 0 || !Number.isFinite(x) || !Number.isFinite(y)) return null;
    const ci = Math.floor((x - this.x0) / this.cell), cj = Math.floor((y - this.y0) / this.cell);
    const inGrid = ci >= 0 && cj >= 0 && ci < this.cols && cj < this.rows;
    let best = -1, bestD = Infinity;
    const visit = (k: number): boolean => {
      for (let q = this.start[k]; q < this.start[k + 1]; q++) {
        const tri = this.items[q];
        const d = this.distanceTo(tri, x, y);
        if (d < bestD || (d === bestD && tri < best)) { bestD = d; best = tri; }
        if (d === 0) return true;
      }
      return false;
    };
    if (inGrid) {
      const maxR = Math.max(this.cols, this.rows);
      for (let r = 0; r <= maxR; r++) {
        for (let j = cj - r; j <= cj + r; j++) {
          if (j < 0 || j >= this.rows) continue;
          const step = j === cj - r || j === cj + r ? 1 : 2 * r;
          for (let i = ci - r; i <= ci + r; i += Math.max(1, step)) {
            if (i < 0 || i >= this.cols) continue;
            if (visit(j * this.cols + i) && r === 0) return this.result(best, x, y, 0);
          }
        }
        if (bestD <= r * this.cell) break;
      }
    } else {
      for (let tri = 0; tri < nt; tri++) {
        const d = this.distanceTo(tri, x, y);
        if (d < bestD) { bestD = d; best = tri; }
      }
    }
    return this.result(best, x, y, bestD);
  }

  private result(tri: number, x: number, y: number, d: number): PointLocation {
    return { triangle: tri, bary: this.barycentric(tri, x, y), inside: d === 0, distance: d };
  }
}

/** One-off query (builds a locator each call: O(triangles)). */
export function locatePoint(mesh: TriMesh, x: number, y: number): PointLocation | null {
  return new MeshLocator(mesh).locate(x, y);
}

/** True if (x, y) lies in (or on the edge of) some triangle. */
export function pointInMesh(mesh: TriMesh, x: number, y: number): boolean {
  return locatePoint(mesh, x, y)?.inside ?? false;
}
