/**
 * The planck joints we run (planck-rigid.ts's RigidPivot / RigidPrismatic, planck-joint.ts's
 * SoftSpringJoint) inside our island solver (planck-island.ts) must give the same bits as (1)
 * planck's own RevoluteJoint / PrismaticJoint on planck's own solver and (2) for the soft
 * springs, which planck lacks, a reference spring written here against planck's body objects.
 * The scene mixes springs of every mode, pivots, sliders with and without limits, planck's own
 * limited revolute joints and a prismatic motor, contacts on jointed bodies, and joints and
 * bodies made and removed on the way (islands searched again).
 */
import { describe, expect, it } from 'vitest';
import { Box, Circle, Joint, PrismaticJoint, RevoluteJoint, Vec2, World, type Body, type TimeStep } from 'planck';
import { softInto, wrapAngle } from '../../src/core/physics/soft';
import { installIslandSolver } from '../../src/core/physics/planck-island';
import { RigidPivot, RigidPrismatic } from '../../src/core/physics/planck-rigid';
import { SoftSpringJoint, type BodyInternals, type SoftJointOptions } from '../../src/core/physics/planck-joint';
import { Random } from '../../src/core/util/random';

interface JointInternals {
  m_next: JointInternals | null;
  m_impulse?: { x: number; y: number; z?: number } | number;
  m_limitState?: number;
  ix?: number;
  iy?: number;
}

/** Every body's position, angle and velocities, every joint's accumulated impulse and limit state. */
function state(world: World): number[] {
  const out: number[] = [];
  for (let b = world.getBodyList(); b; b = b.getNext()) {
    const p = b.getPosition(), v = b.getLinearVelocity();
    out.push(p.x, p.y, b.getAngle(), v.x, v.y, b.getAngularVelocity());
  }
  for (let j = world.getJointList() as unknown as JointInternals | null; j; j = j.m_next) {
    const I = j.m_impulse;
    if (typeof I === 'number') out.push(I);
    else if (I) out.push(I.x, I.y, I.z ?? 0);
    if (typeof j.ix === 'number') out.push(j.ix, j.iy ?? 0);
    if (typeof j.m_limitState === 'number') out.push(j.m_limitState);
  }
  return out;
}

/**
 * The reference spring: Box2D v3's soft step (soft.ts's coefficients) in the operation order the
 * engine has always used, read and written through planck's body objects, one joint at a time.
 */
