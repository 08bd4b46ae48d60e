// Pins the active-set solver's exact output (both paths: Schur-complement rounds and
// refactorising every round; a box whose upper bound binds) and computeBBW's weights, so a
// refactor keeps the bits. A deliberate change to the solver updates the digests and says why.
import { createHash } from 'node:crypto';
import { describe, expect, it } from 'vitest';
import { prepareSharedFactor, solveBoxQp } from '../../src/core/weights/boxqp';
import { computeBBW } from '../../src/core/weights/bbw';
import { cotangentLaplacian, voronoiMass } from '../../src/core/weights/laplacian';
import { nestedDissectionOrder } from '../../src/core/weights/ordering';
import { symmetricTripleProduct } from '../../src/core/weights/sparse';
import { farthestPointHandles, latticeMesh, SHAPES } from './testMesh';

const digest = (...parts: (ArrayBufferView | string)[]): string => {
  const h = createHash('sha256');
  for (const p of parts) h.update(typeof p === 'string' ? p : new Uint8Array(p.buffer, p.byteOffset, p.byteLength));
  return h.digest('hex').slice(0, 16);
};

function solveAll(shape: keyof typeof SHAPES, schur: boolean, upper: number): string {
  const mesh = latticeMesh(700, SHAPES[shape], 3);
  const n = mesh.vertices.length >> 1;
  const L = cotangentLaplacian(mesh);
  const Q = symmetricTripleProduct(L, voronoiMass(mesh).map((m) => 1 / m));
  const handles = farthestPointHandles(mesh, 6);
  const isHandle = new Set(handles);
  const order = nestedDissectionOrder(Q, mesh.vertices, [...Array(n).keys()].filter((i) => !isHandle.has(i)));
  const sf = prepareSharedFactor(Q, order);
  const pinv = new Int32Array(n).fill(-1);
  const xs: Float64Array[] = [];
  const iterations: number[] = [];
  for (const hv of handles) {
    const x = new Float64Array(n);
    x[hv] = 1;
    const r = solveBoxQp(sf, x, pinv, { lower: 0, upper, tolerance: 1e-9, maxIterations: 500, neighbours: L, schur });
    expect(r.converged).toBe(true);
    xs.push(x);
    iterations.push(r.iterations);
  }
  return `${iterations.join(',')} ${digest(...xs)}`;
}

const PINNED: Record<string, string> = {
  'ell schur': '15,15,14,16,6,22 3117a0c07c392394',
  'ell direct': '15,15,14,16,6,22 75e79256a209cd0e',
  'hole schur': '19,14,13,19,8,9 8f2935aca8b5dc9e',
  'hole direct': '19,14,13,19,8,9 e98f0af927a80c80',
  'square schur': '18,15,18,18,1,21 8c3c5e1fa36c44ea',
  'square direct': '18,15,18,18,1,21 f3d053fc3d1d6bfb',
  'ell upper 0.4 schur': '13,19,26,17,19,22 14bebaf49251f446',
  'ell upper 0.4 direct': '13,19,26,17,19,22 2c2eb757bdf0e033',
  'computeBBW hole': '14,10,16,11,3 dcfcab608f372ec9',
};

describe('solveBoxQp and computeBBW outputs are pinned bit for bit', () => {
  const runs: Record<string, () => string> = {};
  for (const shape of ['ell', 'hole', 'square'] as const) {
    runs[`${shape} schur`] = () => solveAll(shape, true, 1);
    runs[`${shape} direct`] = () => solveAll(shape, false, 1);
  }
  runs['ell upper 0.4 schur'] = () => solveAll('ell', true, 0.4);
  runs['ell upper 0.4 direct'] = () => solveAll('ell', false, 0.4);
  runs['computeBBW hole'] = () => {
    const mesh = latticeMesh(600, SHAPES.hole, 7);
    const r = computeBBW(mesh, farthestPointHandles(mesh, 5));
    return `${r.iterations.join(',')} ${digest(r.weights)}`;
  };
  for (const [name, run] of Object.entries(runs)) {
    it(name, () => {
      const got = run();
      if (process.env.PRINT_PINS) console.log(`  '${name}': '${got}',`);
      expect(got).toBe(PINNED[name]);
    });
  }
});
