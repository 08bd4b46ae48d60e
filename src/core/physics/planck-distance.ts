/**
 * planck's GJK distance (Distance, with its Simplex and SimplexCache) and its time of impact
 * (TimeOfImpact: conservative advancement with separation functions and a mixed bisection /
 * false-position root finder), both as in Box2D 2.x, in scalar, non-allocating code that gives
 * the same bits: every float operation in planck's order, the same iteration counts, the same
 * simplex cache. planck's Distance builds two index arrays per call and TimeOfImpact empties its
 * cache's index arrays at every call (so each call regrows them), and every Vec2 helper goes
 * through objects; here the simplex, the cache, the proxies' poses and the separation function
 * live in typed-array scratch and module variables.
 *
 * Proxies are circle (one vertex: the centre, radius m_radius) and polygon shapes (m_vertices,
 * m_count, m_radius), exactly what planck's computeDistanceProxy hands over for them. Edge and
 * chain shapes are left to planck.
 */
import { Settings } from 'planck';
import type { ShapeState, SweepState, V } from './planck-internals';

/** What a distance proxy reads of a circle or polygon shape. */
export type ProxyShape = Pick<ShapeState, 'm_type' | 'm_radius' | 'm_p' | 'm_vertices' | 'm_count'>;
/** What the sweeps' transforms read. */
export type SweepLike = Pick<SweepState, 'localCenter' | 'c0' | 'c' | 'a0' | 'a'>;

/** planck's EPSILON. */
const EPSILON = 1e-9;

// ---- Proxies: vertex lists (a circle's is a one-slot array holding its centre) and counts.
const circleA: V[] = [{ x: 0, y: 0 }];
const circleB: V[] = [{ x: 0, y: 0 }];
let vertsA: V[] = circleA;
let vertsB: V[] = circleB;
let countA = 0;
let countB = 0;
let radiusA = 0;
let radiusB = 0;

/** Whether the shape is one this module handles (circle or polygon). */
export function isProxyShape(s: { m_type: string }): boolean {
  return s.m_type === 'circle' || s.m_type === 'polygon';
}

/** Shape.computeDistanceProxy for proxy A (which 0) or B (1); circle or polygon shapes only. */
export function setProxy(which: number, s: ProxyShape): void {
  if (which === 0) {
    if (s.m_type === 'circle') {
      circleA[0] = s.m_p;
      vertsA = circleA;
      countA = 1;
    } else {
      vertsA = s.m_vertices;
      countA = s.m_count;
    }
    radiusA = s.m_radius;
  } else {
    if (s.m_type === 'circle') {
      circleB[0] = s.m_p;
      vertsB = circleB;
      countB = 1;
    } else {
      vertsB = s.m_vertices;
      countB = s.m_count;
    }
    radiusB = s.m_radius;
  }
}

/** A proxy given by vertex list, count and radius (as DistanceProxy.setVertices); for the tests. */
export function setProxyVertices(which: number, vertices: V[], count: number, radius: number): void {
  if (which === 0) {
    vertsA = vertices;
    countA = count;
    radiusA = radius;
  } else {
    vertsB = vertices;
    countB = count;
    radiusB = radius;
  }
}

/** DistanceProxy.getSupport: the first of n vertices with the largest dot product with (dx, dy), -1 if none. */
function support(verts: V[], n: number, dx: number, dy: number): number {
  let best = -1;
  let bestValue = -Infinity;
  for (let i = 0; i < n; ++i) {
    const v = verts[i];
    const value = v.x * dx + v.y * dy;
    if (value > bestValue) {
      best = i;
      bestValue = value;
    }
  }
  return best;
}

// ---- Transforms of A and B (rotation c, s; origin x, y): XF[0..3] for A, XF[4..7] for B.
export const XF = new Float64Array(8);

// ---- The simplex: three vertices of 7 doubles (wA, wB, w, a) and 2 indices each.
const SV = new Float64Array(21);
const SI = new Int32Array(6);
const WAX = 0, WAY = 1, WBX = 2, WBY = 3, WX = 4, WY = 5, A = 6;
let count = 0;

