/**
 * The box2d3 backend's allocation-free calls (box2d3-direct.ts): the module as loadBox2D3 loads
 * it (profiling clock replaced, per-frame setters through embind's invokers) must simulate
 * exactly as the binding loaded and called plainly, bit for bit, through every per-frame call the
 * backend makes; the clock replacement must store 0 for the monotonic clock only and leave
 * Box2D's profile at 0; the load hooks must leave WebAssembly as they found it.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import Box2DFactory from 'box2d3-wasm';
import { describe, expect, it } from 'vitest';
import { Box2D3World, box2d3LoadInfo, loadBox2D3, type Box2DModule } from '../../src/core/physics/box2d3';
import { findImportSlots, wasmClock, withLoadHooks } from '../../src/core/physics/box2d3-direct';
import type { BodyId, JointId } from '../../src/core/physics/types';

const PPM = 64;

/** A world exercising every per-frame call of the backend; returns every body's transform and velocity after each frame. */
function play(B: Box2DModule, frames: number): Float64Array[] {
  const w = new Box2D3World(B, { gravity: [0, 300], pixelsPerMeter: PPM });
  w.createBody({ kind: 'static', position: [0, 260], shapes: [{ type: 'box', halfWidth: 300, halfHeight: 5 }] });
  const drivers = [0, 1, 2].map((i) => w.createBody({ kind: 'kinematic', position: [-120 + 120 * i, 0], angle: 0.2 * i }));
  const masses: BodyId[] = [];
  const springs: JointId[] = [], points: JointId[] = [], angular: JointId[] = [], sliders: JointId[] = [];
  for (let i = 0; i < 9; i++) {
    const m = w.createBody({ kind: 'dynamic', position: [-160 + 40 * i, 70 + 9 * (i % 2)], angle: 0.15 * i, velocity: [2 * i, -4], shapes: [{ type: i % 3 ? 'circle' : 'box', radius: 7, halfWidth: 7, halfHeight: 4, density: 0.01, restitution: 0.3 } as never] });
    masses.push(m);
    if (i % 3 === 0) points.push(w.createSpring({ bodyA: drivers[i % 3], bodyB: m, restLength: 0, frequencyHz: 3, dampingRatio: 0.2 }));
    else springs.push(w.createSpring({ bodyA: drivers[i % 3], bodyB: m, restLength: 45, frequencyHz: 2.5, dampingRatio: 0.1 }));
  }
  for (let i = 1; i < masses.length; i += 2) angular.push(w.createAngularSpring({ bodyA: masses[i - 1], bodyB: masses[i], frequencyHz: 4, dampingRatio: 0.3 }));
  sliders.push(w.createPrismatic({ bodyA: drivers[1], bodyB: masses[4], anchor: [0, 70], axis: [0, 1], frequencyHz: 3, dampingRatio: 0.2, lowerTranslation: -40, upperTranslation: 40 }));
  w.createPivot({ bodyA: masses[7], bodyB: masses[8], anchor: [120, 75] });
  const ids = [...drivers, ...masses];
  const out: Float64Array[] = [];
  const lengths = new Float64Array(springs.length);
  const angles = new Float64Array(angular.length);
  for (let f = 0; f < frames; f++) {
    drivers.forEach((d, i) => w.setKinematicTarget(d, [-120 + 120 * i + 50 * Math.sin(f / 8 + i), 25 * Math.cos(f / 6)], 0.3 * Math.sin(f / 10 + i)));
    masses.forEach((m, i) => {
      if (i % 2) w.applyForce(m, [40 * Math.sin(f + i), -30], [5, 2]);
      else w.applyForce(m, [-20, 15 * Math.cos(f / 3)]);
      if (i % 4 === 1) w.applyTorque(m, 50 * Math.sin(f / 5));
    });
    springs.forEach((_, i) => (lengths[i] = 45 + 10 * Math.sin(f / 7 + i)));
    w.setSpringRestLengths(springs, lengths);
    angular.forEach((_, i) => (angles[i] = 0.4 * Math.sin(f / 9 + i)));
    w.setSpringReferenceAngles(angular, angles);
    if (f % 5 === 2) {
      for (const j of [...springs, ...points, ...angular, ...sliders]) w.setSpringParams(j, { frequencyHz: 2 + (f % 3), dampingRatio: 0.1 + 0.05 * (f % 4) });
      w.setLinearDamping(masses[2], 0.1 * (f % 3));
      w.setGravityScale(masses[5], 1 - 0.2 * (f % 2));
    }
    if (f % 11 === 6) {
      w.setTransform(masses[3], [10 + f, 20], 0.4);
      w.setVelocity(masses[6], [-30, 12]);
      w.setAngularVelocity(masses[6], 2.5);
      w.setKinematicTarget(drivers[2], [140, -10], 0.1, true);
    }
    w.step(1 / 24, 4);
    const xf = w.readTransforms(ids, new Float64Array(3 * ids.length));
    const vel = w.readVelocities(ids, new Float64Array(2 * ids.length));
    out.push(Float64Array.from([...xf, ...vel, ...ids.map((id) => w.getAngularVelocity(id)), w.kineticEnergy()]));
  }
  w.destroy();
  return out;
}

