/**
 * Exact squared Euclidean distance transform on a pixel grid (Felzenszwalb &
 * Huttenlocher 2004, lower envelope of parabolas, O(N) for any radius).
 * Used for morphological dilation by a radius (threshold the distance), for
 * the local width of the shape (boundary resampling), for nearest-island
 * queries when bridging islands, and for the Poisson-disk boundary margin.
 */

const FAR = 1e20;

/**
 * Squared distance from every cell to the nearest source cell. Sources are the
 * cells where `isSource(i)` holds, or — when a byte mask is given — where
 * mask[i] !== 0 (mask[i] === 0 with `invert`). Cells with no source anywhere
 * get ~1e20. If `feature` is given it receives the index of the nearest source
 * cell (−1 when there is none).
 */
export function squaredDistanceTransform(
  width: number,
  height: number,
  isSource: ((index: number) => boolean) | Uint8Array,
  feature?: Int32Array,
  invert = false,
): Float32Array {
  const n = width * height;
  const out = new Float32Array(n);
  const m = Math.max(width, height);
  const f = new Float64Array(m);
  const d = new Float64Array(m);
  const arg = new Int32Array(m);
  const v = new Int32Array(m);
  const z = new Float64Array(m + 1);
  // column pass: nearest source row in the same column
  const tmp = new Float64Array(n);
  const rowOf = feature ? new Int32Array(n) : null;
  for (let x = 0; x < width; x++) {
    if (typeof isSource === 'function') for (let y = 0; y < height; y++) f[y] = isSource(y * width + x) ? 0 : FAR;
    else for (let y = 0; y < height; y++) f[y] = (isSource[y * width + x] !== 0) !== invert ? 0 : FAR;
    envelope(f, height, d, arg, v, z);
    for (let y = 0; y < height; y++) {
      tmp[y * width + x] = d[y];
      if (rowOf) rowOf[y * width + x] = arg[y];
    }
  }
  // row pass
  for (let y = 0; y < height; y++) {
    const row = y * width;
    for (let x = 0; x < width; x++) f[x] = tmp[row + x];
    envelope(f, width, d, arg, v, z);
    for (let x = 0; x < width; x++) {
      out[row + x] = d[x];
      if (feature && rowOf) {
        const sx = arg[x];
        feature[row + x] = d[x] >= FAR * 0.5 ? -1 : rowOf[row + sx] * width + sx;
      }
    }
  }
  return out;
}

/** 1D lower envelope of parabolas (q - v)^2 + f[v]; writes distances and argmins. */
function envelope(f: Float64Array, n: number, d: Float64Array, arg: Int32Array, v: Int32Array, z: Float64Array): void {
  let k = 0;
  v[0] = 0;
  z[0] = -Infinity;
  z[1] = Infinity;
  for (let q = 1; q < n; q++) {
    let s = (f[q] + q * q - (f[v[k]] + v[k] * v[k])) / (2 * q - 2 * v[k]);
    while (s <= z[k]) {
      k--;
      s = (f[q] + q * q - (f[v[k]] + v[k] * v[k])) / (2 * q - 2 * v[k]);
    }
    k++;
    v[k] = q;
    z[k] = s;
    z[k + 1] = Infinity;
  }
  k = 0;
  for (let q = 0; q < n; q++) {
    while (z[k + 1] < q) k++;
    const dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
    arg[q] = v[k];
  }
}