/** SimplexVertex.set: vertex `to` (0..2) becomes a copy of vertex `from`. */
function copyVertex(to: number, from: number): void {
  const t = to * 7, f = from * 7;
  SI[to * 2] = SI[from * 2];
  SI[to * 2 + 1] = SI[from * 2 + 1];
  SV[t + WAX] = SV[f + WAX];
  SV[t + WAY] = SV[f + WAY];
  SV[t + WBX] = SV[f + WBX];
  SV[t + WBY] = SV[f + WBY];
  SV[t + WX] = SV[f + WX];
  SV[t + WY] = SV[f + WY];
  SV[t + A] = SV[f + A];
}

/** Simplex vertex k from the proxies' vertices iA, iB at the transforms (transformVec2, then w = wB - wA). */
function setVertex(k: number, iA: number, iB: number): void {
  const o = k * 7;
  SI[k * 2] = iA;
  SI[k * 2 + 1] = iB;
  const va = vertsA[iA], vb = vertsB[iB];
  const ax = XF[0] * va.x - XF[1] * va.y + XF[2];
  const ay = XF[1] * va.x + XF[0] * va.y + XF[3];
  const bx = XF[4] * vb.x - XF[5] * vb.y + XF[6];
  const by = XF[5] * vb.x + XF[4] * vb.y + XF[7];
  SV[o + WAX] = ax;
  SV[o + WAY] = ay;
  SV[o + WBX] = bx;
  SV[o + WBY] = by;
  SV[o + WX] = bx - ax;
  SV[o + WY] = by - ay;
}

/**
 * Simplex.getMetric into MET[0]: 0, the edge length, or the signed doubled area
 * (cross(w2 - w1, w3 - w1)). Results go through scratch, not return values: a double returned
 * from a call V8 does not inline is boxed into a new heap number.
 */
const MET = new Float64Array(1);
function metric(): void {
  if (count === 2) {
    const dx = SV[WX] - SV[7 + WX], dy = SV[WY] - SV[7 + WY];
    MET[0] = Math.sqrt(dx * dx + dy * dy);
  } else if (count === 3) {
    const ex = SV[7 + WX] - SV[WX], ey = SV[7 + WY] - SV[WY];
    const fx = SV[14 + WX] - SV[WX], fy = SV[14 + WY] - SV[WY];
    MET[0] = ex * fy - ey * fx;
  } else {
    MET[0] = 0;
  }
}

// ---- The simplex cache (SimplexCache): metric, count and up to three index pairs.
export const CACHE = new Float64Array(1);
export const CACHE_I = new Int32Array(6);
let cacheCount = 0;
export function cacheCountOf(): number {
  return cacheCount;
}
/** SimplexCache.recycle (or a cache given by the tests). */
export function setCache(metricValue: number, n: number): void {
  CACHE[0] = metricValue;
  cacheCount = n;
}

/** Simplex.readCache: the cached vertices at the new transforms, dropped when the metric changed much. */
function readCache(): void {
  count = cacheCount;
  for (let i = 0; i < count; ++i) {
    setVertex(i, CACHE_I[i * 2], CACHE_I[i * 2 + 1]);
    SV[i * 7 + A] = 0;
  }
  if (count > 1) {
    const metric1 = CACHE[0];
    metric();
    const metric2 = MET[0];
    if (metric2 < 0.5 * metric1 || 2 * metric1 < metric2 || metric2 < EPSILON) count = 0;
  }
  if (count === 0) {
    setVertex(0, 0, 0);
    SV[A] = 1;
    count = 1;
  }
}

/** Simplex.writeCache. */
function writeCache(): void {
  metric();
  CACHE[0] = MET[0];
  cacheCount = count;
  for (let i = 0; i < count; ++i) {
    CACHE_I[i * 2] = SI[i * 2];
    CACHE_I[i * 2 + 1] = SI[i * 2 + 1];
  }
}

/** Simplex.solve2: the closest point of segment w1 w2 to the origin, in barycentric weights. */
function solve2(): void {
  const w1x = SV[WX], w1y = SV[WY], w2x = SV[7 + WX], w2y = SV[7 + WY];
  const ex = w2x - w1x, ey = w2y - w1y;
  const d12_2 = -(w1x * ex + w1y * ey);
  if (d12_2 <= 0) {
    SV[A] = 1;
    count = 1;
    return;
  }
  const d12_1 = w2x * ex + w2y * ey;
  if (d12_1 <= 0) {
    SV[7 + A] = 1;
    count = 1;
    copyVertex(0, 1);
    return;
  }
  const inv = 1 / (d12_1 + d12_2);
  SV[A] = d12_1 * inv;
  SV[7 + A] = d12_2 * inv;
  count = 2;
}

