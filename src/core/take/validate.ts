/**
 * Take validation (docs/takes.md). `parseTake` checks the file on its own and reports every
 * problem with its JSON path; `takeDocument` checks it against the character it is replayed on
 * (controls exist, rigs name real handles, parameters in range) and returns the document the
 * replay simulates: the character with the take's physics inputs. Nothing half-loads.
 */
import { Checker, ValidationError, describe, aKind, type Problem } from '../format/check';
import { parseCharacter, MAX_STAGE_SIDE, MAX_SUBSTEPS } from '../format/validate';
import { FORMAT_ID, FORMAT_VERSION, type CharacterDocument } from '../format/types';
import { LIMITS, coordinateBound } from '../format/limits';
import { documentHash as documentHashOf, shapeHash } from './identity';
import { MAX_TAKE_CONTROLS, MAX_TAKE_FRAMES, MAX_TAKE_PASSES, MAX_TAKE_TRIGGER_EVENTS, TAKE_FORMAT_ID, TAKE_FORMAT_VERSION, type HeldInput, type Take, type TakePass, type TakeTrack, type TriggerEvent } from './types';
import { combinePasses } from './passes';

const HASH = /^[0-9a-f]{16}$/;
const COORD_LIMIT = 1e6;
const TAKE_KEYS = ['format', 'version', 'name', 'created', 'fps', 'seed', 'backend', 'substeps', 'character', 'rigs', 'groups', 'forces', 'emitters', 'controls', 'frames', 'releases', 'trim', 'triggers', 'document', 'passes'];

export function parseTakeJson(text: string): Take {
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (e) {
    throw new ValidationError('Take', [{ path: '(root)', message: `not valid JSON: ${(e as Error).message}` }]);
  }
  return parseTake(json);
}

export function parseTake(input: unknown): Take {
  const c = new Checker();
  const take = checkTake(input, c);
  c.throwIfAny('Take');
  if (!take) throw new ValidationError('Take', c.problems);
  return take;
}

function checkTake(input: unknown, c: Checker): Take | undefined {
  if (!c.isObject(input, '')) return undefined;
  c.noUnknownKeys(input, '', TAKE_KEYS);
  if (input.format !== TAKE_FORMAT_ID) c.fail('format', `expected "${TAKE_FORMAT_ID}", got ${describe(input.format)}`);
  const version = c.number(input, 'version', '', { integer: true, min: 1 });
  if (version !== undefined && version > TAKE_FORMAT_VERSION) c.fail('version', `this app reads take versions up to ${TAKE_FORMAT_VERSION}; the take is version ${version} (made by a newer app)`);
  const name = c.string(input, 'name', '', { optional: true }) ?? 'Take';
  if (name.length > 200) c.fail('name', `expected at most 200 characters, got ${name.length}`);
  const created = c.string(input, 'created', '', { optional: true }) ?? '';
  if (created && Number.isNaN(Date.parse(created))) c.fail('created', `expected an ISO 8601 date, got ${describe(created)}`);
  const fps = c.oneOf(input, 'fps', '', [24, 30, 60, 120] as const);
  const seed = c.number(input, 'seed', '', { integer: true, min: 0, max: 2 ** 32 - 1 });
  const backend = c.oneOf(input, 'backend', '', ['planck', 'box2d3'] as const);
  const substeps = c.number(input, 'substeps', '', { integer: true, min: 1, max: MAX_SUBSTEPS });

  let character: Take['character'] | undefined;
  if (c.isObject(input.character, 'character')) {
    const o = input.character;
    c.noUnknownKeys(o, 'character', ['name', 'version', 'hash', 'shape']);
    const cn = c.string(o, 'name', 'character');
    const cv = c.number(o, 'version', 'character', { integer: true, min: 1 });
    const ch = c.string(o, 'hash', 'character');
    const cs = c.string(o, 'shape', 'character');
    if (ch !== undefined && !HASH.test(ch)) c.fail('character.hash', 'expected 16 lowercase hex digits');
    if (cs !== undefined && !HASH.test(cs)) c.fail('character.shape', 'expected 16 lowercase hex digits');
    if (cn !== undefined && cv !== undefined && ch !== undefined && cs !== undefined) character = { name: cn, version: cv, hash: ch, shape: cs };
  }

  // Physics inputs: their structure here; against real handles in takeDocument. Forces and
  // emitters need no handles, so the character validator checks them fully now.
  const rigs = input.rigs === undefined ? [] : input.rigs;
  if (c.list(rigs, 'rigs', LIMITS.rigs, 'rigs')) {
    rigs.forEach((r, i) => {
      if (!c.isObject(r, `rigs[${i}]`)) return;
      c.string(r, 'id', `rigs[${i}]`, { nonEmpty: true });
      c.oneOf(r, 'type', `rigs[${i}]`, ['follow', 'rest', 'collision'] as const);
      c.isObject(r.params, `rigs[${i}].params`);
    });
  }
  const groups = input.groups === undefined ? [] : input.groups;
  if (c.list(groups, 'groups', LIMITS.groups, 'groups')) groups.forEach((g, i) => c.isObject(g, `groups[${i}]`));
  const physics = checkFreePhysics(input.forces, input.emitters, c);

  const { controls, frames, releases } = checkTrack(input, '', c);
  const passes = checkPasses(input.passes, { controls, frames, releases }, c);

  let trim: [number, number] = [0, frames.length];
  if (input.trim !== undefined) {
    const t = c.vec2(input.trim, 'trim');
    if (t) {
      if (!Number.isInteger(t[0]) || !Number.isInteger(t[1]) || t[0] < 0 || t[1] > frames.length || t[0] >= t[1]) {
        c.fail('trim', `expected whole frames [start, end) with 0 <= start < end <= ${frames.length}, got [${t.join(', ')}]`);
      } else trim = t;
    }
  }

  const triggers = input.triggers === undefined ? undefined : checkTriggerEvents(input.triggers, frames.length, c);

  let document: CharacterDocument | undefined;
  if (input.document !== undefined) {
    try {
      document = parseCharacter(input.document);
    } catch (e) {
      if (!(e instanceof ValidationError)) throw e;
      for (const p of e.problems) c.fail(p.path === '(root)' ? 'document' : `document.${p.path}`, p.message);
    }
    if (document && character && shapeHash(document) !== character.shape) {
      c.fail('document', `the embedded character does not match character.shape (${character.shape}): it is not the character this take was recorded on`);
    }
  }

  if (!fps || seed === undefined || !backend || substeps === undefined || !character || !Array.isArray(rigs) || !Array.isArray(groups) || !physics) return undefined;
  return {
    format: TAKE_FORMAT_ID,
    version: TAKE_FORMAT_VERSION,
    name,
    created,
    fps,
    seed,
    backend,
    substeps,
    character,
    rigs: rigs as Take['rigs'],
    groups: groups as Take['groups'],
    forces: physics.forces,
    emitters: physics.emitters,
    controls,
    frames,
    releases,
    trim,
    ...(triggers ? { triggers } : {}),
    ...(document ? { document } : {}),
    ...(passes ? { passes } : {}),
  };
}

