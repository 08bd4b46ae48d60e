/**
 * Triangle-mesh quality improvement and measurement.
 *  - `delaunayFlips`: Lawson edge flips towards the constrained Delaunay
 *    triangulation. Boundary edges (edges with one triangle) are never
 *    flipped, so the covered region does not change.
 *  - `smoothInterior`: Laplacian smoothing of free interior vertices; a move is
 *    kept only if no incident triangle inverts and the worst incident angle
 *    does not get worse.
 *  - `angleStats`: minimum / mean-minimum triangle angles.
 * Triangles are kept with positive orientation: cross(b − a, c − a) > 0.
 */

export function orient2(v: ArrayLike<number>, a: number, b: number, c: number): number {
  const ax = v[2 * a], ay = v[2 * a + 1];
  return (v[2 * b] - ax) * (v[2 * c + 1] - ay) - (v[2 * b + 1] - ay) * (v[2 * c] - ax);
}

/** Smallest interior angle (radians) of triangle a, b, c. */
export function minAngle(v: ArrayLike<number>, a: number, b: number, c: number): number {
  const ang = (p: number, q: number, r: number): number => {
    const ux = v[2 * q] - v[2 * p], uy = v[2 * q + 1] - v[2 * p + 1];
    const wx = v[2 * r] - v[2 * p], wy = v[2 * r + 1] - v[2 * p + 1];
    return Math.abs(Math.atan2(ux * wy - uy * wx, ux * wx + uy * wy));
  };
  return Math.min(ang(a, b, c), ang(b, c, a), ang(c, a, b));
}

/** Opposite half-edge per half-edge (e = 3t + k runs from corner k to k+1), −1 on the boundary. */
export function buildOpposites(tris: ArrayLike<number>, nv: number): Int32Array {
  const m = tris.length;
  const opp = new Int32Array(m).fill(-1);
  const map = new Map<number, number>();
  for (let e = 0; e < m; e++) {
    const t = e - (e % 3);
    const a = tris[e], b = tris[t + ((e % 3) + 1) % 3];
    const key = b * nv + a;
    const o = map.get(key);
    if (o !== undefined) { opp[e] = o; opp[o] = e; map.delete(key); }
    else map.set(a * nv + b, e);
  }
  return opp;
}

function cornerAngle(v: ArrayLike<number>, p: number, q: number, r: number): number {
  const ux = v[2 * q] - v[2 * p], uy = v[2 * q + 1] - v[2 * p + 1];
  const wx = v[2 * r] - v[2 * p], wy = v[2 * r + 1] - v[2 * p + 1];
  return Math.abs(Math.atan2(ux * wy - uy * wx, ux * wx + uy * wy));
}

/** In-place Lawson flips over all edges; returns the number of flips. */
export function delaunayFlips(v: ArrayLike<number>, tris: Uint32Array | number[], opp?: Int32Array): number {
  const nv = v.length >> 1;
  const o = opp ?? buildOpposites(tris, nv);
  const stack: number[] = [];
  for (let e = tris.length - 1; e >= 0; e--) if (o[e] > e) stack.push(e);
  return legalizeEdges(v, tris, o, stack);
}

/**
 * Lawson flips starting from the half-edges on `stack` (consumed). An edge is
 * flipped when the two angles opposite it sum to more than 180° and the flip
 * keeps both triangles positive; boundary edges (opp −1) are never flipped.
 * `opp` is kept up to date.
 */
export function legalizeEdges(v: ArrayLike<number>, tris: Uint32Array | number[], o: Int32Array, stack: number[]): number {
  const m = tris.length;
  let flips = 0;
  const limit = 50 * m + 1000;
  while (stack.length > 0 && flips < limit) {
    const e = stack.pop()!;
    const e2 = o[e];
    if (e2 < 0) continue;
    const t1 = e - (e % 3), k1 = e % 3, t2 = e2 - (e2 % 3), k2 = e2 % 3;
    const a = tris[t1 + k1], b = tris[t1 + (k1 + 1) % 3], c = tris[t1 + (k1 + 2) % 3];
    const d = tris[t2 + (k2 + 2) % 3];
    if (cornerAngle(v, c, a, b) + cornerAngle(v, d, b, a) <= Math.PI + 1e-9) continue;
    if (orient2(v, a, d, c) <= 0 || orient2(v, d, b, c) <= 0) continue;
    const ebc = t1 + (k1 + 1) % 3, eca = t1 + (k1 + 2) % 3;
    const ead = t2 + (k2 + 1) % 3, edb = t2 + (k2 + 2) % 3;
    const obc = o[ebc], oca = o[eca], oad = o[ead], odb = o[edb];
    tris[t1] = a; tris[t1 + 1] = d; tris[t1 + 2] = c;
    tris[t2] = d; tris[t2 + 1] = b; tris[t2 + 2] = c;
    const link = (x: number, y: number): void => { o[x] = y; if (y >= 0) o[y] = x; };
    link(t1, oad); link(t1 + 1, t2 + 2); link(t1 + 2, oca);
    link(t2, odb); link(t2 + 1, obc);
    flips++;
    stack.push(t1, t1 + 2, t2, t2 + 1);
  }
  return flips;
}