/** Simplex.solve3: Voronoi regions of triangle w1 w2 w3 (vertices, edges, interior) in Box2D's order. */
function solve3(): void {
  const w1x = SV[WX], w1y = SV[WY], w2x = SV[7 + WX], w2y = SV[7 + WY], w3x = SV[14 + WX], w3y = SV[14 + WY];
  const e12x = w2x - w1x, e12y = w2y - w1y;
  const d12_1 = w2x * e12x + w2y * e12y;
  const d12_2 = -(w1x * e12x + w1y * e12y);
  const e13x = w3x - w1x, e13y = w3y - w1y;
  const d13_1 = w3x * e13x + w3y * e13y;
  const d13_2 = -(w1x * e13x + w1y * e13y);
  const e23x = w3x - w2x, e23y = w3y - w2y;
  const d23_1 = w3x * e23x + w3y * e23y;
  const d23_2 = -(w2x * e23x + w2y * e23y);
  const n123 = e12x * e13y - e12y * e13x;
  const d123_1 = n123 * (w2x * w3y - w2y * w3x);
  const d123_2 = n123 * (w3x * w1y - w3y * w1x);
  const d123_3 = n123 * (w1x * w2y - w1y * w2x);
  if (d12_2 <= 0 && d13_2 <= 0) {
    SV[A] = 1;
    count = 1;
    return;
  }
  if (d12_1 > 0 && d12_2 > 0 && d123_3 <= 0) {
    const inv = 1 / (d12_1 + d12_2);
    SV[A] = d12_1 * inv;
    SV[7 + A] = d12_2 * inv;
    count = 2;
    return;
  }
  if (d13_1 > 0 && d13_2 > 0 && d123_2 <= 0) {
    const inv = 1 / (d13_1 + d13_2);
    SV[A] = d13_1 * inv;
    SV[14 + A] = d13_2 * inv;
    count = 2;
    copyVertex(1, 2);
    return;
  }
  if (d12_1 <= 0 && d23_2 <= 0) {
    SV[7 + A] = 1;
    count = 1;
    copyVertex(0, 1);
    return;
  }
  if (d13_1 <= 0 && d23_1 <= 0) {
    SV[14 + A] = 1;
    count = 1;
    copyVertex(0, 2);
    return;
  }
  if (d23_1 > 0 && d23_2 > 0 && d123_1 <= 0) {
    const inv = 1 / (d23_1 + d23_2);
    SV[7 + A] = d23_1 * inv;
    SV[14 + A] = d23_2 * inv;
    count = 2;
    copyVertex(0, 2);
    return;
  }
  const inv = 1 / (d123_1 + d123_2 + d123_3);
  SV[A] = d123_1 * inv;
  SV[7 + A] = d123_2 * inv;
  SV[14 + A] = d123_3 * inv;
  count = 3;
}

/** Distance's output: witness points (pA x, y, pB x, y), the distance; iterations in distanceIterations. */
export const OUT = new Float64Array(5);
let iterations = 0;
export function distanceIterations(): number {
  return iterations;
}
/** The indices saved before each GJK iteration (planck's saveA / saveB, allocated per call there). */
const SAVE = new Int32Array(6);

/**
 * planck's Distance for the proxies set above at the transforms in XF, reading and writing the
 * cache above: GJK from the cached simplex, at most Settings.maxDistanceIterations support
 * steps, stopping on a full simplex, a search direction shorter than EPSILON, or a repeated
 * support pair. With useRadii the radii are taken off the distance and the witness points
 * moved onto the surfaces (or merged when the shapes overlap). Returns false, leaving the
 * output alone, if a support search found no vertex (a NaN direction): planck would throw there.
 */
