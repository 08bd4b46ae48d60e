/**
 * planck.js backend (default): pure JS, float64, synchronous. Scales pixels to metres
 * (1 m = pixelsPerMeter px). Springs are SoftSpringJoint (planck-joint.ts); pivots and the rigid
 * part of prismatic joints are planck's RevoluteJoint / PrismaticJoint (planck-rigid.ts: the same
 * maths without allocating). step(dt, n) calls
 * world.step(dt / n) n times, re-applying the frame's forces before each substep.
 */
import { Box, Circle, RevoluteJoint, Vec2 as PVec2, World, type Body, type Fixture, type Joint } from 'planck';
import { wrapAngle } from './soft';
import type { NormalizedBody, NormalizedFilter } from './validate';
import { DEFAULT_POINT_RADIUS_PX, WorldBase, type BodyRecBase, type JointRecBase, type NormalizedSpring } from './worldBase';
import { SoftSpringJoint } from './planck-joint';
import { RigidPivot, RigidPrismatic } from './planck-rigid';
import { installToiFirstPass } from './planck-toi';
import { installIslandSolver } from './planck-island';
import { installBroadPhase } from './planck-broadphase';
import { installNarrowPhase } from './planck-narrow';
import type { BodyId, JointId, PivotDef, PrismaticDef, Vec2, WorldOptions } from './types';

interface PlanckBody extends BodyRecBase {
  body: Body;
  /** Force (px units) and torque accumulated for the current frame. */
  fx: number;
  fy: number;
  torque: number;
  hasForce: boolean;
}

interface PlanckJoint extends JointRecBase {
  natives: Joint[];
  /** The spring part (absent on pivots). */
  spring: SoftSpringJoint | null;
}

export class PlanckWorld extends WorldBase<PlanckBody, PlanckJoint> {
  readonly backend = 'planck' as const;
  private readonly world: World;
  private readonly s: number;
  private readonly velocityIterations: number;
  private readonly positionIterations: number;
  /** Bodies with a force or torque this frame, in the order they got it (hasForce marks them). */
  private readonly forced: PlanckBody[] = [];

  constructor(options: WorldOptions = {}) {
    super(options.gravity, options.pixelsPerMeter);
    this.s = this.pixelsPerMeter;
    this.velocityIterations = Math.max(1, Math.round(options.velocityIterations ?? 8));
    this.positionIterations = Math.max(1, Math.round(options.positionIterations ?? 3));
    this.world = new World({
      gravity: PVec2(this.gravity[0] / this.s, this.gravity[1] / this.s),
      allowSleep: false,
      warmStarting: true,
      continuousPhysics: true,
      subStepping: false,
      blockSolve: true,
    });
    keepSolverCapacity(this.world);
    installToiFirstPass(this.world);
    installIslandSolver(this.world);
    installBroadPhase(this.world);
    installNarrowPhase(this.world);
  }

  private v(x: number, y: number): PVec2 {
    return PVec2(x / this.s, y / this.s);
  }

  /** Scratch vector for the per-frame calls (planck copies what it is given). */
  private readonly scratch = PVec2(0, 0);
  /** (x, y) in metres in the scratch vector: px in, like v() but without allocating. */
  private m(x: number, y: number): PVec2 {
    this.scratch.x = x / this.s;
    this.scratch.y = y / this.s;
    return this.scratch;
  }

