/**
 * The box2d3 backend's batched reads: poses from the step's move events and velocities from the
 * world's body states, read off the WASM heap, must equal the binding's per-body getters bit for
 * bit, across teleports, velocity writes, kinematic targets, contacts, joints and bodies created
 * and destroyed every frame (Box2D reuses body indices); and a long run must not grow the WASM
 * heap.
 */
import { describe, expect, it } from 'vitest';
import { Box2D3World, loadBox2D3, type Box2DModule } from '../../src/core/physics/box2d3';
import type { BodyId } from '../../src/core/physics/types';

const PPM = 64;

/** Internals this test checks (the backend's private fields, by name). */
interface Internals {
  heap: { states: boolean } | null;
  worldAt: number;
  bodies: Map<BodyId, { bid: Parameters<Box2DModule['b2Body_GetPosition']>[0] }>;
}

/** Transforms and velocities of `ids` straight from the binding's getters, px and rad. */
function fromGetters(B: Box2DModule, w: Box2D3World, ids: BodyId[]): { xf: Float64Array; vel: Float64Array } {
  const bodies = (w as unknown as Internals).bodies;
  const xf = new Float64Array(3 * ids.length);
  const vel = new Float64Array(2 * ids.length);
  ids.forEach((id, i) => {
    const bid = bodies.get(id)!.bid;
    const p = B.b2Body_GetPosition(bid);
    const q = B.b2Body_GetRotation(bid);
    const v = B.b2Body_GetLinearVelocity(bid);
    xf.set([p.x * PPM, p.y * PPM, Math.atan2(q.s, q.c)], 3 * i);
    vel.set([v.x * PPM, v.y * PPM], 2 * i);
    p.delete();
    q.delete();
    v.delete();
  });
  return { xf, vel };
}

/** Indices where a and b differ as Float64 bit patterns. */
function bitDiffs(a: Float64Array, b: Float64Array): number[] {
  const out: number[] = [];
  for (let i = 0; i < Math.max(a.length, b.length); i++) if (!Object.is(a[i], b[i])) out.push(i);
  return out;
}

/** A scene with contacts, springs, a pivot chain, kinematic drivers and particles that come and go. */
function scene(w: Box2D3World) {
  w.createBody({ kind: 'static', position: [0, 300], shapes: [{ type: 'box', halfWidth: 400, halfHeight: 4 }] });
  const drivers = [0, 1, 2].map((i) => w.createBody({ kind: 'kinematic', position: [-150 + 150 * i, 0] }));
  const masses: BodyId[] = [];
  for (let i = 0; i < 12; i++) {
    const m = w.createBody({ kind: 'dynamic', position: [-200 + 35 * i, 60 + 7 * (i % 3)], angle: 0.1 * i, velocity: [3.7 * i, -1.3], shapes: [{ type: i % 2 ? 'circle' : 'box', radius: 8, halfWidth: 8, halfHeight: 5, density: 0.01, restitution: 0.2 } as never] });
    w.createSpring({ bodyA: drivers[i % 3], bodyB: m, restLength: i % 4 === 0 ? 0 : 40, frequencyHz: 2 + (i % 5), dampingRatio: 0.1 });
    masses.push(m);
  }
  const links: BodyId[] = [];
  let prev = drivers[1];
  for (let k = 0; k < 4; k++) {
    const link = w.createBody({ kind: 'dynamic', position: [0, 20 * (k + 1)], mass: 1, inertia: 200, angularDamping: 0.5 });
    w.createPivot({ bodyA: prev, bodyB: link, anchor: [0, 20 * k] });
    if (k > 0) w.createAngularSpring({ bodyA: prev, bodyB: link, frequencyHz: 3, dampingRatio: 0.3 });
    links.push(link);
    prev = link;
  }
  return { drivers, masses, links };
}

