/**
 * One scene benchmark run, shared by the Node bench (bench/scenes.ts) and the browser bench
 * page (bench/browser/): plays a performance through a Simulation on one backend and records,
 * per frame, the rig step (SecondaryMotion.step: physics and rigs), the rest of Simulation.step
 * (primary pose, LBS of every layer) and, when given, what `draw` costs (the browser's render).
 * Imports only the core, so it runs in Node and in a page.
 */
import { Simulation, type SecondaryMotion } from '../src/core/sim/simulation';
import { applyScript } from '../src/core/sim/trace';
import type { PerformanceScript } from '../src/core/sim/performance';
import type { PreparedCharacter } from '../src/core/sim/prepare';
import { createSecondaryMotion } from '../src/core/rigs/index';
import type { BackendName } from '../src/core/physics/types';

export const SCENE_FRAMES = 240;
/** Frames dropped at the start (JIT warm-up). */
export const SCENE_WARMUP = 24;

export interface SceneSamples {
  sim: number[];
  /** The rig step's CPU time (ms) where a CPU clock was given (Node), else empty. */
  simCpu: number[];
  deform: number[];
  draw: number[];
}

/** Wraps a SecondaryMotion so each step's wall time is recorded. */
function timed(inner: SecondaryMotion, out: number[], cpuOut: number[], cpu?: () => number): SecondaryMotion {
  return {
    step(frame, poses) {
      const c0 = cpu ? cpu() : 0;
      const t0 = performance.now();
      inner.step(frame, poses);
      out.push(performance.now() - t0);
      if (cpu) cpuOut.push(cpu() - c0);
    },
    reset: (f) => inner.reset(f),
    references: () => inner.references(),
    particles: () => inner.particles(),
    particleIds: () => inner.particleIds?.() ?? [],
    setParameters: (rigs, groups) => inner.setParameters(rigs, groups),
    resets: () => inner.resets?.() ?? [],
    destroy: () => inner.destroy(),
  };
}

/**
 * `cpu`: a CPU-time clock in ms (Node: process.cpuUsage), so a shared machine's scheduling
 * (other processes running while a frame is timed) can be told apart from the step's own cost.
 */
export async function timeScene(prepared: PreparedCharacter, script: PerformanceScript, backend: BackendName, draw?: (sim: Simulation) => void, frames = SCENE_FRAMES, cpu?: () => number): Promise<SceneSamples> {
  const simMs: number[] = [];
  const simCpu: number[] = [];
  const totalMs: number[] = [];
  const drawMs: number[] = [];
  prepared.doc.simulation.backend = backend;
  const inner = await createSecondaryMotion(prepared, { backend });
  const sim = new Simulation(prepared, { secondary: inner ? timed(inner, simMs, simCpu, cpu) : null });
  sim.reset();
  for (let f = 0; f < frames; f++) {
    applyScript(sim, script, f);
    if (f === 0) {
      sim.reset(true);
      continue;
    }
    const t0 = performance.now();
    sim.step();
    totalMs.push(performance.now() - t0);
    if (!inner) {
      simMs.push(0);
      if (cpu) simCpu.push(0);
    }
    if (draw) {
      const t1 = performance.now();
      draw(sim);
      drawMs.push(performance.now() - t1);
    }
  }
  sim.destroy();
  const w = SCENE_WARMUP;
  return {
    sim: simMs.slice(w),
    simCpu: simCpu.slice(w),
    deform: totalMs.slice(w).map((t, i) => t - simMs[w + i]),
    draw: drawMs.slice(w),
  };
}
