/**
 * Backend-independent part of a PhysicsWorld: handle bookkeeping (bodies, joints, ids), argument
 * checks (validate.ts) on every call, kinematic-target and force semantics. Backends subclass
 * WorldBase and implement the protected hooks in metres. The per-frame calls (targets, forces,
 * transforms, reads, step) allocate nothing here.
 */
import type {
  AngularSpringDef,
  BackendName,
  BodyDef,
  BodyId,
  BodyKind,
  CollisionFilter,
  JointId,
  LinearSpringDef,
  PhysicsWorld,
  PivotDef,
  PrismaticDef,
  SpringUpdate,
  Vec2,
  WorldStats,
} from './types';
import { MAX_SUBSTEPS } from './soft';
import { checkFinite, checkNonNegative, checkPair, checkPositive, checkVec, normalizeBody, normalizeFilter, type NormalizedBody, type NormalizedFilter } from './validate';

export const DEFAULT_PIXELS_PER_METER = 64;
/** Radius of the disc whose inertia a shapeless rotating body gets by default, px. */
export const DEFAULT_POINT_RADIUS_PX = 8;

export type JointKind = 'spring' | 'pointSpring' | 'angularSpring' | 'pivot' | 'prismatic';

export interface BodyRecBase {
  id: BodyId;
  kind: BodyKind;
  /** Mass in mass units (0 for static/kinematic). */
  mass: number;
  /** Inertia about the centre of mass, mass·px² (0 when rotation is fixed). */
  inertia: number;
  joints: Set<JointId>;
  /** Pending kinematic target [x, y, angle] in px for the next step. */
  target: [number, number, number] | null;
  /** Kinematic body was given a non-zero velocity that must be cancelled when no target comes. */
  moving: boolean;
  /** Storage `target` points to when set (made on the first target). */
  targetBuffer?: [number, number, number];
}

export interface JointRecBase {
  id: JointId;
  kind: JointKind;
  bodyA: BodyId;
  bodyB: BodyId;
  hz: number;
  zeta: number;
  restLength: number;
  referenceAngle: number;
}

export interface NormalizedSpring {
  bodyA: BodyId;
  bodyB: BodyId;
  ax: number;
  ay: number;
  bx: number;
  by: number;
  restLength: number;
  hz: number;
  zeta: number;
}

function springParams(name: string, d: { frequencyHz: number; dampingRatio: number }): { hz: number; zeta: number } {
  return { hz: checkNonNegative(`${name}.frequencyHz`, d.frequencyHz), zeta: checkNonNegative(`${name}.dampingRatio`, d.dampingRatio) };
}

export abstract class WorldBase<B extends BodyRecBase, J extends JointRecBase> implements PhysicsWorld {
  abstract readonly backend: BackendName;
  readonly pixelsPerMeter: number;
  protected readonly bodies = new Map<BodyId, B>();
  protected readonly joints = new Map<JointId, J>();
  /** Kinematic bodies, in creation order (deterministic iteration; an array, so no iterator per step). */
  protected readonly kinematics: B[] = [];
  private nextBody = 1;
  private nextJoint = 1;
  private lastStepMs = 0;
  /** Kinematic bodies driven to a target in the current (or last) step (pooled). */
  private readonly driven: B[] = [];
  protected destroyed = false;
  protected gravity: [number, number];

  constructor(gravity: Vec2 | undefined, pixelsPerMeter: number | undefined) {
    this.pixelsPerMeter = pixelsPerMeter === undefined ? DEFAULT_PIXELS_PER_METER : checkPositive('pixelsPerMeter', pixelsPerMeter);
    const g = gravity === undefined ? [0, 0] : checkVec('gravity', gravity);
    this.gravity = [g[0], g[1]];
  }

