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
 *
 * Each round's equality-constrained solve reuses ONE sparse factorisation
 * Q_FF = L Lᵀ of all free variables F (shared by every handle): fixing the
 * active set A at values c is the Lagrange system
 *   Q_FF x = b + E_A μ,  E_Aᵀ x = c   ⇒   (YᵀY) μ = c − Yᵀz,  x = L⁻ᵀ(z + Y μ),
 * with z = L⁻¹ b and Y = L⁻¹ E_A, whose columns are sparse (the elimination
 * tree path of each active variable) and cached across rounds and handles.
 * The small dense Schur complement S = YᵀY (|A| × |A|, a few hundred) keeps
 * its Cholesky factor up to date: a row appended per newly fixed variable, a
 * rank-1 update of the trailing block per freed one (Yᵀz is simply the
 * unconstrained solution on A).
 * So a round costs one triangular solve instead of a factorisation. Before
 * accepting a converged active set, x is polished by iterative refinement
 * against the exact residual of Q_II x_I = b_I − Q_IA c, so the answer is as
 * accurate as a fresh factorisation of Q_II. If S is numerically singular the
 * handle falls back to factorising Q_II every round (the plain method).
 */
import {
  backSolveInPlace,
  type CholeskyFactor,
  choleskyOfSubmatrix,
  choleskySolveInPlace,
  factorTree,
  forwardSolveInPlace,
  unitForwardSolve,
} from './cholesky';
import type { CsrMatrix } from './sparse';

export interface BoxQpOptions {
  lower: number;
  upper: number;
  /** Bound violation / multiplier (in x units, g_i / Q_ii) treated as zero. */
  tolerance: number;
  maxIterations: number;
  /** Symmetric neighbour pattern (e.g. the Laplacian) for the local-extreme test. */
  neighbours: CsrMatrix;
  /** false: factorise Q_II afresh every round instead of using the Schur complement (for tests). */
  schur?: boolean;
}

export interface BoxQpResult {
  iterations: number;
  converged: boolean;
}

const FREE = 0;
const AT_LOWER = 1;
const AT_UPPER = 2;
const NOT_VAR = 3;

/** Relative size below which a new Schur pivot counts as singular. */
const SCHUR_PIVOT_RTOL = 1e-13;
/** Refinement stops when the correction is below this (in x units). */
const REFINE_TOL = 1e-15;
const MAX_REFINE = 4;

/**
 * The factorisation of Q over all free variables (in elimination order), its
 * elimination tree and a cache of the sparse columns L⁻¹ e_k, shared by the
 * per-handle solves. Build once with `prepareSharedFactor`.
 */
export interface SharedFactor {
  Q: CsrMatrix;
  /** order[k] = vertex of unknown k (a fill-reducing elimination order). */
  order: Int32Array;
  /** pos[v] = k with order[k] = v, or -1 outside the free set. */
  pos: Int32Array;
  factor: CholeskyFactor;
  parent: Int32Array;
  depth: Int32Array;
  /** diag[k] = Q[order[k], order[k]]. */
  diag: Float64Array;
  columns: Array<PathColumn | undefined>;
  work: Float64Array;
  /** Schur complement storage, reused by each handle's solve. */
  schur?: SchurSystem;
}

export function prepareSharedFactor(Q: CsrMatrix, order: Int32Array): SharedFactor {
  const n = Q.rows;
  const m = order.length;
  const pos = new Int32Array(n).fill(-1);
  const factor = choleskyOfSubmatrix(Q, order, pos);
  for (let k = 0; k < m; k++) pos[order[k]] = k;
  const { parent, depth } = factorTree(factor);
  const diag = new Float64Array(m);
  for (let k = 0; k < m; k++) {
    const v = order[k];
    for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) if (Q.colIdx[p] === v) diag[k] = Q.values[p];
  }
  return { Q, order, pos, factor, parent, depth, diag, columns: new Array(m), work: new Float64Array(m) };
}

/** L⁻¹ e_k on its nonzeros: the tree path from k (nodes[0] = k) and the values there. */
interface PathColumn {
  nodes: Int32Array;
  vals: Float64Array;
}

