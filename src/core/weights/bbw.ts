/**
 * Bounded biharmonic weights (Jacobson, Baran, Popović & Sorkine, SIGGRAPH
 * 2011), as used for layer deformation in Willett et al. (UIST 2017, §4).
 *
 * For each handle j:  minimise ½ wᵀ Q w,  Q = L M⁻¹ L (eq. 5–6),
 *   subject to w = 1 at handle j's vertex, 0 at the other handle vertices,
 *   and 0 ≤ w ≤ 1 (eq. 7; no partition-of-unity constraint during the solve),
 * then every row is normalised to sum to 1 (as libigl's bbw + normalize_row_sums).
 *
 * Solver: one Cholesky factorisation of Q over the non-handle vertices (the
 * equality set is shared) gives the unconstrained biharmonic weights for all
 * handles; each handle then runs the primal-dual active-set method of
 * boxqp.ts from that solution, whose rounds reuse the same factorisation
 * through a small Schur complement, and which terminates at the exact QP
 * optimum.
 *
 * Edge cases:
 *  - one handle: all weights 1, no solve;
 *  - degenerate triangles (repeated vertices, zero area) are left out of L
 *    and M (see laplacian.ts) but still count for connectivity below;
 *  - vertices not solved (in a component, over the valid triangles, with no
 *    handle) copy the weights of the nearest solved vertex by graph distance
 *    over all triangles; a component that reaches no solved vertex at all is
 *    bound rigidly (weight 1) to the handle nearest to it in the plane;
 *  - a row whose weights all vanish is treated as unsolved in the same way.
 * Output never contains NaN/Infinity and is bitwise deterministic.
 */
import type { TriMesh } from '../geometry/types';
import type { WeightMatrix } from './types';
import { prepareSharedFactor, solveBoxQp } from './boxqp';
import { connectedComponents, nearestKnownVertex, vertexAdjacency } from './components';
import { cotangentLaplacian, validTriangles, voronoiMass } from './laplacian';
import { nestedDissectionOrder } from './ordering';
import { symmetricTripleProduct } from './sparse';

export interface BBWOptions {
  onProgress?: (done: number, total: number) => void;
  /** Active-set iterations allowed per handle (default 500); exceeding it throws. */
  maxIterations?: number;
  /** Bound/multiplier tolerance of the active-set method, in weight units (default 1e-9). */
  tolerance?: number;
}

export interface BBWResult extends WeightMatrix {
  /** Active-set iterations used per handle. */
  iterations: number[];
  /** Wall-clock seconds spent in computeBBW. */
  seconds: number;
}

const now = (): number => (typeof performance !== 'undefined' ? performance.now() : Date.now());

export function computeBBW(mesh: TriMesh, handleVertices: ArrayLike<number>, options: BBWOptions = {}): BBWResult {
  const start = now();
  const n = validateMesh(mesh);
  const handles = validateHandles(handleVertices, n);
  const h = handles.length;
  const maxIterations = options.maxIterations ?? 500;
  const tolerance = options.tolerance ?? 1e-9;
  if (!(maxIterations >= 1)) throw new Error(`computeBBW: maxIterations must be ≥ 1 (got ${maxIterations})`);
  if (!(tolerance > 0 && tolerance < 1e-2)) throw new Error(`computeBBW: tolerance must be in (0, 0.01) (got ${tolerance})`);

  const W = new Float64Array(n * h);
  const iterations = new Array<number>(h).fill(0);
  if (h === 1) {
    W.fill(1);
    options.onProgress?.(1, 1);
    return finish(n, h, W, iterations, start);
  }

  // Operators over the valid triangles.
  const tris = validTriangles(mesh);
  const L = cotangentLaplacian(mesh, tris);
  const mass = voronoiMass(mesh, tris);
  const invMass = new Float64Array(n);
  for (let i = 0; i < n; i++) invMass[i] = mass[i] > 0 ? 1 / mass[i] : 0;
  const Q = symmetricTripleProduct(L, invMass);

  // Solve only where a handle pins the energy down.
  const comp = connectedComponents(n, mesh.triangles, tris);
  const handled = new Uint8Array(n);
  for (const v of handles) handled[comp[v]] = 1;
  const isHandle = new Int32Array(n).fill(-1);
  handles.forEach((v, j) => (isHandle[v] = j));
  const freeList: number[] = [];
  for (let i = 0; i < n; i++) if (handled[comp[i]] && isHandle[i] < 0 && mass[i] > 0) freeList.push(i);
  const order = nestedDissectionOrder(Q, mesh.vertices, freeList);
  const pinv = new Int32Array(n).fill(-1);

  // One factorisation of Q over the free set serves every handle and every active-set round.
  const shared = order.length > 0 ? prepareSharedFactor(Q, order) : null;
  const x = new Float64Array(n);
  for (let j = 0; j < h; j++) {
    x.fill(0);
    x[handles[j]] = 1;
    if (shared) {
      const res = solveBoxQp(shared, x, pinv, { lower: 0, upper: 1, tolerance, maxIterations, neighbours: L });
      if (!res.converged) {
        throw new Error(
          `computeBBW: active-set solve for handle ${j} (vertex ${handles[j]}) did not converge in ${maxIterations} iterations`,
        );
      }
      iterations[j] = res.iterations;
    }
    for (const v of order) W[v * h + j] = x[v];
    for (const v of handles) W[v * h + j] = v === handles[j] ? 1 : 0;
    options.onProgress?.(j + 1, h);
  }

  // Rows that were solved and carry weight; everything else is filled in.
  const known = new Uint8Array(n);
  for (let i = 0; i < n; i++) {
    if (!(isHandle[i] >= 0 || (handled[comp[i]] && mass[i] > 0))) continue;
    let s = 0;
    for (let j = 0; j < h; j++) s += W[i * h + j];
    if (s > 1e-12 && Number.isFinite(s)) known[i] = 1;
  }
  fillUnknownRows(mesh, handles, known, W);
  return finish(n, h, W, iterations, start);
}