describe('box2d3 batched reads', () => {
  it('equal the per-body getters bit for bit, through teleports, writes and bodies that come and go', async () => {
    const B = await loadBox2D3();
    const w = new Box2D3World(B, { gravity: [0, 400], pixelsPerMeter: PPM });
    const { drivers, masses, links } = scene(w);
    const particles: BodyId[] = [];
    let compared = 0;
    const check = (ids: BodyId[], when: string) => {
      const want = fromGetters(B, w, ids);
      const xf = w.readTransforms(ids, new Float64Array(3 * ids.length));
      const vel = w.readVelocities(ids, new Float64Array(2 * ids.length));
      const pos = w.readPositions(ids, new Float64Array(2 * ids.length));
      expect(bitDiffs(xf, want.xf), `transforms ${when}`).toEqual([]);
      expect(bitDiffs(vel, want.vel), `velocities ${when}`).toEqual([]);
      expect(bitDiffs(pos, Float64Array.from(ids.flatMap((_, i) => [want.xf[3 * i], want.xf[3 * i + 1]]))), `positions ${when}`).toEqual([]);
      ids.forEach((id, i) => {
        expect(Object.is(w.getAngle(id), want.xf[3 * i + 2])).toBe(true);
        expect(w.getPosition(id)).toEqual([want.xf[3 * i], want.xf[3 * i + 1]]);
        expect(w.getVelocity(id)).toEqual([want.vel[2 * i], want.vel[2 * i + 1]]);
      });
      compared += ids.length;
    };
    // Bodies just created (kinematic, rotated, with velocities) read what Box2D stored.
    check([...drivers, ...masses, ...links], 'created');
    for (let f = 0; f < 120; f++) {
      drivers.forEach((d, i) => w.setKinematicTarget(d, [-150 + 150 * i + 60 * Math.sin(f / 9 + i), 30 * Math.cos(f / 7)], 0.2 * Math.sin(f / 11)));
      w.applyForce(masses[f % masses.length], [300, -200]);
      // A particle a frame; the oldest goes after 10, so Box2D hands the freed indices out again.
      particles.push(w.createBody({ kind: 'dynamic', position: [-100 + (f % 20) * 10, -40], velocity: [20, 50], bullet: true, fixedRotation: true, shapes: [{ type: 'circle', radius: 3, density: 0.02 }] }));
      if (particles.length > 10) w.destroyBody(particles.shift()!);
      check([particles[particles.length - 1]], `created, frame ${f}`);
      if (f % 17 === 5) {
        w.setTransform(masses[3], [10, 10], 0.5);
        w.setVelocity(links[2], [-40, 15]);
        check([masses[3], links[2]], `after writes, frame ${f}`);
      }
      w.step(1 / 24, 8);
      check([...drivers, ...masses, ...links, ...particles], `frame ${f}`);
    }
    // The fast path was taken (an update of the binding that changes the layout fails here first).
    const internals = w as unknown as Internals;
    expect(internals.heap?.states).toBe(true);
    expect(internals.worldAt).toBeGreaterThan(0);
    expect(compared).toBeGreaterThan(120 * 19);
    w.destroy();
  });

  it('frees every binding object it allocates: no WASM heap growth from reads, writes or a long run', async () => {
    const B = await loadBox2D3();
    const allocated = () => B.GetMemoryStats().allocatedSpace;
    const before = allocated();
    const w = new Box2D3World(B, { gravity: [0, 400], pixelsPerMeter: PPM });
    // No shapes on the masses, so Box2D's own arrays (contacts, pairs) stop growing early.
    const drivers = [0, 1].map((i) => w.createBody({ kind: 'kinematic', position: [-100 + 200 * i, 0] }));
    const masses = [0, 1, 2, 3, 4, 5].map((i) => w.createBody({ kind: 'dynamic', position: [-100 + 40 * i, 50], mass: 1 }));
    masses.forEach((m, i) => w.createSpring({ bodyA: drivers[i % 2], bodyB: m, restLength: i % 3 === 0 ? 0 : 30, frequencyHz: 3, dampingRatio: 0.2 }));
    const particles: BodyId[] = [];
    const buf = new Float64Array(3 * 16);
    const frame = (f: number) => {
      drivers.forEach((d, i) => w.setKinematicTarget(d, [-100 + 200 * i + 50 * Math.sin(f / 9 + i), 0], 0.1 * Math.sin(f / 13)));
      w.applyForce(masses[f % masses.length], [300, -200]);
      particles.push(w.createBody({ kind: 'dynamic', position: [-100 + (f % 20) * 10, -40], velocity: [20, 50], bullet: true, shapes: [{ type: 'circle', radius: 3, density: 0.02, filter: { category: 2, mask: 0 } }] }));
      if (particles.length > 10) w.destroyBody(particles.shift()!);
      w.step(1 / 24, 8);
      w.readTransforms(masses, buf);
      w.readVelocities(particles, buf);
      w.setSpringParams(1, { frequencyHz: 2 + (f % 3), dampingRatio: 0.1 });
    };
    let f = 0;
    for (; f < 200; f++) frame(f);
    const warm = allocated();
    for (; f < 3200; f++) frame(f);
    expect(allocated() - warm, 'bytes the WASM heap grew over 3000 steps').toBe(0);
    // Reads through the getters (after writes) and every write, many times between two steps.
    for (let i = 0; i < 2000; i++) {
      const m = masses[i % masses.length];
      w.setTransform(m, [i % 50, 20], 0.01 * i);
      w.setVelocity(m, [i % 7, -3]);
      w.getPosition(m);
      w.getAngle(m);
      w.getVelocity(m);
      w.readTransforms(masses, buf);
      w.applyForce(m, [1, 2], [3, 4]);
      w.applyTorque(m, 5);
      w.setSpringParams(1 + (i % 6), { frequencyHz: 1 + (i % 4), dampingRatio: 0.2 });
      w.setKinematicTarget(drivers[i % 2], [i % 30, 0], 0.2, i % 2 === 0);
    }
    expect(allocated() - warm, 'bytes the WASM heap grew over 2000 rounds of reads and writes').toBe(0);
    w.destroy();
    expect(allocated(), 'bytes still allocated after destroy').toBe(before);
  });
});