function column(sf: SharedFactor, k: number): PathColumn {
  let y = sf.columns[k];
  if (!y) {
    const vals = unitForwardSolve(sf.factor, sf.parent, sf.depth, k, sf.work);
    const nodes = new Int32Array(vals.length);
    for (let j = k, t = 0; j >= 0; j = sf.parent[j], t++) nodes[t] = j;
    y = { nodes, vals };
    sf.columns[k] = y;
  }
  return y;
}

/**
 * (L⁻¹e_a)·(L⁻¹e_b). Tree paths that meet stay together up to the root, so
 * they share a common tail, found by bisection from the root end.
 */
function pathDot(ya: PathColumn, yb: PathColumn): number {
  const na = ya.nodes;
  const nb = yb.nodes;
  const la = na.length;
  const lb = nb.length;
  // Largest c such that the last c nodes agree.
  let lo = 0;
  let hi = Math.min(la, lb);
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (na[la - mid] === nb[lb - mid]) lo = mid;
    else hi = mid - 1;
  }
  const va = ya.vals;
  const vb = yb.vals;
  const oa = la - lo;
  const ob = lb - lo;
  let s = 0;
  for (let t = 0; t < lo; t++) s += va[oa + t] * vb[ob + t];
  return s;
}

function pathGather(y: PathColumn, v: Float64Array): number {
  const { nodes, vals } = y;
  let s = 0;
  for (let t = 0; t < nodes.length; t++) s += vals[t] * v[nodes[t]];
  return s;
}

function pathScatter(y: PathColumn, alpha: number, v: Float64Array): void {
  const { nodes, vals } = y;
  for (let t = 0; t < nodes.length; t++) v[nodes[t]] += alpha * vals[t];
}

/**
 * Dense Cholesky S = R Rᵀ (R lower, row-major, stride `cap`) of the Schur
 * complement over the active list, grown one row at a time.
 */
export class SchurSystem {
  cap = 0;
  size = 0;
  S = new Float64Array(0);
  R = new Float64Array(0);
  /** Active positions and their fixed values, in the order of S's rows. */
  act = new Int32Array(0);
  val = new Float64Array(0);

  constructor(private readonly sf: SharedFactor) {}

  /** Empties the active list (keeps the storage). */
  clear(): void {
    this.size = 0;
  }

  private reserve(k: number): void {
    if (k <= this.cap) return;
    const cap = Math.max(16, k, this.cap * 2);
    const S = new Float64Array(cap * cap);
    const R = new Float64Array(cap * cap);
    for (let i = 0; i < this.size; i++) {
      S.set(this.S.subarray(i * this.cap, i * this.cap + this.size), i * cap);
      R.set(this.R.subarray(i * this.cap, i * this.cap + i + 1), i * cap);
    }
    const act = new Int32Array(cap);
    act.set(this.act.subarray(0, this.size));
    const val = new Float64Array(cap);
    val.set(this.val.subarray(0, this.size));
    this.cap = cap;
    this.S = S;
    this.R = R;
    this.act = act;
    this.val = val;
  }

  /** Appends active position k with value c; false if S would become (numerically) singular. */
  append(k: number, c: number): boolean {
    this.reserve(this.size + 1);
    const { sf, cap, S, R } = this;
    const i = this.size;
    const yk = column(sf, k);
    for (let j = 0; j < i; j++) {
      const s = pathDot(yk, column(sf, this.act[j]));
      S[i * cap + j] = s;
      S[j * cap + i] = s;
    }
    let d = 0;
    for (let t = 0; t < yk.vals.length; t++) d += yk.vals[t] * yk.vals[t];
    S[i * cap + i] = d;
    this.act[i] = k;
    this.val[i] = c;
    this.size = i + 1;
    return this.factorRow(i);
  }

  /** Row i of R from row i of S and rows < i of R. */
  private factorRow(i: number): boolean {
    const { cap, S, R } = this;
    const ri = i * cap;
    let d = S[ri + i];
    for (let j = 0; j < i; j++) {
      const rj = j * cap;
      let s = S[ri + j];
      for (let q = 0; q < j; q++) s -= R[ri + q] * R[rj + q];
      const r = s / R[rj + j];
      R[ri + j] = r;
      d -= r * r;
    }
    if (!(d > SCHUR_PIVOT_RTOL * S[ri + i])) return false;
    R[ri + i] = Math.sqrt(d);
    return true;
  }