/** Vertices on boundary edges. */
export function boundaryVertices(tris: ArrayLike<number>, nv: number, opp?: Int32Array): Uint8Array {
  const o = opp ?? buildOpposites(tris, nv);
  const flag = new Uint8Array(nv);
  for (let e = 0; e < tris.length; e++) {
    if (o[e] >= 0) continue;
    const t = e - (e % 3);
    flag[tris[e]] = 1;
    flag[tris[t + ((e % 3) + 1) % 3]] = 1;
  }
  return flag;
}

/**
 * Laplacian smoothing of vertices with fixed[i] = 0. Each pass moves a vertex to
 * its neighbours' centroid (or halfway) if that keeps every incident triangle
 * positively oriented and does not lower the smallest incident angle.
 */
export function smoothInterior(v: Float64Array, tris: ArrayLike<number>, fixed: Uint8Array, passes: number): number {
  const nv = v.length >> 1;
  const nt = tris.length / 3;
  const start = new Int32Array(nv + 1);
  for (let i = 0; i < tris.length; i++) start[tris[i] + 1]++;
  for (let i = 0; i < nv; i++) start[i + 1] += start[i];
  const inc = new Int32Array(tris.length);
  const fill = start.slice(0, nv);
  for (let t = 0; t < nt; t++) for (let k = 0; k < 3; k++) inc[fill[tris[3 * t + k]]++] = t;
  let moved = 0;
  const worst = (i: number): number => {
    let w = Infinity;
    for (let q = start[i]; q < start[i + 1]; q++) {
      const t = inc[q];
      const a = tris[3 * t], b = tris[3 * t + 1], c = tris[3 * t + 2];
      if (orient2(v, a, b, c) <= 1e-12) return -1;
      w = Math.min(w, minAngle(v, a, b, c));
    }
    return w;
  };
  for (let pass = 0; pass < passes; pass++) {
    for (let i = 0; i < nv; i++) {
      if (fixed[i] || start[i + 1] === start[i]) continue;
      let sx = 0, sy = 0, cnt = 0;
      for (let q = start[i]; q < start[i + 1]; q++) {
        const t = inc[q];
        for (let k = 0; k < 3; k++) {
          const u = tris[3 * t + k];
          if (u !== i) { sx += v[2 * u]; sy += v[2 * u + 1]; cnt++; }
        }
      }
      if (cnt === 0) continue;
      const ox = v[2 * i], oy = v[2 * i + 1];
      const before = worst(i);
      const cx = sx / cnt, cy = sy / cnt;
      let done = false;
      for (const f of [1, 0.5]) {
        v[2 * i] = ox + f * (cx - ox);
        v[2 * i + 1] = oy + f * (cy - oy);
        if (worst(i) >= before) { done = true; break; }
      }
      if (done) moved++;
      else { v[2 * i] = ox; v[2 * i + 1] = oy; }
    }
  }
  return moved;
}

export interface AngleStats {
  minAngleDeg: number;
  meanMinAngleDeg: number;
  /** Minimum angle over triangles with no vertex on the boundary (NaN if none). */
  interiorMinAngleDeg: number;
  minArea: number;
}

export function angleStats(v: ArrayLike<number>, tris: ArrayLike<number>, boundary?: Uint8Array): AngleStats {
  const nt = tris.length / 3;
  let mn = Infinity, sum = 0, inner = Infinity, minArea = Infinity;
  for (let t = 0; t < nt; t++) {
    const a = tris[3 * t], b = tris[3 * t + 1], c = tris[3 * t + 2];
    const ang = minAngle(v, a, b, c);
    mn = Math.min(mn, ang);
    sum += ang;
    minArea = Math.min(minArea, orient2(v, a, b, c) / 2);
    if (boundary && !boundary[a] && !boundary[b] && !boundary[c]) inner = Math.min(inner, ang);
  }
  const deg = 180 / Math.PI;
  return {
    minAngleDeg: nt ? mn * deg : 0,
    meanMinAngleDeg: nt ? (sum / nt) * deg : 0,
    interiorMinAngleDeg: Number.isFinite(inner) ? inner * deg : NaN,
    minArea: nt ? minArea : 0,
  };
}
