/**
 * Box-constrained convex QP  min ½ xᵀQx  s.t.  x_K fixed, lo ≤ x_F ≤ hi,
 * the per-handle problem of BBW (Jacobson et al. 2011, eq. 6 with the
 * bound constraints of eq. 7, without partition of unity).
 *
 * Primal-dual active-set method (Hintermüller, Ito & Kunisch 2002; the same
 * rule as libigl's active_set): given a guess, fix every variable that
 * violates a bound at that bound, solve the equality-constrained problem on
 * the rest, free every fixed variable whose multiplier has the wrong sign,
 * and repeat until the active set stops changing. At that point x is the
 * exact KKT point (up to the tolerance below), i.e. the unique optimum.
 */
import { type CholeskyFactor, choleskyOfSubmatrix, choleskySolveInPlace } from './cholesky';
import type { CsrMatrix } from './sparse';

export interface BoxQpOptions {
  lower: number;
  upper: number;
  /** Bound violation / multiplier (in x units, g_i / Q_ii) treated as zero. */
  tolerance: number;
  maxIterations: number;
}

export interface BoxQpResult {
  iterations: number;
  converged: boolean;
}

const FREE = 0;
const AT_LOWER = 1;
const AT_UPPER = 2;

/**
 * Solves in place. `x` (length Q.rows) holds the fixed values outside
 * `vars` and, on `vars`, the starting guess (typically the unconstrained
 * optimum); on return it holds the optimum. `vars` must be in a
 * fill-reducing elimination order. `pinv` is scratch (length Q.rows, all -1).
 */
export function solveBoxQp(Q: CsrMatrix, vars: Int32Array, x: Float64Array, pinv: Int32Array, opt: BoxQpOptions): BoxQpResult {
  const { lower, upper, tolerance: tol } = opt;
  const m = vars.length;
  const state = new Uint8Array(m);
  const diag = new Float64Array(m);
  for (let a = 0; a < m; a++) {
    const v = vars[a];
    for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) if (Q.colIdx[p] === v) diag[a] = Q.values[p];
  }

  let iterations = 0;
  let changed = fixViolators(vars, state, x, lower, upper, tol);
  let converged = changed === 0;
  while (!converged && iterations < opt.maxIterations) {
    iterations++;
    // Fix the active variables at their bounds; solve for the free ones (in elimination order).
    let nFree = 0;
    for (let a = 0; a < m; a++) if (state[a] === FREE) nFree++;
    const freeOrder = new Int32Array(nFree);
    for (let a = 0, q = 0; a < m; a++) {
      const v = vars[a];
      if (state[a] === AT_LOWER) x[v] = lower;
      else if (state[a] === AT_UPPER) x[v] = upper;
      else freeOrder[q++] = v;
    }
    if (nFree > 0) solveRestricted(Q, freeOrder, x, pinv);

    // Free the bound variables whose multipliers have the wrong sign...
    changed = 0;
    for (let a = 0; a < m; a++) {
      if (state[a] === FREE) continue;
      const v = vars[a];
      // Gradient g = (Qx)_v; at a lower bound optimality needs g ≥ 0, at an upper bound g ≤ 0.
      let g = 0;
      for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) g += Q.values[p] * x[Q.colIdx[p]];
      const scaled = g / diag[a];
      if ((state[a] === AT_LOWER && scaled < -tol) || (state[a] === AT_UPPER && scaled > tol)) {
        state[a] = FREE;
        changed++;
      }
    }
    // ...and fix the free ones that left the box.
    changed += fixViolators(vars, state, x, lower, upper, tol);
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

/** Moves free variables that violate a bound (by more than tol) onto it; returns how many. */
function fixViolators(vars: Int32Array, state: Uint8Array, x: Float64Array, lower: number, upper: number, tol: number): number {
  let moved = 0;
  for (let a = 0; a < vars.length; a++) {
    if (state[a] !== FREE) continue;
    const xv = x[vars[a]];
    if (xv < lower - tol) {
      state[a] = AT_LOWER;
      moved++;
    } else if (xv > upper + tol) {
      state[a] = AT_UPPER;
      moved++;
    }
  }
  return moved;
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