describe('box2d3 direct calls', () => {
  it('simulate bit for bit as the plainly loaded binding called through embind', async () => {
    const hooked = await loadBox2D3();
    const plain = (await Box2DFactory({ pthreadCount: 0 } as never)) as Box2DModule;
    // In Node the deluxe build (imported shared memory): the wasm clock and the raw calls are in use.
    expect(box2d3LoadInfo(hooked)).toEqual({ clock: 'wasm', raw: true });
    expect(box2d3LoadInfo(plain)).toEqual({ clock: null, raw: false });
    const a = play(hooked, 150);
    const b = play(plain, 150);
    expect(a.length).toBe(b.length);
    let moved = 0;
    for (let f = 0; f < a.length; f++) {
      const diffs = a[f].reduce<number[]>((acc, x, i) => (Object.is(x, b[f][i]) ? acc : [...acc, i]), []);
      expect(diffs, `frame ${f}`).toEqual([]);
      expect(a[f].every(Number.isFinite)).toBe(true);
      if (f > 0) moved += Math.abs(a[f][3] - a[f - 1][3]);
    }
    expect(moved, 'the scene moves').toBeGreaterThan(50);
  });

  it("leaves Box2D's profile at 0 ms (monotonic clock stored as 0), where the plain binding measures time", async () => {
    const profileAfterSteps = (B: Box2DModule) => {
      const w = new Box2D3World(B, { gravity: [0, 300], pixelsPerMeter: PPM });
      for (let i = 0; i < 150; i++) w.createBody({ kind: 'dynamic', position: [(i % 15) * 9, -Math.floor(i / 15) * 9], shapes: [{ type: 'circle', radius: 4, density: 0.01 }] });
      w.createBody({ kind: 'static', position: [60, 40], shapes: [{ type: 'box', halfWidth: 200, halfHeight: 5 }] });
      let step = 0, solve = 0;
      for (let f = 0; f < 20; f++) {
        w.step(1 / 24, 4);
        const p = B.b2World_GetProfile((w as unknown as { wid: Parameters<Box2DModule['b2World_GetProfile']>[0] }).wid);
        step += p.step;
        solve += p.solve + p.collide;
        p.delete();
      }
      w.destroy();
      return { step, solve };
    };
    expect(profileAfterSteps(await loadBox2D3())).toEqual({ step: 0, solve: 0 });
    const plain = profileAfterSteps((await Box2DFactory({ pthreadCount: 0 } as never)) as Box2DModule);
    expect(plain.step).toBeGreaterThan(0);
  });

  it('clock shim: 0 for the monotonic clock, the original for every other clock', () => {
    for (const shared of [true, false]) {
      const memory = new WebAssembly.Memory(shared ? { initial: 1, maximum: 4, shared: true } : { initial: 1 });
      const calls: [number, bigint, number][] = [];
      const original = (id: number, precision: bigint, out: number) => {
        calls.push([id, precision, out]);
        return 28;
      };
      const clock = wasmClock(memory, original as never) as unknown as (id: number, precision: bigint, out: number) => number;
      expect(clock).toBeTypeOf('function');
      const words = new Int32Array(memory.buffer);
      words[4] = -1;
      words[5] = 12345;
      expect(clock(1, 1000n, 16)).toBe(0);
      expect([words[4], words[5]]).toEqual([0, 0]);
      words[6] = 7;
      expect(clock(0, 5n, 24)).toBe(28);
      expect(clock(3, 9n, 32)).toBe(28);
      expect(calls).toEqual([
        [0, 5n, 24],
        [3, 9n, 32],
      ]);
      expect(words[6], 'other clocks are written by the original only').toBe(7);
    }
  });

  it('load hooks restore WebAssembly.instantiate / instantiateStreaming, also when the load fails', async () => {
    const inst = WebAssembly.instantiate, streaming = WebAssembly.instantiateStreaming;
    let during: unknown = null;
    const r = await withLoadHooks(async () => {
      during = WebAssembly.instantiate;
      // A module without Emscripten's imports passes through untouched.
      const bytes = new Uint8Array([0x00, 0x61, 0x73, 0x6d, 1, 0, 0, 0]);
      return WebAssembly.instantiate(bytes, {});
    });
    expect(during).not.toBe(inst);
    expect(r.capture).toBeNull();
    expect(r.module.instance).toBeInstanceOf(WebAssembly.Instance);
    expect(WebAssembly.instantiate).toBe(inst);
    await expect(withLoadHooks(async () => Promise.reject(new Error('no wasm')))).rejects.toThrow('no wasm');
    expect(WebAssembly.instantiate).toBe(inst);
    expect(WebAssembly.instantiateStreaming).toBe(streaming);
  });

  it('finds the clock and the registration import in both builds by their wasm types alone', () => {
    const dir = fileURLToPath(new URL('../../node_modules/box2d3-wasm/build/dist/es', import.meta.url));
    const seen = new Set<string>();
    for (const build of ['deluxe', 'compat']) {
      const bytes = new Uint8Array(readFileSync(join(dir, build, `Box2D.${build}.wasm`)));
      const slots = findImportSlots(bytes);
      expect(slots, build).not.toBeNull();
      // The glue's import objects hold these keys as its clock and embind registration (its names, unminified).
      const glue = readFileSync(join(dir, build, `Box2D.${build}.mjs`), 'utf8');
      expect(glue).toContain(`/** @export */ ${slots!.clock.name}: _clock_time_get,`);
      expect(glue).toContain(`/** @export */ ${slots!.register.name}: __embind_register_function,`);
      seen.add(`${slots!.clock.name}/${slots!.register.name}`);
    }
    expect(seen.size, 'the minified keys differ between the builds').toBe(2);
    // Not Emscripten: no such imports, or not a wasm binary.
    expect(findImportSlots(new Uint8Array([0x00, 0x61, 0x73, 0x6d, 1, 0, 0, 0]))).toBeNull();
    expect(findImportSlots(new Uint8Array([1, 2, 3]))).toBeNull();
  });
});