  // ---- hooks (px in, px out; backends scale) ----
  protected abstract makeBody(id: BodyId, def: NormalizedBody): B;
  protected abstract freeBody(rec: B): void;
  protected abstract makeSpring(id: JointId, def: NormalizedSpring): J;
  protected abstract makeAngularSpring(id: JointId, bodyA: B, bodyB: B, hz: number, zeta: number, reference: number | undefined): J;
  protected abstract makePivot(id: JointId, bodyA: B, bodyB: B, def: PivotDef, anchor: Vec2): J;
  protected abstract makePrismatic(id: JointId, bodyA: B, bodyB: B, def: PrismaticDef, anchor: Vec2, axis: Vec2, hz: number, zeta: number): J;
  protected abstract updateSpring(rec: J): void;
  protected abstract freeJoint(rec: J): void;
  protected abstract applyFilter(rec: B, f: NormalizedFilter): void;
  protected abstract position(rec: B): [number, number];
  protected abstract angle(rec: B): number;
  protected abstract velocity(rec: B): [number, number];
  protected abstract angularVelocity(rec: B): number;
  protected abstract teleport(rec: B, x: number, y: number, angle: number): void;
  protected abstract writeVelocity(rec: B, vx: number, vy: number): void;
  protected abstract writeAngularVelocity(rec: B, w: number): void;
  protected abstract writeLinearDamping(rec: B, d: number): void;
  protected abstract writeGravityScale(rec: B, s: number): void;
  protected abstract addForce(rec: B, fx: number, fy: number, point: Vec2 | undefined): void;
  protected abstract addTorque(rec: B, t: number): void;
  /** Start moving a kinematic body to its target over dt (target null = hold still). */
  protected abstract driveKinematic(rec: B, target: [number, number, number] | null, dt: number, substeps: number): void;
  protected abstract advance(dt: number, substeps: number): void;
  /** After advance(): snap kinematics to their targets if the backend needs it, clear forces. */
  protected abstract finishStep(driven: B[]): void;
  protected abstract writeGravity(): void;
  protected abstract readMany(ids: ArrayLike<BodyId>, out: Float64Array, what: 'pos' | 'xf' | 'vel'): void;
  protected abstract kineticEnergyImpl(): number;
  protected abstract freeWorld(): void;

  /** Current angle of a kinematic body when a target omits it (box2d3 tracks it without a read). */
  protected kinematicAngle(rec: B): number {
    return this.angle(rec);
  }

  // ---- helpers ----
  protected live(): void {
    if (this.destroyed) throw new Error('physics: world has been destroyed');
  }

  protected body(id: BodyId, name = 'body'): B {
    this.live();
    const rec = this.bodies.get(id);
    if (!rec) throw new Error(`physics: ${name} ${String(id)} does not exist`);
    return rec;
  }

  protected joint(id: JointId): J {
    this.live();
    const rec = this.joints.get(id);
    if (!rec) throw new Error(`physics: joint ${String(id)} does not exist`);
    return rec;
  }

  private pair(name: string, a: BodyId, b: BodyId): [B, B] {
    const ra = this.body(a, `${name}.bodyA`);
    const rb = this.body(b, `${name}.bodyB`);
    if (ra === rb) throw new Error(`physics: ${name} needs two different bodies`);
    if (ra.kind !== 'dynamic' && rb.kind !== 'dynamic') throw new Error(`physics: ${name} needs at least one dynamic body`);
    return [ra, rb];
  }

  private register(rec: J, a: B, b: B): JointId {
    this.joints.set(rec.id, rec);
    a.joints.add(rec.id);
    b.joints.add(rec.id);
    return rec.id;
  }

  // ---- bodies ----
  createBody(def: BodyDef): BodyId {
    this.live();
    const n = normalizeBody(def);
    const id = this.nextBody++;
    const rec = this.makeBody(id, n);
    this.bodies.set(id, rec);
    if (rec.kind === 'kinematic') this.kinematics.push(rec);
    return id;
  }

  destroyBody(id: BodyId): void {
    const rec = this.body(id);
    if (rec.joints.size > 0) for (const j of [...rec.joints]) this.destroyJoint(j);
    this.freeBody(rec);
    this.bodies.delete(id);
    if (rec.kind === 'kinematic') this.kinematics.splice(this.kinematics.indexOf(rec), 1);
  }