export function distance(useRadii: boolean): boolean {
  readCache();
  const maxIters = Settings.maxDistanceIterations;
  let iter = 0;
  while (iter < maxIters) {
    const saveCount = count;
    for (let i = 0; i < saveCount; ++i) {
      SAVE[i * 2] = SI[i * 2];
      SAVE[i * 2 + 1] = SI[i * 2 + 1];
    }
    if (count === 2) solve2();
    else if (count === 3) solve3();
    if (count === 3) break;
    // Simplex.getSearchDirection: towards the origin from the point or the segment's side.
    let dx: number, dy: number;
    if (count === 1) {
      dx = -SV[WX];
      dy = -SV[WY];
    } else {
      const ex = SV[7 + WX] - SV[WX], ey = SV[7 + WY] - SV[WY];
      const sgn = -(ex * SV[WY] - ey * SV[WX]);
      if (sgn > 0) {
        dx = -ey;
        dy = ex;
      } else {
        dx = ey;
        dy = -ex;
      }
    }
    if (dx * dx + dy * dy < EPSILON * EPSILON) break;
    // Support of A in -d and of B in d, each in its body's frame (derotVec2 of -1·d and d).
    const nx = -1 * dx, ny = -1 * dy;
    const iA = support(vertsA, countA, XF[0] * nx + XF[1] * ny, -XF[1] * nx + XF[0] * ny);
    const iB = support(vertsB, countB, XF[4] * dx + XF[5] * dy, -XF[5] * dx + XF[4] * dy);
    if (iA < 0 || iB < 0) return false;
    setVertex(count, iA, iB);
    ++iter;
    let duplicate = false;
    for (let i = 0; i < saveCount; ++i) {
      if (iA === SAVE[i * 2] && iB === SAVE[i * 2 + 1]) {
        duplicate = true;
        break;
      }
    }
    if (duplicate) break;
    ++count;
  }
  // Simplex.getWitnessPoints, then the distance between them.
  let pax: number, pay: number, pbx: number, pby: number;
  if (count === 1) {
    pax = SV[WAX];
    pay = SV[WAY];
    pbx = SV[WBX];
    pby = SV[WBY];
  } else if (count === 2) {
    const a1 = SV[A], a2 = SV[7 + A];
    pax = a1 * SV[WAX] + a2 * SV[7 + WAX];
    pay = a1 * SV[WAY] + a2 * SV[7 + WAY];
    pbx = a1 * SV[WBX] + a2 * SV[7 + WBX];
    pby = a1 * SV[WBY] + a2 * SV[7 + WBY];
  } else {
    const a1 = SV[A], a2 = SV[7 + A], a3 = SV[14 + A];
    pax = a1 * SV[WAX] + a2 * SV[7 + WAX] + a3 * SV[14 + WAX];
    pay = a1 * SV[WAY] + a2 * SV[7 + WAY] + a3 * SV[14 + WAY];
    pbx = pax;
    pby = pay;
  }
  const ddx = pax - pbx, ddy = pay - pby;
  let dist = Math.sqrt(ddx * ddx + ddy * ddy);
  iterations = iter;
  writeCache();
  if (useRadii) {
    const rA = radiusA, rB = radiusB;
    if (dist > rA + rB && dist > EPSILON) {
      dist -= rA + rB;
      let nx = pbx - pax, ny = pby - pay;
      const len = Math.sqrt(nx * nx + ny * ny);
      if (len > 0) {
        const inv = 1 / len;
        nx *= inv;
        ny *= inv;
      }
      pax += rA * nx;
      pay += rA * ny;
      pbx -= rB * nx;
      pby -= rB * ny;
    } else {
      const px = pax - pbx, py = pay - pby;
      pax = px;
      pay = py;
      pbx = px;
      pby = py;
      dist = 0;
    }
  }
  OUT[0] = pax;
  OUT[1] = pay;
  OUT[2] = pbx;
  OUT[3] = pby;
  OUT[4] = dist;
  return true;
}

// ---- Time of impact.

/** The two normalized sweep copies: localCenter x, y, c0 x, y, c x, y, a0, a, at 0 (A) and 8 (B). */
const SW = new Float64Array(16);
const LCX = 0, LCY = 1, C0X = 2, C0Y = 3, CX = 4, CY = 5, A0 = 6, A1 = 7;

/** Sweep.set then Sweep.normalize into SW[o..]: a0 into [-π, π) by planck's mod, a shifted alike. */
function loadSweep(sw: SweepLike, o: number): void {
  SW[o + LCX] = sw.localCenter.x;
  SW[o + LCY] = sw.localCenter.y;
  SW[o + C0X] = sw.c0.x;
  SW[o + C0Y] = sw.c0.y;
  SW[o + CX] = sw.c.x;
  SW[o + CY] = sw.c.y;
  const a0 = sw.a0;
  // planck's mod(a0, -π, π).
  let m = (a0 - -Math.PI) % (Math.PI - -Math.PI);
  m = m + (m < 0 ? Math.PI : -Math.PI);
  SW[o + A1] = sw.a - (a0 - m);
  SW[o + A0] = m;
}