class ReferenceSpring extends Joint {
  readonly softOnly = true;
  private readonly o: SoftJointOptions;
  private readonly A: BodyInternals;
  private readonly B: BodyInternals;
  private on = false;
  private sc = { massScale: 0, impulseScale: 0 };
  private r = [0, 0, 0, 0];
  private u = [0, 0, 0, 0];
  private kinv = [0, 0, 0];
  private mass = 0;
  private bias = [0, 0];
  ix = 0;
  iy = 0;
  constructor(a: Body, b: Body, o: SoftJointOptions) {
    super({ collideConnected: true }, a, b);
    this.o = o;
    this.A = a as unknown as BodyInternals;
    this.B = b as unknown as BodyInternals;
  }
  getAnchorA(): Vec2 {
    return Vec2(0, 0);
  }
  getAnchorB(): Vec2 {
    return Vec2(0, 0);
  }
  getReactionForce(): Vec2 {
    return Vec2(0, 0);
  }
  getReactionTorque(): number {
    return 0;
  }
  _reset(): void {}
  /** P on A (minus) and B (plus) with angular parts LA, LB. */
  private push(Px: number, Py: number, LA: number, LB: number): void {
    const a = this.A, b = this.B;
    a.c_velocity.v.x -= a.m_invMass * Px;
    a.c_velocity.v.y -= a.m_invMass * Py;
    a.c_velocity.w -= a.m_invI * LA;
    b.c_velocity.v.x += b.m_invMass * Px;
    b.c_velocity.v.y += b.m_invMass * Py;
    b.c_velocity.w += b.m_invI * LB;
  }
  private apply(px: number, py: number): void {
    const mode = this.o.mode;
    if (mode === 'angle') {
      this.A.c_velocity.w -= this.A.m_invI * px;
      this.B.c_velocity.w += this.B.m_invI * px;
    } else if (mode === 'point') this.push(px, py, this.r[0] * py - this.r[1] * px, this.r[2] * py - this.r[3] * px);
    else this.push(px * this.u[0], px * this.u[1], px * this.u[2], px * this.u[3]);
  }
  initVelocityConstraints(step: TimeStep): void {
    const { A, B, o } = this;
    const mA = A.m_invMass, mB = B.m_invMass, iA = A.m_invI, iB = B.m_invI;
    const rate = softInto(o.hz, o.zeta, step.dt, this.sc);
    this.on = o.hz > 0 && mA + mB > 0;
    if (!this.on) {
      this.ix = this.iy = 0;
      return;
    }
    if (o.mode === 'angle') {
      const k = iA + iB;
      this.mass = k > 0 ? 1 / k : 0;
      this.on = k > 0;
      this.bias[0] = rate * wrapAngle(B.c_position.a - A.c_position.a - o.rest);
    } else {
      const ca = Math.cos(A.c_position.a), sa = Math.sin(A.c_position.a);
      const cb = Math.cos(B.c_position.a), sb = Math.sin(B.c_position.a);
      const la = o.localAnchorA ?? { x: 0, y: 0 }, lb = o.localAnchorB ?? { x: 0, y: 0 };
      const pax = la.x - A.m_sweep.localCenter.x, pay = la.y - A.m_sweep.localCenter.y;
      const pbx = lb.x - B.m_sweep.localCenter.x, pby = lb.y - B.m_sweep.localCenter.y;
      const rAx = ca * pax - sa * pay, rAy = sa * pax + ca * pay;
      const rBx = cb * pbx - sb * pby, rBy = sb * pbx + cb * pby;
      this.r = [rAx, rAy, rBx, rBy];
      const dx = B.c_position.c.x + rBx - A.c_position.c.x - rAx;
      const dy = B.c_position.c.y + rBy - A.c_position.c.y - rAy;
      if (o.mode === 'point') {
        const a11 = mA + mB + rAy * rAy * iA + rBy * rBy * iB;
        const a12 = -rAy * rAx * iA - rBy * rBx * iB;
        const a22 = mA + mB + rAx * rAx * iA + rBx * rBx * iB;
        let det = a11 * a22 - a12 * a12;
        det = det !== 0 ? 1 / det : 0;
        this.kinv = [det * a22, -det * a12, det * a11];
        this.bias = [rate * dx, rate * dy];
      } else {
        let ux: number, uy: number, C: number, a1: number;
        if (o.mode === 'distance') {
          const len = Math.sqrt(dx * dx + dy * dy);
          if (len < 1e-9) {
            this.on = false;
            this.ix = 0;
            return;
          }
          ux = dx / len;
          uy = dy / len;
          a1 = rAx * uy - rAy * ux;
          C = len - o.rest;
        } else {
          const ax = o.localAxisA ?? { x: 1, y: 0 };
          ux = ca * ax.x - sa * ax.y;
          uy = sa * ax.x + ca * ax.y;
          a1 = (dx + rAx) * uy - (dy + rAy) * ux;
          C = dx * ux + dy * uy - o.rest;
        }
        const a2 = rBx * uy - rBy * ux;
        this.u = [ux, uy, a1, a2];
        const k = mA + mB + iA * a1 * a1 + iB * a2 * a2;
        this.mass = k > 0 ? 1 / k : 0;
        this.bias[0] = rate * C;
      }
    }
    if (step.warmStarting) {
      this.ix *= step.dtRatio;
      this.iy *= step.dtRatio;
      this.apply(this.ix, this.iy);
    } else this.ix = this.iy = 0;
  }
  solveVelocityConstraints(): void {
    if (!this.on) return;
    const a = this.A.c_velocity, b = this.B.c_velocity;
    const { massScale, impulseScale } = this.sc;
    if (this.o.mode === 'point') {
      const [rAx, rAy, rBx, rBy] = this.r;
      const cx = b.v.x - b.w * rBy - a.v.x + a.w * rAy + this.bias[0];
      const cy = b.v.y + b.w * rBx - a.v.y - a.w * rAx + this.bias[1];
      const [k11, k12, k22] = this.kinv;
      const px = -massScale * (k11 * cx + k12 * cy) - impulseScale * this.ix;
      const py = -massScale * (k12 * cx + k22 * cy) - impulseScale * this.iy;
      this.ix += px;
      this.iy += py;
      this.apply(px, py);
      return;
    }
    const cdot = this.o.mode === 'angle' ? b.w - a.w : this.u[0] * (b.v.x - a.v.x) + this.u[1] * (b.v.y - a.v.y) + this.u[3] * b.w - this.u[2] * a.w;
    const imp = -massScale * this.mass * (cdot + this.bias[0]) - impulseScale * this.ix;
    this.ix += imp;
    this.apply(imp, 0);
  }
  solvePositionConstraints(): boolean {
    return true;
  }
}