  hasBody(id: BodyId): boolean {
    return !this.destroyed && this.bodies.has(id);
  }

  setFilter(id: BodyId, filter: CollisionFilter): void {
    this.applyFilter(this.body(id), normalizeFilter('filter', filter));
  }

  getPosition(id: BodyId): [number, number] {
    return this.position(this.body(id));
  }
  getAngle(id: BodyId): number {
    return this.angle(this.body(id));
  }
  getVelocity(id: BodyId): [number, number] {
    return this.velocity(this.body(id));
  }
  getAngularVelocity(id: BodyId): number {
    return this.angularVelocity(this.body(id));
  }
  getMass(id: BodyId): number {
    return this.body(id).mass;
  }

  setTransform(id: BodyId, position: Vec2, angle?: number): void {
    const rec = this.body(id);
    const p = checkPair('position', position);
    const a = angle === undefined ? this.angle(rec) : checkFinite('angle', angle);
    this.teleport(rec, p[0], p[1], a);
  }
  setVelocity(id: BodyId, velocity: Vec2): void {
    const rec = this.body(id);
    const v = checkPair('velocity', velocity);
    if (rec.kind !== 'static') this.writeVelocity(rec, v[0], v[1]);
  }
  setAngularVelocity(id: BodyId, omega: number): void {
    const rec = this.body(id);
    const w = checkFinite('angularVelocity', omega);
    if (rec.kind !== 'static') this.writeAngularVelocity(rec, w);
  }
  setLinearDamping(id: BodyId, damping: number): void {
    this.writeLinearDamping(this.body(id), checkNonNegative('linearDamping', damping));
  }
  setGravityScale(id: BodyId, scale: number): void {
    this.writeGravityScale(this.body(id), checkFinite('gravityScale', scale));
  }
  applyForce(id: BodyId, force: Vec2, point?: Vec2): void {
    const rec = this.body(id);
    const f = checkPair('force', force);
    if (point !== undefined) checkPair('point', point);
    if (rec.kind === 'dynamic') this.addForce(rec, f[0], f[1], point);
  }
  applyTorque(id: BodyId, torque: number): void {
    const rec = this.body(id);
    const t = checkFinite('torque', torque);
    if (rec.kind === 'dynamic') this.addTorque(rec, t);
  }
  setKinematicTarget(id: BodyId, position: Vec2, angle?: number, teleport = false): void {
    const rec = this.body(id);
    if (rec.kind !== 'kinematic') throw new Error(`physics: setKinematicTarget needs a kinematic body, body ${id} is ${rec.kind}`);
    const p = checkPair('target position', position);
    const x = p[0], y = p[1];
    const a = angle === undefined ? (rec.target ? rec.target[2] : this.kinematicAngle(rec)) : checkFinite('target angle', angle);
    if (teleport) {
      this.teleport(rec, x, y, a);
      this.writeVelocity(rec, 0, 0);
      this.writeAngularVelocity(rec, 0);
      rec.moving = false;
      rec.target = null;
    } else {
      // One buffer per body, reused frame after frame.
      const t = (rec.targetBuffer ??= [0, 0, 0]);
      t[0] = x;
      t[1] = y;
      t[2] = a;
      rec.target = t;
    }
  }

  readPositions(ids: ArrayLike<BodyId>, out: Float64Array): Float64Array {
    return this.read(ids, out, 'pos', 2);
  }
  readTransforms(ids: ArrayLike<BodyId>, out: Float64Array): Float64Array {
    return this.read(ids, out, 'xf', 3);
  }
  readVelocities(ids: ArrayLike<BodyId>, out: Float64Array): Float64Array {
    return this.read(ids, out, 'vel', 2);
  }
  private read(ids: ArrayLike<BodyId>, out: Float64Array, what: 'pos' | 'xf' | 'vel', stride: number): Float64Array {
    this.live();
    if (out.length < ids.length * stride) throw new Error(`physics: output array too short (${out.length} < ${ids.length * stride})`);
    for (let i = 0; i < ids.length; i++) this.body(ids[i]);
    this.readMany(ids, out, what);
    for (let i = 0; i < ids.length * stride; i++) {
      if (!Number.isFinite(out[i])) throw new Error(`physics: body ${ids[Math.floor(i / stride)]} has a non-finite state (simulation diverged)`);
    }
    return out;
  }
  kineticEnergy(): number {
    this.live();
    return this.kineticEnergyImpl();
  }

