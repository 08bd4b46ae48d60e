/**
 * Issue 10 on scenes built for it (not the examples), both backends, 24/30/60/120 FPS:
 * particles never pass through a moving collision rig, a folded lattice recovers without the
 * guard's reset (no pop) and settles within 3 s, a rope can sag under gravity, 120 FPS moves like
 * 24 FPS, and traces carry particle ids and guard resets.
 */
import { describe, expect, it } from 'vitest';
import type { BackendName } from '../../src/core/physics/types';
import { captureFrame, runTrace } from '../../src/core/sim/trace';
import { BACKENDS, dist, drive, frameMotion, hold, horizontalRope, plateScene, pos, primaryPos, snapshot, squareScene, start, ThroughCounter, UMBRELLA_HOLD, umbrellaScene } from './helpers';

const RATES = [24, 30, 60, 120] as const;
const configs = BACKENDS.flatMap((b) => RATES.map((fps) => [b, fps] as [BackendName, number]));

describe.each(configs)('umbrella in the rain on %s at %i FPS', (backend, fps) => {
  it('no drop passes through the canopy moving sideways at 240 px/s, then thrusting up at 1000 px/s', async () => {
    const run = await start(umbrellaScene({ fps }), backend);
    const count = new ThroughCounter(run, 10);
    const [hx, hy] = UMBRELLA_HOLD;
    hold(run, 'hold', 1.5, () => count.frame());
    drive(run, 'hold', (t) => (t < 1.5 ? [hx + 240 * t, hy] : [hx + 360, hy - Math.min(380, 1000 * (t - 1.5))]), 2.5, () => count.frame());
    console.log(`[${backend} ${fps}] umbrella R20: ${count.through} through, ${count.hits} particle-frames on the canopy, ${run.rigs.sweepCorrections} swept corrections, ${run.rigs.recoveries} resets`);
    expect(count.hits).toBeGreaterThan(200 * (fps / 24));
    expect(count.through).toBe(0);
  });

  it('no drop at 2000 px/s passes through a canopy swept sideways at 1000 px/s', async () => {
    const run = await start(umbrellaScene({ fps, rainSpeed: 2000, rate: 200, restStrength: 60 }), backend);
    const count = new ThroughCounter(run, 10);
    const [hx, hy] = UMBRELLA_HOLD;
    hold(run, 'hold', 0.5, () => count.frame());
    // Back and forth across the stage at 1000 px/s.
    drive(run, 'hold', (t) => [hx + 300 * Math.sin((1000 / 300) * t), hy], 2.5, () => count.frame());
    console.log(`[${backend} ${fps}] fast rain: ${count.through} through, ${count.hits} on the canopy, ${run.rigs.sweepCorrections} swept corrections`);
    expect(count.hits).toBeGreaterThan(50 * (fps / 24));
    expect(count.through).toBe(0);
  });
});

describe.each(configs)('a folded lattice recovers by itself on %s at %i FPS', (backend, fps) => {
  it.each([50, 75, 100])('Rest strength %i: 1000 px teleports, no guard reset, no pop, settled within 3 s', async (R) => {
    for (const [cols, rows, S] of [[4, 3, 0], [6, 2, 40], [3, 5, 0]]) {
      const run = await start(plateScene(R, S, cols, rows, fps), backend);
      for (const [dx, dy] of [[1000, 0], [-700, -180], [0, 600]]) {
        hold(run, 'c', 0.2);
        const [cx, cy] = primaryPos(run, 'c');
        let last = snapshot(run);
        let excess = -Infinity, settled = 0;
        drive(run, 'c', () => [cx + dx, cy + dy], 4, (t) => {
          const m = frameMotion(run, last);
          last = snapshot(run, last);
          if (t > 1) excess = Math.max(excess, m.response - (2 * m.primary + 60));
          let dev = 0;
          for (const h of run.prepared.doc.handles) if (h.kind === 'response') dev = Math.max(dev, dist(pos(run, h.id), primaryPos(run, h.id)));
          if (dev > 2) settled = t;
        });
        const what = `${cols}x${rows} S${S} teleport (${dx}, ${dy})`;
        expect(run.rigs.recoveries, `${what}: guard resets ${JSON.stringify(run.rigs.lastRecovery)}`).toBe(0);
        expect(excess, `${what}: a handle jumped`).toBeLessThanOrEqual(0);
        expect(settled, `${what}: settled (within 2 px) after`).toBeLessThan(3);
      }
      run.sim.destroy();
    }
  });
});

