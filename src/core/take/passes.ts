/**
 * Layered takes (docs/takes.md, "Layered takes"): a take built up in passes, each pass recorded
 * while the earlier ones play back. A take's `controls`/`frames`/`releases` are always the
 * combination of its active passes, so replay, re-simulation and export read one track list.
 *
 * Combination, per control handle: from the first frame a pass touches a handle (holds it, or
 * lets it go at a point), that handle comes from that pass; before it, and for every handle the
 * pass never touches, from the earlier passes. So the combined take is what the performer saw
 * while recording the pass. Active passes: the soloed ones if any pass is soloed, else the ones
 * not muted. Pure and deterministic: the same passes give the same combined take, byte for byte.
 */
import type { HeldInput, Take, TakePass, TakeTrack } from './types';

/** A take's passes; a take recorded in one go (no `passes`) is one pass. */
export function passesOf(take: Take): TakePass[] {
  return take.passes ?? [{ name: 'Pass 1', controls: take.controls, frames: take.frames, releases: take.releases }];
}

/** Which passes take part in the combination. */
export function activePasses(passes: readonly TakePass[]): boolean[] {
  const solo = passes.some((p) => p.solo);
  return passes.map((p) => (solo ? !!p.solo : !p.muted));
}

/** First frame each control of a pass is touched (held or let go at a point). */
function firstTouch(pass: TakePass): number[] {
  const first = pass.controls.map(() => Infinity);
  pass.frames.forEach((f, i) => {
    for (const h of f) if (i < first[h[0]]) first[h[0]] = i;
  });
  for (const r of pass.releases) if (r[0] < first[r[1]]) first[r[1]] = r[0];
  return first;
}

/** The one track list replay and export read. */
export function combinePasses(passes: readonly TakePass[]): TakeTrack {
  const on = activePasses(passes);
  const used = passes.filter((_, i) => on[i]);
  const length = Math.max(1, ...(used.length ? used : passes).map((p) => p.frames.length));
  const controls: string[] = [];
  const index = new Map<string, number>();
  // Per combined control: which passes (in order) take it over, from which frame.
  const owners: { pass: number; local: number; from: number }[][] = [];
  passes.forEach((p, pi) => {
    if (!on[pi]) return;
    const first = firstTouch(p);
    p.controls.forEach((id, local) => {
      if (first[local] === Infinity) return;
      let ci = index.get(id);
      if (ci === undefined) {
        ci = controls.length;
        controls.push(id);
        index.set(id, ci);
        owners.push([]);
      }
      owners[ci].push({ pass: pi, local, from: first[local] });
    });
  });
  const ownerAt = (ci: number, f: number) => {
    let o: { pass: number; local: number } | null = null;
    for (const w of owners[ci]) if (w.from <= f) o = w;
    return o;
  };
  const frames: HeldInput[][] = [];
  for (let f = 0; f < length; f++) {
    const held: HeldInput[] = [];
    for (let ci = 0; ci < controls.length; ci++) {
      const o = ownerAt(ci, f);
      const row = o && passes[o.pass].frames[f];
      const h = row?.find((x) => x[0] === o!.local);
      if (h) held.push([ci, h[1], h[2]]);
    }
    frames.push(held);
  }
  const releases: Take['releases'] = [];
  passes.forEach((p, pi) => {
    if (!on[pi]) return;
    for (const [f, local, x, y] of p.releases) {
      const ci = index.get(p.controls[local])!;
      if (ownerAt(ci, f)?.pass === pi) releases.push([f, ci, x, y]);
    }
  });
  releases.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  return { controls, frames, releases };
}

/** `take` with these passes: the combined track recomputed, the trim kept where it still fits. */
export function withPasses(take: Take, passes: TakePass[]): Take {
  if (passes.length === 0) throw new Error('a take keeps at least one pass (delete the take instead)');
  const track = combinePasses(passes);
  const n = track.frames.length;
  const whole = take.trim[0] === 0 && take.trim[1] === take.frames.length;
  const s = Math.min(take.trim[0], n - 1);
  const trim: [number, number] = whole ? [0, n] : [s, Math.max(s + 1, Math.min(take.trim[1], n))];
  return { ...take, ...track, passes, trim };
}

/** The passes to play back under a new pass recorded in place of pass `replacing` (or after the last). */
export function basePasses(take: Take, replacing?: number): TakePass[] {
  return passesOf(take).filter((_, i) => i !== replacing);
}

/** Adds `pass` (at the end, or in place of pass `replacing`). */
export function addPass(take: Take, pass: TakePass, replacing?: number): Take {
  const ps = [...passesOf(take)];
  if (replacing === undefined) ps.push(pass);
  else ps[replacing] = { ...pass, name: ps[replacing].name };
  return withPasses(take, ps);
}

export function removePass(take: Take, i: number): Take {
  return withPasses(take, passesOf(take).filter((_, j) => j !== i));
}

/** Mute or solo a pass (`value` false clears it). */
export function setPassFlag(take: Take, i: number, flag: 'muted' | 'solo', value: boolean): Take {
  return withPasses(
    take,
    passesOf(take).map((p, j) => {
      if (j !== i) return p;
      const { [flag]: _, ...rest } = p;
      return value ? { ...rest, [flag]: true } : rest;
    }),
  );
}