/** A track (`controls`, `frames`, `releases`) at `at` (a JSON path prefix: '' or `passes[1].`). */
function checkTrack(input: Record<string, unknown>, at: string, c: Checker): TakeTrack {
  const controls: string[] = [];
  if (c.isArray(input.controls, `${at}controls`)) {
    if (input.controls.length > MAX_TAKE_CONTROLS) c.fail(`${at}controls`, `expected at most ${MAX_TAKE_CONTROLS} control handles, got ${input.controls.length}`);
    input.controls.forEach((id, i) => {
      if (typeof id !== 'string' || id.length === 0) return c.fail(`${at}controls[${i}]`, `expected a handle id, got ${describe(id)}`);
      if (controls.includes(id)) return c.fail(`${at}controls[${i}]`, `handle "${id}" is listed twice`);
      controls.push(id);
    });
  }

  const frames: HeldInput[][] = [];
  if (c.isArray(input.frames, `${at}frames`)) {
    if (input.frames.length === 0) c.fail(`${at}frames`, 'expected at least one frame');
    if (input.frames.length > MAX_TAKE_FRAMES) c.fail(`${at}frames`, `expected at most ${MAX_TAKE_FRAMES} frames (10 minutes at 60 FPS), got ${input.frames.length}`);
    else
      input.frames.forEach((f, i) => {
        const p = `${at}frames[${i}]`;
        if (!c.isArray(f, p)) return;
        const held: HeldInput[] = [];
        const seen = new Set<number>();
        f.forEach((h, j) => {
          const v = checkInput(h, `${p}[${j}]`, controls.length, c, 3);
          if (!v) return;
          if (seen.has(v[0])) return c.fail(`${p}[${j}][0]`, `control ${v[0]} ("${controls[v[0]]}") is held twice in one frame`);
          seen.add(v[0]);
          held.push([v[0], v[1], v[2]]);
        });
        frames.push(held);
      });
  }

  const releases: Take['releases'] = [];
  if (input.releases !== undefined && c.isArray(input.releases, `${at}releases`)) {
    let last = 0;
    input.releases.forEach((r, i) => {
      const p = `${at}releases[${i}]`;
      if (!Array.isArray(r) || r.length !== 4) return c.fail(p, 'expected [frame, control index, x, y]');
      const f = c.numberValue(r[0], `${p}[0]`, { integer: true, min: 1, max: Math.max(1, frames.length - 1) });
      const v = checkInput(r.slice(1), p, controls.length, c, 3, 1);
      if (f === undefined || !v) return;
      if (f < last) return c.fail(`${p}[0]`, `releases must be in frame order (${f} after ${last})`);
      last = f;
      releases.push([f, v[0], v[1], v[2]]);
    });
  }

  return { controls, frames, releases };
}

