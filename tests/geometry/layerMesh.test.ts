// Layer mesh construction: coverage, quality, density, handles, islands, holes, bad input, determinism.
import { describe, expect, it } from 'vitest';
import { buildLayerMesh, MeshError } from '../../src/core/geometry/layerMesh';
import { disc, ring, lShape, maskFrom, noisyDisc, expectValidMesh, uncovered } from './helpers';

const O = { originX: 10, originY: -5 };

describe('buildLayerMesh on ordinary shapes', () => {
  const cases = {
    disc: () => disc(256, 256, 128, 128, 100),
    ring: () => ring(256, 128, 45, 110),
    lShape,
  };
  for (const [name, make] of Object.entries(cases)) {
    it(`${name}: valid, covers every opaque pixel centre, good angles`, () => {
      const mask = make();
      const m = buildLayerMesh(mask, { ...O, spacing: 20 });
      expectValidMesh(m.mesh);
      expect(uncovered(mask, m.mesh, O.originX, O.originY)).toBe(0);
      expect(m.stats.interiorMinAngleDeg).toBeGreaterThanOrEqual(20);
      expect(m.stats.minAngleDeg).toBeGreaterThanOrEqual(15);
      expect(m.stats.meanMinAngleDeg).toBeGreaterThanOrEqual(40);
      expect(m.stats.vertices).toBe(m.mesh.vertices.length / 2);
      expect(m.stats.triangles).toBe(m.mesh.triangles.length / 3);
    });
  }

  it('ring keeps its hole; tiny holes are filled', () => {
    const m = buildLayerMesh(ring(256, 128, 45, 110), { ...O, spacing: 20 });
    expect(m.stats.holes).toBe(1);
    // nothing of the mesh inside the hole (beyond the dilation margin + simplification slack)
    const holeMask = maskFrom(256, 256, (x, y) => Math.hypot(x - 128, y - 128) < 38);
    expect(uncovered(holeMask, m.mesh, O.originX, O.originY, 1)).toBe(holeMask.data.filter((a) => a).length);
    const pin = maskFrom(128, 128, (x, y) => Math.hypot(x - 64, y - 64) <= 50 && Math.hypot(x - 64, y - 64) >= 2);
    const p = buildLayerMesh(pin, { ...O, spacing: 20, dilate: 0 });
    expect(p.stats.holes).toBe(0);
  });

  it('stays inside the image rectangle and UVs are in [0, 1]', () => {
    const mask = maskFrom(100, 80, () => true); // fully opaque, touches every edge
    const m = buildLayerMesh(mask, { ...O, spacing: 16 });
    expectValidMesh(m.mesh);
    expect(uncovered(mask, m.mesh, O.originX, O.originY)).toBe(0);
    for (let i = 0; i < m.uv.length; i++) {
      expect(m.uv[i]).toBeGreaterThanOrEqual(0);
      expect(m.uv[i]).toBeLessThanOrEqual(1);
    }
    const v = m.mesh.vertices;
    for (let i = 0; i < v.length / 2; i++) {
      expect(m.uv[2 * i]).toBeCloseTo((v[2 * i] - O.originX) / 100, 5);
      expect(m.uv[2 * i + 1]).toBeCloseTo((v[2 * i + 1] - O.originY) / 80, 5);
    }
  });

  it('vertex count tracks spacing (~1/spacing²)', () => {
    const mask = disc(512, 512, 256, 256, 230);
    const counts = [12, 24, 48].map((s) => buildLayerMesh(mask, { ...O, spacing: s }).stats.vertices);
    expect(counts[0]).toBeGreaterThan(counts[1]);
    expect(counts[1]).toBeGreaterThan(counts[2]);
    // halving the spacing multiplies the count by ~4 (boundary terms make it a bit less)
    expect(counts[0] / counts[1]).toBeGreaterThan(3);
    expect(counts[0] / counts[1]).toBeLessThan(4.6);
    expect(counts[1] / counts[2]).toBeGreaterThan(2.6);
    // area / (hexagonal cell area) estimate within 35%
    const est = (Math.PI * 232 ** 2) / ((Math.sqrt(3) / 2) * 24 * 24);
    expect(counts[1]).toBeGreaterThan(est * 0.75);
    expect(counts[1]).toBeLessThan(est * 1.35);
  });

  it('is deterministic (same input → same bits)', () => {
    const mask = noisyDisc(7);
    const pts: [number, number][] = [[138, 120], [100, 90]];
    const a = buildLayerMesh(mask, { ...O, spacing: 18, points: pts });
    const b = buildLayerMesh(mask, { ...O, spacing: 18, points: pts });
    expect(Buffer.from(a.mesh.vertices.buffer).equals(Buffer.from(b.mesh.vertices.buffer))).toBe(true);
    expect(Array.from(a.mesh.triangles)).toEqual(Array.from(b.mesh.triangles));
    expect(Array.from(a.pointVertex)).toEqual(Array.from(b.pointVertex));
  });
});

