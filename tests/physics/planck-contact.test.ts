/**
 * planck-contact.ts sets up and solves the contacts of an island's velocity and position
 * iterations with its own scalar code; with it switched off the same islands run planck's
 * initConstraint, initVelocityConstraint, warmStartConstraint, solveVelocityConstraint,
 * storeConstraintImpulses and solvePositionConstraint (planck-island.ts's path, checked against
 * planck in planck-island.test.ts). The two must agree to the last bit (the examples also with
 * planck-narrow.ts's contact update against planck's): (1) a busy world (a jointed chain of
 * every joint kind swung over static ground, boxes and circles landing: one-point and two-point
 * block-solved contacts, some with restitution) hashed after every step; (2) every example scene in public/examples played
 * on planck, all bodies, contact impulses and joint impulses hashed after every substep.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterEach, describe, expect, it } from 'vitest';
import { Box, Circle, RevoluteJoint, Vec2, World, type Body } from 'planck';
import { installIslandSolver } from '../../src/core/physics/planck-island';
import { contactSolver } from '../../src/core/physics/planck-contact';
import { narrowPhase } from '../../src/core/physics/planck-narrow';
import { RigidPivot, RigidPrismatic } from '../../src/core/physics/planck-rigid';
import { SoftSpringJoint } from '../../src/core/physics/planck-joint';
import { Random } from '../../src/core/util/random';
import { BitHash as Hash, hashBodies } from './helpers';
import { EXAMPLES_DIR, loadCharacter, loadPerformance } from '../../src/node/load';
import { Simulation } from '../../src/core/sim/simulation';
import { applyScript } from '../../src/core/sim/trace';
import { createSecondaryMotion } from '../../src/core/rigs/index';

interface WorldInternals {
  m_contactList: { m_next: unknown; m_touchingFlag: boolean; m_manifold: { pointCount: number; points: { normalImpulse: number; tangentImpulse: number }[] } } | null;
  m_jointList: { m_next: unknown; m_impulse?: { x: number; y: number; z?: number } | number; ix?: number; iy?: number } | null;
}

/** Every body's state, every contact's and joint's accumulated impulses. */
function hashWorld(world: World, h: Hash): { touching1: number; touching2: number } {
  const w = world as unknown as WorldInternals;
  hashBodies(world, h);
  let touching1 = 0, touching2 = 0;
  for (let c = w.m_contactList; c; c = c.m_next as typeof c) {
    const m = c.m_manifold;
    if (c.m_touchingFlag && m.pointCount === 1) touching1++;
    if (c.m_touchingFlag && m.pointCount === 2) touching2++;
    for (let i = 0; i < m.pointCount; i++) {
      h.add(m.points[i].normalImpulse);
      h.add(m.points[i].tangentImpulse);
    }
  }
  for (let j = w.m_jointList; j; j = j.m_next as typeof j) {
    const I = j.m_impulse;
    if (typeof I === 'number') h.add(I);
    else if (I) {
      h.add(I.x);
      h.add(I.y);
      h.add(I.z ?? 0);
    }
    if (typeof j.ix === 'number') {
      h.add(j.ix);
      h.add(j.iy ?? 0);
    }
  }
  return { touching1, touching2 };
}

afterEach(() => {
  contactSolver.enabled = true;
  narrowPhase.enabled = true;
});

