/**
 * Making takes: from a live Simulation (the performer's hands, frame by frame) or from a
 * performance script; and re-simulation (same performance, other physics inputs).
 */
import type { CharacterDocument, PhysicsBackendName } from '../format/types';
import type { Simulation } from '../sim/simulation';
import { sampleTrack, type PerformanceScript } from '../sim/performance';
import { characterRef } from './identity';
import { POSITION_QUANTUM, TAKE_FORMAT_ID, TAKE_FORMAT_VERSION, type HeldInput, type Take, type TakePass, type TakeTrack, type TriggerEvent } from './types';
import { applyTakeInputs } from './replay';
import type { SwapState, TriggerEdge } from '../sim/swaps';

const q = (v: number) => Math.round(v / POSITION_QUANTUM) * POSITION_QUANTUM + 0;

/** A take's physics inputs and identity, from the document it is recorded on. */
export function takeHeader(doc: CharacterDocument, name: string): Omit<Take, 'controls' | 'frames' | 'releases' | 'trim'> {
  const clone = <T>(v: T): T => JSON.parse(JSON.stringify(v)) as T;
  return {
    format: TAKE_FORMAT_ID,
    version: TAKE_FORMAT_VERSION,
    name,
    created: new Date().toISOString(),
    fps: doc.simulation.fps,
    seed: doc.simulation.seed,
    backend: doc.simulation.backend,
    substeps: doc.simulation.substeps,
    character: characterRef(doc),
    rigs: clone(doc.rigs),
    groups: clone(doc.groups),
    forces: clone(doc.forces),
    emitters: clone(doc.emitters),
  };
}

/**
 * Records what the performer does to a live Simulation. `start()` puts the character at rest
 * (every released control back at its rest place, held controls where they are held, rigs at
 * rest) so that the take starts from a state a replay can rebuild; then call `onStep()` after
 * every simulation step (Player.stepListeners). While recording, positions given to the
 * simulation are rounded to the take's 1/1000 px, so the replay sees exactly what the live
 * simulation saw; let-go points are caught too.
 *
 * With a `base` (the combined track of a take's other passes) it records a new pass: the base
 * plays back on the simulation frame by frame, every handle the performer touches is theirs from
 * then on (the base no longer drives it), and only the performer's handles are recorded
 * (`stopPass()`), so combining the pass with the base gives what was seen live.
 */
export class TakeRecorder {
  private controls: string[] = [];
  private index = new Map<string, number>();
  private frames: HeldInput[][] = [];
  private releases: Take['releases'] = [];
  private pending: [string, number, number][] = [];
  private header: Omit<Take, 'controls' | 'frames' | 'releases' | 'trim'>;
  private triggers: TriggerEvent[] = [];
  private swaps: SwapState | null = null;
  private readonly onEdge = (id: string, edge: TriggerEdge) => {
    if (!this.broken) this.triggers.push([this.frames.length, id, edge]);
  };
  /** Why recording stopped by itself (the simulation was reset or stepped by someone else). */
  broken: string | null = null;
  /** Handles the performer has touched (with a base, the base no longer drives them). */
  private claimed = new Set<string>();
  private baseHeld = new Set<number>();
  private baseRelease = 0;
  private applyingBase = false;

  constructor(readonly sim: Simulation, name = 'Take', private readonly base: TakeTrack | null = null) {
    this.header = takeHeader(sim.character.doc, name);
  }

  get frameCount(): number {
    return this.frames.length;
  }

  start(): void {
    const sim = this.sim;
    const held = sim.heldControls();
    sim.reset();
    const self = this;
    const proto = Object.getPrototypeOf(sim) as Simulation;
    // Instance overrides (removed by stop()): quantised positions, and let-go points.
    sim.setControl = function (id: string, x: number, y: number) {
      if (self.applyingBase) {
        if (self.claimed.has(id)) return;
      } else self.claimed.add(id);
      proto.setControl.call(sim, id, q(x), q(y));
    };
    sim.releaseControl = function (id: string) {
      if (self.applyingBase) {
        if (!self.claimed.has(id)) proto.releaseControl.call(sim, id);
        return;
      }
      self.claimed.add(id);
      if (sim.isDriven(id)) {
        const h = sim.heldControls().find((c) => c.id === id);
        if (h) self.pending.push([id, h.x, h.y]);
      }
      proto.releaseControl.call(sim, id);
    };
    this.claimed.clear();
    for (const h of held) sim.setControl(h.id, h.x, h.y);
    if (this.base) this.withBase(() => {
      this.baseHeld.clear();
      this.baseRelease = 0;
      for (const [ci, x, y] of this.base!.frames[0]) {
        sim.setControl(this.base!.controls[ci], x, y);
        this.baseHeld.add(ci);
      }
    });
    sim.reset(true);
    this.pending = [];
    this.frames = [this.capture()];
    this.applyBase(1);
  }

