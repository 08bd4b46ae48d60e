/**
 * The fuzz suite's runner: cases (seed, index) run in child processes (child.ts), one at a time
 * each, `jobs` at once. A case that takes longer than the time budget is a hang (its process is
 * killed and replaced); a process that dies (a V8 trap, out of memory) is a crash. The report
 * counts the outcomes and gives the reproducer of every failure: `--seed S --case I` and the
 * mutations.
 */
import { fork, type ChildProcess } from 'node:child_process';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadExamples } from './examples';
import { makeCase, type Target } from './mutate';
import { FAILURES, OUTCOMES, type CaseResult, type Outcome } from './run';

export interface FuzzOptions {
  cases: number;
  seed: number;
  /** First case index (so `--case I` runs case I alone). */
  start?: number;
  /** Child processes at once. */
  jobs?: number;
  /**
   * Seconds a case may take (preparing and running) before it counts as a hang. Preparation is
   * stopped (with a refusal naming the layer) at half of it.
   */
  budgetSeconds?: number;
  /** Frames simulated per case. */
  frames?: number;
  /** Called after each case (progress). */
  onResult?: (done: number, r: FuzzCaseReport) => void;
}

export interface FuzzCaseReport extends CaseResult {
  index: number;
  example: string;
  target: Target;
  seconds: number;
}

export interface FuzzFailure extends FuzzCaseReport {
  mutations: string[];
  reproduce: string;
}

export interface FuzzReport {
  seed: number;
  cases: number;
  counts: Record<Outcome, number>;
  byTarget: Record<Target, Record<Outcome, number>>;
  failures: FuzzFailure[];
  seconds: number;
  slowest: { index: number; seconds: number } | null;
}

const CHILD = join(dirname(fileURLToPath(import.meta.url)), 'child.ts');

function zeroCounts(): Record<Outcome, number> {
  return Object.fromEntries(OUTCOMES.map((o) => [o, 0])) as Record<Outcome, number>;
}

interface Slot {
  child: ChildProcess;
  ready: Promise<void>;
  stderr: string;
}

function spawn(): Slot {
  const child = fork(CHILD, [], { execArgv: ['--import', 'tsx', '--max-old-space-size=2048'], stdio: ['ignore', 'ignore', 'pipe', 'ipc'] });
  const slot: Slot = { child, stderr: '', ready: Promise.resolve() };
  child.stderr!.on('data', (d: Buffer) => {
    slot.stderr = (slot.stderr + d.toString()).slice(-2000);
  });
  slot.ready = new Promise((resolve, reject) => {
    const onMsg = (m: { ready?: boolean }) => {
      if (m.ready) {
        child.off('message', onMsg);
        resolve();
      }
    };
    child.on('message', onMsg);
    child.once('exit', (code) => reject(new Error(`fuzz worker exited (${code}) before it was ready: ${slot.stderr}`)));
  });
  return slot;
}

/** Runs one case on a slot; resolves with the result, replacing the slot's process when it hung or died. */
function runOn(slot: Slot, seed: number, index: number, frames: number, budgetMs: number): Promise<{ result: CaseResult; replace: boolean }> {
  return new Promise((resolve) => {
    const child = slot.child;
    slot.stderr = '';
    let settled = false;
    const finish = (result: CaseResult, replace: boolean) => {
      if (settled) return;
      settled = true;
      clearTimeout(timer);
      child.off('message', onMsg);
      child.off('exit', onExit);
      if (replace) child.kill('SIGKILL');
      resolve({ result, replace });
    };
    const onMsg = (m: { index?: number; outcome?: Outcome; detail?: string }) => {
      if (m.index === index && m.outcome) finish({ outcome: m.outcome, detail: m.detail ?? '' }, false);
    };
    const onExit = (code: number | null, signal: string | null) => {
      const last = slot.stderr.trim().split('\n').slice(-3).join(' | ').slice(0, 300);
      finish({ outcome: 'crash', detail: `the process died (${signal ?? `exit ${code}`})${last ? `: ${last}` : ''}` }, true);
    };
    const timer = setTimeout(() => finish({ outcome: 'hang', detail: `over the ${budgetMs / 1000} s budget` }, true), budgetMs);
    child.on('message', onMsg);
    child.once('exit', onExit);
    child.send({ seed, index, frames, prepareSeconds: budgetMs / 2000 });
  });
}

export async function runFuzz(opts: FuzzOptions): Promise<FuzzReport> {
  const start = opts.start ?? 0;
  const jobs = Math.max(1, Math.min(opts.jobs ?? 2, opts.cases));
  const budgetMs = (opts.budgetSeconds ?? 30) * 1000;
  const frames = opts.frames ?? 24;
  const examples = loadExamples();
  const counts = zeroCounts();
  const byTarget: FuzzReport['byTarget'] = { character: zeroCounts(), script: zeroCounts(), take: zeroCounts(), link: zeroCounts() };
  const failures: FuzzFailure[] = [];
  let slowest: FuzzReport['slowest'] = null;
  const t0 = Date.now();
  let next = start;
  let done = 0;
  const end = start + opts.cases;

  const worker = async () => {
    let slot = spawn();
    await slot.ready;
    while (next < end) {
      const index = next++;
      const c = makeCase(examples, opts.seed, index);
      const t = Date.now();
      const { result, replace } = await runOn(slot, opts.seed, index, frames, budgetMs);
      const seconds = (Date.now() - t) / 1000;
      if (replace) {
        slot = spawn();
        await slot.ready;
      }
      counts[result.outcome]++;
      byTarget[c.target][result.outcome]++;
      if (!slowest || seconds > slowest.seconds) slowest = { index, seconds };
      const report: FuzzCaseReport = { ...result, index, example: c.example, target: c.target, seconds };
      if (FAILURES.has(result.outcome)) failures.push({ ...report, mutations: c.mutations, reproduce: `npm run fuzz -- --seed ${opts.seed} --case ${index}` });
      opts.onResult?.(++done, report);
    }
    slot.child.kill();
  };
  await Promise.all(Array.from({ length: jobs }, worker));
  failures.sort((a, b) => a.index - b.index);
  return { seed: opts.seed, cases: opts.cases, counts, byTarget, failures, seconds: (Date.now() - t0) / 1000, slowest };
}

/** The report as a table (outcome × target) and the failures with their reproducers. */
export function formatReport(r: FuzzReport): string {
  const targets = ['character', 'script', 'take', 'link'] as const;
  const w = Math.max(...OUTCOMES.map((o) => o.length));
  const lines = [`fuzz: ${r.cases} cases, seed ${r.seed}, ${r.seconds.toFixed(0)} s${r.slowest ? ` (slowest: case ${r.slowest.index}, ${r.slowest.seconds.toFixed(1)} s)` : ''}`, ''];
  lines.push(`${'outcome'.padEnd(w)}  ${targets.map((t) => t.padStart(9)).join(' ')}      total`);
  for (const o of OUTCOMES) lines.push(`${o.padEnd(w)}  ${targets.map((t) => String(r.byTarget[t][o]).padStart(9)).join(' ')}  ${String(r.counts[o]).padStart(9)}${FAILURES.has(o) ? '  (failure)' : ''}`);
  lines.push('');
  if (r.failures.length === 0) lines.push('no failures');
  for (const f of r.failures) {
    lines.push(`${f.outcome}: case ${f.index} (${f.example}, ${f.target}, ${f.seconds.toFixed(1)} s): ${f.detail}`);
    lines.push(`  mutations: ${f.mutations.join('; ')}`);
    lines.push(`  reproduce: ${f.reproduce}`);
  }
  return lines.join('\n');
}
