/**
 * Linear blend skinning (the deformation the paper drives with bounded biharmonic weights):
 *   v' = sum_j w_j(v) * (R_j (v - c_j) + p_j)
 * where c_j is handle j's rest position and (p_j, R_j) its current position and rotation.
 * Each handle transform is folded into an affine map [R_j | t_j] with t_j = p_j - R_j c_j, so a
 * vertex costs 6 multiply-adds per handle.
 */
import type { WeightMatrix } from '../weights/types';

/** Scratch space reused across frames so the per-frame path allocates nothing. */
export class Skinner {
  private affine: Float64Array;

  constructor(readonly handleCount: number) {
    this.affine = new Float64Array(6 * Math.max(1, handleCount));
  }

  /**
   * @param rest   rest vertices, x,y interleaved
   * @param w      weights, vertex-major
   * @param restHandles  c_j, x,y interleaved
   * @param poses  current (x, y, angle) per handle, interleaved
   * @param out    deformed vertices (same layout as rest)
   */
  skin(rest: Float64Array, w: WeightMatrix, restHandles: ArrayLike<number>, poses: ArrayLike<number>, out: Float64Array): void {
    const h = w.handleCount;
    if (h !== this.handleCount) throw new Error(`skin: weights have ${h} handles, skinner was made for ${this.handleCount}`);
    const A = this.affine;
    for (let j = 0; j < h; j++) {
      const c = Math.cos(poses[3 * j + 2]), s = Math.sin(poses[3 * j + 2]);
      const cx = restHandles[2 * j], cy = restHandles[2 * j + 1];
      A[6 * j] = c; A[6 * j + 1] = -s; A[6 * j + 2] = poses[3 * j] - (c * cx - s * cy);
      A[6 * j + 3] = s; A[6 * j + 4] = c; A[6 * j + 5] = poses[3 * j + 1] - (s * cx + c * cy);
    }
    const W = w.weights;
    const n = w.vertexCount;
    if (h === 1) {
      for (let v = 0; v < n; v++) {
        const x = rest[2 * v], y = rest[2 * v + 1];
        out[2 * v] = A[0] * x + A[1] * y + A[2];
        out[2 * v + 1] = A[3] * x + A[4] * y + A[5];
      }
      return;
    }
    for (let v = 0, row = 0; v < n; v++, row += h) {
      let a = 0, b = 0, tx = 0, c = 0, d = 0, ty = 0, sum = 0;
      for (let j = 0, k = 0; j < h; j++, k += 6) {
        const wj = W[row + j];
        if (wj === 0) continue;
        sum += wj;
        a += wj * A[k]; b += wj * A[k + 1]; tx += wj * A[k + 2];
        c += wj * A[k + 3]; d += wj * A[k + 4]; ty += wj * A[k + 5];
      }
      // Weights are stored as float32, so rows sum to 1 only to ~1e-7; dividing by the sum keeps
      // a rest pose exactly at rest (and rigid motions exactly rigid).
      const x = rest[2 * v], y = rest[2 * v + 1];
      const inv = sum > 0 ? 1 / sum : 0;
      out[2 * v] = (a * x + b * y + tx) * inv;
      out[2 * v + 1] = (c * x + d * y + ty) * inv;
    }
  }

  /**
   * Rotation of the blended linear part at vertex v (polar angle of sum_j w_j R_j), valid after
   * `skin` has run with the same poses. Used for reference orientations.
   */
  angleAt(w: WeightMatrix, v: number): number {
    const h = w.handleCount;
    const A = this.affine;
    let a = 0, b = 0, c = 0, d = 0;
    for (let j = 0; j < h; j++) {
      const wj = w.weights[v * h + j];
      if (wj === 0) continue;
      a += wj * A[6 * j]; b += wj * A[6 * j + 1];
      c += wj * A[6 * j + 3]; d += wj * A[6 * j + 4];
    }
    return Math.atan2(c - b, a + d);
  }
}
