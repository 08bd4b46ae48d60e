/**
 * Retiring particles that can never be seen again (src/core/rigs/particles.ts, docs/rigs.md):
 * the same emitters run with and without retirement must show exactly the same particles on
 * the stage, frame by frame, and retirement must actually remove the ones that left for good.
 */
import { describe, expect, it } from 'vitest';
import type { EmitterDef, ForcesDef } from '../../src/core/format/types';
import { createPhysicsWorld } from '../../src/core/physics/index';
import { comeBack, Particles, RETIRE_MARGIN } from '../../src/core/rigs/particles';
import { gravityVector, Wind } from '../../src/core/rigs/forces';
import { WIND_DRAG } from '../../src/core/rigs/params';
import { BACKENDS } from './helpers';

const STAGE: [number, number] = [400, 300];
const FPS = 24;

/** Frames of (id, x, y) for the particles within the stage box grown by their radius. */
async function run(backend: (typeof BACKENDS)[number], emitters: EmitterDef[], forces: ForcesDef, retire: boolean, frames = 120) {
  const world = await createPhysicsWorld(backend);
  world.setGravity(gravityVector(forces));
  const ps = new Particles(world, emitters, 7, STAGE, forces);
  ps.retireUnseen = retire;
  const wind = forces.wind ? new Wind(forces.wind, 7) : null;
  const v: [number, number] = [0, 0], f: [number, number] = [0, 0];
  const seen: string[] = [];
  let alive = 0;
  for (let k = 0; k < frames; k++) {
    ps.beforeStep(1 / FPS);
    if (wind) {
      const n = ps.read(true);
      for (let i = 0; i < n; i++) {
        wind.velocity(k / FPS, ps.positions[2 * i], ps.positions[2 * i + 1], v);
        const m = ps.alive[i].mass;
        f[0] = WIND_DRAG * m * (v[0] - ps.velocities[2 * i]);
        f[1] = WIND_DRAG * m * (v[1] - ps.velocities[2 * i + 1]);
        world.applyForce(ps.alive[i].body, f);
      }
    }
    world.step(1 / FPS, 4);
    const n = ps.read();
    ps.remember();
    alive += n;
    const row: string[] = [];
    for (let i = 0; i < n; i++) {
      const x = ps.positions[2 * i], y = ps.positions[2 * i + 1], r = ps.alive[i].radius;
      if (x >= -r && x <= STAGE[0] + r && y >= -r && y <= STAGE[1] + r) row.push(`${ps.alive[i].id}:${x.toFixed(6)},${y.toFixed(6)}`);
    }
    seen.push(row.join(' '));
  }
  world.destroy();
  return { seen, retired: ps.retired, alive };
}

const emitter = (over: Partial<EmitterDef>): EmitterDef => ({ id: 'e', a: [0, -30], b: [400, -30], direction: Math.PI / 2, speed: 150, rate: 30, lifetime: 3, radius: 3, ...over });

describe('particles that can never be seen again', () => {
  it('comeBack bounds the distance back towards the box', () => {
    // No wind: gravity away or none, moving away: never back.
    expect(comeBack(-100, 0, null, 5)).toBe(0);
    expect(comeBack(-100, -980, null, 5)).toBe(0);
    // Gravity back towards the box: v t + g t^2 / 2 at the end of the lifetime.
    expect(comeBack(-100, 980, null, 1)).toBeCloseTo(390, 9);
    expect(comeBack(-1000, 980, null, 1)).toBe(0);
    // Wind that can blow back: terminal speed w + g / drag, reached exponentially.
    expect(comeBack(0, 0, 50, 100)).toBeGreaterThan(50 * 99);
    expect(comeBack(0, 0, -50, 100)).toBe(0);
  });

  for (const backend of BACKENDS) {
    it(`[${backend}] rain falling through the stage: same frames on stage, most retired below it`, async () => {
      // Spawned above the stage and beside it (x from -150), falling in, with a gusty wind.
      const forces: ForcesDef = { gravity: { magnitude: 980, direction: Math.PI / 2 }, wind: { speed: 60, direction: 0, randomness: 0.3 } };
      const e = [emitter({ a: [-150, -30], b: [550, -30] })];
      const on = await run(backend, e, forces, true), off = await run(backend, e, forces, false);
      expect(on.seen).toEqual(off.seen);
      expect(on.seen.some((r) => r.length > 0)).toBe(true);
      expect(off.retired).toBe(0);
      // Drops fall out of a 300 px stage in about 0.6 s (without retirement they live until 400
      // px below it, the far-off-stage rule); those blown in from the left are kept meanwhile.
      expect(on.retired).toBeGreaterThan(100);
      expect(on.alive).toBeLessThan(0.6 * off.alive);
    });

    it(`[${backend}] drops thrown up from below come back into view before they are retired`, async () => {
      // From below the stage, thrown up hard: out of the box but moving towards it; after they
      // fall back out they move away with gravity and are retired.
      const forces: ForcesDef = { gravity: { magnitude: 600, direction: Math.PI / 2 } };
      const e = [emitter({ a: [50, 360], b: [350, 360], direction: -Math.PI / 2, speed: 700, lifetime: 4 })];
      const on = await run(backend, e, forces, true), off = await run(backend, e, forces, false);
      expect(on.seen).toEqual(off.seen);
      expect(on.seen.some((r) => r.length > 0)).toBe(true);
      expect(on.retired).toBeGreaterThan(20);
    });

    it(`[${backend}] a drift that gravity turns back is kept; one that never returns is retired`, async () => {
      // Shot left out of the stage with gravity to the right: they come back, none retired
      // before they are seen again; shot left with no sideways pull, retired once out.
      const back: ForcesDef = { gravity: { magnitude: 400, direction: 0 } };
      const e = [emitter({ a: [20, 100], b: [20, 200], direction: Math.PI, speed: 300, lifetime: 3 })];
      const on = await run(backend, e, back, true), off = await run(backend, e, back, false);
      expect(on.seen).toEqual(off.seen);
      const away = await run(backend, e, {}, true);
      expect(away.retired).toBeGreaterThan(50);
      // None retired within RETIRE_MARGIN + radius of the stage: the first frames still see them.
      expect(away.seen[0].length).toBeGreaterThan(0);
      expect(RETIRE_MARGIN).toBeGreaterThan(0);
    });
  }
});