/** The time of the next sweepTransform / separation (scratch: a double argument is boxed when V8 does not inline the call). */
const BETA = new Float64Array(1);

/** Sweep.getTransform(xf, beta) of sweep copy `o` into XF[x..x+3], beta = BETA[0]. */
function sweepTransform(o: number, x: number): void {
  const beta = BETA[0];
  const angle = (1 - beta) * SW[o + A0] + beta * SW[o + A1];
  const c = Math.cos(angle), s = Math.sin(angle);
  let px = (1 - beta) * SW[o + C0X] + beta * SW[o + CX];
  let py = (1 - beta) * SW[o + C0Y] + beta * SW[o + CY];
  const lx = SW[o + LCX], ly = SW[o + LCY];
  px -= c * lx - s * ly;
  py -= s * lx + c * ly;
  XF[x] = c;
  XF[x + 1] = s;
  XF[x + 2] = px;
  XF[x + 3] = py;
}

// The separation function: type (1 points, 2 face of A, 3 face of B), local point, axis, indices.
const POINTS = 1, FACE_A = 2, FACE_B = 3;
let sepType = -1;
let sepIndexA = -1;
let sepIndexB = -1;
const SEP = new Float64Array(4);
const LPX = 0, LPY = 1, AXX = 2, AXY = 3;

/**
 * SeparationFunction.initialize from the cache at time BETA[0]: one point pair gives the axis
 * between the two points; two points on one shape give that face's normal (pointing to the
 * other shape) through the face's midpoint.
 */
function initSeparation(): void {
  sweepTransform(0, 0);
  sweepTransform(8, 4);
  if (cacheCount === 1) {
    sepType = POINTS;
    const la = vertsA[CACHE_I[0]], lb = vertsB[CACHE_I[1]];
    const pax = XF[0] * la.x - XF[1] * la.y + XF[2], pay = XF[1] * la.x + XF[0] * la.y + XF[3];
    const pbx = XF[4] * lb.x - XF[5] * lb.y + XF[6], pby = XF[5] * lb.x + XF[4] * lb.y + XF[7];
    let ax = pbx - pax, ay = pby - pay;
    const len = Math.sqrt(ax * ax + ay * ay);
    if (len !== 0) {
      const inv = 1 / len;
      ax *= inv;
      ay *= inv;
    }
    SEP[AXX] = ax;
    SEP[AXY] = ay;
  } else if (CACHE_I[0] === CACHE_I[2]) {
    // Both cached points of A are the same vertex: the face is B's.
    sepType = FACE_B;
    faceAxis(vertsB[CACHE_I[1]], vertsB[CACHE_I[3]]);
    const nx = XF[4] * SEP[AXX] - XF[5] * SEP[AXY], ny = XF[5] * SEP[AXX] + XF[4] * SEP[AXY];
    const lx = SEP[LPX], ly = SEP[LPY];
    const pbx = XF[4] * lx - XF[5] * ly + XF[6], pby = XF[5] * lx + XF[4] * ly + XF[7];
    const la = vertsA[CACHE_I[0]];
    const pax = XF[0] * la.x - XF[1] * la.y + XF[2], pay = XF[1] * la.x + XF[0] * la.y + XF[3];
    const s = pax * nx + pay * ny - (pbx * nx + pby * ny);
    if (s < 0) {
      SEP[AXX] = -SEP[AXX];
      SEP[AXY] = -SEP[AXY];
    }
  } else {
    sepType = FACE_A;
    faceAxis(vertsA[CACHE_I[0]], vertsA[CACHE_I[2]]);
    const nx = XF[0] * SEP[AXX] - XF[1] * SEP[AXY], ny = XF[1] * SEP[AXX] + XF[0] * SEP[AXY];
    const lx = SEP[LPX], ly = SEP[LPY];
    const pax = XF[0] * lx - XF[1] * ly + XF[2], pay = XF[1] * lx + XF[0] * ly + XF[3];
    const lb = vertsB[CACHE_I[1]];
    const pbx = XF[4] * lb.x - XF[5] * lb.y + XF[6], pby = XF[5] * lb.x + XF[4] * lb.y + XF[7];
    const s = pbx * nx + pby * ny - (pax * nx + pay * ny);
    if (s < 0) {
      SEP[AXX] = -SEP[AXX];
      SEP[AXY] = -SEP[AXY];
    }
  }
}