  /**
   * Drops the entries whose keep flag is 0. Deleting row/column i of S
   * leaves R's leading rows alone and turns the trailing block into a
   * rank-1 update by the deleted column: R₃₃' R₃₃'ᵀ = R₃₃ R₃₃ᵀ + r₃₂ r₃₂ᵀ
   * (plane rotations, stable), O((size − i)²) per deletion.
   */
  compact(keep: Uint8Array): void {
    for (let i = this.size - 1; i >= 0; i--) if (!keep[i]) this.remove(i);
  }

  private remove(i: number): void {
    const { cap, S, R } = this;
    const size = this.size;
    // Rank-1 update of the trailing block with w = R[i+1.., i] (kept in R's column i).
    for (let k = i + 1; k < size; k++) {
      const rk = k * cap;
      const lkk = R[rk + k];
      const wk = R[rk + i];
      if (wk === 0) continue;
      const r = Math.hypot(lkk, wk);
      const c = r / lkk;
      const sn = wk / lkk;
      R[rk + k] = r;
      for (let p = k + 1; p < size; p++) {
        const rp = p * cap;
        const lpk = (R[rp + k] + sn * R[rp + i]) / c;
        R[rp + k] = lpk;
        R[rp + i] = c * R[rp + i] - sn * lpk;
      }
    }
    // Close the gap: shift rows below i up and columns right of i left.
    for (let p = i; p < size - 1; p++) {
      const dst = p * cap;
      const src = (p + 1) * cap;
      for (let q = 0; q < i; q++) {
        R[dst + q] = R[src + q];
      }
      for (let q = i; q <= p; q++) R[dst + q] = R[src + q + 1];
    }
    for (let p = 0; p < size; p++) {
      if (p === i) continue;
      const src = p * cap;
      const dst = (p < i ? p : p - 1) * cap;
      for (let q = 0; q < i; q++) S[dst + q] = S[src + q];
      for (let q = i + 1; q < size; q++) S[dst + q - 1] = S[src + q];
    }
    this.act.copyWithin(i, i + 1, size);
    this.val.copyWithin(i, i + 1, size);
    this.size = size - 1;
  }

  /** Solves R Rᵀ μ = r in place. */
  solve(r: Float64Array): void {
    const { cap, R, size } = this;
    for (let i = 0; i < size; i++) {
      let s = r[i];
      for (let q = 0; q < i; q++) s -= R[i * cap + q] * r[q];
      r[i] = s / R[i * cap + i];
    }
    for (let i = size - 1; i >= 0; i--) {
      let s = r[i];
      for (let q = i + 1; q < size; q++) s -= R[q * cap + i] * r[q];
      r[i] = s / R[i * cap + i];
    }
  }

  /**
   * Given z = L⁻¹ rhs (overwritten), returns in z the solution x of
   * Q_FF x = rhs + E_A μ with x_A = the active values, or 0 when `homogeneous`.
   * `free` = L⁻ᵀ z (the solution without constraints) if known; else Yᵀz
   * is gathered along the paths.
   */
  solveWith(z: Float64Array, homogeneous: boolean, mu: Float64Array, free: Float64Array | null): void {
    const { sf, size } = this;
    for (let i = 0; i < size; i++) {
      const a = this.act[i];
      const base = free ? free[a] : pathGather(column(sf, a), z);
      mu[i] = (homogeneous ? 0 : this.val[i]) - base;
    }
    this.solve(mu);
    for (let i = 0; i < size; i++) if (mu[i] !== 0) pathScatter(column(sf, this.act[i]), mu[i], z);
    backSolveInPlace(sf.factor, z);
  }
}

/**
 * Solves in place. `x` (length Q.rows) holds the fixed values outside the
 * free set of `sf`; on return it holds the optimum on the free set (the
 * iteration starts from the unconstrained optimum). `pinv` is scratch
 * (length Q.rows, all -1) for the fallback path.
 */
export function solveBoxQp(sf: SharedFactor, x: Float64Array, pinv: Int32Array, opt: BoxQpOptions): BoxQpResult {
  return new ActiveSetSolve(sf, x, pinv, opt).run();
}