  private withBase(fn: () => void): void {
    this.applyingBase = true;
    try {
      fn();
    } finally {
      this.applyingBase = false;
    }
  }

  /** Sets the base's inputs for frame `f` (before the step that makes it), like a replay. */
  private applyBase(f: number): void {
    const base = this.base;
    if (!base) return;
    this.withBase(() => {
      if (f < base.frames.length) this.baseRelease = applyTakeInputs(this.sim, base, f, this.baseHeld, this.baseRelease);
      else if (f === base.frames.length) {
        for (const ci of this.baseHeld) this.sim.releaseControl(base.controls[ci]);
        this.baseHeld.clear();
      }
    });
  }

  /**
   * Records the triggers pressed on `swaps` (after `start()`): it is reset first (everything
   * off, as a replay starts), and each edge is stored at the frame it first shows in.
   */
  recordTriggers(swaps: SwapState): void {
    swaps.reset();
    this.swaps = swaps;
    swaps.listeners.add(this.onEdge);
  }

  private ci(id: string): number {
    let i = this.index.get(id);
    if (i === undefined) {
      i = this.controls.length;
      this.controls.push(id);
      this.index.set(id, i);
    }
    return i;
  }

  private capture(): HeldInput[] {
    const held = this.sim.heldControls();
    return (this.base ? held.filter((h) => this.claimed.has(h.id)) : held).map((h) => [this.ci(h.id), h.x, h.y] as HeldInput);
  }

  /** After each simulation step. */
  onStep(): void {
    if (this.broken) return;
    const f = this.frames.length;
    if (this.sim.frame !== f) {
      this.broken = `the simulation jumped to frame ${this.sim.frame} while frame ${f} was expected (reset during recording?)`;
      this.restore();
      return;
    }
    const prev = new Map(this.frames[f - 1].map((h) => [h[0], h]));
    for (const [id, x, y] of this.pending) {
      const i = this.ci(id);
      const last = prev.get(i);
      // A release exactly where it was last held needs no entry (replay lets go from there).
      if (!last || last[1] !== x || last[2] !== y) this.releases.push([f, i, x, y]);
    }
    this.pending = [];
    this.frames.push(this.capture());
    this.applyBase(f + 1);
  }

  private restore(): void {
    this.swaps?.listeners.delete(this.onEdge);
    delete (this.sim as Partial<Simulation>).setControl;
    delete (this.sim as Partial<Simulation>).releaseControl;
  }

  /** The recorded pass (with a base: the performer's handles alone). */
  stopPass(name: string): TakePass {
    const { controls, frames, releases } = this.stop();
    return { name, controls, frames, releases };
  }

  stop(): Take {
    this.restore();
    const frames = this.frames.map((f) => f.map((h) => [h[0], h[1], h[2]] as HeldInput));
    return { ...this.header, controls: [...this.controls], frames, releases: this.releases.map((r) => [...r] as [number, number, number, number]), trim: [0, frames.length], ...(this.triggers.length ? { triggers: this.triggers.map((e) => [...e] as TriggerEvent) } : {}) };
  }
}

/** A take from a performance script: every track held all the time, sampled at frame times. */
export function takeFromScript(doc: CharacterDocument, script: PerformanceScript, frames: number, name = 'Scripted take'): Take {
  const header = takeHeader(doc, name);
  const fps = header.fps;
  const controls = script.tracks.map((t) => t.handle);
  const p: [number, number] = [0, 0];
  const out: HeldInput[][] = [];
  for (let f = 0; f < frames; f++) {
    out.push(script.tracks.map((t, i) => {
      sampleTrack(t, f / fps, p);
      return [i, q(p[0]), q(p[1])] as HeldInput;
    }));
  }
  return { ...header, controls, frames: out, releases: [], trim: [0, frames] };
}

export interface Resimulation {
  rigs?: Take['rigs'];
  groups?: Take['groups'];
  forces?: Take['forces'];
  emitters?: Take['emitters'];
  backend?: PhysicsBackendName;
  seed?: number;
  substeps?: number;
}

/** The same performance with other physics inputs: replaying it gives new secondary motion on identical primary motion. */
export function resimulate(take: Take, changes: Resimulation): Take {
  const clone = JSON.parse(JSON.stringify(take)) as Take;
  for (const [k, v] of Object.entries(changes)) if (v !== undefined) (clone as unknown as Record<string, unknown>)[k] = JSON.parse(JSON.stringify(v));
  return clone;
}

/** Physics inputs of a document (e.g. after editing rig parameters), for `resimulate`. */
export function physicsOf(doc: CharacterDocument): Resimulation {
  return { rigs: doc.rigs, groups: doc.groups, forces: doc.forces, emitters: doc.emitters, backend: doc.simulation.backend, seed: doc.simulation.seed, substeps: doc.simulation.substeps };
}
