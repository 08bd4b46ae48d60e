/**
 * Compressed sparse row (CSR) matrices in Float64Array / Int32Array form.
 *
 * Support code for the BBW operators (Jacobson et al. 2011, §3): assembling the
 * cotangent Laplacian from per-triangle triplets, products like L·D·L for the
 * bilaplacian Q, and matrix-vector products for gradients of ½wᵀQw.
 * Column indices inside each row are sorted ascending and unique.
 */

export interface CsrMatrix {
  rows: number;
  cols: number;
  /** rowPtr[i]..rowPtr[i+1] indexes row i's entries (length rows + 1). */
  rowPtr: Int32Array;
  colIdx: Int32Array;
  values: Float64Array;
}

/** Growable (row, col, value) list; duplicates are summed on conversion. */
export class TripletList {
  rowIdx: Int32Array;
  colIdx: Int32Array;
  values: Float64Array;
  length = 0;

  constructor(capacity = 16) {
    this.rowIdx = new Int32Array(capacity);
    this.colIdx = new Int32Array(capacity);
    this.values = new Float64Array(capacity);
  }

  push(row: number, col: number, value: number): void {
    if (this.length === this.values.length) this.grow();
    this.rowIdx[this.length] = row;
    this.colIdx[this.length] = col;
    this.values[this.length] = value;
    this.length++;
  }

  private grow(): void {
    const cap = this.values.length * 2;
    const r = new Int32Array(cap);
    const c = new Int32Array(cap);
    const v = new Float64Array(cap);
    r.set(this.rowIdx);
    c.set(this.colIdx);
    v.set(this.values);
    this.rowIdx = r;
    this.colIdx = c;
    this.values = v;
  }
}

/**
 * Builds a CSR matrix from triplets, summing duplicates in insertion order
 * (so the result is bit-for-bit deterministic for a given triplet sequence).
 */
export function csrFromTriplets(rows: number, cols: number, t: TripletList): CsrMatrix {
  const count = new Int32Array(rows + 1);
  for (let p = 0; p < t.length; p++) count[t.rowIdx[p] + 1]++;
  for (let i = 0; i < rows; i++) count[i + 1] += count[i];
  const order = new Int32Array(t.length);
  const next = count.slice(0, rows);
  for (let p = 0; p < t.length; p++) order[next[t.rowIdx[p]]++] = p;

  // Per row: merge duplicates through a dense column marker.
  const slot = new Int32Array(cols).fill(-1);
  const rowPtr = new Int32Array(rows + 1);
  const colTmp = new Int32Array(t.length);
  const valTmp = new Float64Array(t.length);
  let nnz = 0;
  for (let i = 0; i < rows; i++) {
    const start = nnz;
    for (let q = count[i]; q < count[i + 1]; q++) {
      const p = order[q];
      const j = t.colIdx[p];
      const s = slot[j];
      if (s >= start) {
        valTmp[s] += t.values[p];
      } else {
        slot[j] = nnz;
        colTmp[nnz] = j;
        valTmp[nnz] = t.values[p];
        nnz++;
      }
    }
    sortRowSegment(colTmp, valTmp, start, nnz);
    for (let q = start; q < nnz; q++) slot[colTmp[q]] = -1;
    rowPtr[i + 1] = nnz;
  }
  return { rows, cols, rowPtr, colIdx: colTmp.slice(0, nnz), values: valTmp.slice(0, nnz) };
}

/** Insertion sort of one row's (col, value) pairs by column; rows are short. */
function sortRowSegment(col: Int32Array, val: Float64Array, start: number, end: number): void {
  for (let a = start + 1; a < end; a++) {
    const c = col[a];
    const v = val[a];
    let b = a - 1;
    while (b >= start && col[b] > c) {
      col[b + 1] = col[b];
      val[b + 1] = val[b];
      b--;
    }
    col[b + 1] = c;
    val[b + 1] = v;
  }
}

/** y = A x. */
export function csrMultiplyVector(a: CsrMatrix, x: Float64Array, y: Float64Array = new Float64Array(a.rows)): Float64Array {
  const { rowPtr, colIdx, values } = a;
  for (let i = 0; i < a.rows; i++) {
    let s = 0;
    for (let p = rowPtr[i]; p < rowPtr[i + 1]; p++) s += values[p] * x[colIdx[p]];
    y[i] = s;
  }
  return y;
}

/** Entry (i, j) by binary search in row i; 0 when absent. */
export function csrGet(a: CsrMatrix, i: number, j: number): number {
  let lo = a.rowPtr[i];
  let hi = a.rowPtr[i + 1] - 1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    const c = a.colIdx[mid];
    if (c === j) return a.values[mid];
    if (c < j) lo = mid + 1;
    else hi = mid - 1;
  }
  return 0;
}

/**
 * S = A · diag(d) · A for a symmetric A. Only the upper triangle is computed
 * and then mirrored, so S is exactly (bitwise) symmetric.
 */
export function symmetricTripleProduct(a: CsrMatrix, d: Float64Array): CsrMatrix {
  const n = a.rows;
  const { rowPtr, colIdx, values } = a;
  const acc = new Float64Array(n);
  const mark = new Int32Array(n).fill(-1);
  const pattern = new Int32Array(n);
  const upper = new TripletList(rowPtr[n] * 4);
  for (let i = 0; i < n; i++) {
    let count = 0;
    for (let p = rowPtr[i]; p < rowPtr[i + 1]; p++) {
      const k = colIdx[p];
      const aik = values[p] * d[k];
      for (let q = rowPtr[k]; q < rowPtr[k + 1]; q++) {
        const j = colIdx[q];
        if (j < i) continue;
        if (mark[j] !== i) {
          mark[j] = i;
          acc[j] = 0;
          pattern[count++] = j;
        }
        acc[j] += aik * values[q];
      }
    }
    for (let c = 0; c < count; c++) {
      const j = pattern[c];
      upper.push(i, j, acc[j]);
      if (j !== i) upper.push(j, i, acc[j]);
    }
  }
  return csrFromTriplets(n, n, upper);
}
