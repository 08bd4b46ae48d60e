/**
 * Parsing and validation of the BBW command-line input
 * `{"vertices": [[x,y],...], "triangles": [[i,j,k],...], "handles": [[x,y],...]}`.
 * Errors name the JSON path of the offending value. Handles are snapped to
 * the nearest mesh vertex (ties: lowest index), as BBW constrains weights at
 * vertices (Jacobson et al. 2011, §3: point handles are mesh vertices).
 */
import type { TriMesh } from '../geometry/types';

export interface BBWInput {
  mesh: TriMesh;
  handleVertices: Int32Array;
}

export class InputError extends Error {}

function fail(path: string, msg: string): never {
  throw new InputError(`${path}: ${msg}`);
}

function describe(v: unknown): string {
  if (v === null) return 'null';
  if (Array.isArray(v)) return `an array of length ${v.length}`;
  return typeof v === 'string' ? `the string ${JSON.stringify(v.slice(0, 40))}` : `${typeof v} ${String(v)}`;
}

function tupleArray(root: Record<string, unknown>, key: string, width: number): unknown[][] {
  const arr = root[key];
  if (arr === undefined) fail(key, 'missing field');
  if (!Array.isArray(arr)) fail(key, `expected an array, got ${describe(arr)}`);
  arr.forEach((row, i) => {
    if (!Array.isArray(row) || row.length !== width) fail(`${key}[${i}]`, `expected an array of ${width} numbers, got ${describe(row)}`);
  });
  return arr as unknown[][];
}

function finite(v: unknown, path: string): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) fail(path, `expected a finite number, got ${describe(v)}`);
  return v;
}

/** Parses the JSON text; throws InputError with a JSON path on bad input. */
export function parseBBWInput(text: string): BBWInput {
  let root: unknown;
  try {
    root = JSON.parse(text);
  } catch (e) {
    throw new InputError(`invalid JSON: ${(e as Error).message}`);
  }
  if (root === null || typeof root !== 'object' || Array.isArray(root)) {
    throw new InputError(`(root): expected an object with vertices, triangles, handles; got ${describe(root)}`);
  }
  const obj = root as Record<string, unknown>;
  const verts = tupleArray(obj, 'vertices', 2);
  const tris = tupleArray(obj, 'triangles', 3);
  const hands = tupleArray(obj, 'handles', 2);
  const n = verts.length;
  if (n === 0) fail('vertices', 'mesh has no vertices');
  if (hands.length === 0) fail('handles', 'no handles given (need at least one)');

  const vertices = new Float64Array(2 * n);
  verts.forEach((row, i) => {
    vertices[2 * i] = finite(row[0], `vertices[${i}][0]`);
    vertices[2 * i + 1] = finite(row[1], `vertices[${i}][1]`);
  });
  const triangles = new Uint32Array(3 * tris.length);
  tris.forEach((row, f) => {
    for (let c = 0; c < 3; c++) {
      const path = `triangles[${f}][${c}]`;
      const v = row[c];
      if (typeof v !== 'number' || !Number.isInteger(v)) fail(path, `expected an integer vertex index, got ${describe(v)}`);
      if (v < 0 || v >= n) fail(path, `index ${v} out of range (mesh has ${n} vertices)`);
      triangles[3 * f + c] = v;
    }
  });
  const handleVertices = new Int32Array(hands.length);
  const taken = new Map<number, number>();
  hands.forEach((row, j) => {
    const hx = finite(row[0], `handles[${j}][0]`);
    const hy = finite(row[1], `handles[${j}][1]`);
    let best = 0;
    let bestD = Infinity;
    for (let i = 0; i < n; i++) {
      const dx = vertices[2 * i] - hx;
      const dy = vertices[2 * i + 1] - hy;
      const d = dx * dx + dy * dy;
      if (d < bestD) {
        bestD = d;
        best = i;
      }
    }
    const prev = taken.get(best);
    if (prev !== undefined) fail(`handles[${j}]`, `snaps to vertex ${best}, the same vertex as handles[${prev}] (duplicate handle)`);
    taken.set(best, j);
    handleVertices[j] = best;
  });
  return { mesh: { vertices, triangles }, handleVertices };
}
