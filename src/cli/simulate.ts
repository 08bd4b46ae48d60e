/**
 * npm run simulate -- <character.json | folder | example> --script performance.json [--frames N | --seconds S] [--fps 24] [--time-limit S] > trace.json
 * Prints the trace (docs/character-format.md) on stdout and nothing else; errors go to stderr, exit 1.
 * The rate is --fps, else the script's own "fps", else the character's. The length is --frames,
 * else --seconds at that rate, else the script's (its "duration", else its last key).
 * --time-limit stops a preparation that takes longer than S seconds, with a message (exit 1).
 */
import { deadlineSignal, loadCharacter, loadPerformance } from '../node/load';
import { Simulation } from '../core/sim/simulation';
import { runTrace } from '../core/sim/trace';
import { createSecondaryMotion } from '../core/rigs/index';
import { scriptFrames } from '../core/sim/performance';

const USAGE = `usage: npm run simulate -- <character.json|folder|example> --script performance.json [--frames N | --seconds S]
         [--fps 24|30|60|120] [--backend planck|box2d3] [--time-limit S] > trace.json
  --frames N      frames to simulate (default: the script's length at the rate)
  --seconds S     the same in seconds (rounded to whole frames)
  --fps R         simulation rate (default: the script's "fps", else the character's)
  --backend B     physics engine (default: the character's)
  --time-limit S  give up preparing the character after S seconds
Prints the trace (docs/character-format.md) on stdout; errors on stderr, exit 1 (2 for usage).
`;

function usage(msg: string): never {
  process.stderr.write(`simulate: ${msg}\n${USAGE}`);
  process.exit(2);
}

const RATES = [24, 30, 60, 120];

async function main(): Promise<void> {
  const args = process.argv.slice(2);
  let character: string | undefined, script: string | undefined, frames: number | undefined, seconds: number | undefined, fps: number | undefined, backend: string | undefined, timeLimit: number | undefined;
  for (let i = 0; i < args.length; i++) {
    const a = args[i];
    const val = () => (i + 1 < args.length ? args[++i] : usage(`${a} needs a value`));
    if (a === '--help' || a === '-h') {
      process.stdout.write(USAGE);
      process.exit(0);
    } else if (a === '--script') script = val();
    else if (a === '--seconds') seconds = Number(val());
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
  if (frames !== undefined && (!Number.isInteger(frames) || frames < 1 || frames > 1_000_000)) usage('--frames must be a whole number from 1 to 1000000');
  if (seconds !== undefined && !(seconds > 0 && seconds <= 3600)) usage('--seconds must be a number of seconds above 0, at most 3600');
  if (frames !== undefined && seconds !== undefined) usage('give --frames or --seconds, not both');
  if (fps !== undefined && !RATES.includes(fps)) usage('--fps must be 24, 30, 60 or 120');
  if (backend !== undefined && backend !== 'planck' && backend !== 'box2d3') usage('--backend must be planck or box2d3');
  if (timeLimit !== undefined && !(timeLimit > 0 && Number.isFinite(timeLimit))) usage('--time-limit must be a positive number of seconds');
  const loaded = loadCharacter(character, timeLimit !== undefined ? deadlineSignal(timeLimit) : undefined);
  const doc = loaded.prepared.doc;
  if (backend !== undefined) doc.simulation.backend = backend as 'planck' | 'box2d3';
  const perf = loadPerformance(script, doc);
  if (fps === undefined && perf.fpsGiven) {
    if (!RATES.includes(perf.fps)) throw new Error(`${script}: fps: the script is at ${perf.fps} FPS; the simulation runs at 24, 30, 60 or 120 (or give --fps)`);
    fps = perf.fps;
  }
  if (fps !== undefined) doc.simulation.fps = fps as 24 | 30 | 60 | 120;
  const rate = doc.simulation.fps;
  if (frames === undefined) frames = seconds !== undefined ? Math.max(1, Math.round(seconds * rate)) : scriptFrames(perf, rate);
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
