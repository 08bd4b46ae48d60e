/**
 * Replay: a take back into frames, deterministically. One function (`TakeReplay`) serves the
 * live player, offline export, the CLI and the tests, so they all apply the physics inputs in
 * the same order:
 *   frame 0:  nothing held -> the frame's held controls set -> reset(keepInputs) (rigs at rest)
 *   frame f:  releases recorded for f (set at the release point, let go) -> controls held at
 *             f-1 but not at f let go -> held controls set -> step.
 * A fresh Simulation and RigSystem per replay: the same take gives the same frames bit for bit.
 */
import type { CharacterDocument } from '../format/types';
import type { LayerGeometry, PreparedCharacter } from '../sim/prepare';
import { assembleCharacter } from '../sim/prepare';
import { Simulation, type SecondaryMotion } from '../sim/simulation';
import { createSecondaryMotion } from '../rigs/index';
import { hashBytes } from '../util/hash';
import { SwapState } from '../sim/swaps';
import type { Take, TakeTrack } from './types';
import { takeDocument } from './validate';

/** The prepared character with a take's physics inputs (geometry is reused: it depends on layers and handles only). */
export function preparedForTake(prepared: PreparedCharacter, take: Take): PreparedCharacter {
  const doc = takeDocument(take, prepared.doc);
  const geometries = new Map<string, LayerGeometry>(prepared.layers.map((l) => [l.def.id, l.geometry]));
  return assembleCharacter(doc, geometries);
}

export interface ReplayOptions {
  /** Builds the secondary motion (default: the rig system on the take's backend). */
  secondary?: (prepared: PreparedCharacter) => Promise<SecondaryMotion | null>;
  /** Drop the document background (the exporter paints its own). */
  transparent?: boolean;
}

/** Applies the inputs of frame `f` (f >= 1) before its step; `held` is the set held at f-1 (updated). */
export function applyTakeInputs(sim: Simulation, take: TakeTrack, f: number, held: Set<number>, releaseFrom = 0): number {
  const ids = take.controls;
  let r = releaseFrom;
  const rel = take.releases;
  while (r < rel.length && rel[r][0] < f) r++;
  for (; r < rel.length && rel[r][0] === f; r++) {
    const [, ci, x, y] = rel[r];
    sim.setControl(ids[ci], x, y);
    sim.releaseControl(ids[ci]);
    held.delete(ci);
  }
  const now = take.frames[f];
  const still = new Set(now.map((h) => h[0]));
  for (const ci of held) if (!still.has(ci)) sim.releaseControl(ids[ci]);
  held.clear();
  for (const [ci, x, y] of now) {
    sim.setControl(ids[ci], x, y);
    held.add(ci);
  }
  return r;
}

/** Steps a Simulation through a take, one frame per `next()`. */
export class TakeReplay {
  /** Frame the simulation shows; -1 before the first `next()`. */
  frame = -1;
  private held = new Set<number>();
  private releaseIndex = 0;
  /** Which artwork each layer shows (the take's trigger edges, applied before each frame). */
  readonly swaps: SwapState;
  private triggerIndex = 0;

  private constructor(readonly take: Take, readonly sim: Simulation) {
    this.swaps = new SwapState(sim.character.doc.triggers ?? []);
  }

  static async create(prepared: PreparedCharacter, take: Take, options: ReplayOptions = {}): Promise<TakeReplay> {
    const p = preparedForTake(prepared, take);
    if (options.transparent) delete (p.doc as CharacterDocument).background;
    const secondary = await (options.secondary ?? ((pc) => createSecondaryMotion(pc, { backend: take.backend })))(p);
    return new TakeReplay(take, new Simulation(p, { secondary }));
  }

  get frameCount(): number {
    return this.take.frames.length;
  }

  /** Advances to the next frame; false (and no change) past the last one. */
  next(): boolean {
    const f = this.frame + 1;
    if (f >= this.take.frames.length) return false;
    const sim = this.sim;
    if (f === 0) {
      sim.reset();
      this.held.clear();
      this.releaseIndex = 0;
      for (const [ci, x, y] of this.take.frames[0]) {
        sim.setControl(this.take.controls[ci], x, y);
        this.held.add(ci);
      }
      sim.reset(true);
      this.swaps.reset();
      this.triggerIndex = 0;
    } else {
      this.releaseIndex = applyTakeInputs(sim, this.take, f, this.held, this.releaseIndex);
      sim.step();
    }
    const events = this.take.triggers ?? [];
    for (; this.triggerIndex < events.length && events[this.triggerIndex][0] <= f; this.triggerIndex++) this.swaps.edge(events[this.triggerIndex][1], events[this.triggerIndex][2]);
    this.frame = f;
    return true;
  }

  /** Runs from the start to frame `f` (a replay only goes forwards). */
  seek(f: number): void {
    if (f < this.frame) this.frame = -1;
    while (this.frame < f && this.next()) {}
  }

  destroy(): void {
    this.sim.destroy();
  }
}

function bytesOf(a: Float64Array): Uint8Array {
  return new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
}

/** Hash of everything a frame draws: final handle poses, every layer's final vertices, particles. */
export function frameHash(sim: Simulation): string {
  const parts: Float64Array[] = [sim.final, ...sim.character.doc.layers.map((l) => sim.layerVertices(l.id))];
  const ps = sim.particles();
  if (ps.length) parts.push(Float64Array.from(ps.flat()));
  const all = new Float64Array(parts.reduce((n, p) => n + p.length, 0));
  let o = 0;
  for (const p of parts) {
    all.set(p, o);
    o += p.length;
  }
  return hashBytes(bytesOf(all));
}

/** Hash of the primary motion alone (the primary pose of every handle). */
export function primaryHash(sim: Simulation): string {
  return hashBytes(bytesOf(sim.primary));
}

/** Replays a whole take and returns per-frame hashes of the drawn state and of the primary motion. */
export async function replayHashes(prepared: PreparedCharacter, take: Take, options: ReplayOptions = {}): Promise<{ frames: string[]; primary: string[] }> {
  const r = await TakeReplay.create(prepared, take, options);
  const frames: string[] = [];
  const primary: string[] = [];
  try {
    while (r.next()) {
      frames.push(frameHash(r.sim));
      primary.push(primaryHash(r.sim));
    }
  } finally {
    r.destroy();
  }
  return { frames, primary };
}