  protected makeBody(id: BodyId, d: NormalizedBody): PlanckBody {
    const s = this.s;
    const body = this.world.createBody({
      type: d.kind,
      position: this.v(d.x, d.y),
      angle: d.angle,
      linearVelocity: d.kind === 'static' ? PVec2(0, 0) : this.v(d.vx, d.vy),
      angularVelocity: d.kind === 'static' ? 0 : d.w,
      linearDamping: d.linearDamping,
      angularDamping: d.angularDamping,
      gravityScale: d.gravityScale,
      fixedRotation: d.fixedRotation,
      bullet: d.bullet,
      allowSleep: false,
      awake: true,
    });
    let dense = false;
    for (const sh of d.shapes) {
      const shape =
        sh.type === 'box'
          ? new Box(sh.hx / s, sh.hy / s, this.v(sh.ox, sh.oy), sh.angle)
          : new Circle(this.v(sh.ox, sh.oy), sh.hx / s);
      body.createFixture({
        shape,
        density: sh.density * s * s,
        friction: sh.friction,
        restitution: sh.restitution,
        filterCategoryBits: sh.filter.category,
        filterMaskBits: sh.filter.mask,
        filterGroupIndex: sh.filter.group,
      });
      if (sh.density > 0) dense = true;
    }
    let mass = 0;
    let inertia = 0;
    if (d.kind === 'dynamic') {
      const md = { mass: 0, center: PVec2(0, 0), I: 0 };
      body.getMassData(md);
      const c2 = md.center.x * md.center.x + md.center.y * md.center.y;
      if (dense) {
        const shapeMass = md.mass;
        const iCenter = md.I - shapeMass * c2;
        mass = d.mass ?? shapeMass;
        inertia = (iCenter * (mass / shapeMass)) * s * s;
      } else {
        mass = d.mass ?? 1;
        inertia = d.inertia ?? 0.5 * mass * DEFAULT_POINT_RADIUS_PX * DEFAULT_POINT_RADIUS_PX;
        md.center = PVec2(0, 0);
      }
      const cc = dense ? c2 : 0;
      body.setMassData({ mass, center: md.center, I: inertia / (s * s) + mass * cc });
      if (d.fixedRotation) inertia = 0;
    }
    return { id, kind: d.kind, mass, inertia, joints: new Set(), target: null, moving: false, body, fx: 0, fy: 0, torque: 0, hasForce: false };
  }

  protected freeBody(rec: PlanckBody): void {
    if (rec.hasForce) this.forced.splice(this.forced.indexOf(rec), 1);
    this.world.destroyBody(rec.body);
  }

  private newJoint(rec: Omit<PlanckJoint, 'natives' | 'spring'>, natives: Joint[], spring: SoftSpringJoint | null): PlanckJoint {
    for (const j of natives) this.world.createJoint(j);
    return { ...rec, natives, spring };
  }

  protected makeSpring(id: JointId, d: NormalizedSpring): PlanckJoint {
    const a = this.bodies.get(d.bodyA)!.body;
    const b = this.bodies.get(d.bodyB)!.body;
    const zero = d.restLength === 0;
    const spring = new SoftSpringJoint(a, b, {
      mode: zero ? 'point' : 'distance',
      hz: d.hz,
      zeta: d.zeta,
      rest: d.restLength / this.s,
      localAnchorA: this.v(d.ax, d.ay),
      localAnchorB: this.v(d.bx, d.by),
    });
    const base = { id, kind: zero ? ('pointSpring' as const) : ('spring' as const), bodyA: d.bodyA, bodyB: d.bodyB, hz: d.hz, zeta: d.zeta, restLength: d.restLength, referenceAngle: 0 };
    return this.newJoint(base, [spring], spring);
  }

  protected makeAngularSpring(id: JointId, A: PlanckBody, B: PlanckBody, hz: number, zeta: number, reference: number | undefined): PlanckJoint {
    const ref = reference ?? wrapAngle(B.body.getAngle() - A.body.getAngle());
    const spring = new SoftSpringJoint(A.body, B.body, { mode: 'angle', hz, zeta, rest: ref });
    return this.newJoint({ id, kind: 'angularSpring', bodyA: A.id, bodyB: B.id, hz, zeta, restLength: 0, referenceAngle: ref }, [spring], spring);
  }

  protected makePivot(id: JointId, A: PlanckBody, B: PlanckBody, def: PivotDef, anchor: Vec2): PlanckJoint {
    const limit = def.lowerAngle !== undefined || def.upperAngle !== undefined;
    const j = new (limit ? RevoluteJoint : RigidPivot)(
      {
        collideConnected: !!def.collideConnected,
        enableLimit: limit,
        lowerAngle: def.lowerAngle ?? -Infinity,
        upperAngle: def.upperAngle ?? Infinity,
      },
      A.body,
      B.body,
      this.v(anchor[0], anchor[1]),
    );
    return this.newJoint({ id, kind: 'pivot', bodyA: A.id, bodyB: B.id, hz: 0, zeta: 0, restLength: 0, referenceAngle: 0 }, [j], null);
  }

