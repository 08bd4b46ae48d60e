import { describe, expect, it } from 'vitest';
import { cotangentLaplacian, validTriangles, voronoiMass } from '../../src/core/weights/laplacian';
import { csrGet, symmetricTripleProduct } from '../../src/core/weights/sparse';
import { latticeMesh, SHAPES } from './testMesh';
import { loadFixtures } from './helpers';

const tri = (coords: number[], tris: number[]) => ({ vertices: Float64Array.from(coords), triangles: Uint32Array.from(tris) });

describe('cotangent Laplacian', () => {
  for (const f of loadFixtures()) {
    it(`${f.name}: rows sum to zero, symmetric, diagonal negative`, () => {
      const L = cotangentLaplacian(f.mesh);
      const n = L.rows;
      let scale = 0;
      for (let i = 0; i < n; i++) scale = Math.max(scale, Math.abs(csrGet(L, i, i)));
      for (let i = 0; i < n; i++) {
        let s = 0;
        for (let p = L.rowPtr[i]; p < L.rowPtr[i + 1]; p++) {
          const j = L.colIdx[p];
          s += L.values[p];
          expect(csrGet(L, j, i)).toBe(L.values[p]);
        }
        expect(Math.abs(s)).toBeLessThan(1e-12 * scale);
        expect(csrGet(L, i, i)).toBeLessThan(0);
      }
    });
  }

  it('matches ½(cot α + cot β) on a right isosceles triangle (libigl sign convention)', () => {
    // Corner 0 has the right angle (cot 0 = 0); corners 1, 2 have 45° (cot = 1).
    const L = cotangentLaplacian(tri([0, 0, 1, 0, 0, 1], [0, 1, 2]));
    expect(csrGet(L, 1, 2)).toBeCloseTo(0, 15);
    expect(csrGet(L, 0, 1)).toBeCloseTo(0.5, 15);
    expect(csrGet(L, 0, 2)).toBeCloseTo(0.5, 15);
    expect(csrGet(L, 0, 0)).toBeCloseTo(-1, 15);
  });

  it('is exact on linear functions at interior vertices (L x = 0)', () => {
    const mesh = latticeMesh(400, SHAPES.square, 3);
    const L = cotangentLaplacian(mesh);
    const n = L.rows;
    const V = mesh.vertices;
    let worst = 0;
    for (let i = 0; i < n; i++) {
      const x = V[2 * i], y = V[2 * i + 1];
      if (x <= 0 || x >= 1 || y <= 0 || y >= 1) continue;
      let s = 0;
      for (let p = L.rowPtr[i]; p < L.rowPtr[i + 1]; p++) s += L.values[p] * (2 * V[2 * L.colIdx[p]] - 3 * V[2 * L.colIdx[p] + 1]);
      worst = Math.max(worst, Math.abs(s));
    }
    expect(worst).toBeLessThan(1e-10);
  });
});

describe('Voronoi mass matrix', () => {
  it('splits an equilateral triangle in thirds and an obtuse one ½, ¼, ¼', () => {
    const eq = voronoiMass(tri([0, 0, 1, 0, 0.5, Math.sqrt(3) / 2], [0, 1, 2]));
    const area = Math.sqrt(3) / 4;
    for (const m of eq) expect(m).toBeCloseTo(area / 3, 14);
    const ob = voronoiMass(tri([0, 0, 2, 0, 1, 0.2], [0, 1, 2]));
    expect(ob[2]).toBeCloseTo(0.1, 14);
    expect(ob[0]).toBeCloseTo(0.05, 14);
    expect(ob[1]).toBeCloseTo(0.05, 14);
  });

  it('sums to the total mesh area', () => {
    const mesh = latticeMesh(900, SHAPES.hole, 4);
    const m = voronoiMass(mesh);
    let total = 0;
    for (const v of m) total += v;
    let area = 0;
    const V = mesh.vertices, T = mesh.triangles;
    for (let f = 0; f < T.length / 3; f++) {
      const [a, b, c] = [T[3 * f], T[3 * f + 1], T[3 * f + 2]];
      area += 0.5 * Math.abs((V[2 * b] - V[2 * a]) * (V[2 * c + 1] - V[2 * a + 1]) - (V[2 * b + 1] - V[2 * a + 1]) * (V[2 * c] - V[2 * a]));
    }
    expect(Math.abs(total - area)).toBeLessThan(1e-12);
  });

  it('skips degenerate triangles', () => {
    const mesh = tri([0, 0, 1, 0, 0, 1, 2, 0], [0, 1, 2, 0, 1, 3]);
    expect(Array.from(validTriangles(mesh))).toEqual([0]);
  });
});

describe('bilaplacian Q = L M⁻¹ L', () => {
  it('is exactly symmetric with zero row sums', () => {
    const mesh = latticeMesh(300, SHAPES.ell, 5);
    const L = cotangentLaplacian(mesh);
    const Q = symmetricTripleProduct(L, voronoiMass(mesh).map((m) => 1 / m));
    for (let i = 0; i < Q.rows; i++) {
      let s = 0;
      let diag = 0;
      for (let p = Q.rowPtr[i]; p < Q.rowPtr[i + 1]; p++) {
        s += Q.values[p];
        if (Q.colIdx[p] === i) diag = Q.values[p];
        expect(csrGet(Q, Q.colIdx[p], i)).toBe(Q.values[p]);
      }
      expect(Math.abs(s)).toBeLessThan(1e-9 * diag);
    }
  });
});