/**
 * Layered takes: every pass is a track like the take's own, and the take's track must be their
 * combination (nothing edited by hand out of step).
 */
function checkPasses(raw: unknown, track: TakeTrack, c: Checker): TakePass[] | undefined {
  if (raw === undefined || !c.isArray(raw, 'passes')) return undefined;
  if (raw.length === 0) c.fail('passes', 'expected at least one pass (or no `passes` field)');
  if (raw.length > MAX_TAKE_PASSES) {
    c.fail('passes', `expected at most ${MAX_TAKE_PASSES} passes, got ${raw.length}`);
    return undefined;
  }
  const before = c.problems.length;
  const passes: TakePass[] = [];
  raw.forEach((p, i) => {
    const at = `passes[${i}]`;
    if (!c.isObject(p, at)) return;
    c.noUnknownKeys(p, at, ['name', 'muted', 'solo', 'controls', 'frames', 'releases']);
    const name = c.string(p, 'name', at, { optional: true }) ?? `Pass ${i + 1}`;
    if (name.length > 200) c.fail(`${at}.name`, `expected at most 200 characters, got ${name.length}`);
    const flags: Pick<TakePass, 'muted' | 'solo'> = {};
    for (const k of ['muted', 'solo'] as const) {
      if (p[k] === undefined) continue;
      if (typeof p[k] !== 'boolean') c.fail(`${at}.${k}`, `expected true or false, got ${describe(p[k])}`);
      else if (p[k]) flags[k] = true;
    }
    passes.push({ name, ...flags, ...checkTrack(p, `${at}.`, c) });
  });
  if (c.problems.length > before || passes.length === 0) return undefined;
  if (JSON.stringify(combinePasses(passes)) !== JSON.stringify(track)) {
    c.fail('passes', 'the take\'s controls, frames and releases are not the combination of its passes (edited out of step?)');
    return undefined;
  }
  return passes;
}

/** [frame, trigger id, "down" | "up"], in frame order, within the take's frames. */
function checkTriggerEvents(value: unknown, frameCount: number, c: Checker): TriggerEvent[] {
  if (!c.list(value, 'triggers', MAX_TAKE_TRIGGER_EVENTS, 'trigger events')) return [];
  const out: TriggerEvent[] = [];
  let last = 0;
  value.forEach((r, i) => {
    const p = `triggers[${i}]`;
    if (!Array.isArray(r) || r.length !== 3) return c.fail(p, 'expected [frame, trigger id, "down" or "up"]');
    const f = c.numberValue(r[0], `${p}[0]`, { integer: true, min: 0, max: Math.max(0, frameCount - 1) });
    const id: unknown = r[1];
    if (typeof id !== 'string' || id.length === 0 || id.length > LIMITS.idChars) c.fail(`${p}[1]`, `expected a trigger id (1 to ${LIMITS.idChars} characters), got ${describe(id)}`);
    if (r[2] !== 'down' && r[2] !== 'up') c.fail(`${p}[2]`, `expected "down" or "up", got ${describe(r[2])}`);
    if (f === undefined || typeof id !== 'string' || (r[2] !== 'down' && r[2] !== 'up')) return;
    if (f < last) return c.fail(`${p}[0]`, `trigger events must be in frame order (${f} after ${last})`);
    last = f;
    out.push([f, id, r[2]]);
  });
  return out;
}

/** [control index, x, y] (from `at` in `raw`). */
function checkInput(raw: unknown, p: string, controlCount: number, c: Checker, len: number, pathOffset = 0): HeldInput | undefined {
  if (!Array.isArray(raw) || raw.length !== len) {
    c.fail(p, 'expected [control index, x, y]');
    return undefined;
  }
  const i = c.numberValue(raw[0], `${p}[${pathOffset}]`, { integer: true, min: 0 });
  if (i !== undefined && i >= controlCount) {
    c.fail(`${p}[${pathOffset}]`, `no control ${i}: the take lists ${controlCount} control${controlCount === 1 ? '' : 's'}`);
    return undefined;
  }
  const x = c.numberValue(raw[1], `${p}[${pathOffset + 1}]`, { min: -COORD_LIMIT, max: COORD_LIMIT });
  const y = c.numberValue(raw[2], `${p}[${pathOffset + 2}]`, { min: -COORD_LIMIT, max: COORD_LIMIT });
  return i === undefined || x === undefined || y === undefined ? undefined : [i, x, y];
}

