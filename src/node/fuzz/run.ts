/**
 * One fuzz case, in process: the mutated files go through the same path as `npm run simulate`
 * (parse and validate, read and check the images, budgets, prepare, validate the script, run)
 * or, for takes and links, the app's (decode the link, validate the take, replay it). The outcome
 * says how it ended; `runner.ts` runs each case in a child process with a time budget, so a hang
 * or a crash of the process is an outcome too.
 */
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ValidationError } from '../../core/format/check';
import { parseCharacterJson } from '../../core/format/validate';
import type { LayerGeometry, PreparedCharacter } from '../../core/sim/prepare';
import { parsePerformance } from '../../core/sim/performance';
import { Simulation } from '../../core/sim/simulation';
import { applyScript } from '../../core/sim/trace';
import { startCharacter } from '../../core/sim/start';
import { parseTakeJson } from '../../core/take/validate';
import { TakeReplay } from '../../core/take/replay';
import type { Take } from '../../core/take/types';
import { decodeShare, ShareLinkError } from '../../io/share';
import { deadlineSignal, prepareFromDisk } from '../load';

const STOPPED = 'the fuzz time budget';
import { hashBytes } from '../../core/util/hash';
import { decodeAlphaMask } from '../../core/geometry/png';
import type { AlphaMask } from '../../core/geometry/types';
import type { MutatedCase } from './mutate';

/**
 * `stopped-at-budget`: preparation ran past its time budget and was stopped with a refusal that
 * names the layer (legal but huge documents on a slow or busy machine); not a failure, but
 * counted apart from the refusals of the limits.
 */
export const OUTCOMES = ['refused-with-path', 'ran-finite', 'stopped-at-budget', 'crash', 'hang', 'non-finite-trace', 'refusal-without-path'] as const;
export type Outcome = (typeof OUTCOMES)[number];
export const FAILURES: ReadonlySet<Outcome> = new Set(['crash', 'hang', 'non-finite-trace', 'refusal-without-path']);

export interface CaseResult {
  outcome: Outcome;
  /** The refusal or error message (cut to 300 characters), or what was not finite. */
  detail: string;
}

export interface RunOptions {
  /** Frames simulated (or replayed) per case. */
  frames: number;
  /** Geometry reused across cases of one process (layerJobKey → geometry). */
  cache: Map<string, LayerGeometry>;
  /** Decoded masks reused across cases (hash of the PNG bytes → mask). */
  masks: Map<string, AlphaMask>;
  /** Seconds preparation may take before it is stopped (a refusal naming the layer). */
  prepareSeconds: number;
}

/** Longest refusal message a person is shown (20 problems of a few hundred characters). */
const MAX_MESSAGE_CHARS = 10_000;
/** A JSON path: (root) only for problems of the whole text (not JSON, not an object). */
const ROOT_OK = /^(not valid JSON|expected an object)/;

/** Whether a refusal says where and what, readably (item 2 of issue 9). */
export function refusalProblem(e: ValidationError): string | null {
  if (e.message.length > MAX_MESSAGE_CHARS) return `message of ${e.message.length} characters`;
  if (e.problems.length === 0) return 'no problem listed';
  for (const p of e.problems) {
    if (!p.path) return `no path for "${p.message}"`;
    if (p.path === '(root)' && !ROOT_OK.test(p.message)) return `only "(root)" for "${p.message.slice(0, 80)}"`;
    // Our own words, not the user's quoted values (`got "NaN"` is fine) nor the JSON parser's excerpt.
    if (/^not valid JSON/.test(p.message)) continue;
    const bad = ownWordsProblem(p.message);
    if (bad) return bad;
  }
  return null;
}

/** "undefined" or a bare NaN in a message's own words (quoted values are the user's). */
export function ownWordsProblem(message: string): string | null {
  const words = message.replace(/"(?:[^"\\]|\\.)*"/g, '""');
  if (/\bundefined\b/.test(words)) return `"undefined" in "${message.slice(0, 80)}"`;
  if (/(^|[^-\w])NaN\b/.test(words.replace(/non-finite number NaN/g, ''))) return `a bare "NaN" in "${message.slice(0, 80)}"`;
  return null;
}

