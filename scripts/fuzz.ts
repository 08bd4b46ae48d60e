/**
 * npm run fuzz -- [--cases N] [--seed S] [--case I | --start I] [--jobs J] [--budget SECONDS] [--frames F] [--quiet]
 * Mutates the built-in examples (src/node/fuzz/mutate.ts) and checks that every case ends in a
 * refusal that says where, or a finite run within the time budget. Prints the table of outcomes
 * and the reproducer of every failure; exits 1 when there is a failure.
 */
import { formatReport, runFuzz } from '../src/node/fuzz/runner';
import { FAILURES, OUTCOMES, type Outcome } from '../src/node/fuzz/run';

function usage(msg: string): never {
  process.stderr.write(`fuzz: ${msg}\nusage: npm run fuzz -- [--cases N] [--seed S] [--case I] [--jobs J] [--budget SECONDS] [--frames F] [--quiet]\n`);
  process.exit(2);
}

const args = process.argv.slice(2);
let cases = 200, seed = 1, start = 0, jobs = 2, budget = 30, frames = 24, quiet = false;
for (let i = 0; i < args.length; i++) {
  const a = args[i];
  const num = () => {
    const v = Number(args[++i]);
    if (!Number.isFinite(v) || v < 0) usage(`${a} needs a number`);
    return v;
  };
  if (a === '--cases') cases = Math.floor(num());
  else if (a === '--seed') seed = num();
  else if (a === '--case') { start = Math.floor(num()); cases = 1; }
  else if (a === '--start') start = Math.floor(num());
  else if (a === '--jobs') jobs = Math.max(1, Math.floor(num()));
  else if (a === '--budget') budget = num();
  else if (a === '--frames') frames = Math.max(1, Math.floor(num()));
  else if (a === '--quiet') quiet = true;
  else usage(`unknown argument ${a}`);
}

const sofar = Object.fromEntries(OUTCOMES.map((o) => [o, 0])) as Record<Outcome, number>;
const report = await runFuzz({
  cases, seed, start, jobs, budgetSeconds: budget, frames,
  onResult: (done, r) => {
    sofar[r.outcome]++;
    if (cases === 1) process.stderr.write(`case ${r.index} (${r.example}, ${r.target}): ${r.outcome} in ${r.seconds.toFixed(1)} s${r.detail ? `\n  ${r.detail}` : ''}\n`);
    else if (FAILURES.has(r.outcome)) process.stderr.write(`fuzz: case ${r.index} ${r.outcome}: ${r.detail}\n`);
    if (cases > 1 && !quiet && (done % 100 === 0 || done === cases)) process.stderr.write(`fuzz: ${done}/${cases} ${OUTCOMES.map((o) => `${o} ${sofar[o]}`).join(', ')}\n`);
  },
});
process.stdout.write(formatReport(report) + '\n');
process.exitCode = report.failures.length > 0 ? 1 : 0;