/** Forces and emitters through the character validator, on a one-layer stand-in document. */
function checkFreePhysics(forces: unknown, emitters: unknown, c: Checker): { forces: Take['forces']; emitters: Take['emitters'] } | undefined {
  const standIn = {
    format: FORMAT_ID,
    version: FORMAT_VERSION,
    // The largest stage: coordinates are bounded against the real character in takeDocument.
    size: [MAX_STAGE_SIDE, MAX_STAGE_SIDE],
    layers: [{ id: 'l', image: 'l.png', x: 0, y: 0, parent: null, order: 0 }],
    handles: [],
    ...(forces !== undefined ? { forces } : {}),
    ...(emitters !== undefined ? { emitters } : {}),
  };
  try {
    const d = parseCharacter(standIn);
    return { forces: d.forces, emitters: d.emitters };
  } catch (e) {
    if (!(e instanceof ValidationError)) throw e;
    for (const p of e.problems) c.fail(p.path, p.message);
    return undefined;
  }
}

/** How a take relates to a character document. */
export interface TakeMatch {
  /** The very document the take was recorded on. */
  exact: boolean;
  /** Same size, layers and handles: the primary motion replays as recorded. */
  shape: boolean;
}

export function matchTake(take: Take, doc: CharacterDocument): TakeMatch {
  return { exact: take.character.hash === documentHashOf(doc), shape: take.character.shape === shapeHash(doc) };
}

/**
 * The document a take replays on: `doc` with the take's rigs, groups, forces, emitters and
 * simulation settings, checked as a whole. Problems keep the take's paths (`rigs[0].handles[2]`,
 * `fps`, `controls[1]`).
 */
export function takeDocument(take: Take, doc: CharacterDocument): CharacterDocument {
  const problems: Problem[] = [];
  // Held positions lie in the character's coordinate box, like its handles (docs/character-format.md, "Limits").
  const bound = coordinateBound(doc.size);
  const outside = (x: number, y: number) => Math.abs(x) > bound || Math.abs(y) > bound;
  let far = 0;
  take.frames.forEach((f, i) => f.forEach((h, j) => {
    if (outside(h[1], h[2]) && far++ < 20) problems.push({ path: `frames[${i}][${j}]`, message: `position [${h[1]}, ${h[2]}] is outside the character's coordinate box (±${bound} px)` });
  }));
  take.releases.forEach((r, i) => {
    if (outside(r[2], r[3]) && far++ < 20) problems.push({ path: `releases[${i}]`, message: `position [${r[2]}, ${r[3]}] is outside the character's coordinate box (±${bound} px)` });
  });
  take.controls.forEach((id, i) => {
    const h = doc.handles.find((x) => x.id === id);
    if (!h) problems.push({ path: `controls[${i}]`, message: `no handle "${id}" in character "${doc.name}"` });
    else if (h.kind !== 'control') problems.push({ path: `controls[${i}]`, message: `handle "${id}" is ${aKind(h.kind)} handle; a take moves control handles` });
  });
  take.passes?.forEach((p, i) => p.controls.forEach((id, j) => {
    const h = doc.handles.find((x) => x.id === id);
    if (!h || h.kind !== 'control') problems.push({ path: `passes[${i}].controls[${j}]`, message: `no control handle "${id}" in character "${doc.name}"` });
  }));
  const triggerIds = new Set((doc.triggers ?? []).map((t) => t.id));
  let unknown = 0;
  (take.triggers ?? []).forEach((e, i) => {
    if (!triggerIds.has(e[1]) && unknown++ < 20) problems.push({ path: `triggers[${i}][1]`, message: `no trigger "${e[1]}" in character "${doc.name}"` });
  });
  let merged: CharacterDocument | undefined;
  try {
    merged = parseCharacter({
      ...doc,
      rigs: take.rigs,
      groups: take.groups,
      forces: take.forces,
      emitters: take.emitters,
      simulation: { fps: take.fps, substeps: take.substeps, seed: take.seed, backend: take.backend },
    });
  } catch (e) {
    if (!(e instanceof ValidationError)) throw e;
    for (const p of e.problems) {
      const m = /^simulation\.(\w+)/.exec(p.path);
      problems.push({ path: m ? m[1] : /^(rigs|groups|forces|emitters)\b/.test(p.path) ? p.path : `(character) ${p.path}`, message: p.message });
    }
  }
  if (problems.length > 0 || !merged) throw new ValidationError(`Take "${take.name}" on character "${doc.name}"`, problems);
  return merged;
}
