/**
 * npm run simulate -- <character.json | folder | example> --script performance.json --frames N [--fps 24] [--time-limit S] > trace.json
 * Prints the trace (docs/character-format.md) on stdout and nothing else; errors go to stderr, exit 1.
 * --time-limit stops a preparation that takes longer than S seconds, with a message (exit 1).
 */
import { deadlineSignal, loadCharacter, loadPerformance } from '../node/load';
import { Simulation } from '../core/sim/simulation';
import { runTrace } from '../core/sim/trace';
import { createSecondaryMotion } from '../core/rigs/index';

function usage(msg: string): never {
  process.stderr.write(`simulate: ${msg}\nusage: npm run simulate -- <character.json|folder|example> --script performance.json --frames N [--fps 24|30|60|120] [--backend planck|box2d3] [--time-limit S] > trace.json\n`);
  process.exit(2);
}

async function main(): Promise<void> {
  const args = process.argv.slice(2);
  let character: string | undefined, script: string | undefined, frames: number | undefined, fps: number | undefined, backend: string | undefined, timeLimit: number | undefined;
  for (let i = 0; i < args.length; i++) {
    const a = args[i];
    const val = () => (i + 1 < args.length ? args[++i] : usage(`${a} needs a value`));
    if (a === '--script') script = val();
    else if (a === '--frames') frames = Number(val());
    else if (a === '--fps') fps = Number(val());
    else if (a === '--backend') backend = val();
    else if (a === '--time-limit') timeLimit = Number(val());
    else if (a.startsWith('--')) usage(`unknown option ${a}`);
    else if (character === undefined) character = a;
    else usage(`unexpected argument ${a}`);
  }
  if (!character) usage('no character given');
  if (!script) usage('no --script given');
  if (frames === undefined || !Number.isInteger(frames) || frames < 1 || frames > 1_000_000) usage('--frames must be a whole number from 1 to 1000000');
  if (fps !== undefined && ![24, 30, 60, 120].includes(fps)) usage('--fps must be 24, 30, 60 or 120');
  if (backend !== undefined && backend !== 'planck' && backend !== 'box2d3') usage('--backend must be planck or box2d3');
  if (timeLimit !== undefined && !(timeLimit > 0 && Number.isFinite(timeLimit))) usage('--time-limit must be a positive number of seconds');
  const loaded = loadCharacter(character, timeLimit !== undefined ? deadlineSignal(timeLimit) : undefined);
  const doc = loaded.prepared.doc;
  if (fps !== undefined) doc.simulation.fps = fps as 24 | 30 | 60 | 120;
  if (backend !== undefined) doc.simulation.backend = backend as 'planck' | 'box2d3';
  const perf = loadPerformance(script, doc);
  const secondary = await createSecondaryMotion(loaded.prepared);
  const sim = new Simulation(loaded.prepared, { secondary });
  const trace = runTrace(sim, perf, frames);
  sim.destroy();
  process.stdout.write(JSON.stringify(trace) + '\n');
}

main().catch((e) => {
  process.stderr.write(`simulate: ${(e as Error).message}\n`);
  process.exit(1);
});