describe.each(BACKENDS)('gravity "sag" on %s', (backend) => {
  it('a rope drawn horizontal hangs well below its origin with "sag" and keeps its drawn pose with "drawn"', async () => {
    for (const R of [1, 30]) {
      for (const mode of ['sag', 'drawn', undefined] as const) {
        const run = await start(horizontalRope(R, mode), backend);
        hold(run, 'c', 8);
        const tip = pos(run, 'r8');
        console.log(`[${backend}] rope R${R} gravity ${mode ?? '(default)'}: tip at (${tip[0].toFixed(1)}, ${tip[1].toFixed(1)}), origin (200, 200)`);
        if (mode === 'sag') expect(tip[1] - 200).toBeGreaterThan(R === 1 ? 150 : 60);
        else expect(Math.abs(tip[1] - 200)).toBeLessThan(0.5);
        // At rest: hangs still, finite.
        expect(run.rigs.recoveries).toBe(0);
      }
    }
  });
});

describe.each(BACKENDS)('120 FPS on %s', (backend) => {
  it('moves within 5 % of 24 FPS on the same performance', async () => {
    const keys: [number, number, number][] = [[0, 160, 100], [0.4, 320, 100], [0.8, 320, 180], [1.2, 200, 60], [1.6, 160, 100]];
    const script = { fps: 24, tracks: [{ handle: 'c', keys }] };
    const traces = [];
    for (const fps of [24, 120]) {
      const run = await start(squareScene({ restStrength: 25, stretchiness: 40 }, { simulation: { fps } }), backend);
      traces.push(runTrace(run.sim, script, Math.round(4 * fps) + 1));
    }
    const [t24, t120] = traces;
    let worst = 0, swing = 0;
    for (let f = 0; f < t24.frames.length; f++) {
      const a = t24.frames[f], b = t120.frames[5 * f];
      for (const id of Object.keys(a.references)) {
        swing = Math.max(swing, dist(a.handles[id], a.references[id]));
        worst = Math.max(worst, dist(a.handles[id], b.handles[id]));
      }
    }
    console.log(`[${backend}] 120 vs 24 FPS: largest difference ${worst.toFixed(2)} px, largest secondary offset ${swing.toFixed(1)} px (${((100 * worst) / swing).toFixed(2)} %)`);
    expect(swing).toBeGreaterThan(10);
    expect(worst).toBeLessThan(0.05 * swing);
  });
});

describe.each(BACKENDS)('traces on %s', (backend) => {
  it('"particleIds" parallel to "particles", stable for a particle\'s life; no new fields without particles or resets', async () => {
    const run = await start(umbrellaScene({ rate: 60 }), backend);
    const script = { fps: 24, tracks: [{ handle: 'hold', keys: [[0, ...UMBRELLA_HOLD], [2, UMBRELLA_HOLD[0] + 200, UMBRELLA_HOLD[1]]] as [number, number, number][] }] };
    const trace = runTrace(run.sim, script, 72);
    let followed = 0;
    for (let f = 1; f < trace.frames.length; f++) {
      const a = trace.frames[f - 1], b = trace.frames[f];
      if (b.particles.length === 0) continue;
      expect(b.particleIds!.length).toBe(b.particles.length);
      expect(new Set(b.particleIds).size).toBe(b.particleIds!.length);
      const before = new Map((a.particleIds ?? []).map((id, i) => [id, a.particles[i]]));
      b.particleIds!.forEach((id, i) => {
        const p = before.get(id);
        if (!p) return;
        followed++;
        // The same drop: it moved no farther than it can in a frame (400 px/s at spawn plus
        // gravity over its 2.5 s life), and no drop ever moves up by more than a bounce.
        expect(dist(p, b.particles[i])).toBeLessThan((400 + 980 * 2.5) / 24 + 2);
        expect(b.particles[i][1] - p[1]).toBeGreaterThan(-15);
      });
      expect(b.resets).toBeUndefined();
    }
    expect(followed).toBeGreaterThan(500);
    // A scene without particles: frames have exactly the fields they always had.
    const plain = await start(squareScene({ restStrength: 30 }), backend);
    plain.sim.step();
    expect(Object.keys(captureFrame(plain.sim))).toEqual(['frame', 'handles', 'references', 'particles', 'layers']);
  });

  it('"resets" lists the rigs on the frame the guard reset them', async () => {
    const run = await start(squareScene({ restStrength: 30 }), backend);
    const [cx, cy] = primaryPos(run, 'c');
    const frames = [];
    for (let f = 0; f < 6; f++) {
      // Frame 3 throws the layer 20 stage diagonals away in one frame: the guard's runaway case.
      run.sim.setControl('c', f >= 3 ? cx + 20000 : cx, cy);
      run.sim.step();
      frames.push(captureFrame(run.sim));
    }
    expect(run.rigs.recoveries).toBe(1);
    expect(frames.map((f) => f.resets ?? null)).toEqual([null, null, null, ['lattice'], null, null]);
  });
});
