/**
 * Fill-reducing elimination order for the sparse Cholesky factorisation of
 * the bilaplacian Q (Jacobson et al. 2011, §3.1 solve the QP with sparse
 * factorisations of Q restricted to the free vertices).
 *
 * Geometric nested dissection (George 1973; Gilbert–Miller–Teng): split the
 * vertex set at the coordinate median of its longer bounding-box axis, take
 * as separator the vertices of either half that have a graph neighbour in
 * the other half, recurse on both halves and number the separator last.
 * For planar meshes this gives O(n log n) fill, and any subset of the order
 * is still a valid dissection, so one global order serves every sub-problem
 * of the active-set iterations.
 */
import type { CsrMatrix } from './sparse';

const LEAF_SIZE = 48;

/**
 * Orders `subset` (vertex indices) for elimination. `graph` is a symmetric
 * sparsity pattern over all vertices (entries outside the subset are
 * ignored); `xy` are interleaved coordinates. Deterministic.
 */
export function nestedDissectionOrder(graph: CsrMatrix, xy: Float64Array, subset: ArrayLike<number>): Int32Array {
  const n = graph.rows;
  const side = new Int8Array(n); // scratch: 0 outside current block, 1 / 2 = half
  const inBlock = new Int32Array(n).fill(-1);
  const out = new Int32Array(subset.length);
  let written = 0;
  let blockId = 0;

  // Explicit stack of pending blocks; a block emits its separator after its
  // two halves, so we push [separator-marker, right, left].
  type Task = { kind: 'split'; verts: Int32Array } | { kind: 'emit'; verts: Int32Array };
  const stack: Task[] = [{ kind: 'split', verts: Int32Array.from(subset) }];
  const key = new Float64Array(n);

  while (stack.length > 0) {
    const task = stack.pop()!;
    const verts = task.verts;
    if (task.kind === 'emit' || verts.length <= LEAF_SIZE) {
      out.set(verts, written);
      written += verts.length;
      continue;
    }
    let minX = Infinity, maxX = -Infinity, minY = Infinity, maxY = -Infinity;
    for (const v of verts) {
      const x = xy[2 * v], y = xy[2 * v + 1];
      if (x < minX) minX = x;
      if (x > maxX) maxX = x;
      if (y < minY) minY = y;
      if (y > maxY) maxY = y;
    }
    const axis = maxX - minX >= maxY - minY ? 0 : 1;
    for (const v of verts) key[v] = xy[2 * v + axis];
    const sorted = Array.from(verts).sort((a, b) => key[a] - key[b] || a - b);
    const half = sorted.length >> 1;
    const id = blockId++;
    for (let q = 0; q < sorted.length; q++) {
      const v = sorted[q];
      inBlock[v] = id;
      side[v] = q < half ? 1 : 2;
    }
    // Separator: vertices with a neighbour on the other side (both sides contribute).
    const left: number[] = [];
    const right: number[] = [];
    const sep: number[] = [];
    for (const v of sorted) {
      let cut = false;
      for (let p = graph.rowPtr[v]; p < graph.rowPtr[v + 1]; p++) {
        const u = graph.colIdx[p];
        if (inBlock[u] === id && side[u] !== side[v]) {
          cut = true;
          break;
        }
      }
      if (cut) sep.push(v);
      else if (side[v] === 1) left.push(v);
      else right.push(v);
    }
    // The two-sided cut is twice as wide as needed: move back every cut vertex
    // whose neighbours across are all still in the separator.
    thinSeparator(graph, inBlock, side, id, sep, left, right);
    for (const v of verts) inBlock[v] = -1;
    stack.push({ kind: 'emit', verts: Int32Array.from(sep) });
    if (right.length > 0) stack.push({ kind: 'split', verts: Int32Array.from(right) });
    if (left.length > 0) stack.push({ kind: 'split', verts: Int32Array.from(left) });
  }
  return out;
}

/**
 * Greedy separator thinning: a separator vertex on side s can move back into
 * side s when none of its neighbours lies in the opposite side's interior.
 * Processes vertices in a fixed order, so the result is deterministic.
 */
function thinSeparator(
  graph: CsrMatrix,
  inBlock: Int32Array,
  side: Int8Array,
  id: number,
  sep: number[],
  left: number[],
  right: number[],
): void {
  for (const v of sep) side[v] = 3 + side[v]; // 4 = sep from left, 5 = sep from right
  const kept: number[] = [];
  for (const v of sep) {
    const home = side[v] - 3; // 1 or 2
    let ok = true;
    for (let p = graph.rowPtr[v]; p < graph.rowPtr[v + 1]; p++) {
      const u = graph.colIdx[p];
      if (inBlock[u] !== id) continue;
      const s = side[u];
      // Neighbour in the other half's interior, or in the other half's part of the separator
      // that has already moved back: moving v would reconnect the halves.
      if (s === 3 - home) {
        ok = false;
        break;
      }
    }
    if (ok) {
      side[v] = home;
      (home === 1 ? left : right).push(v);
    } else {
      kept.push(v);
    }
  }
  sep.length = 0;
  for (const v of kept) sep.push(v);
}