  protected makePrismatic(id: JointId, A: PlanckBody, B: PlanckBody, def: PrismaticDef, anchor: Vec2, axis: Vec2, hz: number, zeta: number): PlanckJoint {
    const limit = def.lowerTranslation !== undefined || def.upperTranslation !== undefined;
    const p = this.v(anchor[0], anchor[1]);
    const rigid = new RigidPrismatic(
      {
        collideConnected: !!def.collideConnected,
        enableLimit: limit,
        lowerTranslation: (def.lowerTranslation ?? -1e9) / this.s,
        upperTranslation: (def.upperTranslation ?? 1e9) / this.s,
      },
      A.body,
      B.body,
      p,
      PVec2(axis[0], axis[1]),
    );
    const spring = new SoftSpringJoint(A.body, B.body, {
      mode: 'axis',
      hz,
      zeta,
      rest: (def.restTranslation ?? 0) / this.s,
      localAnchorA: A.body.getLocalPoint(p),
      localAnchorB: B.body.getLocalPoint(p),
      localAxisA: A.body.getLocalVector(PVec2(axis[0], axis[1])),
    });
    const rest = def.restTranslation ?? 0;
    return this.newJoint({ id, kind: 'prismatic', bodyA: A.id, bodyB: B.id, hz, zeta, restLength: rest, referenceAngle: 0 }, [rigid, spring], spring);
  }

  protected updateSpring(rec: PlanckJoint): void {
    const sp = rec.spring!;
    sp.hz = rec.hz;
    sp.zeta = rec.zeta;
    if (rec.kind === 'spring') sp.rest = rec.restLength / this.s;
    if (rec.kind === 'angularSpring') sp.rest = rec.referenceAngle;
  }

  protected freeJoint(rec: PlanckJoint): void {
    for (const j of rec.natives) this.world.destroyJoint(j);
  }

  protected applyFilter(rec: PlanckBody, f: NormalizedFilter): void {
    for (let fx: Fixture | null = rec.body.getFixtureList(); fx; fx = fx.getNext()) {
      fx.setFilterData({ groupIndex: f.group, categoryBits: f.category, maskBits: f.mask });
    }
  }

  protected position(rec: PlanckBody): [number, number] {
    const p = rec.body.getPosition();
    return [p.x * this.s, p.y * this.s];
  }
  protected angle(rec: PlanckBody): number {
    return wrapAngle(rec.body.getAngle());
  }
  protected velocity(rec: PlanckBody): [number, number] {
    const v = rec.body.getLinearVelocity();
    return [v.x * this.s, v.y * this.s];
  }
  protected angularVelocity(rec: PlanckBody): number {
    return rec.body.getAngularVelocity();
  }
  protected teleport(rec: PlanckBody, x: number, y: number, angle: number): void {
    rec.body.setTransform(this.m(x, y), angle);
  }
  protected writeVelocity(rec: PlanckBody, vx: number, vy: number): void {
    rec.body.setLinearVelocity(this.m(vx, vy));
  }
  protected writeAngularVelocity(rec: PlanckBody, w: number): void {
    rec.body.setAngularVelocity(w);
  }
  protected writeLinearDamping(rec: PlanckBody, d: number): void {
    rec.body.setLinearDamping(d);
  }
  protected writeGravityScale(rec: PlanckBody, s: number): void {
    rec.body.setGravityScale(s);
  }
  protected addForce(rec: PlanckBody, fx: number, fy: number, point: Vec2 | undefined): void {
    rec.fx += fx;
    rec.fy += fy;
    if (point) {
      const c = rec.body.getWorldCenter();
      rec.torque += (point[0] - c.x * this.s) * fy - (point[1] - c.y * this.s) * fx;
    }
    this.markForced(rec);
  }
  protected addTorque(rec: PlanckBody, t: number): void {
    rec.torque += t;
    this.markForced(rec);
  }
  private markForced(rec: PlanckBody): void {
    if (rec.hasForce) return;
    rec.hasForce = true;
    this.forced.push(rec);
  }