describe('hard shapes', () => {
  it('two islands are merged into one connected mesh', () => {
    const mask = maskFrom(300, 160, (x, y) => Math.hypot(x - 70, y - 80) <= 50 || Math.hypot(x - 230, y - 80) <= 50);
    const m = buildLayerMesh(mask, { ...O, spacing: 20 });
    expectValidMesh(m.mesh);
    expect(m.stats.islandsMerged).toBe(1);
    expect(uncovered(mask, m.mesh, O.originX, O.originY)).toBe(0);
    expect(connectedComponents(m.mesh)).toBe(1);
  });

  it('nearby islands merge by dilation, far ones by a bridge', () => {
    const near = maskFrom(200, 100, (x, y) => (x > 20 && x < 96 && y > 20 && y < 80) || (x > 106 && x < 180 && y > 20 && y < 80));
    const a = buildLayerMesh(near, { ...O, spacing: 32 });
    expect(a.stats.islandsMerged).toBe(1);
    expect(a.stats.notes.join(' ')).toMatch(/dilating/);
    expect(connectedComponents(a.mesh)).toBe(1);
    const many = maskFrom(400, 400, (x, y) => Math.hypot((x % 100) - 50, (y % 100) - 50) < 12);
    const b = buildLayerMesh(many, { ...O, spacing: 16 });
    expectValidMesh(b.mesh);
    expect(b.stats.islandsMerged).toBe(15);
    expect(b.stats.notes.join(' ')).toMatch(/bridges/);
    expect(connectedComponents(b.mesh)).toBe(1);
    expect(uncovered(many, b.mesh, O.originX, O.originY)).toBe(0);
  });

  it('thin strip and 1-px line are covered with valid triangles', () => {
    const strip = maskFrom(300, 60, (x, y) => x > 10 && x < 290 && y > 27 && y < 33);
    const a = buildLayerMesh(strip, { ...O, spacing: 24 });
    expectValidMesh(a.mesh);
    expect(uncovered(strip, a.mesh, O.originX, O.originY)).toBe(0);
    expect(a.stats.minAngleDeg).toBeGreaterThan(10);
    const line = maskFrom(200, 200, (x, y) => Math.abs(y - (0.4 * x + 30)) < 0.5 && x > 5 && x < 195);
    for (const dilate of [0, 2]) {
      const b = buildLayerMesh(line, { ...O, spacing: 24, dilate });
      expectValidMesh(b.mesh);
      expect(uncovered(line, b.mesh, O.originX, O.originY)).toBe(0);
    }
  });

  it('noisy boundary: covered, bounded vertex count, decent angles', () => {
    const mask = noisyDisc(3);
    const m = buildLayerMesh(mask, { ...O, spacing: 20 });
    expectValidMesh(m.mesh);
    expect(uncovered(mask, m.mesh, O.originX, O.originY)).toBe(0);
    const est = (Math.PI * 96 ** 2) / ((Math.sqrt(3) / 2) * 400) + (2 * Math.PI * 96) / 20;
    expect(m.stats.vertices).toBeLessThan(est * 2);
    expect(m.stats.interiorMinAngleDeg).toBeGreaterThanOrEqual(20);
    expect(m.stats.minAngleDeg).toBeGreaterThan(5);
  });

  it('one pixel and tiny layers use the quad fallback', () => {
    const one = maskFrom(50, 50, (x, y) => x === 20.5 && y === 30.5);
    const m = buildLayerMesh(one, { ...O, spacing: 24 });
    expectValidMesh(m.mesh);
    expect(uncovered(one, m.mesh, O.originX, O.originY)).toBe(0);
    expect(m.stats.vertices).toBe(4);
    expect(m.stats.notes.join(' ')).toMatch(/quad/);
    const corner = maskFrom(1, 1, () => true);
    const c = buildLayerMesh(corner, { ...O, points: [[10.5, -4.5]] });
    expectValidMesh(c.mesh);
    expect(uncovered(corner, c.mesh, O.originX, O.originY)).toBe(0);
    expect(c.mesh.vertices[2 * c.pointVertex[0]]).toBe(10.5);
  });
});

describe('handle points', () => {
  it('inside points become exact vertices; others map to the nearest vertex', () => {
    const mask = disc(256, 256, 128, 128, 100);
    const pts: [number, number][] = [[O.originX + 128, O.originY + 128], [O.originX + 140.3, O.originY + 77.7], [O.originX + 101.01, O.originY + 180.5], [O.originX + 128, O.originY + 28.5], [O.originX + 300, O.originY + 128]];
    const m = buildLayerMesh(mask, { ...O, spacing: 24, points: pts });
    expectValidMesh(m.mesh);
    const v = m.mesh.vertices;
    for (let i = 0; i < 3; i++) {
      expect(v[2 * m.pointVertex[i]]).toBe(pts[i][0]);
      expect(v[2 * m.pointVertex[i] + 1]).toBe(pts[i][1]);
    }
    // near the boundary: a boundary vertex close by
    const near = m.pointVertex[3];
    expect(Math.hypot(v[2 * near] - pts[3][0], v[2 * near + 1] - pts[3][1])).toBeLessThan(4);
    // far outside: the nearest vertex of the mesh
    const far = m.pointVertex[4];
    let best = Infinity;
    for (let i = 0; i < v.length / 2; i++) best = Math.min(best, Math.hypot(v[2 * i] - pts[4][0], v[2 * i + 1] - pts[4][1]));
    expect(Math.hypot(v[2 * far] - pts[4][0], v[2 * far + 1] - pts[4][1])).toBe(best);
    expect(m.stats.minAngleDeg).toBeGreaterThan(12);
    expect(new Set(m.pointVertex).size).toBe(5);
  });

  it('identical points share a vertex; distinct points on one vertex throw naming both', () => {
    const mask = disc(128, 128, 64, 64, 50);
    const m = buildLayerMesh(mask, { ...O, points: [[70, 60], [70, 60]] });
    expect(m.pointVertex[0]).toBe(m.pointVertex[1]);
    expect(() => buildLayerMesh(mask, { ...O, points: [[O.originX + 300, O.originY + 64], [O.originX + 301, O.originY + 64]] }))
      .toThrow(/points\[0\].*points\[1\]/);
  });
});

