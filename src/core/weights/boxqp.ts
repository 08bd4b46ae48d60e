/**
 * Box-constrained convex QP  min ½ xᵀQx  s.t.  x_K fixed, lo ≤ x_F ≤ hi,
 * the per-handle problem of BBW (Jacobson et al. 2011, eq. 6 with the
 * bound constraints of eq. 7, without partition of unity).
 *
 * Primal-dual active-set method (Hintermüller, Ito & Kunisch 2002, the rule
 * of libigl's active_set) with one change in which violators get fixed:
 * each round solves the equality-constrained problem on the free variables,
 * frees every fixed variable whose multiplier has the wrong sign, and fixes
 * at its bound every free variable that violates the bound AND is a local
 * extreme of x among its free mesh neighbours (a local minimum below the
 * lower bound, a local maximum above the upper one). Fixing all violators
 * (libigl) over-predicts badly for BBW: the unconstrained weights dip below
 * zero over about half the domain while the final active set is a thin
 * ridge, so PDAS spends O(√n) rounds freeing a band per round. Fixing only
 * the local extremes grows the active set almost monotonically onto the
 * ridge in ~20 rounds, independent of resolution. The stopping test is
 * unchanged: if any free variable violates a bound, the free minimum
 * (maximum) does and is fixed, so no change means no violator and no
 * wrong-sign multiplier, i.e. x is the exact KKT point (up to the tolerance
 * below), the unique optimum.
 */
import { type CholeskyFactor, choleskyOfSubmatrix, choleskySolveInPlace } from './cholesky';
import type { CsrMatrix } from './sparse';

export interface BoxQpOptions {
  lower: number;
  upper: number;
  /** Bound violation / multiplier (in x units, g_i / Q_ii) treated as zero. */
  tolerance: number;
  maxIterations: number;
  /** Symmetric neighbour pattern (e.g. the Laplacian) for the local-extreme test. */
  neighbours: CsrMatrix;
}

export interface BoxQpResult {
  iterations: number;
  converged: boolean;
}

const FREE = 0;
const AT_LOWER = 1;
const AT_UPPER = 2;
const NOT_VAR = 3;

/**
 * Solves in place. `x` (length Q.rows) holds the fixed values outside
 * `vars` and, on `vars`, the starting guess (typically the unconstrained
 * optimum); on return it holds the optimum. `vars` must be in a
 * fill-reducing elimination order. `pinv` is scratch (length Q.rows, all -1).
 */
export function solveBoxQp(Q: CsrMatrix, vars: Int32Array, x: Float64Array, pinv: Int32Array, opt: BoxQpOptions): BoxQpResult {
  const { lower, upper, tolerance: tol, neighbours } = opt;
  const m = vars.length;
  // Per-vertex state; vertices outside `vars` never move and are ignored by the extreme test.
  const state = new Uint8Array(Q.rows).fill(NOT_VAR);
  for (let a = 0; a < m; a++) state[vars[a]] = FREE;
  const diag = new Float64Array(m);
  for (let a = 0; a < m; a++) {
    const v = vars[a];
    for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) if (Q.colIdx[p] === v) diag[a] = Q.values[p];
  }
  const picked = new Int32Array(m);

  let iterations = 0;
  let changed = fixExtremeViolators(vars, state, x, lower, upper, tol, neighbours, picked);
  let converged = changed === 0;
  while (!converged && iterations < opt.maxIterations) {
    iterations++;
    // Fix the active variables at their bounds; solve for the free ones (in elimination order).
    let nFree = 0;
    for (let a = 0; a < m; a++) if (state[vars[a]] === FREE) nFree++;
    const freeOrder = new Int32Array(nFree);
    for (let a = 0, q = 0; a < m; a++) {
      const v = vars[a];
      if (state[v] === AT_LOWER) x[v] = lower;
      else if (state[v] === AT_UPPER) x[v] = upper;
      else freeOrder[q++] = v;
    }
    if (nFree > 0) solveRestricted(Q, freeOrder, x, pinv);

    // Free the bound variables whose multipliers have the wrong sign...
    changed = 0;
    for (let a = 0; a < m; a++) {
      const v = vars[a];
      const s = state[v];
      if (s === FREE) continue;
      // Gradient g = (Qx)_v; at a lower bound optimality needs g ≥ 0, at an upper bound g ≤ 0.
      let g = 0;
      for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) g += Q.values[p] * x[Q.colIdx[p]];
      const scaled = g / diag[a];
      if ((s === AT_LOWER && scaled < -tol) || (s === AT_UPPER && scaled > tol)) {
        state[v] = FREE;
        changed++;
      }
    }
    // ...and fix the free ones that left the box at a local extreme.
    changed += fixExtremeViolators(vars, state, x, lower, upper, tol, neighbours, picked);
    converged = changed === 0;
  }
  // Round-off inside the tolerance band: clamp onto the box.
  for (let a = 0; a < m; a++) {
    const v = vars[a];
    if (x[v] < lower) x[v] = lower;
    else if (x[v] > upper) x[v] = upper;
  }
  return { iterations, converged };
}

/**
 * Fixes at its bound every free variable that violates it by more than tol
 * and is a local extreme of x among its free neighbours (ties count as
 * extremes); returns how many. Decisions use the state before this call.
 */
function fixExtremeViolators(
  vars: Int32Array,
  state: Uint8Array,
  x: Float64Array,
  lower: number,
  upper: number,
  tol: number,
  nb: CsrMatrix,
  picked: Int32Array,
): number {
  let count = 0;
  for (let a = 0; a < vars.length; a++) {
    const v = vars[a];
    if (state[v] !== FREE) continue;
    const xv = x[v];
    let below: boolean;
    if (xv < lower - tol) below = true;
    else if (xv > upper + tol) below = false;
    else continue;
    let extreme = true;
    for (let p = nb.rowPtr[v]; p < nb.rowPtr[v + 1]; p++) {
      const u = nb.colIdx[p];
      if (state[u] !== FREE) continue;
      if (below ? x[u] < xv : x[u] > xv) {
        extreme = false;
        break;
      }
    }
    if (extreme) picked[count++] = below ? v : ~v;
  }
  for (let c = 0; c < count; c++) {
    const e = picked[c];
    if (e >= 0) state[e] = AT_LOWER;
    else state[~e] = AT_UPPER;
  }
  return count;
}

/** Solves Q_II x_I = −Q_IK x_K for I = `order`, K = everything else. */
export function solveRestricted(Q: CsrMatrix, order: Int32Array, x: Float64Array, pinv: Int32Array): CholeskyFactor {
  const f = choleskyOfSubmatrix(Q, order, pinv);
  const b = new Float64Array(order.length);
  restrictedRhs(Q, order, x, pinv, b);
  choleskySolveInPlace(f, b);
  for (let k = 0; k < order.length; k++) x[order[k]] = b[k];
  return f;
}

/** b_k = −Σ_{j ∉ I} Q_{order[k], j} x_j. */
export function restrictedRhs(Q: CsrMatrix, order: Int32Array, x: Float64Array, pinv: Int32Array, b: Float64Array): void {
  for (let k = 0; k < order.length; k++) pinv[order[k]] = k;
  for (let k = 0; k < order.length; k++) {
    const v = order[k];
    let s = 0;
    for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) {
      const j = Q.colIdx[p];
      if (pinv[j] < 0) s -= Q.values[p] * x[j];
    }
    b[k] = s;
  }
  for (let k = 0; k < order.length; k++) pinv[order[k]] = -1;
}
