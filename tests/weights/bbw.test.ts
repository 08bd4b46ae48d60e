import { describe, expect, it } from 'vitest';
import { computeBBW } from '../../src/core/weights/bbw';
import { farthestPointHandles, latticeMesh, SHAPES } from './testMesh';
import type { TriMesh } from '../../src/core/geometry/types';
import { loadFixtures } from './helpers';

function checkWeights(mesh: TriMesh, handles: number[], w: Float32Array): void {
  const n = mesh.vertices.length >> 1;
  const h = handles.length;
  expect(w.length).toBe(n * h);
  let worstSum = 0;
  for (let v = 0; v < n; v++) {
    let s = 0;
    for (let j = 0; j < h; j++) {
      const x = w[v * h + j];
      expect(Number.isFinite(x)).toBe(true);
      expect(x).toBeGreaterThanOrEqual(0);
      expect(x).toBeLessThanOrEqual(1);
      s += x;
    }
    worstSum = Math.max(worstSum, Math.abs(s - 1));
  }
  expect(worstSum).toBeLessThan(1e-6);
  handles.forEach((v, j) => {
    for (let k = 0; k < h; k++) expect(w[v * h + k]).toBe(k === j ? 1 : 0);
  });
}

describe('computeBBW against libigl reference fixtures', () => {
  for (const f of loadFixtures()) {
    it(`${f.name}: within 0.01 of igl.bbw (and bounded, partition of unity, interpolating)`, () => {
      const r = computeBBW(f.mesh, f.handleVertices);
      checkWeights(f.mesh, f.handleVertices, r.weights);
      let worst = 0;
      for (let i = 0; i < r.weights.length; i++) worst = Math.max(worst, Math.abs(r.weights[i] - f.reference[i]));
      expect(worst).toBeLessThan(0.01);
      // In practice we match to float32 rounding; keep a tighter guard too.
      expect(worst).toBeLessThan(1e-4);
      expect(r.iterations.length).toBe(f.handleVertices.length);
    });
  }
});

describe('computeBBW properties', () => {
  const mesh = latticeMesh(500, SHAPES.ell, 11);
  const handles = farthestPointHandles(mesh, 5);

  it('is deterministic (same bits twice)', () => {
    const a = computeBBW(mesh, handles);
    const b = computeBBW(mesh, handles);
    expect(Buffer.from(a.weights.buffer).equals(Buffer.from(b.weights.buffer))).toBe(true);
  });

  it('actually needs the bounds: the unconstrained solve would go negative', () => {
    const r = computeBBW(mesh, handles);
    checkWeights(mesh, handles, r.weights);
    expect(r.iterations.some((k) => k > 0)).toBe(true);
  });

  it('reports progress per handle', () => {
    const seen: Array<[number, number]> = [];
    computeBBW(mesh, handles, { onProgress: (d, t) => seen.push([d, t]) });
    expect(seen).toEqual(handles.map((_, j) => [j + 1, handles.length]));
  });

  it('throws instead of returning an unconverged solve', () => {
    expect(() => computeBBW(mesh, handles, { maxIterations: 1 })).toThrow(/did not converge in 1 iterations/);
  });

  it('one handle: all weights 1 without solving', () => {
    const r = computeBBW(mesh, [7]);
    expect(r.weights.every((x) => x === 1)).toBe(true);
    expect(r.iterations).toEqual([0]);
  });

  it('errors: no handles, duplicates, out of range, NaN, bad triangle index', () => {
    expect(() => computeBBW(mesh, [])).toThrow(/no handles/);
    expect(() => computeBBW(mesh, [3, 9, 3])).toThrow(/handles 0 and 2 are both at vertex 3/);
    expect(() => computeBBW(mesh, [0, 100000])).toThrow(/handle 1: vertex index 100000 out of range/);
    expect(() => computeBBW(mesh, [0, 1.5])).toThrow(/handle 1/);
    const bad = { vertices: mesh.vertices.slice(), triangles: mesh.triangles };
    bad.vertices[9] = NaN;
    expect(() => computeBBW(bad, [0, 1])).toThrow(/vertex 4 has a non-finite y coordinate/);
    const badTri = { vertices: mesh.vertices, triangles: mesh.triangles.slice() };
    badTri.triangles[7] = 99999;
    expect(() => computeBBW(badTri, [0, 1])).toThrow(/triangle 2 corner 1: index 99999 out of range/);
  });

  it('disconnected component without a handle is bound rigidly to the nearest handle', () => {
    const a = latticeMesh(100, SHAPES.square, 1);
    const na = a.vertices.length >> 1;
    // Second copy shifted right by 3: no handle on it; nearest handle is the one at x = 1.
    const vertices = new Float64Array(4 * na);
    vertices.set(a.vertices);
    for (let i = 0; i < na; i++) {
      vertices[2 * (na + i)] = a.vertices[2 * i] + 3;
      vertices[2 * (na + i) + 1] = a.vertices[2 * i + 1];
    }
    const triangles = new Uint32Array(2 * a.triangles.length);
    triangles.set(a.triangles);
    for (let p = 0; p < a.triangles.length; p++) triangles[a.triangles.length + p] = a.triangles[p] + na;
    const mesh2 = { vertices, triangles };
    const left = 0; // (0, 0)
    let right = 0; // the vertex at (1, 1)
    for (let i = 0; i < na; i++) if (a.vertices[2 * i] === 1 && a.vertices[2 * i + 1] === 1) right = i;
    const r = computeBBW(mesh2, [left, right]);
    for (let i = na; i < 2 * na; i++) {
      expect(r.weights[2 * i]).toBe(0);
      expect(r.weights[2 * i + 1]).toBe(1);
    }
    for (let i = 0; i < na; i++) expect(r.weights[2 * i] + r.weights[2 * i + 1]).toBeCloseTo(1, 6);
  });

  it('degenerate triangles are skipped; a vertex only on them copies its graph neighbour', () => {
    const a = latticeMesh(100, SHAPES.square, 1);
    const na = a.vertices.length >> 1;
    // Extra vertex on the midpoint of the bottom edge between vertices 0 and 1, in a zero-area triangle.
    const vertices = new Float64Array(2 * na + 2);
    vertices.set(a.vertices);
    vertices[2 * na] = 0.5 * (a.vertices[0] + a.vertices[2]);
    vertices[2 * na + 1] = 0;
    const triangles = new Uint32Array(a.triangles.length + 3);
    triangles.set(a.triangles);
    triangles.set([0, 1, na], a.triangles.length);
    const handles = [0, na - 1];
    const r = computeBBW({ vertices, triangles }, handles);
    for (const x of r.weights) expect(Number.isFinite(x)).toBe(true);
    // Vertex na is adjacent to 0 (a handle) and 1; it copies the row of the lower-index neighbour, vertex 0.
    expect(r.weights[2 * na]).toBe(1);
    expect(r.weights[2 * na + 1]).toBe(0);
  });
});
