/**
 * The live loop: pointer input -> Simulation (fixed animation step, 24 FPS by default) -> Stage.
 * The simulation advances in whole frames of 1/fps seconds however fast the display refreshes;
 * the stage redraws on every display frame, interpolating the layers (and particles, by id)
 * between the last two simulation frames by the time left over, so a 24 FPS performance moves
 * smoothly on a 60 or 120 Hz display (no extra physics: takes and export see whole frames only). Each pointer (mouse, pen, each finger) grabs the
 * nearest control handle under it, so several fingers move several handles at once.
 */
import type { Simulation } from '../core/sim/simulation';
import type { Stage } from '../render/stage';
import { SwapState } from '../core/sim/swaps';

/** How close (CSS px) a pointer must come to a control handle to grab it. */
export const GRAB_RADIUS_PX = 28;
/** Never run more than this many simulation frames per display frame (after a stall). */
const MAX_CATCH_UP = 4;

export interface FrameTiming {
  simulationMs: number;
  deformationMs: number;
  renderMs: number;
}

export class Player {
  paused = false;
  /** When false (rigging), pointers do not grab control handles; the editor's tools get them. */
  inputEnabled = true;
  private raf = 0;
  private last = -1;
  private acc = 0;
  private grabs = new Map<number, string>();
  /** Control handles driven by something else (the face tracker): pointers do not grab them. */
  readonly reserved = new Set<string>();
  readonly timing: FrameTiming = { simulationMs: 0, deformationMs: 0, renderMs: 0 };
  onFrame: ((p: Player) => void) | null = null;
  /** Called after every simulation frame (recorders, HUDs); add and remove freely. */
  readonly stepListeners = new Set<(p: Player) => void>();
  /** Called after every drawn frame, live or paused (live output); add and remove freely. */
  readonly frameListeners = new Set<(p: Player) => void>();

  /** Live trigger state (keys and on-screen buttons); drawn by the stage, recorded into takes. */
  swaps: SwapState;

  constructor(public sim: Simulation, readonly stage: Stage) {
    this.swaps = new SwapState(sim.character.doc.triggers ?? []);
    stage.swaps = this.swaps;
    const c = stage.app.canvas;
    c.addEventListener('pointerdown', this.down);
    c.addEventListener('pointermove', this.move);
    c.addEventListener('pointerup', this.up);
    c.addEventListener('pointercancel', this.up);
    c.addEventListener('lostpointercapture', this.up);
    stage.render();
  }

  start(): void {
    if (this.raf) return;
    const tick = (now: number) => {
      this.raf = requestAnimationFrame(tick);
      this.tick(now);
    };
    this.raf = requestAnimationFrame(tick);
  }

  stop(): void {
    cancelAnimationFrame(this.raf);
    this.raf = 0;
    this.last = -1;
  }

  private tick(now: number): void {
    if (this.last < 0) this.last = now;
    const elapsed = Math.min(0.25, (now - this.last) / 1000);
    this.last = now;
    if (!this.paused) {
      this.acc += elapsed;
      let n = 0;
      while (this.acc >= this.sim.dt && n < MAX_CATCH_UP) {
        this.stepOnce();
        this.acc -= this.sim.dt;
        n++;
      }
      if (n === MAX_CATCH_UP) this.acc = 0;
    }
    this.stage.setInterpolation(this.paused ? 1 : this.acc / this.sim.dt);
    const t0 = performance.now();
    this.stage.render();
    this.timing.renderMs = performance.now() - t0;
    this.onFrame?.(this);
    for (const l of this.frameListeners) l(this);
  }

  /**
   * Swaps in a rebuilt simulation (after an edit) without a gap in the live loop; the old one is
   * destroyed. Held pointers are let go (their handles may no longer exist).
   */
  setSimulation(sim: Simulation): void {
    if (sim === this.sim) return;
    const old = this.sim;
    this.grabs.clear();
    this.sim = sim;
    this.acc = 0;
    this.swaps = new SwapState(sim.character.doc.triggers ?? []);
    if (this.stage.simulation === sim) this.stage.swaps = this.swaps;
    old.destroy();
  }

  /** One animation frame of simulation. */
  stepOnce(): void {
    this.sim.step();
    this.stage.captureStep();
    for (const l of this.stepListeners) l(this);
    this.timing.simulationMs = this.sim.timing.simulationMs;
    this.timing.deformationMs = this.sim.timing.deformationMs;
  }

  /** Advance exactly one frame while paused (the step button). */
  stepFrame(): void {
    this.stepOnce();
    this.stage.setInterpolation(1);
    this.stage.render();
    this.onFrame?.(this);
  }

  reset(): void {
    this.grabs.clear();
    this.sim.reset();
    this.acc = 0;
    this.stage.setInterpolation(1);
    this.stage.render();
    this.onFrame?.(this);
  }

  private local(e: PointerEvent): [number, number] {
    const r = this.stage.app.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  /** The control handle nearest to a canvas point, within the grab radius. */
  pick(cx: number, cy: number): string | null {
    const sim = this.sim;
    const hs = sim.character.doc.handles;
    const taken = new Set(this.grabs.values());
    let best: string | null = null;
    let bd = GRAB_RADIUS_PX;
    for (let i = 0; i < hs.length; i++) {
      if (hs[i].kind !== 'control' || taken.has(hs[i].id) || this.reserved.has(hs[i].id)) continue;
      const [x, y] = this.stage.toCanvas(sim.final[3 * i], sim.final[3 * i + 1]);
      const d = Math.hypot(x - cx, y - cy);
      if (d < bd) {
        bd = d;
        best = hs[i].id;
      }
    }
    return best;
  }

  private down = (e: PointerEvent) => {
    if (!this.inputEnabled) return;
    const [cx, cy] = this.local(e);
    const id = this.pick(cx, cy);
    if (!id) return;
    e.preventDefault();
    this.stage.app.canvas.setPointerCapture?.(e.pointerId);
    this.grabs.set(e.pointerId, id);
    const [x, y] = this.stage.toCharacter(cx, cy);
    this.sim.setControl(id, x, y);
  };

  private move = (e: PointerEvent) => {
    const id = this.grabs.get(e.pointerId);
    if (!id) return;
    e.preventDefault();
    const [cx, cy] = this.local(e);
    const [x, y] = this.stage.toCharacter(cx, cy);
    this.sim.setControl(id, x, y);
  };

  private up = (e: PointerEvent) => {
    const id = this.grabs.get(e.pointerId);
    if (!id) return;
    this.grabs.delete(e.pointerId);
    this.sim.releaseControl(id);
  };

  /** Presses or lets go a trigger (a key, an on-screen button); redrawn at once, even while paused. */
  trigger(id: string, edge: 'down' | 'up'): boolean {
    const changed = this.swaps.edge(id, edge);
    if (changed && this.paused) this.stage.render();
    return changed;
  }

  /** Lets every held trigger go (the window lost the keyboard). */
  releaseTriggers(): void {
    for (const t of this.swaps.triggers) if (this.swaps.isHeld(t.id)) this.trigger(t.id, 'up');
  }

  get grabbed(): string[] {
    return [...this.grabs.values()];
  }

  destroy(): void {
    this.stop();
    const c = this.stage.app.canvas;
    c.removeEventListener('pointerdown', this.down);
    c.removeEventListener('pointermove', this.move);
    c.removeEventListener('pointerup', this.up);
    c.removeEventListener('pointercancel', this.up);
    c.removeEventListener('lostpointercapture', this.up);
    this.sim.destroy();
  }
}
