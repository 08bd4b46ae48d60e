/**
 * planck-island.ts redoes planck's island solver (never-sleeping worlds) and leaves soft springs
 * out of the position iterations; it must give planck's results to the last bit. Two identical
 * worlds, one on planck's solver and one on ours: a kinematic driver swinging a chain of boxes on
 * pivots, sliders and soft springs of every mode, with damping, gravity scales and forces, boxes
 * and circles tumbling onto static ground (contacts join and leave islands), several islands.
 */
import { describe, expect, it } from 'vitest';
import { Box, Circle, Vec2, World, type Body } from 'planck';
import { installIslandSolver } from '../../src/core/physics/planck-island';
import { RigidPivot, RigidPrismatic } from '../../src/core/physics/planck-rigid';
import { SoftSpringJoint } from '../../src/core/physics/planck-joint';
import { Random } from '../../src/core/util/random';

function build(ours: boolean, allowSleep = false, withLoose = true): { world: World; driver: Body; forced: Body[]; loose: Body[]; chain: Body[] } {
  const world = new World({ gravity: Vec2(0, 9.8), allowSleep, warmStarting: true, continuousPhysics: true, subStepping: false, blockSolve: true });
  if (ours) installIslandSolver(world);
  const r = new Random(5);
  const driver = world.createBody({ type: 'kinematic', position: Vec2(0, 0) });
  const ground = world.createBody({ type: 'static', position: Vec2(0, 7) });
  ground.createFixture({ shape: new Box(14, 0.2), friction: 0.5 });
  const forced: Body[] = [];
  const loose: Body[] = [];
  const chain: Body[] = [];
  let prev = driver;
  const modes = ['point', 'distance', 'axis', 'angle'] as const;
  for (let i = 0; i < 10; i++) {
    const b = world.createBody({ type: 'dynamic', position: Vec2(0.6 * (i + 1), 0.1 * i), linearDamping: 0.1 * (i % 3), angularDamping: 0.2, gravityScale: i % 4 === 0 ? 0.5 : 1 });
    b.createFixture({ shape: new Box(0.25, 0.08), density: 1, friction: 0.3, filterGroupIndex: -1 });
    const anchor = Vec2(0.6 * i + 0.3, 0.05 * i);
    if (i % 3 === 0) world.createJoint(new RigidPivot({}, prev, b, anchor));
    else if (i % 3 === 1) world.createJoint(new RigidPrismatic({ enableLimit: true, lowerTranslation: -0.05, upperTranslation: 0.08 }, prev, b, anchor, Vec2(1, 0.3)));
    const mode = modes[i % 4];
    world.createJoint(new SoftSpringJoint(prev, b, { mode, hz: 2 + i, zeta: 0.3, rest: mode === 'angle' ? 0.1 : 0.5, localAnchorA: Vec2(0.1, 0), localAnchorB: Vec2(-0.1, 0), localAxisA: Vec2(0.6, 0.8) }));
    if (i % 2 === 0) forced.push(b);
    chain.push(b);
    prev = b;
  }
  // Loose bodies: their own islands until they land on the ground or the chain.
  for (let i = 0; i < (withLoose ? 14 : 0); i++) {
    const b = world.createBody({ type: 'dynamic', position: Vec2(r.range(-3, 8), r.range(-4, 4)), angle: r.range(0, 3), angularVelocity: r.range(-4, 4) });
    b.createFixture({ shape: i % 2 ? new Circle(0.15) : new Box(0.2, 0.12), density: 1, friction: 0.4, restitution: 0.2 });
    loose.push(b);
  }
  return { world, driver, forced, loose, chain };
}

/** Steps on which the island search ran (planck's solver: every step). */
let searches = 0;

