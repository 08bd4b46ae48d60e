/** Shared loaders for the BBW tests: libigl reference fixtures (scripts/bbw-crosscheck.py). */
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { TriMesh } from '../../src/core/geometry/types';

export interface BBWFixture {
  name: string;
  mesh: TriMesh;
  handleVertices: number[];
  /** libigl weights, row-normalised, row-major [v * h + j]. */
  reference: Float64Array;
}

const DIR = fileURLToPath(new URL('../fixtures/bbw/', import.meta.url));

export function loadFixtures(): BBWFixture[] {
  return readdirSync(DIR)
    .filter((f) => f.endsWith('.json'))
    .sort()
    .map((f) => {
      const d = JSON.parse(readFileSync(join(DIR, f), 'utf8'));
      return {
        name: f.replace(/\.json$/, ''),
        mesh: { vertices: Float64Array.from(d.vertices.flat()), triangles: Uint32Array.from(d.triangles.flat()) },
        handleVertices: d.handleVertices,
        reference: Float64Array.from(d.weights.flat()),
      };
    });
}
