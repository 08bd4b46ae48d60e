/**
 * Headless runs: play a performance script through a Simulation and record a trace.
 *   {"fps": 24, "frames": [{"frame": 0, "handles": {"<id>": [x, y, angle]}, "references":
 *    {"<response id>": [x, y]}, "particles": [[x, y], ...], "layers": {"<layer id>":
 *    [minX, minY, maxX, maxY]}}, ...]}
 * Frames with particles add "particleIds": [id, ...] (parallel to "particles", stable for a
 * particle's life); frames where the guard reset rigs add "resets": ["<rig id>", ...].
 * Numbers are rounded to 1e-4 so traces are compact; the same input gives the same bytes.
 */
import type { Simulation } from './simulation';
import { sampleTrack, type PerformanceScript } from './performance';

export interface TraceFrame {
  frame: number;
  handles: Record<string, [number, number, number]>;
  references: Record<string, [number, number]>;
  particles: [number, number][];
  particleIds?: number[];
  layers: Record<string, [number, number, number, number]>;
  resets?: string[];
}

export interface Trace {
  fps: number;
  frames: TraceFrame[];
}

const round = (v: number) => Math.round(v * 1e4) / 1e4 + 0; // + 0 turns -0 into 0

/** Applies the script's positions for the simulation's current frame time. */
export function applyScript(sim: Simulation, script: PerformanceScript, frame: number): void {
  const t = frame / sim.fps;
  const p: [number, number] = [0, 0];
  for (const track of script.tracks) {
    sampleTrack(track, t, p);
    sim.setControl(track.handle, p[0], p[1]);
  }
}

export function captureFrame(sim: Simulation): TraceFrame {
  const doc = sim.character.doc;
  const handles: TraceFrame['handles'] = {};
  doc.handles.forEach((h, i) => {
    handles[h.id] = [round(sim.final[3 * i]), round(sim.final[3 * i + 1]), round(sim.final[3 * i + 2])];
  });
  const references: TraceFrame['references'] = {};
  for (const [id, [x, y]] of Object.entries(sim.references())) references[id] = [round(x), round(y)];
  const particles = sim.particles().map(([x, y]) => [round(x), round(y)] as [number, number]);
  const layers: TraceFrame['layers'] = {};
  for (const l of doc.layers) {
    const v = sim.layerVertices(l.id);
    let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
    for (let i = 0; i < v.length; i += 2) {
      if (v[i] < minX) minX = v[i];
      if (v[i] > maxX) maxX = v[i];
      if (v[i + 1] < minY) minY = v[i + 1];
      if (v[i + 1] > maxY) maxY = v[i + 1];
    }
    layers[l.id] = [round(minX), round(minY), round(maxX), round(maxY)];
  }
  const ids = sim.particleIds();
  const resets = sim.resets();
  return {
    frame: sim.frame,
    handles,
    references,
    particles,
    ...(particles.length > 0 && ids.length === particles.length ? { particleIds: [...ids] } : {}),
    layers,
    ...(resets.length > 0 ? { resets: [...resets] } : {}),
  };
}

/**
 * Runs `frames` frames from rest: frame 0 is the pose after the script's first input, so a trace
 * of N frames covers times 0 .. (N-1)/fps.
 */
export function runTrace(sim: Simulation, script: PerformanceScript, frames: number): Trace {
  sim.reset();
  const out: TraceFrame[] = [];
  for (let f = 0; f < frames; f++) {
    applyScript(sim, script, f);
    if (f === 0) sim.reset(true);
    else sim.step();
    out.push(captureFrame(sim));
  }
  return { fps: sim.fps, frames: out };
}