/** The face p1 p2's local unit normal cross(p2 - p1, 1) into the axis and its midpoint into the local point. */
function faceAxis(p1: V, p2: V): void {
  const tx = p2.x - p1.x, ty = p2.y - p1.y;
  let ax = 1 * ty, ay = -1 * tx;
  const len = Math.sqrt(ax * ax + ay * ay);
  if (len > 0) {
    const inv = 1 / len;
    ax *= inv;
    ay *= inv;
  }
  SEP[AXX] = ax;
  SEP[AXY] = ay;
  SEP[LPX] = 0.5 * p1.x + 0.5 * p2.x;
  SEP[LPY] = 0.5 * p1.y + 0.5 * p2.y;
}

/**
 * SeparationFunction.compute: the separation along the axis at time BETA[0]; with `find` the deepest
 * points (support vertices against the axis) are looked up first (findMinSeparation), without it
 * the last ones are reused (evaluate). Into SEPV[0] (not returned: see MET); NaN if a support
 * search found no vertex.
 */
const SEPV = new Float64Array(1);
function separation(find: boolean): void {
  sweepTransform(0, 0);
  sweepTransform(8, 4);
  const ac = XF[0], as = XF[1], bc = XF[4], bs = XF[5];
  if (sepType === POINTS) {
    const ax = SEP[AXX], ay = SEP[AXY];
    if (find) {
      const nx = -1 * ax, ny = -1 * ay;
      sepIndexA = support(vertsA, countA, ac * ax + as * ay, -as * ax + ac * ay);
      sepIndexB = support(vertsB, countB, bc * nx + bs * ny, -bs * nx + bc * ny);
    }
    if (sepIndexA < 0 || sepIndexB < 0) {
      SEPV[0] = NaN;
      return;
    }
    const la = vertsA[sepIndexA], lb = vertsB[sepIndexB];
    const pax = ac * la.x - as * la.y + XF[2], pay = as * la.x + ac * la.y + XF[3];
    const pbx = bc * lb.x - bs * lb.y + XF[6], pby = bs * lb.x + bc * lb.y + XF[7];
    SEPV[0] = pbx * ax + pby * ay - (pax * ax + pay * ay);
    return;
  }
  if (sepType === FACE_A) {
    const nx = ac * SEP[AXX] - as * SEP[AXY], ny = as * SEP[AXX] + ac * SEP[AXY];
    const lx = SEP[LPX], ly = SEP[LPY];
    const pax = ac * lx - as * ly + XF[2], pay = as * lx + ac * ly + XF[3];
    if (find) {
      const mx = -1 * nx, my = -1 * ny;
      sepIndexA = -1;
      sepIndexB = support(vertsB, countB, bc * mx + bs * my, -bs * mx + bc * my);
    }
    if (sepIndexB < 0) {
      SEPV[0] = NaN;
      return;
    }
    const lb = vertsB[sepIndexB];
    const pbx = bc * lb.x - bs * lb.y + XF[6], pby = bs * lb.x + bc * lb.y + XF[7];
    SEPV[0] = pbx * nx + pby * ny - (pax * nx + pay * ny);
    return;
  }
  const nx = bc * SEP[AXX] - bs * SEP[AXY], ny = bs * SEP[AXX] + bc * SEP[AXY];
  const lx = SEP[LPX], ly = SEP[LPY];
  const pbx = bc * lx - bs * ly + XF[6], pby = bs * lx + bc * ly + XF[7];
  if (find) {
    const mx = -1 * nx, my = -1 * ny;
    sepIndexB = -1;
    sepIndexA = support(vertsA, countA, ac * mx + as * my, -as * mx + ac * my);
  }
  if (sepIndexA < 0) {
    SEPV[0] = NaN;
    return;
  }
  const la = vertsA[sepIndexA];
  const pax = ac * la.x - as * la.y + XF[2], pay = as * la.x + ac * la.y + XF[3];
  SEPV[0] = pax * nx + pay * ny - (pbx * nx + pby * ny);
}

