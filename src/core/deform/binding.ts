/**
 * Binding a point to a triangle of a mesh by barycentric coordinates, so the point can be
 * carried by the mesh's deformation (attachments: "the attachment position on the child layer
 * must always coincide with the attachment position on the parent"). A point outside the mesh
 * binds to the nearest triangle with extrapolated barycentrics (an affine extension).
 * Runs once per attachment when a character is prepared, so a linear scan is fine.
 */
import type { TriMesh } from '../geometry/types';
import { polarAngle } from '../math/pose';

export interface PointBinding {
  triangle: number;
  b0: number;
  b1: number;
  b2: number;
  /** 0 when the point is inside the triangle, else its distance to it (px). */
  distance: number;
}

function barycentric(ax: number, ay: number, bx: number, by: number, cx: number, cy: number, px: number, py: number): [number, number, number] | null {
  const d = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy);
  if (Math.abs(d) < 1e-12) return null;
  const l0 = ((by - cy) * (px - cx) + (cx - bx) * (py - cy)) / d;
  const l1 = ((cy - ay) * (px - cx) + (ax - cx) * (py - cy)) / d;
  return [l0, l1, 1 - l0 - l1];
}

function segmentDistance(px: number, py: number, ax: number, ay: number, bx: number, by: number): number {
  const dx = bx - ax, dy = by - ay;
  const len2 = dx * dx + dy * dy;
  const t = len2 > 0 ? Math.max(0, Math.min(1, ((px - ax) * dx + (py - ay) * dy) / len2)) : 0;
  return Math.hypot(px - (ax + t * dx), py - (ay + t * dy));
}

export function bindPoint(mesh: TriMesh, x: number, y: number): PointBinding {
  const V = mesh.vertices, T = mesh.triangles;
  let best: PointBinding | null = null;
  for (let t = 0; t < T.length / 3; t++) {
    const i = T[3 * t], j = T[3 * t + 1], k = T[3 * t + 2];
    const ax = V[2 * i], ay = V[2 * i + 1], bx = V[2 * j], by = V[2 * j + 1], cx = V[2 * k], cy = V[2 * k + 1];
    const b = barycentric(ax, ay, bx, by, cx, cy, x, y);
    if (!b) continue;
    const eps = -1e-9;
    let distance = 0;
    if (b[0] < eps || b[1] < eps || b[2] < eps) {
      distance = Math.min(segmentDistance(x, y, ax, ay, bx, by), segmentDistance(x, y, bx, by, cx, cy), segmentDistance(x, y, cx, cy, ax, ay));
    }
    if (!best || distance < best.distance) {
      best = { triangle: t, b0: b[0], b1: b[1], b2: b[2], distance };
      if (distance === 0) break;
    }
  }
  if (!best) throw new Error('bindPoint: the mesh has no non-degenerate triangle');
  return best;
}

/** Position of a bound point on a (deformed) vertex array. */
export function boundPosition(mesh: TriMesh, verts: ArrayLike<number>, b: PointBinding, out: [number, number] = [0, 0]): [number, number] {
  const T = mesh.triangles;
  const i = T[3 * b.triangle], j = T[3 * b.triangle + 1], k = T[3 * b.triangle + 2];
  out[0] = b.b0 * verts[2 * i] + b.b1 * verts[2 * j] + b.b2 * verts[2 * k];
  out[1] = b.b0 * verts[2 * i + 1] + b.b1 * verts[2 * j + 1] + b.b2 * verts[2 * k + 1];
  return out;
}

/**
 * Rotation of the bound triangle from rest to deformed: the polar angle of its deformation
 * gradient F = D * E^-1 (E, D: rest and deformed edge matrices).
 */
export function boundAngle(mesh: TriMesh, verts: ArrayLike<number>, b: PointBinding): number {
  const R = mesh.vertices, T = mesh.triangles;
  const i = T[3 * b.triangle], j = T[3 * b.triangle + 1], k = T[3 * b.triangle + 2];
  const e00 = R[2 * j] - R[2 * i], e10 = R[2 * j + 1] - R[2 * i + 1];
  const e01 = R[2 * k] - R[2 * i], e11 = R[2 * k + 1] - R[2 * i + 1];
  const d00 = verts[2 * j] - verts[2 * i], d10 = verts[2 * j + 1] - verts[2 * i + 1];
  const d01 = verts[2 * k] - verts[2 * i], d11 = verts[2 * k + 1] - verts[2 * i + 1];
  const det = e00 * e11 - e01 * e10;
  if (Math.abs(det) < 1e-12) return 0;
  // E^-1 = [e11 -e01; -e10 e00] / det
  const i00 = e11 / det, i01 = -e01 / det, i10 = -e10 / det, i11 = e00 / det;
  const f00 = d00 * i00 + d01 * i10, f01 = d00 * i01 + d01 * i11;
  const f10 = d10 * i00 + d11 * i10, f11 = d10 * i01 + d11 * i11;
  return polarAngle(f00, f01, f10, f11);
}