  // ---- joints ----
  createSpring(def: LinearSpringDef): JointId {
    this.live();
    const [a, b] = this.pair('spring', def.bodyA, def.bodyB);
    const { hz, zeta } = springParams('spring', def);
    const [ax, ay] = def.localAnchorA === undefined ? [0, 0] : checkVec('spring.localAnchorA', def.localAnchorA);
    const [bx, by] = def.localAnchorB === undefined ? [0, 0] : checkVec('spring.localAnchorB', def.localAnchorB);
    const restLength = checkNonNegative('spring.restLength', def.restLength);
    const rec = this.makeSpring(this.nextJoint++, { bodyA: a.id, bodyB: b.id, ax, ay, bx, by, restLength, hz, zeta });
    return this.register(rec, a, b);
  }

  createAngularSpring(def: AngularSpringDef): JointId {
    this.live();
    const [a, b] = this.pair('angularSpring', def.bodyA, def.bodyB);
    const { hz, zeta } = springParams('angularSpring', def);
    const ref = def.referenceAngle === undefined ? undefined : checkFinite('angularSpring.referenceAngle', def.referenceAngle);
    return this.register(this.makeAngularSpring(this.nextJoint++, a, b, hz, zeta, ref), a, b);
  }

  createPivot(def: PivotDef): JointId {
    this.live();
    const [a, b] = this.pair('pivot', def.bodyA, def.bodyB);
    const anchor = checkVec('pivot.anchor', def.anchor);
    if (def.lowerAngle !== undefined) checkFinite('pivot.lowerAngle', def.lowerAngle);
    if (def.upperAngle !== undefined) checkFinite('pivot.upperAngle', def.upperAngle);
    return this.register(this.makePivot(this.nextJoint++, a, b, def, anchor), a, b);
  }

  createPrismatic(def: PrismaticDef): JointId {
    this.live();
    const [a, b] = this.pair('prismatic', def.bodyA, def.bodyB);
    const anchor = checkVec('prismatic.anchor', def.anchor);
    const [ux, uy] = checkVec('prismatic.axis', def.axis);
    const len = Math.hypot(ux, uy);
    if (!(len > 1e-12)) throw new Error('physics: prismatic.axis must have non-zero length');
    const { hz, zeta } = springParams('prismatic', def);
    if (def.restTranslation !== undefined) checkFinite('prismatic.restTranslation', def.restTranslation);
    if (def.lowerTranslation !== undefined) checkFinite('prismatic.lowerTranslation', def.lowerTranslation);
    if (def.upperTranslation !== undefined) checkFinite('prismatic.upperTranslation', def.upperTranslation);
    const rec = this.makePrismatic(this.nextJoint++, a, b, def, anchor, [ux / len, uy / len], hz, zeta);
    return this.register(rec, a, b);
  }

  setSpringParams(id: JointId, update: SpringUpdate): void {
    const rec = this.joint(id);
    if (rec.kind === 'pivot') throw new Error(`physics: joint ${id} is a pivot and has no spring`);
    const hz = update.frequencyHz === undefined ? rec.hz : checkNonNegative('frequencyHz', update.frequencyHz);
    const zeta = update.dampingRatio === undefined ? rec.zeta : checkNonNegative('dampingRatio', update.dampingRatio);
    let rest = rec.restLength;
    if (update.restLength !== undefined) {
      rest = checkNonNegative('restLength', update.restLength);
      if (rec.kind !== 'spring') throw new Error(`physics: restLength can only change on a spring with restLength > 0 (joint ${id} is ${rec.kind})`);
      if (rest === 0) throw new Error('physics: restLength of a non-zero-length spring must stay > 0; create a zero-length spring instead');
    }
    let ref = rec.referenceAngle;
    if (update.referenceAngle !== undefined) {
      ref = checkFinite('referenceAngle', update.referenceAngle);
      if (rec.kind !== 'angularSpring') throw new Error(`physics: referenceAngle only applies to angular springs (joint ${id} is ${rec.kind})`);
    }
    rec.hz = hz;
    rec.zeta = zeta;
    rec.restLength = rest;
    rec.referenceAngle = ref;
    this.updateSpring(rec);
  }

