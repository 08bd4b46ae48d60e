/**
 * Command-line bounded biharmonic weights (Jacobson et al. 2011):
 *   npm run bbw -- mesh.json > weights.json      (or `-` to read stdin)
 * Input  {"vertices": [[x,y],...], "triangles": [[i,j,k],...], "handles": [[x,y],...]}
 * Output {"weights": [[w per handle] per vertex], "seconds": s} on stdout only;
 * errors go to stderr with exit code 1 (2 for usage).
 */
import { readFileSync } from 'node:fs';
import { computeBBW } from '../core/weights/bbw';
import { parseBBWInput } from '../core/weights/meshInput';
import { LIMITS } from '../core/format/limits';

/** The largest problem solved: a layer's vertex budget many times over, and a layer's handle limit. */
const MAX_VERTICES = 200_000;
const MAX_HANDLES = LIMITS.handlesPerLayer;

function main(argv: string[]): number {
  if (argv.length !== 1 || argv[0] === '-h' || argv[0] === '--help') {
    process.stderr.write('usage: npm run bbw -- <mesh.json | ->\n');
    return 2;
  }
  const source = argv[0];
  let text: string;
  try {
    text = readFileSync(source === '-' ? 0 : source, 'utf8');
  } catch (e) {
    process.stderr.write(`bbw: cannot read ${source === '-' ? 'stdin' : source}: ${(e as Error).message}\n`);
    return 1;
  }
  try {
    const { mesh, handleVertices } = parseBBWInput(text);
    // Budgets before the solve (a solve per handle over the whole mesh).
    if (mesh.vertices.length / 2 > MAX_VERTICES) throw new Error(`vertices: at most ${MAX_VERTICES} vertices, got ${mesh.vertices.length / 2}`);
    if (handleVertices.length > MAX_HANDLES) throw new Error(`handles: at most ${MAX_HANDLES} handles, got ${handleVertices.length}`);
    const result = computeBBW(mesh, handleVertices);
    const h = result.handleCount;
    const rows: string[] = [];
    for (let v = 0; v < result.vertexCount; v++) {
      const row: number[] = [];
      for (let j = 0; j < h; j++) row.push(result.weights[v * h + j]);
      rows.push(JSON.stringify(row));
    }
    process.stdout.write(`{"weights":[${rows.join(',')}],"seconds":${result.seconds}}\n`);
    return 0;
  } catch (e) {
    process.stderr.write(`bbw: ${source}: ${(e as Error).message}\n`);
    return 1;
  }
}

process.exitCode = main(process.argv.slice(2));
