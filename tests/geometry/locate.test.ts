// Point location: containing triangle, barycentrics reproduce the point, nearest triangle outside.
import { describe, expect, it } from 'vitest';
import { buildLayerMesh } from '../../src/core/geometry/layerMesh';
import { MeshLocator, locatePoint, pointInMesh } from '../../src/core/geometry/locate';
import { Random } from '../../src/core/util/random';
import { ring } from './helpers';

describe('locate', () => {
  const { mesh } = buildLayerMesh(ring(200, 100, 30, 90), { originX: -50, originY: 20, spacing: 16 });
  const loc = new MeshLocator(mesh);
  const v = mesh.vertices, t = mesh.triangles;
  const reproduce = (tri: number, b: [number, number, number]): [number, number] => {
    let x = 0, y = 0;
    for (let k = 0; k < 3; k++) { x += b[k] * v[2 * t[3 * tri + k]]; y += b[k] * v[2 * t[3 * tri + k] + 1]; }
    return [x, y];
  };

  it('barycentrics reproduce random points, inside and outside', () => {
    const rng = new Random(5);
    let inside = 0;
    for (let i = 0; i < 500; i++) {
      const x = rng.range(-80, 180), y = rng.range(-10, 250);
      const r = loc.locate(x, y)!;
      const [px, py] = reproduce(r.triangle, r.bary);
      expect(px).toBeCloseTo(x, 6);
      expect(py).toBeCloseTo(y, 6);
      expect(r.bary[0] + r.bary[1] + r.bary[2]).toBeCloseTo(1, 9);
      if (r.inside) { inside++; expect(Math.min(...r.bary)).toBeGreaterThanOrEqual(-1e-9); expect(r.distance).toBe(0); }
      else expect(r.distance).toBeGreaterThan(0);
    }
    expect(inside).toBeGreaterThan(100);
  });

  it('inside/outside classification matches the shape', () => {
    expect(pointInMesh(mesh, -50 + 100 + 60, 20 + 100)).toBe(true); // in the ring band
    expect(pointInMesh(mesh, -50 + 100, 20 + 100)).toBe(false); // the hole
    expect(pointInMesh(mesh, -50 + 400, 20 + 100)).toBe(false); // far outside
  });

  it('outside points get the nearest triangle (brute-force check)', () => {
    const rng = new Random(9);
    for (let i = 0; i < 50; i++) {
      const x = rng.range(-300, 400), y = rng.range(-300, 500);
      const r = locatePoint(mesh, x, y)!;
      let best = Infinity;
      for (let k = 0; k < t.length / 3; k++) best = Math.min(best, distToTri(k, x, y));
      expect(r.distance).toBeCloseTo(best, 6);
    }
  });

  function distToTri(k: number, x: number, y: number): number {
    const b = loc.barycentric(k, x, y);
    if (Math.min(...b) >= 0) return 0;
    let d = Infinity;
    for (let e = 0; e < 3; e++) {
      const p = t[3 * k + e], q = t[3 * k + (e + 1) % 3];
      const ax = v[2 * p], ay = v[2 * p + 1], dx = v[2 * q] - ax, dy = v[2 * q + 1] - ay;
      const s = Math.max(0, Math.min(1, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy)));
      d = Math.min(d, Math.hypot(x - ax - s * dx, y - ay - s * dy));
    }
    return d;
  }
});
