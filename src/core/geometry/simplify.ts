/**
 * Boundary simplification + resampling in one pass: a greedy "sleeve" chord
 * fit (in the spirit of Zhao–Saalfeld sleeve fitting) with asymmetric
 * tolerances. From each kept vertex we extend the chord along the traced
 * contour as far as
 *   - every skipped contour point lies within `epsOut` outside the chord
 *     (the chord may add transparent area) and within `epsIn` inside it
 *     (the chord may cut into the region only a little, so it never cuts
 *     off opaque pixels: the traced boundary already sits a dilation margin
 *     outside them),
 *   - the chord is no longer than the local maximum edge length (the target
 *     spacing, shortened where the shape is thin), and
 *   - the chord crosses no other part of any traced contour.
 * The result is a polygon whose edges are close to the target spacing on
 * smooth parts and shorter only where needed for shape fidelity.
 */

import { SegmentGrid } from './segmentGrid';

export interface SimplifyOptions {
  epsIn: number;
  epsOut: number;
  /** Maximum edge length at each contour point (same length as the ring's point count). */
  maxLen: Float64Array;
  /** Grid over all traced contours, for crossing checks (optional). */
  grid?: SegmentGrid;
  ringId?: number;
}

export function simplifyRing(points: Float64Array, opt: SimplifyOptions): Float64Array {
  const n = points.length >> 1;
  if (n <= 3) return points.slice();
  // deterministic start: leftmost, then topmost point (a convex corner, always kept)
  let s = 0;
  for (let i = 1; i < n; i++) {
    const x = points[2 * i], y = points[2 * i + 1], bx = points[2 * s], by = points[2 * s + 1];
    if (x < bx || (x === bx && y < by)) s = i;
  }
  const X = (k: number): number => points[2 * ((s + k) % n)];
  const Y = (k: number): number => points[2 * ((s + k) % n) + 1];
  const L = (k: number): number => opt.maxLen[(s + k) % n];
  const ring = opt.ringId ?? 0;
  const grid = opt.grid;
  const maxSpan = Math.min(n, 8192);
  // chord i→j (indices relative to s, j may be n = the start again) within tolerances?
  const chordOk = (i: number, j: number, lim: number): boolean => {
    const ax = X(i), ay = Y(i), bx = X(j), by = Y(j);
    const dx = bx - ax, dy = by - ay;
    const len = Math.hypot(dx, dy);
    if (len > lim || len < 1e-9) return false;
    for (let k = i + 1; k < j; k++) {
      const d = (dx * (Y(k) - ay) - dy * (X(k) - ax)) / len;
      if (d > opt.epsOut || -d > opt.epsIn) return false;
      // skipped points must project onto the chord (no folding back)
      const t = ((X(k) - ax) * dx + (Y(k) - ay) * dy) / (len * len);
      if (t < -0.05 || t > 1.05) return false;
    }
    return true;
  };
  const limit = (i: number, j: number): number => {
    let lim = Infinity;
    for (let k = i; k <= j; k++) lim = Math.min(lim, L(k));
    return lim;
  };
  const crossesOthers = (i: number, j: number): boolean => {
    if (!grid || j === i + 1) return false;
    const gi = (s + i) % n, gj = (s + j) % n;
    return grid.crosses(X(i), Y(i), X(j), Y(j), (id) => {
      if (grid.ring[id] !== ring) return false;
      // skip the contour segments the chord replaces and its two neighbours
      const rel = (grid.index[id] - gi + n) % n;
      const span = (gj - gi + n) % n || n;
      return rel <= span || rel === n - 1;
    });
  };
  const idx: number[] = [];
  let i = 0;
  while (i < n) {
    idx.push(i);
    let lim = L(i);
    let j = i + 1;
    for (let c = i + 2; c <= n && c - i <= maxSpan; c++) {
      lim = Math.min(lim, L(c));
      if (!chordOk(i, c, lim)) break;
      j = c;
    }
    while (j > i + 1 && crossesOthers(i, j)) j--;
    i = j;
  }
  // relaxation: slide each kept vertex along the contour to even out the two
  // edges meeting there (short edges make thin triangles), keeping all tolerances
  const m = idx.length;
  if (m >= 4) {
    for (let sweep = 0; sweep < 2; sweep++) {
      for (let q = 1; q < m; q++) {
        const a = idx[q - 1], b = q + 1 < m ? idx[q + 1] : n, cur = idx[q];
        const score = (c: number): number => Math.min(Math.hypot(X(c) - X(a), Y(c) - Y(a)), Math.hypot(X(b) - X(c), Y(b) - Y(c)));
        let best = cur, bestScore = score(cur);
        for (let c = a + 1; c < b; c++) {
          if (c === cur) continue;
          const sc = score(c);
          if (sc <= bestScore + 1e-9) continue;
          if (!chordOk(a, c, limit(a, c)) || !chordOk(c, b, limit(c, b))) continue;
          if (crossesOthers(a, c) || crossesOthers(c, b)) continue;
          best = c; bestScore = sc;
        }
        idx[q] = best;
      }
    }
  }
  const out: number[] = [];
  for (const k of idx) out.push(X(k), Y(k));
  return Float64Array.from(out);
}

/**
 * Maximum boundary edge length at each contour point: the target spacing,
 * reduced to about the local width of the shape so thin parts get
 * well-shaped triangles. `din2` holds, per grid cell, the squared distance to
 * the nearest outside cell (0 outside). The width is measured by walking
 * inward along the contour normal until the distance stops growing.
 */
export function localMaxLength(
  points: Float64Array, din2: Float32Array, w: number, h: number, spacing: number, minLen: number,
): Float64Array {
  const n = points.length >> 1;
  const out = new Float64Array(n);
  const reach = spacing / 2;
  for (let k = 0; k < n; k++) {
    const a = (k + n - 2) % n, b = (k + 2) % n;
    let tx = points[2 * b] - points[2 * a], ty = points[2 * b + 1] - points[2 * a + 1];
    const tl = Math.hypot(tx, ty) || 1;
    tx /= tl; ty /= tl;
    const nx = -ty, ny = tx; // region is on the left
    const px = points[2 * k], py = points[2 * k + 1];
    let best = 0;
    for (let step = 0.5; step <= reach + 0.5; step += 1) {
      const cx = Math.floor(px + nx * step), cy = Math.floor(py + ny * step);
      if (cx < 0 || cy < 0 || cx >= w || cy >= h) break;
      const v = din2[cy * w + cx];
      if (v <= 0) { if (step > 1.5) break; else continue; }
      const dv = Math.sqrt(v);
      if (dv > best) best = dv;
      else if (dv < best - 1.5) break;
    }
    out[k] = Math.min(spacing, Math.max(minLen, 2 * best));
  }
  return out;
}
