/**
 * Linear blend skinning (the deformation the paper drives with bounded biharmonic weights):
 *   v' = sum_j w_j(v) * (R_j (v - c_j) + p_j)
 * where c_j is handle j's rest position and (p_j, R_j) its current position and rotation.
 *
 * Handle transforms are rotations, so the blended linear part sum_j w_j R_j is [[a, -b], [b, a]]
 * with a = sum w_j cos_j, b = sum w_j sin_j: two multiply-adds per handle for it and two for the
 * translation t_j = p_j - R_j c_j. Weights are kept sparse (bounded biharmonic weights are
 * exactly zero over large regions) and renormalised in double precision once, when bound, so a
 * rest pose stays exactly at rest and a rigid motion exactly rigid.
 */
import type { WeightMatrix } from '../weights/types';

/** Weights below this are dropped when binding (their row is renormalised). */
const DROP_BELOW = 1e-7;

export class Skinner {
  readonly handleCount: number;
  readonly vertexCount: number;
  private readonly rowStart: Int32Array;
  private readonly col: Int32Array;
  private readonly val: Float64Array;
  /** Per handle, interleaved: cos, sin, tx, ty. */
  private readonly T: Float64Array;
  /** Dense copy of the normalised weights when most are non-zero (skips the index lookups). */
  private readonly dense: Float64Array | null;

  constructor(weights: WeightMatrix) {
    const n = weights.vertexCount, h = weights.handleCount;
    this.handleCount = h;
    this.vertexCount = n;
    const W = weights.weights;
    let nnz = 0;
    for (let i = 0; i < n * h; i++) if (W[i] >= DROP_BELOW) nnz++;
    this.rowStart = new Int32Array(n + 1);
    this.col = new Int32Array(nnz);
    this.val = new Float64Array(nnz);
    let k = 0;
    for (let v = 0; v < n; v++) {
      this.rowStart[v] = k;
      let sum = 0;
      const start = k;
      for (let j = 0; j < h; j++) {
        const w = W[v * h + j];
        if (w >= DROP_BELOW) {
          this.col[k] = j;
          this.val[k] = w;
          sum += w;
          k++;
        }
      }
      if (sum > 0) for (let q = start; q < k; q++) this.val[q] /= sum;
    }
    this.rowStart[n] = k;
    this.T = new Float64Array(4 * h);
    if (nnz > 0.6 * n * h) {
      this.dense = new Float64Array(n * h);
      for (let v = 0; v < n; v++) for (let q = this.rowStart[v]; q < this.rowStart[v + 1]; q++) this.dense[v * h + this.col[q]] = this.val[q];
    } else this.dense = null;
  }

  /**
   * @param rest         rest vertices, x,y interleaved
   * @param restHandles  c_j, x,y interleaved
   * @param poses        current (x, y, angle) per handle, interleaved
   * @param out          deformed vertices (same layout as rest)
   */
  skin(rest: Float64Array, restHandles: ArrayLike<number>, poses: ArrayLike<number>, out: Float64Array): void {
    const h = this.handleCount;
    const T = this.T;
    for (let j = 0; j < h; j++) {
      const c = Math.cos(poses[3 * j + 2]), s = Math.sin(poses[3 * j + 2]);
      const cx = restHandles[2 * j], cy = restHandles[2 * j + 1];
      T[4 * j] = c;
      T[4 * j + 1] = s;
      T[4 * j + 2] = poses[3 * j] - (c * cx - s * cy);
      T[4 * j + 3] = poses[3 * j + 1] - (s * cx + c * cy);
    }
    const n = this.vertexCount;
    const D = this.dense;
    // Two copies of the blend on purpose: this is every frame's inner loop (bench: deform), and
    // the dense row (index j) and the sparse one (index col[k]) are each kept as one flat loop.
    if (D) {
      for (let v = 0, row = 0; v < n; v++, row += h) {
        let a = 0, b = 0, x0 = 0, y0 = 0;
        for (let j = 0, t = 0; j < h; j++, t += 4) {
          const w = D[row + j];
          a += w * T[t];
          b += w * T[t + 1];
          x0 += w * T[t + 2];
          y0 += w * T[t + 3];
        }
        const x = rest[2 * v], y = rest[2 * v + 1];
        out[2 * v] = a * x - b * y + x0;
        out[2 * v + 1] = b * x + a * y + y0;
      }
      return;
    }
    const rs = this.rowStart, col = this.col, val = this.val;
    for (let v = 0; v < n; v++) {
      let a = 0, b = 0, x0 = 0, y0 = 0;
      const end = rs[v + 1];
      for (let k = rs[v]; k < end; k++) {
        const t = 4 * col[k], w = val[k];
        a += w * T[t];
        b += w * T[t + 1];
        x0 += w * T[t + 2];
        y0 += w * T[t + 3];
      }
      const x = rest[2 * v], y = rest[2 * v + 1];
      out[2 * v] = a * x - b * y + x0;
      out[2 * v + 1] = b * x + a * y + y0;
    }
  }

  /**
   * Rotation of the blended linear part at vertex v (polar angle of sum_j w_j R_j), valid after
   * `skin` has run. Used for the orientation of reference points and origins.
   */
  angleAt(v: number): number {
    let a = 0, b = 0;
    for (let k = this.rowStart[v]; k < this.rowStart[v + 1]; k++) {
      a += this.val[k] * this.T[4 * this.col[k]];
      b += this.val[k] * this.T[4 * this.col[k] + 1];
    }
    return Math.atan2(b, a);
  }
}