/** Fallback rows, see the header comment. */
function fillUnknownRows(mesh: TriMesh, handles: Int32Array, known: Uint8Array, W: Float64Array): void {
  const n = known.length;
  const h = handles.length;
  if (known.every((k) => k === 1)) return;
  const source = nearestKnownVertex(known, vertexAdjacency(n, mesh.triangles));
  const allComp = connectedComponents(n, mesh.triangles, rangeOf((mesh.triangles.length / 3) | 0));
  const rigidHandle = new Map<number, number>();
  const V = mesh.vertices;
  for (let i = 0; i < n; i++) {
    if (known[i]) continue;
    if (source[i] >= 0) {
      for (let j = 0; j < h; j++) W[i * h + j] = W[source[i] * h + j];
      continue;
    }
    let j = rigidHandle.get(allComp[i]);
    if (j === undefined) {
      j = nearestHandleToComponent(V, allComp, allComp[i], handles);
      rigidHandle.set(allComp[i], j);
    }
    for (let k = 0; k < h; k++) W[i * h + k] = k === j ? 1 : 0;
  }
}

function nearestHandleToComponent(V: Float64Array, comp: Int32Array, c: number, handles: Int32Array): number {
  let best = 0;
  let bestD = Infinity;
  for (let i = 0; i < comp.length; i++) {
    if (comp[i] !== c) continue;
    for (let j = 0; j < handles.length; j++) {
      const dx = V[2 * i] - V[2 * handles[j]];
      const dy = V[2 * i + 1] - V[2 * handles[j] + 1];
      const d = dx * dx + dy * dy;
      if (d < bestD) {
        bestD = d;
        best = j;
      }
    }
  }
  return best;
}

function rangeOf(m: number): Int32Array {
  const r = new Int32Array(m);
  for (let i = 0; i < m; i++) r[i] = i;
  return r;
}

function finish(n: number, h: number, W: Float64Array, iterations: number[], start: number): BBWResult {
  const weights = new Float32Array(n * h);
  for (let i = 0; i < n; i++) {
    let s = 0;
    for (let j = 0; j < h; j++) s += W[i * h + j];
    for (let j = 0; j < h; j++) weights[i * h + j] = W[i * h + j] / s;
  }
  return { vertexCount: n, handleCount: h, weights, iterations, seconds: (now() - start) / 1000 };
}

function validateMesh(mesh: TriMesh): number {
  const V = mesh.vertices;
  const T = mesh.triangles;
  if (V.length % 2 !== 0) throw new Error(`computeBBW: mesh.vertices has odd length ${V.length} (expected x,y pairs)`);
  if (T.length % 3 !== 0) throw new Error(`computeBBW: mesh.triangles has length ${T.length}, not a multiple of 3`);
  const n = V.length >> 1;
  if (n === 0) throw new Error('computeBBW: mesh has no vertices');
  for (let i = 0; i < V.length; i++) {
    if (!Number.isFinite(V[i])) {
      throw new Error(`computeBBW: vertex ${i >> 1} has a non-finite ${i % 2 === 0 ? 'x' : 'y'} coordinate (${V[i]})`);
    }
  }
  for (let p = 0; p < T.length; p++) {
    if (T[p] >= n) {
      throw new Error(`computeBBW: triangle ${(p / 3) | 0} corner ${p % 3}: index ${T[p]} out of range (mesh has ${n} vertices)`);
    }
  }
  return n;
}

function validateHandles(handleVertices: ArrayLike<number>, n: number): Int32Array {
  const h = handleVertices.length;
  if (h === 0) throw new Error('computeBBW: no handles given (need at least one handle vertex)');
  const out = new Int32Array(h);
  const seen = new Map<number, number>();
  for (let j = 0; j < h; j++) {
    const v = handleVertices[j];
    if (!Number.isInteger(v) || v < 0 || v >= n) {
      throw new Error(`computeBBW: handle ${j}: vertex index ${v} out of range (mesh has ${n} vertices)`);
    }
    const prev = seen.get(v);
    if (prev !== undefined) throw new Error(`computeBBW: handles ${prev} and ${j} are both at vertex ${v} (duplicate handle vertex)`);
    seen.set(v, j);
    out[j] = v;
  }
  return out;
}
