import { describe, expect, it } from 'vitest';
import { choleskyOfSubmatrix, choleskySolveInPlace, NotPositiveDefiniteError } from '../../src/core/weights/cholesky';
import { cotangentLaplacian, voronoiMass } from '../../src/core/weights/laplacian';
import { nestedDissectionOrder } from '../../src/core/weights/ordering';
import { csrFromTriplets, csrMultiplyVector, symmetricTripleProduct, TripletList } from '../../src/core/weights/sparse';
import { latticeMesh, seededRandom, SHAPES } from './testMesh';

describe('sparse Cholesky with nested dissection', () => {
  const mesh = latticeMesh(1200, SHAPES.hole, 7);
  const n = mesh.vertices.length >> 1;
  const Q = symmetricTripleProduct(cotangentLaplacian(mesh), voronoiMass(mesh).map((m) => 1 / m));
  const fixed = new Set([0, 17, n - 1]);
  const free = [...Array(n).keys()].filter((i) => !fixed.has(i));

  it('orders every free vertex exactly once', () => {
    const order = nestedDissectionOrder(Q, mesh.vertices, free);
    expect(Array.from(order).sort((a, b) => a - b)).toEqual(free);
  });

  it('solves Q_FF x = b to a small relative residual', () => {
    const order = nestedDissectionOrder(Q, mesh.vertices, free);
    const pinv = new Int32Array(n).fill(-1);
    const f = choleskyOfSubmatrix(Q, order, pinv);
    const rand = seededRandom(3);
    const xTrue = new Float64Array(n);
    for (const v of free) xTrue[v] = rand() - 0.5;
    const b = csrMultiplyVector(Q, xTrue);
    const rhs = Float64Array.from(order, (v) => b[v]);
    choleskySolveInPlace(f, rhs);
    let err = 0;
    for (let k = 0; k < order.length; k++) err = Math.max(err, Math.abs(rhs[k] - xTrue[order[k]]));
    expect(err).toBeLessThan(1e-6);
    expect(pinv.every((p) => p === -1)).toBe(true);
  });

  it('rejects an indefinite matrix', () => {
    const t = new TripletList();
    for (const [i, j, v] of [[0, 0, 1], [0, 1, 2], [1, 0, 2], [1, 1, 1]]) t.push(i, j, v);
    const A = csrFromTriplets(2, 2, t);
    expect(() => choleskyOfSubmatrix(A, Int32Array.from([0, 1]), new Int32Array(2).fill(-1))).toThrow(NotPositiveDefiniteError);
  });
});