  setSpringRestLengths(ids: ArrayLike<JointId>, lengths: ArrayLike<number>): void {
    if (lengths.length < ids.length) throw new Error(`physics: setSpringRestLengths: ${ids.length} springs but ${lengths.length} lengths`);
    for (let i = 0; i < ids.length; i++) {
      const rec = this.joint(ids[i]);
      const rest = lengths[i];
      // The checks of setSpringParams, inline: a call with the number would box it.
      if (!(rest > 0) || rest === Infinity || rec.kind !== 'spring') this.setSpringParams(ids[i], { restLength: rest });
      rec.restLength = rest;
      this.updateSpring(rec);
    }
  }

  setSpringReferenceAngles(ids: ArrayLike<JointId>, angles: ArrayLike<number>): void {
    if (angles.length < ids.length) throw new Error(`physics: setSpringReferenceAngles: ${ids.length} springs but ${angles.length} angles`);
    for (let i = 0; i < ids.length; i++) {
      const rec = this.joint(ids[i]);
      const ref = angles[i];
      if (!Number.isFinite(ref) || rec.kind !== 'angularSpring') this.setSpringParams(ids[i], { referenceAngle: ref });
      rec.referenceAngle = ref;
      this.updateSpring(rec);
    }
  }

  destroyJoint(id: JointId): void {
    const rec = this.joint(id);
    this.freeJoint(rec);
    this.joints.delete(id);
    this.bodies.get(rec.bodyA)?.joints.delete(id);
    this.bodies.get(rec.bodyB)?.joints.delete(id);
  }

  hasJoint(id: JointId): boolean {
    return !this.destroyed && this.joints.has(id);
  }

  // ---- world ----
  setGravity(gravity: Vec2): void {
    this.live();
    const g = checkVec('gravity', gravity);
    this.gravity = [g[0], g[1]];
    this.writeGravity();
  }
  getGravity(): [number, number] {
    return [this.gravity[0], this.gravity[1]];
  }

  step(dt: number, substeps: number): void {
    this.live();
    checkPositive('dt', dt);
    checkFinite('substeps', substeps);
    if (!Number.isInteger(substeps) || substeps < 1 || substeps > MAX_SUBSTEPS) {
      throw new Error(`physics: substeps must be an integer in 1..${MAX_SUBSTEPS}, got ${substeps}`);
    }
    const t0 = now();
    const driven = this.driven;
    let n = 0;
    for (let i = 0; i < this.kinematics.length; i++) {
      const rec = this.kinematics[i];
      if (rec.target) {
        this.driveKinematic(rec, rec.target, dt, substeps);
        rec.moving = true;
        driven[n++] = rec;
      } else if (rec.moving) {
        this.driveKinematic(rec, null, dt, substeps);
        rec.moving = false;
      }
    }
    // Cut to this step's bodies, not emptied and refilled: V8 frees the storage of a long array
    // whose length is set to 0, and a push then allocates it again.
    driven.length = n;
    this.advance(dt, substeps);
    this.finishStep(driven);
    for (let i = 0; i < n; i++) driven[i].target = null;
    this.lastStepMs = now() - t0;
  }

  stats(): WorldStats {
    return { bodies: this.bodies.size, joints: this.joints.size, lastStepMs: this.lastStepMs };
  }

  destroy(): void {
    if (this.destroyed) return;
    this.freeWorld();
    this.bodies.clear();
    this.joints.clear();
    this.kinematics.length = 0;
    this.destroyed = true;
  }
}

function now(): number {
  return typeof performance !== 'undefined' ? performance.now() : Date.now();
}