/** One handle's primal-dual active-set solve (see the file comment), step by step. */
class ActiveSetSolve {
  private readonly m: number;
  private readonly lower: number;
  private readonly upper: number;
  private readonly tol: number;
  /** z = L⁻¹ b for the right-hand side b = −Q_FK x_K. */
  private readonly z: Float64Array;
  /** The unconstrained optimum on the free set (Yᵀz for the Schur system). */
  private readonly xf: Float64Array;
  /** Per-vertex state; vertices outside the free set never move and are ignored by the extreme test. */
  private readonly state: Uint8Array;
  /** Variables fixed by the last decision, ~v for the upper bound. */
  private readonly picked: Int32Array;
  private readonly schur: SchurSystem;
  /** Factorise Q_II every round instead of using the Schur complement. */
  private direct: boolean;
  private mu = new Float64Array(0);
  private readonly work: Float64Array;
  private readonly keep: Uint8Array;

  constructor(
    private readonly sf: SharedFactor,
    private readonly x: Float64Array,
    private readonly pinv: Int32Array,
    private readonly opt: BoxQpOptions,
  ) {
    const { Q, order, pos, factor } = sf;
    const m = (this.m = order.length);
    this.lower = opt.lower;
    this.upper = opt.upper;
    this.tol = opt.tolerance;
    const b = new Float64Array(m);
    restrictedRhs(Q, order, x, pos, b);
    this.z = b.slice();
    forwardSolveInPlace(factor, this.z);
    this.xf = this.z.slice();
    backSolveInPlace(factor, this.xf);
    for (let k = 0; k < m; k++) x[order[k]] = this.xf[k];
    this.state = new Uint8Array(Q.rows).fill(NOT_VAR);
    for (let k = 0; k < m; k++) this.state[order[k]] = FREE;
    this.picked = new Int32Array(m);
    this.schur = sf.schur ??= new SchurSystem(sf);
    this.schur.clear();
    this.direct = opt.schur === false;
    this.work = new Float64Array(m);
    this.keep = new Uint8Array(m);
  }

  run(): BoxQpResult {
    let iterations = 0;
    const first = this.fixExtremeViolators();
    this.syncSchur(first);
    let converged = first === 0;
    while (!converged && iterations < this.opt.maxIterations) {
      iterations++;
      this.solveCurrent();
      let changed = this.updateActiveSet();
      if (changed.fixed + changed.freed === 0 && !this.direct) {
        // Apparently converged: polish x and test again.
        this.refine();
        changed = this.updateActiveSet();
      }
      this.syncSchur(changed.fixed);
      converged = changed.fixed + changed.freed === 0;
    }
    this.clampToBox();
    return { iterations, converged };
  }

  /** x on the free set for the current active set (active entries set exactly). */
  private solveCurrent(): void {
    const { x, state, work, m } = this;
    const { order } = this.sf;
    if (!this.direct) {
      if (this.mu.length < this.schur.size) this.mu = new Float64Array(Math.max(2 * this.mu.length, this.schur.size));
      work.set(this.z);
      this.schur.solveWith(work, false, this.mu, this.xf);
      for (let k = 0; k < m; k++) x[order[k]] = work[k];
    }
    for (let k = 0; k < m; k++) {
      const v = order[k];
      if (state[v] === AT_LOWER) x[v] = this.lower;
      else if (state[v] === AT_UPPER) x[v] = this.upper;
    }
    if (this.direct) this.solveFreeDirectly();
  }

  /** The fallback path: a fresh factorisation of Q_II on the free variables. */
  private solveFreeDirectly(): void {
    const { order, Q } = this.sf;
    let nFree = 0;
    for (let k = 0; k < this.m; k++) if (this.state[order[k]] === FREE) nFree++;
    const freeOrder = new Int32Array(nFree);
    for (let k = 0, q = 0; k < this.m; k++) if (this.state[order[k]] === FREE) freeOrder[q++] = order[k];
    if (nFree > 0) solveRestricted(Q, freeOrder, this.x, this.pinv);
  }

