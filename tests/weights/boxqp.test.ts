import { describe, expect, it } from 'vitest';
import { prepareSharedFactor, SchurSystem, solveBoxQp, solveRestricted } from '../../src/core/weights/boxqp';
import { factorTree, forwardSolveInPlace, unitForwardSolve } from '../../src/core/weights/cholesky';
import { cotangentLaplacian, voronoiMass } from '../../src/core/weights/laplacian';
import { nestedDissectionOrder } from '../../src/core/weights/ordering';
import { symmetricTripleProduct } from '../../src/core/weights/sparse';
import { farthestPointHandles, latticeMesh, seededRandom, SHAPES } from './testMesh';

function problem(target: number, shape = SHAPES.ell, handleCount = 5) {
  const mesh = latticeMesh(target, shape, 5);
  const n = mesh.vertices.length >> 1;
  const L = cotangentLaplacian(mesh);
  const Q = symmetricTripleProduct(L, voronoiMass(mesh).map((m) => 1 / m));
  const handles = farthestPointHandles(mesh, handleCount);
  const isHandle = new Set(handles);
  const free = [...Array(n).keys()].filter((i) => !isHandle.has(i));
  const order = nestedDissectionOrder(Q, mesh.vertices, free);
  return { n, L, Q, handles, order };
}

describe('sparse columns of L⁻¹ along the elimination tree', () => {
  const { Q, order } = problem(400);
  const sf = prepareSharedFactor(Q, order);
  const m = order.length;

  it('unitForwardSolve equals a dense forward solve of e_k, supported on the tree path', () => {
    const { parent, depth } = factorTree(sf.factor);
    const work = new Float64Array(m);
    for (const k of [0, 7, m >> 1, m - 2, m - 1]) {
      const dense = new Float64Array(m);
      dense[k] = 1;
      forwardSolveInPlace(sf.factor, dense);
      const y = unitForwardSolve(sf.factor, parent, depth, k, work);
      const onPath = new Float64Array(m);
      for (let j = k, t = 0; j >= 0; j = parent[j], t++) onPath[j] = y[t];
      for (let i = 0; i < m; i++) expect(onPath[i]).toBeCloseTo(dense[i], 12);
      expect(work.every((w) => w === 0)).toBe(true);
    }
  });
});

describe('dense Schur complement with row deletion', () => {
  const { Q, order } = problem(400);
  const m = order.length;

  it('after deletions, solves agree with a system built from the kept rows only', () => {
    const sf = prepareSharedFactor(Q, order);
    const rand = seededRandom(9);
    const picks: number[] = [];
    while (picks.length < 40) {
      const k = Math.floor(rand() * m);
      if (!picks.includes(k)) picks.push(k);
    }
    const a = new SchurSystem(sf);
    for (const k of picks) expect(a.append(k, 0)).toBe(true);
    const keep = Uint8Array.from(picks, (_, i) => (i % 3 === 1 || i === 0 ? 0 : 1));
    a.compact(keep);
    const b = new SchurSystem(sf);
    picks.forEach((k, i) => keep[i] && b.append(k, 0));
    expect(a.size).toBe(b.size);
    expect(Array.from(a.act.subarray(0, a.size))).toEqual(Array.from(b.act.subarray(0, b.size)));
    const r1 = Float64Array.from({ length: a.size }, () => rand() - 0.5);
    const r2 = r1.slice();
    a.solve(r1);
    b.solve(r2);
    let scale = 0;
    for (const v of r2) scale = Math.max(scale, Math.abs(v));
    for (let i = 0; i < r1.length; i++) expect(Math.abs(r1[i] - r2[i])).toBeLessThan(1e-8 * scale);
  });
});

describe('solveBoxQp', () => {
  for (const [name, shape] of [['ell', SHAPES.ell], ['hole', SHAPES.hole]] as const) {
    it(`${name}: Schur-complement rounds reach the same optimum as refactorising every round`, () => {
      const { n, L, Q, handles, order } = problem(900, shape, 6);
      const sf = prepareSharedFactor(Q, order);
      const pinv = new Int32Array(n).fill(-1);
      for (let j = 0; j < handles.length; j++) {
        const run = (schur: boolean) => {
          const x = new Float64Array(n);
          x[handles[j]] = 1;
          const r = solveBoxQp(sf, x, pinv, { lower: 0, upper: 1, tolerance: 1e-9, maxIterations: 500, neighbours: L, schur });
          expect(r.converged).toBe(true);
          return { x, iterations: r.iterations };
        };
        const fast = run(true);
        const plain = run(false);
        let diff = 0;
        for (let i = 0; i < n; i++) diff = Math.max(diff, Math.abs(fast.x[i] - plain.x[i]));
        expect(diff).toBeLessThan(1e-9);
        expect(pinv.every((p) => p === -1)).toBe(true);
      }
    });
  }

  it('the result is the exact solve on its own free set (KKT point)', () => {
    const { n, L, Q, handles, order } = problem(900, SHAPES.square, 6);
    const sf = prepareSharedFactor(Q, order);
    const pinv = new Int32Array(n).fill(-1);
    let sawActive = false;
    for (let j = 0; j < handles.length; j++) {
      const x = new Float64Array(n);
      x[handles[j]] = 1;
      solveBoxQp(sf, x, pinv, { lower: 0, upper: 1, tolerance: 1e-9, maxIterations: 500, neighbours: L });
      // Re-solve Q_II x_I = −Q_IK x_K on I = {0 < x < 1} with a fresh factorisation.
      const inner = Int32Array.from(Array.from(order).filter((v) => x[v] > 0 && x[v] < 1));
      if (inner.length < order.length) sawActive = true;
      const y = x.slice();
      solveRestricted(Q, inner, y, pinv);
      let diff = 0;
      for (let i = 0; i < n; i++) diff = Math.max(diff, Math.abs(x[i] - y[i]));
      expect(diff).toBeLessThan(1e-6);
      // Multipliers on the bound variables have the right sign.
      for (const v of order) {
        if (x[v] > 0 && x[v] < 1) continue;
        let g = 0;
        let d = 0;
        for (let p = Q.rowPtr[v]; p < Q.rowPtr[v + 1]; p++) {
          g += Q.values[p] * x[Q.colIdx[p]];
          if (Q.colIdx[p] === v) d = Q.values[p];
        }
        if (x[v] === 0) expect(g / d).toBeGreaterThan(-1e-8);
        else expect(g / d).toBeLessThan(1e-8);
      }
    }
    expect(sawActive).toBe(true);
  });
});
