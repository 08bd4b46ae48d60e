/**
 * Benchmark for layer mesh construction (src/core/geometry/layerMesh.ts):
 * median build time and mesh stats for synthetic masks of several sizes and
 * spacings. Run standalone with `npx tsx bench/mesh.ts`, or via run().
 */

import { buildLayerMesh } from '../src/core/geometry/layerMesh';
import type { AlphaMask } from '../src/core/geometry/types';

/** A blobby character-like mask: a wobbly disc with a hole and a detached "eye". */
function blob(size: number): AlphaMask {
  const data = new Uint8Array(size * size);
  const c = size / 2, R = size * 0.4;
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const dx = x + 0.5 - c, dy = y + 0.5 - c;
      const a = Math.atan2(dy, dx);
      const r = Math.hypot(dx, dy);
      const edge = R * (1 + 0.08 * Math.sin(5 * a) + 0.03 * Math.sin(17 * a));
      const hole = Math.hypot(dx - R * 0.3, dy + R * 0.2) < R * 0.15;
      const eye = Math.hypot(dx + R * 0.9, dy + R * 0.9) < R * 0.08;
      if ((r <= edge && !hole) || eye) data[y * size + x] = 255;
    }
  }
  return { width: size, height: size, data };
}

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[s.length >> 1];
}

export async function run(): Promise<void> {
  const rows: string[] = [];
  rows.push('size   spacing  median_ms  vertices  triangles  minAngle  interiorMin  meanMin  boundary  holes  islandsMerged');
  for (const size of [256, 1024, 2048]) {
    const mask = blob(size);
    for (const spacing of size === 256 ? [8, 16, 24] : [16, 24, 48]) {
      const reps = size >= 2048 ? 3 : 5;
      const times: number[] = [];
      let stats = buildLayerMesh(mask, { originX: 0, originY: 0, spacing }).stats; // warm-up
      for (let i = 0; i < reps; i++) {
        const t0 = performance.now();
        stats = buildLayerMesh(mask, { originX: 0, originY: 0, spacing }).stats;
        times.push(performance.now() - t0);
      }
      rows.push(
        [`${size}²`.padEnd(6), String(spacing).padStart(7), median(times).toFixed(1).padStart(10), String(stats.vertices).padStart(9),
          String(stats.triangles).padStart(10), stats.minAngleDeg.toFixed(1).padStart(9), stats.interiorMinAngleDeg.toFixed(1).padStart(12),
          stats.meanMinAngleDeg.toFixed(1).padStart(8), String(stats.boundaryVertices).padStart(9), String(stats.holes).padStart(6),
          String(stats.islandsMerged).padStart(14)].join(' ') + (stats.notes.length ? `   (${stats.notes.join('; ')})` : ''),
      );
    }
  }
  console.log('layer mesh build (bench/mesh.ts)');
  for (const r of rows) console.log(r);
}

if (import.meta.url === `file://${process.argv[1]}`) {
  await run();
}
