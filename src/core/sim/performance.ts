/**
 * Performance scripts: what the performer's hands do, as keyed tracks per control handle.
 *   {"fps": 24, "duration": 3, "tracks": [{"handle": "<control id>", "keys": [[t_seconds, x, y], ...]}]}
 * Positions are linear between keys and held after the last key (and before the first).
 * `name` and `description` are free text; `duration` (seconds) is the script's length when it
 * should run on after its last key (default: the last key's time).
 */
import { Checker, aKind } from '../format/check';
import type { CharacterDocument } from '../format/types';
import { LIMITS, coordinateBound, quote } from '../format/limits';
import { MAX_STAGE_SIDE } from '../format/validate';

/** Longest script, seconds (an hour): key times beyond this are mistakes. */
export const MAX_SCRIPT_SECONDS = 3600;

export interface PerformanceTrack {
  handle: string;
  keys: [number, number, number][];
}

export interface PerformanceScript {
  /** The rate the script was written for (24 when it says none). */
  fps: number;
  /** True when the script's own `fps` key gave `fps` (the simulate CLI then runs at it). */
  fpsGiven?: boolean;
  /** Seconds the script lasts, when it says (else its last key). */
  duration?: number;
  tracks: PerformanceTrack[];
}

export function parsePerformance(input: unknown, doc?: CharacterDocument): PerformanceScript {
  const c = new Checker();
  const out: PerformanceScript = { fps: 24, tracks: [] };
  if (c.isObject(input, '')) {
    c.noUnknownKeys(input, '', ['fps', 'tracks', 'name', 'description', 'duration']);
    const fps = c.number(input, 'fps', '', { optional: true, min: 1, max: 240 });
    out.fps = fps ?? 24;
    if (fps !== undefined) out.fpsGiven = true;
    const duration = c.number(input, 'duration', '', { optional: true, min: 0, max: MAX_SCRIPT_SECONDS });
    if (duration !== undefined) out.duration = duration;
    c.string(input, 'name', '', { optional: true });
    c.string(input, 'description', '', { optional: true, maxChars: 10 * LIMITS.idChars });
    // Key positions lie in the character's coordinate box (the largest stage's without a character).
    const bound = coordinateBound(doc ? doc.size : [MAX_STAGE_SIDE, MAX_STAGE_SIDE]);
    const handleById = new Map(doc?.handles.map((h) => [h.id, h]));
    if (c.list(input.tracks, 'tracks', LIMITS.tracks, 'tracks')) {
      input.tracks.forEach((t, i) => {
        const p = `tracks[${i}]`;
        if (!c.isObject(t, p)) return;
        c.noUnknownKeys(t, p, ['handle', 'keys']);
        const handle = c.string(t, 'handle', p, { nonEmpty: true });
        if (handle !== undefined && doc) {
          const h = handleById.get(handle);
          if (!h) c.fail(`${p}.handle`, `no handle "${handle}" in character ${quote(doc.name)}`);
          else if (h.kind !== 'control') c.fail(`${p}.handle`, `handle "${handle}" is ${aKind(h.kind)} handle; a track drives a control handle`);
        }
        const keys: [number, number, number][] = [];
        if (c.list(t.keys, `${p}.keys`, LIMITS.keysPerTrack, 'keys')) {
          if (t.keys.length === 0) c.fail(`${p}.keys`, 'expected at least one key [t, x, y]');
          t.keys.forEach((k, j) => {
            const kp = `${p}.keys[${j}]`;
            if (!Array.isArray(k) || k.length !== 3) return c.fail(kp, 'expected [t_seconds, x, y]');
            const tt = c.numberValue(k[0], `${kp}[0]`, { min: 0, max: MAX_SCRIPT_SECONDS });
            const x = c.numberValue(k[1], `${kp}[1]`, { min: -bound, max: bound });
            const y = c.numberValue(k[2], `${kp}[2]`, { min: -bound, max: bound });
            if (tt === undefined || x === undefined || y === undefined) return;
            if (keys.length > 0 && tt < keys[keys.length - 1][0]) return c.fail(`${kp}[0]`, `key times must not decrease (${tt} after ${keys[keys.length - 1][0]})`);
            keys.push([tt, x, y]);
          });
        }
        if (handle !== undefined) out.tracks.push({ handle, keys });
      });
    }
  }
  c.throwIfAny('Performance script');
  return out;
}

/** Position of a track at time t (seconds). */
export function sampleTrack(track: PerformanceTrack, t: number, out: [number, number] = [0, 0]): [number, number] {
  const k = track.keys;
  if (t <= k[0][0]) { out[0] = k[0][1]; out[1] = k[0][2]; return out; }
  const last = k[k.length - 1];
  if (t >= last[0]) { out[0] = last[1]; out[1] = last[2]; return out; }
  // Binary search for the segment [k[lo], k[lo+1]] containing t.
  let lo = 0, hi = k.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (k[mid][0] <= t) lo = mid; else hi = mid;
  }
  const a = k[lo], b = k[hi];
  const span = b[0] - a[0];
  const u = span > 0 ? (t - a[0]) / span : 1;
  out[0] = a[1] + (b[1] - a[1]) * u;
  out[1] = a[2] + (b[2] - a[2]) * u;
  return out;
}

/** Seconds covered by the script: its `duration`, else its last key. */
export function scriptDuration(script: PerformanceScript): number {
  if (script.duration !== undefined) return script.duration;
  let d = 0;
  for (const t of script.tracks) d = Math.max(d, t.keys[t.keys.length - 1][0]);
  return d;
}

/** The frame count a script gives at `fps` (default its own). */
export function scriptFrames(script: PerformanceScript, fps = script.fps): number {
  return Math.max(1, Math.round(scriptDuration(script) * fps));
}