/** A kinematic driver swinging a jointed chain over static ground, loose boxes and circles landing on it. */
function run(ours: boolean): { hashes: number[]; touching1: number; touching2: number; nonFinite: number } {
  contactSolver.enabled = ours;
  const world = new World({ gravity: Vec2(0, 9.8), allowSleep: false, warmStarting: true, continuousPhysics: true, subStepping: false, blockSolve: true });
  installIslandSolver(world);
  const r = new Random(11);
  const driver = world.createBody({ type: 'kinematic', position: Vec2(0, 0) });
  const ground = world.createBody({ type: 'static', position: Vec2(0, 6) });
  ground.createFixture({ shape: new Box(16, 0.2), friction: 0.6 });
  const modes = ['point', 'distance', 'axis', 'angle'] as const;
  const chain: Body[] = [];
  let prev = driver;
  for (let i = 0; i < 12; i++) {
    const b = world.createBody({ type: 'dynamic', position: Vec2(0.6 * (i + 1), 0.1 * i), angularDamping: 0.1 });
    b.createFixture({ shape: new Box(0.25, 0.08), density: 1, friction: 0.3, filterGroupIndex: -1 });
    const anchor = Vec2(0.6 * i + 0.3, 0.05 * i);
    if (i % 4 === 0) world.createJoint(new RigidPivot({}, prev, b, anchor));
    else if (i % 4 === 1) world.createJoint(new RigidPrismatic({ enableLimit: true, lowerTranslation: -0.04, upperTranslation: 0.06 }, prev, b, anchor, Vec2(1, 0.3)));
    else if (i % 4 === 2) world.createJoint(new RevoluteJoint({ enableLimit: true, lowerAngle: -0.3, upperAngle: 0.4 }, prev, b, anchor));
    else world.createJoint(new RigidPrismatic({ enableMotor: i === 7, motorSpeed: 0.2, maxMotorForce: 3 }, prev, b, anchor, Vec2(0.2, 1)));
    const mode = modes[i % 4];
    world.createJoint(new SoftSpringJoint(prev, b, { mode, hz: 2 + i, zeta: 0.3, rest: mode === 'angle' ? 0.1 : 0.4, localAnchorA: Vec2(0.1, 0), localAnchorB: Vec2(-0.1, 0.02), localAxisA: Vec2(0.6, 0.8) }));
    chain.push(b);
    prev = b;
  }
  for (let i = 0; i < 24; i++) {
    const b = world.createBody({ type: 'dynamic', position: Vec2(r.range(-4, 9), r.range(-5, 3)), angle: r.range(0, 3), angularVelocity: r.range(-4, 4) });
    b.createFixture({ shape: i % 2 ? new Circle(0.15) : new Box(0.22, 0.12), density: 1, friction: 0.4, restitution: i % 3 ? 0 : 0.3 });
  }
  const hashes: number[] = [];
  let touching1 = 0, touching2 = 0, nonFinite = 0;
  for (let step = 0; step < 400; step++) {
    const t = step / 120;
    driver.setLinearVelocity(Vec2(2 * Math.cos(3 * t), 1.5 * Math.sin(2 * t)));
    driver.setAngularVelocity(Math.sin(t));
    chain[5].applyForceToCenter(Vec2(0.4 * Math.sin(5 * t), -0.3), false);
    world.step(1 / 120, 8, 3);
    const h = new Hash();
    const n = hashWorld(world, h);
    touching1 += n.touching1;
    touching2 += n.touching2;
    nonFinite += h.nonFinite;
    hashes.push(h.h);
  }
  return { hashes, touching1, touching2, nonFinite };
}

describe('planck contact solver', () => {
  it("matches planck's contact solve bit for bit", () => {
    const planck = run(false);
    const ours = run(true);
    expect(ours.hashes).toEqual(planck.hashes);
    expect(ours.nonFinite).toBe(0);
    // One-point (circles) and two-point (boxes, block solver) contacts touched on many steps.
    expect(ours.touching1).toBeGreaterThan(400);
    expect(ours.touching2).toBeGreaterThan(400);
  });

  it("plays every example scene the same as planck's contact solve, substep for substep", async () => {
    const examples = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'index.json'), 'utf8')) as { name: string }[];
    const step = World.prototype.step;
    let h = new Hash();
    let contacts1 = 0, contacts2 = 0;
    World.prototype.step = function (this: World, ...a: Parameters<World['step']>) {
      const out = step.apply(this, a);
      const n = hashWorld(this, h);
      contacts1 += n.touching1;
      contacts2 += n.touching2;
      return out;
    };
    try {
      for (const { name } of examples) {
        const loaded = loadCharacter(name);
        loaded.doc.simulation.backend = 'planck';
        const perf = loadPerformance(join(EXAMPLES_DIR, name, 'performance.json'), loaded.doc);
        const play = async (ours: boolean): Promise<{ hash: number; nonFinite: number }> => {
          contactSolver.enabled = ours;
          narrowPhase.enabled = ours;
          h = new Hash();
          const secondary = await createSecondaryMotion(loaded.prepared, { backend: 'planck' });
          const sim = new Simulation(loaded.prepared, { secondary });
          sim.reset();
          for (let f = 0; f < 160; f++) {
            applyScript(sim, perf, f);
            if (f === 0) sim.reset(true);
            else sim.step();
          }
          sim.destroy();
          return { hash: h.h, nonFinite: h.nonFinite };
        };
        const a = await play(false);
        const b = await play(true);
        expect(b.hash, name).toBe(a.hash);
        expect(b.nonFinite, name).toBe(0);
      }
    } finally {
      World.prototype.step = step;
    }
    // The examples have both kinds of contact (rain's drops on the umbrella: one point).
    expect(contacts1).toBeGreaterThan(1000);
    expect(contacts2).toBeGreaterThan(0);
  }, 240_000);
});
