/**
 * Sub-pixel boundary tracing by marching squares.
 *
 * The scalar field is a distance (sqrt of `d2`) sampled at pixel centres
 * (x + 0.5, y + 0.5); the region is { distance ≤ iso }. With `d2` = squared
 * distance to the nearest opaque pixel centre and iso = r + 0.5 this traces the
 * boundary of the opaque pixels dilated by r, interpolated between samples.
 * Samples outside the grid count as outside, and crossing points are clamped
 * to the rectangle [0, clampW] × [0, clampH], so the contour never leaves the
 * image (texels outside the image do not exist).
 *
 * Rings are closed (last point ≠ first) and oriented with the region on the
 * side where cross(direction, p − a) > 0, i.e. outer rings have positive
 * shoelace area and holes negative. Saddle cells are resolved by the average
 * of the four corners, so rings never touch or cross.
 */

export interface Ring {
  /** x, y interleaved. */
  points: Float64Array;
  /** Signed shoelace area (positive = outer boundary, negative = hole). */
  area: number;
}

export function ringArea(p: ArrayLike<number>): number {
  const n = p.length >> 1;
  let a = 0;
  for (let i = 0, j = n - 1; i < n; j = i++) a += p[2 * j] * p[2 * i + 1] - p[2 * i] * p[2 * j + 1];
  return a / 2;
}

export function traceContours(
  w: number,
  h: number,
  d2: Float32Array,
  iso: number,
  clampW = w,
  clampH = h,
): Ring[] {
  const iso2 = iso * iso;
  const pad = 2 * iso + 1;
  const val = (i: number, j: number): number =>
    i < 0 || j < 0 || i >= w || j >= h ? pad : Math.sqrt(d2[j * w + i]);
  const inside = (i: number, j: number): boolean => i >= 0 && j >= 0 && i < w && j < h && d2[j * w + i] <= iso2;

  const H = (w + 1) * (h + 2);
  const V = (w + 2) * (h + 1);
  const next = new Int32Array(H + V).fill(-1);
  const hid = (i: number, j: number): number => (j + 1) * (w + 1) + (i + 1);
  const vid = (i: number, j: number): number => H + (j + 1) * (w + 2) + (i + 1);

  for (let cj = -1; cj < h; cj++) {
    for (let ci = -1; ci < w; ci++) {
      const a = inside(ci, cj), b = inside(ci + 1, cj), c = inside(ci + 1, cj + 1), d = inside(ci, cj + 1);
      const code = (a ? 1 : 0) | (b ? 2 : 0) | (c ? 4 : 0) | (d ? 8 : 0);
      if (code === 0 || code === 15) continue;
      const T = hid(ci, cj), B = hid(ci, cj + 1), L = vid(ci, cj), R = vid(ci + 1, cj);
      if (code === 5 || code === 10) {
        const centre = (val(ci, cj) + val(ci + 1, cj) + val(ci + 1, cj + 1) + val(ci, cj + 1)) / 4;
        const joined = centre <= iso;
        if (code === 5) {
          // a, c inside
          if (joined) { next[T] = R; next[B] = L; } else { next[T] = L; next[B] = R; }
        } else {
          // b, d inside
          if (joined) { next[R] = B; next[L] = T; } else { next[R] = T; next[L] = B; }
        }
        continue;
      }
      // exactly one in→out and one out→in crossing along the walk a→b→c→d→a
      let from = -1, to = -1;
      if (a && !b) from = T; else if (!a && b) to = T;
      if (b && !c) from = R; else if (!b && c) to = R;
      if (c && !d) from = B; else if (!c && d) to = B;
      if (d && !a) from = L; else if (!d && a) to = L;
      next[from] = to;
    }
  }

  const point = (e: number, out: number[]): void => {
    let pi: number, pj: number, qi: number, qj: number;
    if (e < H) {
      const j = Math.floor(e / (w + 1)) - 1;
      pi = (e % (w + 1)) - 1; pj = j; qi = pi + 1; qj = j;
    } else {
      const k = e - H;
      const j = Math.floor(k / (w + 2)) - 1;
      pi = (k % (w + 2)) - 1; pj = j; qi = pi; qj = j + 1;
    }
    const vp = val(pi, pj), vq = val(qi, qj);
    let s = (iso - vp) / (vq - vp);
    if (!(s >= 0.02)) s = 0.02;
    if (s > 0.98) s = 0.98;
    let x = pi + 0.5 + s * (qi - pi);
    let y = pj + 0.5 + s * (qj - pj);
    x = x < 0 ? 0 : x > clampW ? clampW : x;
    y = y < 0 ? 0 : y > clampH ? clampH : y;
    out.push(x, y);
  };

  const rings: Ring[] = [];
  const pts: number[] = [];
  for (let e0 = 0; e0 < next.length; e0++) {
    if (next[e0] < 0) continue;
    pts.length = 0;
    let e = e0;
    while (e >= 0 && next[e] >= 0) {
      point(e, pts);
      const n = next[e];
      next[e] = -1;
      e = n;
    }
    const clean = dedupe(pts);
    if (clean.length >= 6) rings.push({ points: clean, area: ringArea(clean) });
  }
  return rings;
}

/** Drop consecutive duplicate points (clamping can create them). */
function dedupe(pts: number[]): Float64Array {
  const out: number[] = [];
  const n = pts.length >> 1;
  for (let i = 0; i < n; i++) {
    const x = pts[2 * i], y = pts[2 * i + 1];
    const m = out.length;
    if (m >= 2 && out[m - 2] === x && out[m - 1] === y) continue;
    out.push(x, y);
  }
  while (out.length >= 4 && out[0] === out[out.length - 2] && out[1] === out[out.length - 1]) out.length -= 2;
  return Float64Array.from(out);
}