describe('bad input', () => {
  it('fully transparent layer', () => {
    const empty = { width: 64, height: 64, data: new Uint8Array(64 * 64).fill(7) };
    expect(() => buildLayerMesh(empty, O)).toThrow(MeshError);
    expect(() => buildLayerMesh(empty, O)).toThrow('layer image has no pixels with alpha ≥ 8');
  });
  it('mismatched data length and bad options name the problem', () => {
    expect(() => buildLayerMesh({ width: 10, height: 10, data: new Uint8Array(99) }, O)).toThrow(/mask\.data has length 99/);
    const mask = disc(64, 64, 32, 32, 20);
    expect(() => buildLayerMesh(mask, { ...O, spacing: NaN })).toThrow(/option spacing/);
    expect(() => buildLayerMesh(mask, { ...O, spacing: -3 })).toThrow(/option spacing/);
    expect(() => buildLayerMesh(mask, { ...O, dilate: -1 })).toThrow(/option dilate/);
    expect(() => buildLayerMesh(mask, { ...O, alphaThreshold: 300 })).toThrow(/option alphaThreshold/);
    expect(() => buildLayerMesh(mask, { originX: NaN, originY: 0 })).toThrow(/option originX/);
    expect(() => buildLayerMesh(mask, { ...O, maxVertices: 0 })).toThrow(/option maxVertices/);
    expect(() => buildLayerMesh(mask, { ...O, points: [[1, NaN]] })).toThrow(/points\[0\]/);
  });
  it('maxVertices raises the spacing instead of exploding', () => {
    const m = buildLayerMesh(disc(512, 512, 256, 256, 240), { ...O, spacing: 4, maxVertices: 2000 });
    expect(m.stats.vertices).toBeLessThanOrEqual(2000);
    expect(m.stats.spacingUsed).toBeGreaterThan(4);
    expectValidMesh(m.mesh);
  });
  it('huge image falls back to a downsampled trace within the vertex budget (its speed: bench/mesh.ts)', () => {
    const W = 8000, H = 8000;
    const data = new Uint8Array(W * H);
    for (let y = 500; y < 7500; y++) {
      const half = Math.sqrt(Math.max(0, 3500 ** 2 - (y - 4000) ** 2));
      data.fill(255, y * W + Math.ceil(4000 - half), y * W + Math.floor(4000 + half));
    }
    const m = buildLayerMesh({ width: W, height: H, data }, { originX: 0, originY: 0, spacing: 48 });
    expect(m.stats.downsample).toBeGreaterThan(1);
    expectValidMesh(m.mesh);
    expect(m.stats.vertices).toBeLessThanOrEqual(20000);
    // sparse coverage spot-check of opaque pixels
    const sub = { width: 80, height: 80, data: new Uint8Array(6400) };
    for (let j = 0; j < 80; j++) for (let i = 0; i < 80; i++) sub.data[j * 80 + i] = data[(j * 100 + 37) * W + i * 100 + 61];
    const { MeshLocator } = await_locator;
    const loc = new MeshLocator(m.mesh);
    let miss = 0;
    for (let j = 0; j < 80; j++) for (let i = 0; i < 80; i++) if (sub.data[j * 80 + i]) { if (!loc.locate(i * 100 + 61.5, j * 100 + 37.5)!.inside) miss++; }
    expect(miss).toBe(0);
  });
});

import * as await_locator from '../../src/core/geometry/locate';
import type { TriMesh } from '../../src/core/geometry/types';

function connectedComponents(mesh: TriMesh): number {
  const nv = mesh.vertices.length / 2;
  const parent = Array.from({ length: nv }, (_, i) => i);
  const find = (i: number): number => (parent[i] === i ? i : (parent[i] = find(parent[i])));
  const t = mesh.triangles;
  for (let i = 0; i < t.length; i += 3) {
    parent[find(t[i])] = find(t[i + 1]);
    parent[find(t[i + 1])] = find(t[i + 2]);
  }
  return new Set(Array.from({ length: nv }, (_, i) => find(i))).size;
}