interface Options {
  /** planck's RevoluteJoint / PrismaticJoint (true) or ours. */
  planckJoints: boolean;
  /** The reference spring instead of SoftSpringJoint. */
  referenceSprings?: boolean;
  /** Install our island solver. */
  island: boolean;
  springs: boolean;
}

/**
 * A kinematic driver swinging a chain of boxes on pivots, sliders (limited, free, one with a
 * motor), planck's limited revolute joints and springs of every mode over static ground, loose
 * boxes and circles landing on it and on the chain; a joint removed, a body with a joint added,
 * a body deactivated and reactivated. Per step: the world's state.
 */
function play(o: Options, steps = 420): number[][] {
  const world = new World({ gravity: Vec2(0, 9.8), allowSleep: false, warmStarting: true, continuousPhysics: true, subStepping: false, blockSolve: true });
  if (o.island) installIslandSolver(world);
  const r = new Random(17);
  const driver = world.createBody({ type: 'kinematic', position: Vec2(0, 0) });
  const ground = world.createBody({ type: 'static', position: Vec2(0, 5) });
  ground.createFixture({ shape: new Box(16, 0.2), friction: 0.6 });
  const modes = ['point', 'distance', 'axis', 'angle'] as const;
  const chain: Body[] = [];
  const joints: Joint[] = [];
  let prev = driver;
  for (let i = 0; i < 12; i++) {
    const b = world.createBody({ type: 'dynamic', position: Vec2(0.6 * (i + 1), 0.1 * i), angularDamping: 0.1, linearDamping: 0.05 * (i % 3) });
    b.createFixture({ shape: new Box(0.25, 0.08), density: 1, friction: 0.3, filterGroupIndex: -1 });
    const anchor = Vec2(0.6 * i + 0.3, 0.05 * i);
    const k = i % 4;
    if (k === 0) joints.push(world.createJoint(new (o.planckJoints ? RevoluteJoint : RigidPivot)({}, prev, b, anchor))!);
    else if (k === 1) {
      const def = { enableLimit: true, lowerTranslation: -0.04, upperTranslation: 0.06 };
      joints.push(world.createJoint(new (o.planckJoints ? PrismaticJoint : RigidPrismatic)(def, prev, b, anchor, Vec2(1, 0.3)))!);
    } else if (k === 2) joints.push(world.createJoint(new RevoluteJoint({ enableLimit: true, lowerAngle: -0.3, upperAngle: 0.4 }, prev, b, anchor))!);
    else {
      const def = i === 7 ? { enableMotor: true, motorSpeed: 0.2, maxMotorForce: 3 } : {};
      joints.push(world.createJoint(new (o.planckJoints ? PrismaticJoint : RigidPrismatic)(def, prev, b, anchor, Vec2(0.2, 1)))!);
    }
    if (o.springs) {
      const mode = modes[i % 4];
      const def: SoftJointOptions = { mode, hz: 2 + i, zeta: 0.3, rest: mode === 'angle' ? 0.1 : 0.4, localAnchorA: Vec2(0.1, 0), localAnchorB: Vec2(-0.1, 0.02), localAxisA: Vec2(0.6, 0.8) };
      world.createJoint(new (o.referenceSprings ? ReferenceSpring : SoftSpringJoint)(prev, b, def));
    }
    chain.push(b);
    prev = b;
  }
  const loose: Body[] = [];
  for (let i = 0; i < 20; i++) {
    const b = world.createBody({ type: 'dynamic', position: Vec2(r.range(-3, 8), r.range(-5, 3)), angle: r.range(0, 3), angularVelocity: r.range(-4, 4) });
    b.createFixture({ shape: i % 2 ? new Circle(0.15) : new Box(0.22, 0.12), density: 1, friction: 0.4, restitution: i % 3 ? 0 : 0.3 });
    loose.push(b);
  }
  const out: number[][] = [];
  for (let step = 0; step < steps; step++) {
    if (step === 120) world.destroyJoint(joints[4]);
    if (step === 180) {
      const b = world.createBody({ type: 'dynamic', position: Vec2(2, -1) });
      b.createFixture({ shape: new Box(0.3, 0.2), density: 2 });
      world.createJoint(new (o.planckJoints ? RevoluteJoint : RigidPivot)({}, chain[3], b, Vec2(2, -0.5)));
      if (o.springs) world.createJoint(new (o.referenceSprings ? ReferenceSpring : SoftSpringJoint)(chain[9], b, { mode: 'point', hz: 3, zeta: 0.5, rest: 0 }));
    }
    if (step === 240) world.destroyBody(loose[2]);
    if (step === 260) chain[6].setActive(false);
    if (step === 300) chain[6].setActive(true);
    const t = step / 120;
    driver.setLinearVelocity(Vec2(2 * Math.cos(3 * t), 1.5 * Math.sin(2 * t)));
    driver.setAngularVelocity(Math.sin(t));
    chain[5].applyForceToCenter(Vec2(0.4 * Math.sin(5 * t), -0.3), false);
    world.step(1 / 120, 8, 3);
    out.push(state(world));
  }
  return out;
}

