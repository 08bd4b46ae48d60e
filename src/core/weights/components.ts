/**
 * Mesh connectivity helpers for BBW's fallbacks: connected components of a
 * triangle set and breadth-first propagation of weight rows.
 *
 * The BBW energy (Jacobson et al. 2011, eq. 6) decouples over connected
 * components and is singular on a component with no handle, so such
 * components are not solved; bbw.ts fills them with these helpers.
 */

/** Component id per vertex over the given triangles (isolated vertices get their own id). */
export function connectedComponents(n: number, T: Uint32Array, triangles: ArrayLike<number>): Int32Array {
  const parent = new Int32Array(n);
  for (let i = 0; i < n; i++) parent[i] = i;
  const find = (i: number): number => {
    while (parent[i] !== i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  const union = (a: number, b: number): void => {
    const ra = find(a);
    const rb = find(b);
    if (ra < rb) parent[rb] = ra;
    else if (rb < ra) parent[ra] = rb;
  };
  for (let q = 0; q < triangles.length; q++) {
    const f = triangles[q];
    union(T[3 * f], T[3 * f + 1]);
    union(T[3 * f], T[3 * f + 2]);
  }
  const id = new Int32Array(n);
  for (let i = 0; i < n; i++) id[i] = find(i);
  return id;
}

/** Vertex adjacency (CSR pattern, sorted, unique) of all triangles. */
export function vertexAdjacency(n: number, T: Uint32Array): { ptr: Int32Array; adj: Int32Array } {
  const deg = new Int32Array(n + 1);
  const m = (T.length / 3) | 0;
  for (let f = 0; f < m; f++) for (let c = 0; c < 3; c++) deg[T[3 * f + c] + 1] += 2;
  for (let i = 0; i < n; i++) deg[i + 1] += deg[i];
  const raw = new Int32Array(deg[n]);
  const next = deg.slice(0, n);
  for (let f = 0; f < m; f++) {
    for (let c = 0; c < 3; c++) {
      const v = T[3 * f + c];
      raw[next[v]++] = T[3 * f + ((c + 1) % 3)];
      raw[next[v]++] = T[3 * f + ((c + 2) % 3)];
    }
  }
  const ptr = new Int32Array(n + 1);
  const out: number[] = [];
  for (let i = 0; i < n; i++) {
    const row = Array.from(raw.subarray(deg[i], deg[i + 1])).sort((a, b) => a - b);
    for (let q = 0; q < row.length; q++) if (row[q] !== i && (q === 0 || row[q] !== row[q - 1])) out.push(row[q]);
    ptr[i + 1] = out.length;
  }
  return { ptr, adj: Int32Array.from(out) };
}

/**
 * Multi-source BFS: for every vertex not in `known`, the nearest known vertex
 * by hop count over `adjacency` (ties: the source reached first in index
 * order), or -1 when none is reachable.
 */
export function nearestKnownVertex(known: Uint8Array, adjacency: { ptr: Int32Array; adj: Int32Array }): Int32Array {
  const n = known.length;
  const source = new Int32Array(n).fill(-1);
  const queue = new Int32Array(n);
  let head = 0;
  let tail = 0;
  for (let i = 0; i < n; i++) {
    if (known[i]) {
      source[i] = i;
      queue[tail++] = i;
    }
  }
  while (head < tail) {
    const v = queue[head++];
    for (let p = adjacency.ptr[v]; p < adjacency.ptr[v + 1]; p++) {
      const u = adjacency.adj[p];
      if (source[u] === -1) {
        source[u] = source[v];
        queue[tail++] = u;
      }
    }
  }
  return source;
}