  /** Iterative refinement of x against the exact residual of the restricted system. */
  private refine(): void {
    if (this.direct) return;
    const { x, state, work, m } = this;
    const { Q, order, factor } = this.sf;
    for (let it = 0; it < MAX_REFINE; it++) {
      for (let k = 0; k < m; k++) {
        const v = order[k];
        if (state[v] !== FREE) {
          work[k] = 0;
          continue;
        }
        let s = 0;
        for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) s += Q.values[p] * x[Q.colIdx[p]];
        work[k] = -s;
      }
      forwardSolveInPlace(factor, work);
      this.schur.solveWith(work, true, this.mu, null);
      let big = 0;
      for (let k = 0; k < m; k++) {
        const v = order[k];
        if (state[v] !== FREE) continue;
        const d = work[k];
        x[v] += d;
        const a = Math.abs(d);
        if (a > big) big = a;
      }
      if (!(big > REFINE_TOL)) break;
    }
  }

  /** Brings the Schur system in line with `state`; switches to the direct path when it fails. */
  private syncSchur(added: number): void {
    if (this.direct) return;
    const { schur, keep, state, picked } = this;
    const { order, pos } = this.sf;
    let removed = false;
    for (let i = 0; i < schur.size; i++) {
      keep[i] = state[order[schur.act[i]]] === FREE ? 0 : 1;
      if (!keep[i]) removed = true;
    }
    if (removed) schur.compact(keep);
    let ok = true;
    for (let c = 0; ok && c < added; c++) {
      const e = picked[c];
      const v = e >= 0 ? e : ~e;
      ok = schur.append(pos[v], e >= 0 ? this.lower : this.upper);
    }
    if (!ok) this.direct = true;
  }

  /**
   * One PDAS decision: frees the bound variables whose multipliers have the
   * wrong sign, then fixes the free local-extreme violators (listed in
   * `picked`, ~v for the upper bound).
   */
  private updateActiveSet(): { fixed: number; freed: number } {
    const { x, state, tol } = this;
    const { Q, order, diag } = this.sf;
    let freed = 0;
    for (let k = 0; k < order.length; k++) {
      const v = order[k];
      const s = state[v];
      if (s === FREE) continue;
      // Gradient g = (Qx)_v; at a lower bound optimality needs g ≥ 0, at an upper bound g ≤ 0.
      let g = 0;
      for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) g += Q.values[p] * x[Q.colIdx[p]];
      const scaled = g / diag[k];
      if ((s === AT_LOWER && scaled < -tol) || (s === AT_UPPER && scaled > tol)) {
        state[v] = FREE;
        freed++;
      }
    }
    const fixed = this.fixExtremeViolators();
    return { fixed, freed };
  }

  /**
   * Fixes at its bound every free variable that violates it by more than tol
   * and is a local extreme of x among its free neighbours (ties count as
   * extremes); returns how many. Decisions use the state before this call.
   */
  private fixExtremeViolators(): number {
    const { x, state, picked, lower, upper, tol } = this;
    const vars = this.sf.order;
    const nb = this.opt.neighbours;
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

  /** Round-off inside the tolerance band: clamp onto the box. */
  private clampToBox(): void {
    const { x, lower, upper } = this;
    const { order } = this.sf;
    for (let k = 0; k < this.m; k++) {
      const v = order[k];
      if (x[v] < lower) x[v] = lower;
      else if (x[v] > upper) x[v] = upper;
    }
  }
}

/** Solves Q_II x_I = −Q_IK x_K for I = `order`, K = everything else. */
export function solveRestricted(Q: CsrMatrix, order: Int32Array, x: Float64Array, pinv: Int32Array): CholeskyFactor {
  const f = choleskyOfSubmatrix(Q, order, pinv);
  const b = new Float64Array(order.length);
  for (let k = 0; k < order.length; k++) pinv[order[k]] = k;
  restrictedRhs(Q, order, x, pinv, b);
  for (let k = 0; k < order.length; k++) pinv[order[k]] = -1;
  choleskySolveInPlace(f, b);
  for (let k = 0; k < order.length; k++) x[order[k]] = b[k];
  return f;
}

/** b_k = −Σ_{j ∉ I} Q_{order[k], j} x_j, where inI[j] ≥ 0 marks I. */
export function restrictedRhs(Q: CsrMatrix, order: Int32Array, x: Float64Array, inI: Int32Array, b: Float64Array): void {
  for (let k = 0; k < order.length; k++) {
    const v = order[k];
    let s = 0;
    for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) {
      const j = Q.colIdx[p];
      if (inI[j] < 0) s -= Q.values[p] * x[j];
    }
    b[k] = s;
  }
}