/** The first step and value where two runs differ, or null. */
function firstDifference(a: number[][], b: number[][]): string | null {
  if (a.length !== b.length) return `${a.length} vs ${b.length} steps`;
  for (let s = 0; s < a.length; s++) {
    if (a[s].length !== b[s].length) return `step ${s}: ${a[s].length} vs ${b[s].length} values`;
    for (let i = 0; i < a[s].length; i++) if (!Object.is(a[s][i], b[s][i])) return `step ${s} value ${i}: ${a[s][i]} vs ${b[s][i]}`;
  }
  return null;
}

describe('planck joints in our island solver', () => {
  it("matches planck's RevoluteJoint and PrismaticJoint on planck's solver bit for bit", () => {
    const planck = play({ planckJoints: true, island: false, springs: false });
    const ours = play({ planckJoints: false, island: true, springs: false });
    expect(firstDifference(planck, ours)).toBeNull();
    // The chain swings and lands on the ground (contacts on jointed bodies), all finite.
    const last = planck[planck.length - 1];
    expect(last.every(Number.isFinite)).toBe(true);
    let lowest = -Infinity;
    for (let b = 1; b <= 12; b++) lowest = Math.max(lowest, last[6 * b + 1]);
    expect(lowest).toBeGreaterThan(4);
  });

  it('runs the springs as the reference spring does, bit for bit', () => {
    const reference = play({ planckJoints: true, island: false, springs: true, referenceSprings: true });
    const ours = play({ planckJoints: false, island: true, springs: true });
    expect(firstDifference(reference, ours)).toBeNull();
    expect(ours[ours.length - 1].every(Number.isFinite)).toBe(true);
  });
});
