/**
 * Benchmark of computeBBW (bounded biharmonic weights, Jacobson et al. 2011)
 * on jittered lattice meshes: median solve time per (vertices, handles), and
 * libigl's igl.bbw time on the same mesh when python3 + libigl are present
 * (through scripts/bbw-crosscheck.py --time). Run: npx tsx bench/bbw.ts
 * Options (env): BBW_BENCH_SIZES="500,1000" BBW_BENCH_HANDLES="4,8" BBW_BENCH_REPEAT=3
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { computeBBW } from '../src/core/weights/bbw';
import { farthestPointHandles, latticeMesh } from '../tests/weights/testMesh';
import { summarize } from './stats';

const listEnv = (name: string, def: number[]): number[] =>
  process.env[name] ? process.env[name]!.split(',').map(Number) : def;

const ROOT = fileURLToPath(new URL('..', import.meta.url));

function libiglAvailable(): boolean {
  const r = spawnSync('python3', ['-c', 'import igl, numpy, scipy'], { encoding: 'utf8' });
  return r.status === 0;
}

function libiglSeconds(file: string, repeat: number): { seconds: number; converged: boolean } | null {
  const script = join(ROOT, 'scripts', 'bbw-crosscheck.py');
  const r = spawnSync('python3', [script, '--time', file, '--repeat', String(repeat)], { encoding: 'utf8' });
  if (r.status !== 0) return null;
  return JSON.parse(r.stdout.trim());
}

export async function run(): Promise<void> {
  const sizes = listEnv('BBW_BENCH_SIZES', [500, 1000, 2000, 4000, 8000]);
  const handleCounts = listEnv('BBW_BENCH_HANDLES', [4, 8, 15]);
  const maxRepeat = Number(process.env.BBW_BENCH_REPEAT ?? 5);
  const withIgl = libiglAvailable();
  const tmp = mkdtempSync(join(tmpdir(), 'bbw-bench-'));
  console.log(`BBW benchmark: median seconds over up to ${maxRepeat} runs (${3 * maxRepeat} for millisecond rows)${withIgl ? ', libigl via python3' : ' (libigl not available)'}`);
  const header = `${'vertices'.padStart(8)} ${'handles'.padStart(7)} ${'ours s'.padStart(9)} ${'iters/h'.padStart(8)}${
    withIgl ? ` ${'libigl s'.padStart(9)} ${'ours/igl'.padStart(8)}` : ''
  }`;
  console.log(header);
  console.log('-'.repeat(header.length));
  // Warm up the JIT (a few runs, small and medium) so the first rows are not penalised.
  for (const [nv, nh] of [[400, 4], [1500, 6], [400, 4], [1500, 6]]) {
    const warm = latticeMesh(nv, undefined, 2);
    computeBBW(warm, farthestPointHandles(warm, nh));
  }
  try {
    for (const n of sizes) {
      const mesh = latticeMesh(n, undefined, 1);
      const nv = mesh.vertices.length >> 1;
      for (const h of handleCounts) {
        const handles = farthestPointHandles(mesh, h);
        const times: number[] = [];
        let iters = 0;
        // Fewer repeats for slow cases, more (up to 3x) for ones that take milliseconds,
        // where scheduler noise on a shared machine dominates; always a median of what ran.
        for (let r = 0; r < 3 * maxRepeat; r++) {
          const res = computeBBW(mesh, handles);
          times.push(res.seconds);
          iters = res.iterations.reduce((a, b) => a + b, 0) / h;
          if (res.seconds * (r + 1) > 20) break;
          if (r + 1 >= maxRepeat && times.reduce((a, b) => a + b, 0) > 0.25) break;
        }
        const ours = summarize(times).median;
        let line = `${String(nv).padStart(8)} ${String(h).padStart(7)} ${ours.toFixed(3).padStart(9)} ${iters.toFixed(1).padStart(8)}`;
        if (withIgl) {
          const file = join(tmp, `mesh-${nv}-${h}.json`);
          const V = mesh.vertices;
          const json = {
            vertices: Array.from({ length: nv }, (_, i) => [V[2 * i], V[2 * i + 1]]),
            triangles: Array.from({ length: mesh.triangles.length / 3 }, (_, f) => Array.from(mesh.triangles.subarray(3 * f, 3 * f + 3))),
            handles: handles.map((v) => [V[2 * v], V[2 * v + 1]]),
          };
          writeFileSync(file, JSON.stringify(json));
          const igl = libiglSeconds(file, Math.min(times.length, 3));
          line += igl
            ? ` ${igl.seconds.toFixed(3).padStart(9)} ${(ours / igl.seconds).toFixed(2).padStart(8)}${igl.converged ? '' : ' (libigl not converged)'}`
            : ' (libigl failed)';
        }
        console.log(line);
      }
    }
  } finally {
    rmSync(tmp, { recursive: true, force: true });
  }
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  run().catch((e) => {
    console.error(e);
    process.exitCode = 1;
  });
}
