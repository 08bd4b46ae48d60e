/**
 * Sparse Cholesky factorisation A = L Lᵀ of a symmetric positive definite
 * principal submatrix of Q, in a given elimination order.
 *
 * BBW (Jacobson et al. 2011, §3.1) solves a sequence of equality-constrained
 * quadratic problems Q_II w_I = −Q_IK w_K; each is one factorisation of this
 * kind. Algorithm: elimination tree (Liu 1986), row patterns by tree reach,
 * then the up-looking (row-by-row) numeric factorisation (as described in
 * Davis, "Direct Methods for Sparse Linear Systems", ch. 4).
 */
import type { CsrMatrix } from './sparse';

export interface CholeskyFactor {
  /** Matrix dimension (number of ordered unknowns). */
  n: number;
  /** order[k] = original index of unknown k. */
  order: Int32Array;
  /** Column-compressed L; the diagonal is the first entry of each column. */
  colPtr: Int32Array;
  rowIdx: Int32Array;
  values: Float64Array;
}

/** Thrown when a pivot is not positive (matrix not positive definite). */
export class NotPositiveDefiniteError extends Error {}

/**
 * Factors P·A·Pᵀ where A = sym[order, order] and `sym` is a symmetric CSR
 * matrix over all indices; `order` lists the participating indices in
 * elimination order. `pinv` is scratch of length sym.rows filled with -1;
 * it is restored before returning.
 */
export function choleskyOfSubmatrix(sym: CsrMatrix, order: Int32Array, pinv: Int32Array): CholeskyFactor {
  const n = order.length;
  for (let k = 0; k < n; k++) pinv[order[k]] = k;
  try {
    // Upper triangle of the permuted matrix, column-compressed: column k holds rows i ≤ k.
    const cp = new Int32Array(n + 1);
    for (let k = 0; k < n; k++) {
      const v = order[k];
      let c = 0;
      for (let p = sym.rowPtr[v]; p < sym.rowPtr[v + 1]; p++) {
        const i = pinv[sym.colIdx[p]];
        if (i >= 0 && i <= k) c++;
      }
      cp[k + 1] = cp[k] + c;
    }
    const ci = new Int32Array(cp[n]);
    const cx = new Float64Array(cp[n]);
    for (let k = 0, q = 0; k < n; k++) {
      const v = order[k];
      for (let p = sym.rowPtr[v]; p < sym.rowPtr[v + 1]; p++) {
        const i = pinv[sym.colIdx[p]];
        if (i >= 0 && i <= k) {
          ci[q] = i;
          cx[q] = sym.values[p];
          q++;
        }
      }
    }
    return factorUpper(n, cp, ci, cx, order);
  } finally {
    for (let k = 0; k < n; k++) pinv[order[k]] = -1;
  }
}

function eliminationTree(n: number, cp: Int32Array, ci: Int32Array): Int32Array {
  const parent = new Int32Array(n).fill(-1);
  const ancestor = new Int32Array(n).fill(-1);
  for (let k = 0; k < n; k++) {
    for (let p = cp[k]; p < cp[k + 1]; p++) {
      let i = ci[p];
      while (i !== -1 && i < k) {
        const next = ancestor[i];
        ancestor[i] = k; // path compression
        if (next === -1) parent[i] = k;
        i = next;
      }
    }
  }
  return parent;
}

/**
 * Nonzero pattern of row k of L (columns j < k), in topological order, as
 * stack[top..n-1]. mark[] is stamped with k.
 */
function rowReach(
  k: number,
  cp: Int32Array,
  ci: Int32Array,
  parent: Int32Array,
  mark: Int32Array,
  stack: Int32Array,
  path: Int32Array,
): number {
  let top = stack.length;
  mark[k] = k;
  for (let p = cp[k]; p < cp[k + 1]; p++) {
    let i = ci[p];
    if (i >= k) continue;
    let len = 0;
    while (mark[i] !== k) {
      path[len++] = i;
      mark[i] = k;
      i = parent[i];
    }
    while (len > 0) stack[--top] = path[--len];
  }
  return top;
}