  protected driveKinematic(rec: PlanckBody, target: [number, number, number] | null, dt: number): void {
    if (!target) {
      rec.body.setLinearVelocity(this.m(0, 0));
      rec.body.setAngularVelocity(0);
      return;
    }
    const p = rec.body.getPosition();
    const v = this.scratch;
    v.x = (target[0] / this.s - p.x) / dt;
    v.y = (target[1] / this.s - p.y) / dt;
    rec.body.setLinearVelocity(v);
    rec.body.setAngularVelocity(wrapAngle(target[2] - rec.body.getAngle()) / dt);
  }

  protected advance(dt: number, substeps: number): void {
    const h = dt / substeps;
    const s = this.s;
    const f = this.scratch;
    for (let i = 0; i < substeps; i++) {
      for (let k = 0; k < this.forced.length; k++) {
        const rec = this.forced[k];
        f.x = rec.fx / s;
        f.y = rec.fy / s;
        rec.body.applyForceToCenter(f, false);
        if (rec.torque !== 0) rec.body.applyTorque(rec.torque / (s * s), false);
      }
      this.world.step(h, this.velocityIterations, this.positionIterations);
    }
  }

  protected finishStep(driven: PlanckBody[]): void {
    // Remove the float drift of n substeps so kinematic bodies end exactly on target.
    for (const rec of driven) {
      const t = rec.target!;
      rec.body.setTransform(this.m(t[0], t[1]), t[2]);
    }
    for (let k = 0; k < this.forced.length; k++) {
      const rec = this.forced[k];
      rec.fx = 0;
      rec.fy = 0;
      rec.torque = 0;
      rec.hasForce = false;
    }
    this.forced.length = 0;
  }

  protected writeGravity(): void {
    this.world.setGravity(this.v(this.gravity[0], this.gravity[1]));
  }

  protected readMany(ids: ArrayLike<BodyId>, out: Float64Array, what: 'pos' | 'xf' | 'vel'): void {
    const s = this.s;
    const stride = what === 'xf' ? 3 : 2;
    for (let i = 0; i < ids.length; i++) {
      const b = this.bodies.get(ids[i])!.body;
      const v = what === 'vel' ? b.getLinearVelocity() : b.getPosition();
      out[i * stride] = v.x * s;
      out[i * stride + 1] = v.y * s;
      if (stride === 3) out[i * stride + 2] = wrapAngle(b.getAngle());
    }
  }

  protected kineticEnergyImpl(): number {
    let e = 0;
    const s = this.s;
    for (const rec of this.bodies.values()) {
      if (rec.kind !== 'dynamic') continue;
      const v = rec.body.getLinearVelocity();
      const w = rec.body.getAngularVelocity();
      e += 0.5 * rec.mass * (v.x * v.x + v.y * v.y) * s * s + 0.5 * rec.inertia * w * w;
    }
    return e;
  }

  protected freeWorld(): void {
    for (let b = this.world.getBodyList(); b; ) {
      const next = b.getNext();
      this.world.destroyBody(b);
      b = next;
    }
  }
}

/**
 * planck's island solver empties its body/contact/joint lists with `length = 0` for every island
 * of every substep, which makes V8 drop their storage and grow it again push by push. Emptying
 * them by popping keeps the storage (same contents, same order: only the allocation goes).
 */
function keepSolverCapacity(world: World): void {
  const solver = (world as unknown as { m_solver?: { m_stack: unknown[]; m_bodies: unknown[]; m_contacts: unknown[]; m_joints: unknown[]; clear?: () => void } }).m_solver;
  if (!solver || typeof solver.clear !== 'function') return;
  const empty = (a: unknown[]) => {
    while (a.length > 0) a.pop();
  };
  solver.clear = () => {
    empty(solver.m_stack);
    empty(solver.m_bodies);
    empty(solver.m_contacts);
    empty(solver.m_joints);
  };
}
