// Pins buildLayerMesh's exact output on shapes that take each path of the pipeline (plain,
// hole, islands merged by dilation, islands bridged, handle points exact and projected onto the
// boundary, tiny-layer quad, downsampled huge image, maxVertices retry). A refactor must keep
// these bits; a deliberate change to the mesher updates the digests and says why.
import { createHash } from 'node:crypto';
import { describe, expect, it } from 'vitest';
import { buildLayerMesh, type LayerMesh } from '../../src/core/geometry/layerMesh';
import { disc, ring, lShape, maskFrom, noisyDisc } from './helpers';

function digest(m: LayerMesh): string {
  const h = createHash('sha256');
  for (const a of [m.mesh.vertices, m.mesh.triangles, m.uv, m.pointVertex]) h.update(new Uint8Array(a.buffer, a.byteOffset, a.byteLength));
  const { notes, ...numbers } = m.stats;
  h.update(JSON.stringify(numbers)).update(notes.join('\n'));
  return h.digest('hex').slice(0, 16);
}

const O = { originX: 10, originY: -5 };
const cases: Record<string, () => LayerMesh> = {
  disc: () => buildLayerMesh(disc(256, 256, 128, 128, 100), { ...O, spacing: 20 }),
  ringHole: () => buildLayerMesh(ring(256, 128, 45, 110), { ...O, spacing: 20 }),
  lShapeHandles: () => buildLayerMesh(lShape(), { ...O, spacing: 18, points: [[60, 60], [150, 150], [30.2, 14], [200, 100], [60, 60]] }),
  nearIslands: () => buildLayerMesh(maskFrom(200, 100, (x, y) => (x > 20 && x < 96 && y > 20 && y < 80) || (x > 106 && x < 180 && y > 20 && y < 80)), { ...O, spacing: 32 }),
  bridgedIslands: () => buildLayerMesh(maskFrom(400, 400, (x, y) => Math.hypot((x % 100) - 50, (y % 100) - 50) < 12), { ...O, spacing: 16 }),
  noisy: () => buildLayerMesh(noisyDisc(3), { ...O, spacing: 20, alphaThreshold: 100 }),
  tinyQuad: () => buildLayerMesh(maskFrom(10, 10, (x, y) => x > 4 && x < 6 && y > 4 && y < 6), { ...O, points: [[15, 0]] }),
  huge: () => buildLayerMesh(maskFrom(2300, 2100, (x, y) => ((x - 1150) / 1140) ** 2 + ((y - 1050) / 1040) ** 2 < 1), { ...O, spacing: 80 }),
  maxVertices: () => buildLayerMesh(disc(200, 200, 100, 100, 90), { ...O, spacing: 4, maxVertices: 300 }),
};

const PINNED: Record<string, { vertices: number; triangles: number; digest: string }> = {
  disc: { vertices: 107, triangles: 179, digest: "d08cb0ce57b01a20" },
  ringHole: { vertices: 111, triangles: 172, digest: "6e46c7f8ab09d4d8" },
  lShapeHandles: { vertices: 79, triangles: 112, digest: "32b853674c3f8b38" },
  nearIslands: { vertices: 25, triangles: 27, digest: "877bd1c9bd272861" },
  bridgedIslands: { vertices: 492, triangles: 494, digest: "b0a162ad19093916" },
  noisy: { vertices: 165, triangles: 222, digest: "3864c517727bfc3d" },
  tinyQuad: { vertices: 5, triangles: 4, digest: "4a437dace9a96a3b" },
  huge: { vertices: 701, triangles: 1312, digest: "2d9138e7b7a50047" },
  maxVertices: { vertices: 271, triangles: 484, digest: "8f992ca0df4e7204" },
};

describe('buildLayerMesh output is pinned bit for bit', () => {
  for (const [name, make] of Object.entries(cases)) {
    it(name, () => {
      const m = make();
      const got = { vertices: m.stats.vertices, triangles: m.stats.triangles, digest: digest(m) };
      if (process.env.PRINT_PINS) console.log(`  ${name}: ${JSON.stringify(got)},`);
      expect(got).toEqual(PINNED[name]);
    });
  }
});