function run(ours: boolean, allowSleep = false, withLoose = true): number[] {
  const { world, driver, forced, loose, chain } = build(ours, allowSleep, withLoose);
  // A lone static body far from everything (in no island until it is made dynamic).
  const lone = world.createBody({ type: 'static', position: Vec2(40, -5) });
  lone.createFixture({ shape: new Box(0.2, 0.2), density: 1 });
  searches = 0;
  const w = world as unknown as { m_jointList: unknown; m_solver: { m_stack: { push: (...a: unknown[]) => number } } };
  const stack = w.m_solver.m_stack;
  const push = stack.push;
  let pushed = false;
  stack.push = function (...a: unknown[]) {
    pushed = true;
    return push.apply(this, a);
  };
  for (let step = 0; step < 480; step++) {
    // Topology changes: a joint goes, a body comes, a body goes (the islands must follow).
    if (step === 150) world.destroyJoint(world.getJointList()!);
    if (step === 200) {
      const b = world.createBody({ type: 'dynamic', position: Vec2(1, -2) });
      b.createFixture({ shape: new Box(0.3, 0.3), density: 2 });
      world.createJoint(new RigidPivot({}, chain[4], b, Vec2(1, -1)));
    }
    if (step === 260) world.destroyBody(withLoose ? loose[3] : chain[7]);
    // Type and activity changes on bodies outside / inside the kept islands.
    if (step === 100) lone.setType('dynamic');
    if (step === 350) chain[2].setActive(false);
    if (step === 400) chain[2].setActive(true);
    if (step === 320) world.createJoint(new SoftSpringJoint(chain[0], chain[5], { mode: 'point', hz: 4, zeta: 0.5, rest: 0 }));
    pushed = false;
    const t = step / 120;
    driver.setLinearVelocity(Vec2(2 * Math.cos(3 * t), 1.5 * Math.sin(2 * t)));
    driver.setAngularVelocity(Math.sin(t));
    for (const b of forced) {
      b.applyForceToCenter(Vec2(0.3 * Math.sin(t + b.getPosition().x), -0.2), false);
      b.applyTorque(0.01 * Math.cos(t), false);
    }
    world.step(1 / 120, 8, 3);
    if (pushed) searches++;
  }
  const out: number[] = [];
  for (let b = world.getBodyList(); b; b = b.getNext()) out.push(b.getPosition().x, b.getPosition().y, b.getAngle(), b.getLinearVelocity().x, b.getLinearVelocity().y, b.getAngularVelocity());
  return out;
}

describe('planck island solver', () => {
  it('matches planck solveWorld/solveIsland bit for bit', () => {
    const a = run(false);
    const planckSearches = searches;
    const b = run(true);
    // The kept islands are reused on most steps (the search reruns when contacts begin or end).
    expect(planckSearches).toBe(480);
    expect(searches).toBeGreaterThan(3);
    expect(searches).toBeLessThan(480 * 0.8);
    expect(b.length).toBe(a.length);
    for (let i = 0; i < a.length; i++) expect(Object.is(b[i], a[i]), `value ${i}: ${b[i]} vs ${a[i]}`).toBe(true);
    // The scene really moves and lands (not a trivially equal rest state).
    expect(a.every(Number.isFinite)).toBe(true);
    expect(Math.max(...a.filter((_, i) => i % 6 === 1))).toBeGreaterThan(5);
  });

  it('follows joints and bodies made and removed on a rig without contacts', () => {
    const a = run(false, false, false), b = run(true, false, false);
    // Only the ground's contacts (and the topology, type and activity changes) rerun the search here.
    expect(searches).toBeGreaterThanOrEqual(5);
    expect(searches).toBeLessThan(480 * 0.2);
    expect(b.length).toBe(a.length);
    for (let i = 0; i < a.length; i++) expect(Object.is(b[i], a[i]), `value ${i}`).toBe(true);
  });

  it('leaves a world that may sleep to planck', () => {
    const a = run(false, true), b = run(true, true);
    for (let i = 0; i < a.length; i++) expect(Object.is(b[i], a[i])).toBe(true);
  });
});