function factorUpper(n: number, cp: Int32Array, ci: Int32Array, cx: Float64Array, order: Int32Array): CholeskyFactor {
  const parent = eliminationTree(n, cp, ci);
  const mark = new Int32Array(n).fill(-1);
  const stack = new Int32Array(n);
  const path = new Int32Array(n);

  // Column counts of L from the row patterns.
  const count = new Int32Array(n).fill(1);
  for (let k = 0; k < n; k++) {
    const top = rowReach(k, cp, ci, parent, mark, stack, path);
    for (let t = top; t < n; t++) count[stack[t]]++;
  }
  const lp = new Int32Array(n + 1);
  for (let j = 0; j < n; j++) lp[j + 1] = lp[j] + count[j];
  const li = new Int32Array(lp[n]);
  const lx = new Float64Array(lp[n]);
  const fill = new Int32Array(n); // next free slot per column (after the diagonal)
  for (let j = 0; j < n; j++) fill[j] = lp[j] + 1;

  const x = new Float64Array(n);
  mark.fill(-1);
  for (let k = 0; k < n; k++) {
    const top = rowReach(k, cp, ci, parent, mark, stack, path);
    for (let p = cp[k]; p < cp[k + 1]; p++) x[ci[p]] = cx[p];
    let d = x[k];
    x[k] = 0;
    for (let t = top; t < n; t++) {
      const j = stack[t];
      const lkj = x[j] / lx[lp[j]];
      x[j] = 0;
      const end = fill[j];
      for (let p = lp[j] + 1; p < end; p++) x[li[p]] -= lx[p] * lkj;
      d -= lkj * lkj;
      li[end] = k;
      lx[end] = lkj;
      fill[j] = end + 1;
    }
    if (!(d > 0)) throw new NotPositiveDefiniteError(`Cholesky: pivot ${k} is ${d} (matrix not positive definite)`);
    li[lp[k]] = k;
    lx[lp[k]] = Math.sqrt(d);
  }
  return { n, order, colPtr: lp, rowIdx: li, values: lx };
}

/** Solves L Lᵀ y = b in place, with b and y in elimination order. */
export function choleskySolveInPlace(f: CholeskyFactor, b: Float64Array): void {
  forwardSolveInPlace(f, b);
  backSolveInPlace(f, b);
}

/** Solves L y = b in place (elimination order). */
export function forwardSolveInPlace(f: CholeskyFactor, b: Float64Array): void {
  const { n, colPtr: lp, rowIdx: li, values: lx } = f;
  for (let j = 0; j < n; j++) {
    const xj = b[j] / lx[lp[j]];
    b[j] = xj;
    if (xj === 0) continue;
    for (let p = lp[j] + 1; p < lp[j + 1]; p++) b[li[p]] -= lx[p] * xj;
  }
}

/** Solves Lᵀ x = y in place (elimination order). */
export function backSolveInPlace(f: CholeskyFactor, y: Float64Array): void {
  const { n, colPtr: lp, rowIdx: li, values: lx } = f;
  for (let j = n - 1; j >= 0; j--) {
    let s = y[j];
    for (let p = lp[j] + 1; p < lp[j + 1]; p++) s -= lx[p] * y[li[p]];
    y[j] = s / lx[lp[j]];
  }
}

/**
 * Elimination tree of a factor (parent[j] = row of the first off-diagonal
 * entry of column j, -1 for roots) and each node's depth below its root.
 * The nonzeros of L⁻¹ e_k are exactly the path from k to its root.
 */
export function factorTree(f: CholeskyFactor): { parent: Int32Array; depth: Int32Array } {
  const { n, colPtr: lp, rowIdx: li } = f;
  const parent = new Int32Array(n).fill(-1);
  const depth = new Int32Array(n);
  for (let j = 0; j < n; j++) if (lp[j + 1] > lp[j] + 1) parent[j] = li[lp[j] + 1];
  for (let j = n - 1; j >= 0; j--) depth[j] = parent[j] < 0 ? 0 : depth[parent[j]] + 1;
  return { parent, depth };
}

/**
 * y = L⁻¹ e_k restricted to its nonzeros: y[t] is the entry at the t-th node
 * of the tree path from k (t = 0 is k). `work` is length-n scratch of zeros,
 * left zero.
 */
export function unitForwardSolve(f: CholeskyFactor, parent: Int32Array, depth: Int32Array, k: number, work: Float64Array): Float64Array {
  const { colPtr: lp, rowIdx: li, values: lx } = f;
  const y = new Float64Array(depth[k] + 1);
  work[k] = 1;
  for (let j = k, t = 0; j >= 0; j = parent[j], t++) {
    const v = work[j] / lx[lp[j]];
    work[j] = 0;
    y[t] = v;
    if (v === 0) continue;
    for (let p = lp[j] + 1; p < lp[j + 1]; p++) work[li[p]] -= lx[p] * v;
  }
  return y;
}

/** Number of stored entries of L (a cost measure for solves). */
export function factorNonzeros(f: CholeskyFactor): number {
  return f.colPtr[f.n];
}