function classify(e: unknown): CaseResult {
  const message = e instanceof Error ? e.message : String(e);
  const detail = message.slice(0, 300);
  const cause = e instanceof Error && e.cause instanceof ValidationError ? e.cause : e;
  if (cause instanceof ValidationError) {
    const bad = refusalProblem(cause);
    if (bad) return { outcome: 'refusal-without-path', detail: `${bad}: ${detail}` };
    return { outcome: cause.problems.some((p) => p.message.includes(STOPPED)) ? 'stopped-at-budget' : 'refused-with-path', detail };
  }
  // A share link refused as a whole (damaged, too long, a bomb): where is the link itself.
  if (e instanceof ShareLinkError) return ownWordsProblem(message) ? { outcome: 'refusal-without-path', detail } : { outcome: 'refused-with-path', detail };
  return { outcome: 'crash', detail: `${e instanceof Error ? e.name : 'throw'}: ${detail}` };
}

/** The first non-finite value a frame hands on (to a renderer), or null. */
export function nonFinite(sim: Simulation): string | null {
  const check = (what: string, a: ArrayLike<number>) => {
    for (let i = 0; i < a.length; i++) if (!Number.isFinite(a[i])) return `${what}[${i}] = ${a[i]}`;
    return null;
  };
  const doc = sim.character.doc;
  const bad = check('handle poses', sim.final);
  if (bad) return bad;
  for (const l of doc.layers) {
    const b = check(`layer ${l.id} vertices`, sim.layerVertices(l.id));
    if (b) return b;
  }
  for (const [id, p] of Object.entries(sim.references())) {
    const b = check(`reference ${id}`, p);
    if (b) return b;
  }
  const ps = sim.particles();
  for (let i = 0; i < ps.length; i++) {
    const b = check(`particle ${i}`, ps[i]);
    if (b) return b;
  }
  return null;
}

/** Prepares the files of a case from a temporary folder, as the CLI would from disk. */
function prepareFromFiles(c: MutatedCase, characterText: string, opts: RunOptions): PreparedCharacter {
  const dir = mkdtempSync(join(tmpdir(), 'fuzz-'));
  try {
    for (const [name, bytes] of c.files.images) {
      if (bytes === null) mkdirSync(join(dir, name), { recursive: true });
      else writeFileSync(join(dir, name), bytes);
    }
    const doc = parseCharacterJson(characterText);
    const decode = (png: Uint8Array) => {
      const key = `${png.length}:${hashBytes(png)}`;
      const hit = opts.masks.get(key);
      if (hit) return hit;
      const mask = decodeAlphaMask(png);
      opts.masks.set(key, mask);
      return mask;
    };
    return prepareFromDisk(doc, dir, { decode, signal: deadlineSignal(opts.prepareSeconds, STOPPED), cache: opts.cache }).prepared;
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

async function runScript(prepared: PreparedCharacter, scriptJson: unknown, frames: number): Promise<CaseResult> {
  const script = parsePerformance(scriptJson, prepared.doc);
  const sim = await startCharacter(prepared);
  try {
    sim.reset();
    for (let f = 0; f < frames; f++) {
      applyScript(sim, script, f);
      if (f === 0) sim.reset(true);
      else sim.step();
      const bad = nonFinite(sim);
      if (bad) return { outcome: 'non-finite-trace', detail: `frame ${f}: ${bad}` };
    }
  } finally {
    sim.destroy();
  }
  return { outcome: 'ran-finite', detail: '' };
}

async function runTake(prepared: PreparedCharacter, take: Take, frames: number): Promise<CaseResult> {
  const replay = await TakeReplay.create(prepared, take);
  try {
    for (let f = 0; f < frames && replay.next(); f++) {
      const bad = nonFinite(replay.sim);
      if (bad) return { outcome: 'non-finite-trace', detail: `frame ${f}: ${bad}` };
    }
  } finally {
    replay.destroy();
  }
  return { outcome: 'ran-finite', detail: '' };
}

export async function runCase(c: MutatedCase, opts: RunOptions): Promise<CaseResult> {
  try {
    if (c.target === 'character' || c.target === 'script') {
      const prepared = prepareFromFiles(c, c.files.character, opts);
      let scriptJson: unknown;
      try {
        scriptJson = JSON.parse(c.files.script);
      } catch (e) {
        throw new ValidationError('Performance script', [{ path: '(root)', message: `not valid JSON: ${(e as Error).message}` }]);
      }
      return await runScript(prepared, scriptJson, opts.frames);
    }
    const prepared = prepareFromFiles(c, c.files.character, opts);
    const take = c.target === 'take' ? parseTakeJson(c.files.take!) : decodeShare(c.files.link!);
    return await runTake(prepared, take, opts.frames);
  } catch (e) {
    return classify(e);
  }
}
