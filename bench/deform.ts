/**
 * Deformation benchmark: linear blend skinning of a 5,000-vertex mesh by 16 handles, per frame
 * (target: well under 0.3 ms). Weights are dense and smooth (every handle touches every vertex),
 * which is the worst case for the skinning loop.
 */
import { Skinner } from '../src/core/deform/lbs';
import type { WeightMatrix } from '../src/core/weights/types';
import { summarize, table, timeRuns } from './stats';

/**
 * @param support how many nearest handles touch each vertex (h = dense, the worst case; bounded
 * biharmonic weights are exactly zero away from a handle's region, typically 3–6 handles per vertex)
 */
function setup(n: number, h: number, support = h) {
  const rest = new Float64Array(2 * n);
  for (let v = 0; v < n; v++) {
    rest[2 * v] = (v % 71) * 7;
    rest[2 * v + 1] = Math.floor(v / 71) * 7;
  }
  const handles = new Float64Array(2 * h);
  for (let j = 0; j < h; j++) {
    handles[2 * j] = (j % 4) * 160;
    handles[2 * j + 1] = Math.floor(j / 4) * 160;
  }
  const weights = new Float32Array(n * h);
  for (let v = 0; v < n; v++) {
    const d = Array.from({ length: h }, (_, j) => Math.hypot(rest[2 * v] - handles[2 * j], rest[2 * v + 1] - handles[2 * j + 1]) + 1);
    const cut = [...d].sort((a, b) => a - b)[support - 1];
    let s = 0;
    for (let j = 0; j < h; j++) {
      const w = d[j] <= cut ? 1 / (d[j] * d[j]) : 0;
      weights[v * h + j] = w;
      s += w;
    }
    for (let j = 0; j < h; j++) weights[v * h + j] /= s;
  }
  const w: WeightMatrix = { vertexCount: n, handleCount: h, weights };
  return { rest, handles, w };
}

export async function run(): Promise<void> {
  const rows: (string | number)[][] = [['vertices', 'handles', 'handles per vertex', 'median ms', 'p95 ms']];
  for (const [n, h, support] of [[5000, 16, 16], [5000, 16, 4], [5000, 4, 4], [10000, 16, 16], [10000, 16, 4]] as const) {
    const { rest, handles, w } = setup(n, h, support);
    const sk = new Skinner(w);
    const out = new Float64Array(2 * n);
    const poses = new Float64Array(3 * h);
    let frame = 0;
    const samples = timeRuns(() => {
      frame++;
      for (let j = 0; j < h; j++) {
        poses[3 * j] = handles[2 * j] + 10 * Math.sin(frame * 0.1 + j);
        poses[3 * j + 1] = handles[2 * j + 1] + 10 * Math.cos(frame * 0.1 + j);
        poses[3 * j + 2] = 0.2 * Math.sin(frame * 0.05 + j);
      }
      sk.skin(rest, handles, poses, out);
    }, 400, 50);
    const s = summarize(samples);
    rows.push([n, h, support === h ? `${support} (dense)` : support, s.median, s.p95]);
  }
  console.log('\n## Deformation (linear blend skinning), per frame');
  console.log(table(rows));
}

if (import.meta.url === `file://${process.argv[1]}`) await run();