/** TOIOutputState's values. */
export const TOI_FAILED = 1, TOI_OVERLAPPED = 2, TOI_TOUCHING = 3, TOI_SEPARATED = 4;
/** TimeOfImpact's result: TOI_STATE[0] the state (0 if the inputs were unusable), TOI_T[0] the time. */
export const TOI_STATE = new Int32Array(1);
export const TOI_T = new Float64Array(1);
/** The conservative-advancement iterations of the last call (planck's toiIters increment). */
let toiIters = 0;
export function toiIterations(): number {
  return toiIters;
}

/**
 * planck's TimeOfImpact for the proxies set above over sweeps A and B up to tMax (the sweeps are
 * read, not changed: planck works on normalized copies too). Conservative advancement: at t1 the
 * GJK distance of the core shapes; touching if below target + tolerance, target =
 * max(slop, rA + rB - 3 slop); otherwise a separation function from the GJK simplex is pushed
 * forward to the time t2 where it reaches the target (root finder alternating bisection and
 * false position, 50 steps at most), at most maxPolygonVertices times, then t1 = t2 and again,
 * at most Settings.maxTOIIterations times. Returns false (TOI_STATE 0) when the inputs gave a NaN
 * somewhere (planck would throw or report NaN); the caller then falls back to planck.
 */
export function timeOfImpact(sweepA: SweepLike, sweepB: SweepLike, tMax: number): boolean {
  TOI_STATE[0] = 0;
  TOI_T[0] = tMax;
  loadSweep(sweepA, 0);
  loadSweep(sweepB, 8);
  const slop = Settings.linearSlop * Settings.lengthUnitsPerMeter;
  const totalRadius = radiusA + radiusB;
  const target = Math.max(slop, totalRadius - 3 * slop);
  const tolerance = 0.25 * slop;
  let t1 = 0;
  const maxIterations = Settings.maxTOIIterations;
  const maxPush = Settings.maxPolygonVertices;
  let iter = 0;
  let state = 0;
  let tOut = tMax;
  setCache(0, 0);
  sepIndexA = -1;
  sepIndexB = -1;
  for (;;) {
    BETA[0] = t1;
    sweepTransform(0, 0);
    sweepTransform(8, 4);
    if (!distance(false)) return false;
    const d = OUT[4];
    if (d !== d) return false;
    if (d <= 0) {
      state = TOI_OVERLAPPED;
      tOut = 0;
      break;
    }
    if (d < target + tolerance) {
      state = TOI_TOUCHING;
      tOut = t1;
      break;
    }
    BETA[0] = t1;
    initSeparation();
    let done = false;
    let t2 = tMax;
    let pushBackIter = 0;
    for (;;) {
      BETA[0] = t2;
      separation(true);
      let s2 = SEPV[0];
      if (s2 !== s2) return false;
      if (s2 > target + tolerance) {
        state = TOI_SEPARATED;
        tOut = tMax;
        done = true;
        break;
      }
      if (s2 > target - tolerance) {
        t1 = t2;
        break;
      }
      BETA[0] = t1;
      separation(false);
      let s1 = SEPV[0];
      if (s1 !== s1) return false;
      if (s1 < target - tolerance) {
        state = TOI_FAILED;
        tOut = t1;
        done = true;
        break;
      }
      if (s1 <= target + tolerance) {
        state = TOI_TOUCHING;
        tOut = t1;
        done = true;
        break;
      }
      let rootIterCount = 0;
      let a1 = t1;
      let a2 = t2;
      for (;;) {
        let t: number;
        if (rootIterCount & 1) t = a1 + (target - s1) * (a2 - a1) / (s2 - s1);
        else t = 0.5 * (a1 + a2);
        ++rootIterCount;
        BETA[0] = t;
        separation(false);
        const s3 = SEPV[0];
        if (s3 !== s3) return false;
        if (Math.abs(s3 - target) < tolerance) {
          t2 = t;
          break;
        }
        if (s3 > target) {
          a1 = t;
          s1 = s3;
        } else {
          a2 = t;
          s2 = s3;
        }
        if (rootIterCount === 50) break;
      }
      ++pushBackIter;
      if (pushBackIter === maxPush) break;
    }
    ++iter;
    if (done) break;
    if (iter === maxIterations) {
      state = TOI_FAILED;
      tOut = t1;
      break;
    }
  }
  toiIters = iter;
  TOI_STATE[0] = state;
  TOI_T[0] = tOut;
  return true;
}
