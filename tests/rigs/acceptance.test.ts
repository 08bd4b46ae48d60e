/**
 * Issue 10's "Done when", on scenes built for this suite (acceptanceScenes.ts), both backends,
 * 24, 30, 60 and 120 FPS, through the code `npm run simulate` runs (createSecondaryMotion,
 * Simulation, runTrace) and measured on the traces (acceptanceMeasure.ts): no particle through
 * a moving rig, no guard reset, settled within 3 s of a 1000 px teleport at Rest strength >= 50,
 * no jump beyond 2 x the primary motion + 60 px on any frame outside the second after a teleport, "sag"
 * ropes and flaps hang, particle ids stable, and 120 FPS moves within 5 % of 24 FPS.
 * The table of results prints at the end: npx vitest run tests/rigs/acceptance.test.ts
 */
import { afterAll, describe, expect, it } from 'vitest';
import type { BackendName } from '../../src/core/physics/types';
import { createSecondaryMotion } from '../../src/core/rigs/index';
import type { RigSystem } from '../../src/core/rigs/system';
import { Simulation } from '../../src/core/sim/simulation';
import { runTrace, type Trace } from '../../src/core/sim/trace';
import { parsePerformance, type PerformanceScript } from '../../src/core/sim/performance';
import type { PreparedCharacter } from '../../src/core/sim/prepare';
import { measure, type Measured } from './acceptanceMeasure';
import { SCENES, type Scene } from './acceptanceScenes';
import { BACKENDS } from './helpers';

const RATES = [24, 30, 60, 120] as const;

/** What `npm run simulate` does after loading: backend, rigs, Simulation, runTrace. */
async function simulate(prepared: PreparedCharacter, backend: BackendName, script: PerformanceScript, frames: number, limits?: { n: number; least: number }): Promise<Trace> {
  prepared.doc.simulation.backend = backend;
  const secondary = (await createSecondaryMotion(prepared)) as RigSystem;
  const sim = new Simulation(prepared, { secondary });
  const trace = runTrace(sim, script, frames);
  if (limits) (limits.n = secondary.jumpLimited), (limits.least = secondary.jumpLeast);
  sim.destroy();
  return trace;
}

const rows: { scene: string; backend: string; fps: number; m: Measured; limits: { n: number; least: number } }[] = [];

afterAll(() => {
  if (rows.length === 0) return;
  const f = (v: number, d = 1) => (Number.isFinite(v) ? v.toFixed(d) : '-');
  const lines = ['scene | backend | fps | particle-frames near rig | through (swept) | entered (state) | resets | settle s | max jump px | jump excess px | sag px | id problems | jump-limited handle-frames (least factor)'];
  for (const { scene, backend, fps, m, limits } of rows)
    lines.push([scene, backend, fps, m.nearBoundary, m.through, m.entered, m.resets, m.settle.map((s) => f(s, 2)).join(' / ') || '-', f(m.maxJump), f(m.jumpExcess), m.sagDepth === null ? '-' : f(m.sagDepth), m.idProblems, limits.n ? `${limits.n} (${f(limits.least, 2)})` : 0].join(' | '));
  console.log(lines.join('\n'));
});

describe.each(BACKENDS.flatMap((b) => RATES.map((fps) => [b, fps] as [BackendName, number])))('acceptance on %s at %i FPS', (backend, fps) => {
  it.each(SCENES.map((s) => [s.name, s] as [string, Scene]))('%s', async (_, scene) => {
    const limits = { n: 0, least: 1 };
    const trace = await simulate(scene.build(fps), backend, scene.script, Math.round(scene.seconds * fps) + 1, limits);
    const m = measure(scene, trace);
    rows.push({ scene: scene.name, backend, fps, m, limits });
    const what = `${scene.name} on ${backend} at ${fps} FPS`;
    expect(m.resets, `${what}: guard resets`).toBe(0);
    expect(m.idProblems, `${what}: particle id problems`).toBe(0);
    if (scene.boundaries.length > 0) {
      // The rain really meets the rig (particle-frames within 10 px of a boundary).
      expect(m.nearBoundary, `${what}: particles near the rig`).toBeGreaterThan(40 * (fps / 24));
      expect(m.through, `${what}: particles through (swept)`).toBe(0);
      expect(m.entered, `${what}: particles entered (state)`).toBe(0);
    }
    // The jump rule (issue 10): on every frame outside the second after each teleport, no
    // response handle moves farther in a frame than 2 x the largest primary motion + 60 px.
    expect(m.jumpExcess, `${what}: a response handle jumped beyond 2 x primary + 60 px`).toBeLessThanOrEqual(0);
    if (scene.restStrength >= 50) for (const s of m.settle) expect(s, `${what}: settled after a teleport (s)`).toBeLessThan(3);
    if (scene.sag) expect(m.sagDepth!, `${what}: tip below its origin (px)`).toBeGreaterThan(scene.sag.below);
  });
});

describe.each(BACKENDS)('120 FPS against 24 FPS on %s', (backend) => {
  // Zig-zags of the banner and of the tassels, keyed once and sampled at each rate (corners on
  // 1/24 s, so both rates sample the same path).
  const cases: [string, string, [number, number, number][]][] = [
    ['banner lattice 7x2 R50: teleport (-1000, 0)', 'pole', [[0, 1500, 520], [0.25, 1500, 520], [0.5, 1700, 620], [0.75, 1500, 720], [1.0, 1700, 820], [1.25, 1500, 920], [2.0, 1500, 920]]],
    ['three ropes 5/7/10 handles R50/70/95: teleport (-600, 800), then (1000, 0)', 'knot', [[0, 1300, 300], [0.375, 1300, 300], [0.75, 1500, 380], [1.125, 1300, 460], [1.5, 1500, 540], [2.25, 1500, 540]]],
  ];
  it.each(cases)('%s, zig-zag: motion within 5 %', async (name, handle, keys) => {
    const scene = SCENES.find((s) => s.name === name)!;
    const script = parsePerformance({ fps: 24, tracks: [{ handle, keys }] });
    const seconds = keys[keys.length - 1][0];
    const [t24, t120] = [await simulate(scene.build(24), backend, script, Math.round(seconds * 24) + 1), await simulate(scene.build(120), backend, script, Math.round(seconds * 24) * 5 + 1)];
    let worst = 0, swing = 0;
    for (let f = 0; f < t24.frames.length; f++) {
      const a = t24.frames[f], b = t120.frames[5 * f];
      for (const id of Object.keys(a.references)) {
        swing = Math.max(swing, Math.hypot(a.handles[id][0] - a.references[id][0], a.handles[id][1] - a.references[id][1]));
        worst = Math.max(worst, Math.hypot(a.handles[id][0] - b.handles[id][0], a.handles[id][1] - b.handles[id][1]));
      }
    }
    console.log(`[${backend}] ${name.split(':')[0]} 120 vs 24 FPS: largest difference ${worst.toFixed(2)} px of a largest secondary offset ${swing.toFixed(1)} px (${((100 * worst) / swing).toFixed(2)} %)`);
    expect(swing).toBeGreaterThan(10);
    expect(worst).toBeLessThan(0.05 * swing);
  });
});
