/**
 * planck-rigid.ts redoes planck's revolute and prismatic joint solvers without allocating; it
 * must give planck's results to the last bit (so traces do not change, and so a planck upgrade
 * that changes its joints shows up here). Two identical planck worlds, one with planck's joints
 * and one with ours: a chain of boxes on pivots and sliders (with and without limits, so limits
 * become active), driven by a swinging kinematic body, under gravity, with contacts.
 */
import { describe, expect, it } from 'vitest';
import { Box, PrismaticJoint, RevoluteJoint, Vec2, World, type Body } from 'planck';
import { RigidPivot, RigidPrismatic } from '../../src/core/physics/planck-rigid';

function build(ours: boolean): { world: World; bodies: Body[]; driver: Body; limited: unknown[] } {
  const world = new World({ gravity: Vec2(0, 9.8), allowSleep: false, warmStarting: true, continuousPhysics: true, subStepping: false, blockSolve: true });
  const driver = world.createBody({ type: 'kinematic', position: Vec2(0, 0) });
  const floor = world.createBody({ type: 'static', position: Vec2(0, 6) });
  floor.createFixture({ shape: new Box(10, 0.2), friction: 0.4 });
  const bodies: Body[] = [];
  const limited: unknown[] = [];
  let prev = driver;
  for (let i = 0; i < 8; i++) {
    const b = world.createBody({ type: 'dynamic', position: Vec2(0.6 * (i + 1), 0.1 * i), angularDamping: 0.2 });
    b.createFixture({ shape: new Box(0.25, 0.08), density: 1, friction: 0.3, filterGroupIndex: -1 });
    const anchor = Vec2(0.6 * i + 0.3, 0.05 * i);
    if (i % 2 === 0) {
      world.createJoint(new (ours ? RigidPivot : RevoluteJoint)({}, prev, b, anchor));
    } else {
      const withLimit = i % 4 === 1;
      const def = withLimit ? { enableLimit: true, lowerTranslation: -0.05, upperTranslation: 0.08 } : {};
      const j = world.createJoint(new (ours ? RigidPrismatic : PrismaticJoint)(def, prev, b, anchor, Vec2(1, 0.3)));
      if (withLimit) limited.push(j);
    }
    bodies.push(b);
    prev = b;
  }
  return { world, bodies, driver, limited };
}

describe('planck-rigid joints', () => {
  it('match planck RevoluteJoint and PrismaticJoint bit for bit, limits included', () => {
    const a = build(false), b = build(true);
    const h = 1 / 96;
    let differ = 0, moved = 0, atLimit = 0;
    for (let step = 0; step < 600; step++) {
      const t = step * h;
      for (const s of [a, b]) {
        s.driver.setLinearVelocity(Vec2(3 * Math.cos(4 * t), 2 * Math.sin(7 * t)));
        s.driver.setAngularVelocity(2 * Math.sin(3 * t));
        s.bodies[5].applyForceToCenter(Vec2(Math.sin(5 * t), 0), true);
        s.world.step(h, 8, 3);
      }
      for (const j of a.limited) if ((j as { m_limitState: number }).m_limitState !== 0) atLimit++;
      for (let i = 0; i < a.bodies.length; i++) {
        const p = a.bodies[i].getPosition(), q = b.bodies[i].getPosition();
        if (!Object.is(p.x, q.x) || !Object.is(p.y, q.y) || !Object.is(a.bodies[i].getAngle(), b.bodies[i].getAngle())) differ++;
      }
    }
    for (let i = 0; i < a.bodies.length; i++) moved = Math.max(moved, Math.abs(a.bodies[i].getPosition().y - 0.05 * i));
    expect(moved, 'the chain moved').toBeGreaterThan(0.5);
    expect(atLimit, 'substeps with a slider at its limit').toBeGreaterThan(50);
    expect(differ).toBe(0);
  });
});
