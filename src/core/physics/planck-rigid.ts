/**
 * planck.js's RevoluteJoint (without limit or motor) and PrismaticJoint (without motor) with
 * allocation-free solver steps. planck's own solver code builds a few new Vec2/Rot/Mat objects
 * per joint per iteration (over 1 MB per frame on a rig of a hundred joints, and the garbage
 * collections that follow); these subclasses do the same arithmetic in scalars, operation for
 * operation in the same order, so the results are the same to the last bit (traces do not
 * change). A prismatic motor (unused here) is left to planck's code, which reads the same state
 * fields these keep up to date.
 */
import { PrismaticJoint, RevoluteJoint, Settings, type TimeStep } from 'planck';
import { TRIG, trigOfPosition } from './planck-trig';
import type { SolverBodyState, V } from './planck-internals';

interface V3 extends V {
  z: number;
}
type BodyState = SolverBodyState;
/** The planck joint state these solvers read and write (untyped in planck's declarations). */
interface JointState {
  m_bodyA: BodyState;
  m_bodyB: BodyState;
  m_localAnchorA: V;
  m_localAnchorB: V;
  m_impulse: V3;
  m_motorImpulse: number;
  m_referenceAngle: number;
}
interface PrismaticState extends JointState {
  m_localXAxisA: V;
  m_localYAxisA: V;
  m_axis: V;
  m_perp: V;
  m_a1: number;
  m_a2: number;
  m_s1: number;
  m_s2: number;
  m_motorMass: number;
  m_enableLimit: boolean;
  m_enableMotor: boolean;
  m_limitState: number;
  m_lowerTranslation: number;
  m_upperTranslation: number;
}

/**
 * Scratch shared by the helpers below (the solvers run one joint at a time). A double passed to,
 * returned from or stored by a function V8 does not inline is boxed into a new heap number; the
 * helpers take objects only and pass their numbers through here, so the solver steps allocate
 * nothing of their own.
 */
const R = new Float64Array(22);
/** An impulse for push / shift: linear (R_PX, R_PY), angular parts R_LA, R_LB. */
const R_PX = 0, R_PY = 1, R_LA = 2, R_LB = 3;
/** arms' results. */
const R_SA = 4, R_CA = 5, R_SB = 6, R_CB = 7, R_RAX = 8, R_RAY = 9, R_RBX = 10, R_RBY = 11;
/** fillK's arguments. */
const R_S1 = 12, R_S2 = 13, R_A1 = 14, R_A2 = 15;
/** solve33's right-hand side and result. */
const R_VX = 16, R_VY = 17, R_VZ = 18, R_OX = 19, R_OY = 20, R_OZ = 21;

/**
 * The bodies' rotations and the anchors relative to their centres of mass, rotated (planck:
 * Rot.neo(a) and Rot.mulVec2(q, localAnchor - localCenter)), at the solver positions' angles,
 * into R[R_SA..R_RBY].
 */
function arms(j: JointState, m: Masses): void {
  const aA = j.m_bodyA.c_position.a, aB = j.m_bodyB.c_position.a;
  R[R_SA] = Math.sin(aA);
  R[R_CA] = Math.cos(aA);
  R[R_SB] = Math.sin(aB);
  R[R_CB] = Math.cos(aB);
  armsFrom(j, m);
}

/**
 * arms at the start of a substep (initVelocityConstraints): the angles' sin and cos as
 * planck-trig.ts remembers them (every joint of a body asks for the same angle then).
 */
function armsInit(j: JointState, m: Masses): void {
  trigOfPosition(j.m_bodyA);
  R[R_SA] = TRIG[0];
  R[R_CA] = TRIG[1];
  trigOfPosition(j.m_bodyB);
  R[R_SB] = TRIG[0];
  R[R_CB] = TRIG[1];
  armsFrom(j, m);
}

/** The rest of arms, from the rotations in R[R_SA..R_CB]. */
function armsFrom(j: JointState, m: Masses): void {
  const sA = R[R_SA], cA = R[R_CA], sB = R[R_SB], cB = R[R_CB];
  const pax = j.m_localAnchorA.x - m.lcA.x, pay = j.m_localAnchorA.y - m.lcA.y;
  const pbx = j.m_localAnchorB.x - m.lcB.x, pby = j.m_localAnchorB.y - m.lcB.y;
  R[R_RAX] = cA * pax - sA * pay;
  R[R_RAY] = sA * pax + cA * pay;
  R[R_RBX] = cB * pbx - sB * pby;
  R[R_RBY] = sB * pbx + cB * pby;
}

/**
 * A 3x3 matrix by columns, planck's Mat33 ex, ey, ez: K[0..2] = ex.x, ex.y, ex.z, and so on.
 * In a Float64Array of the joint's own: stored into planck's Mat33 (Vec3 columns) or into a
 * {x, y, z} literal (a hidden class the whole program shares), a double could be boxed anew.
 */
type M33 = Float64Array;
const EXX = 0, EXY = 1, EXZ = 2, EYX = 3, EYY = 4, EYZ = 5, EZX = 6, EZY = 7, EZZ = 8;

/** The prismatic joint's 3x3 mass matrix (planck's m_K, built the same way) into K, from m and R[R_S1..R_A2]. */
function fillK(K: M33, m: Masses): void {
  const mA = m.mA, mB = m.mB, iA = m.iA, iB = m.iB;
  const s1 = R[R_S1], s2 = R[R_S2], a1 = R[R_A1], a2 = R[R_A2];
  const k11 = mA + mB + iA * s1 * s1 + iB * s2 * s2;
  const k12 = iA * s1 + iB * s2;
  const k13 = iA * s1 * a1 + iB * s2 * a2;
  let k22 = iA + iB;
  if (k22 == 0) k22 = 1;
  const k23 = iA * a1 + iB * a2;
  const k33 = mA + mB + iA * a1 * a1 + iB * a2 * a2;
  K[EXX] = k11;
  K[EXY] = k12;
  K[EXZ] = k13;
  K[EYX] = k12;
  K[EYY] = k22;
  K[EYZ] = k23;
  K[EZX] = k13;
  K[EZY] = k23;
  K[EZZ] = k33;
}

/**
 * The impulse in R (linear R_PX, R_PY, angular parts R_LA, R_LB) on the solver velocities, as planck applies it:
 * vA.subMul(mA, P), wA -= iA·LA, vB.addMul(mB, P), wB += iB·LB. push and shift stay two
 * functions (and apart from planck-joint.ts's apply): one shared body would pick the fields
 * (v/w or c/a) by name at run time, a keyed access per term on the hottest path.
 */
function push(j: JointState, m: Masses): void {
  const A = j.m_bodyA.c_velocity, B = j.m_bodyB.c_velocity;
  const Px = R[R_PX], Py = R[R_PY];
  A.v.x -= m.mA * Px;
  A.v.y -= m.mA * Py;
  A.w -= m.iA * R[R_LA];
  B.v.x += m.mB * Px;
  B.v.y += m.mB * Py;
  B.w += m.iB * R[R_LB];
}

/** The same on the solver positions (position correction; apart from push for the reason given there). */
function shift(j: JointState, m: Masses): void {
  const A = j.m_bodyA.c_position, B = j.m_bodyB.c_position;
  const Px = R[R_PX], Py = R[R_PY];
  A.c.x -= m.mA * Px;
  A.c.y -= m.mA * Py;
  A.a -= m.iA * R[R_LA];
  B.c.x += m.mB * Px;
  B.c.y += m.mB * Py;
  B.a += m.iB * R[R_LB];
}

/**
 * The bodies' mass properties as planck's initVelocityConstraints copies them into the joint
 * (m_localCenterA, m_invMassA, ...). Kept in a small object of the joint's own: written into
 * planck's joint (some forty fields, these added late) every double stored allocated a new
 * heap number, ~45 bytes per joint per substep.
 */
interface Masses {
  lcA: V;
  lcB: V;
  mA: number;
  mB: number;
  iA: number;
  iB: number;
}

const newMasses = (): Masses => ({ lcA: { x: 0, y: 0 }, lcB: { x: 0, y: 0 }, mA: 0.5, mB: 0.5, iA: 0.5, iB: 0.5 });

function readMasses(j: JointState, m: Masses): void {
  m.lcA = j.m_bodyA.m_sweep.localCenter;
  m.lcB = j.m_bodyB.m_sweep.localCenter;
  m.mA = j.m_bodyA.m_invMass;
  m.mB = j.m_bodyB.m_invMass;
  m.iA = j.m_bodyA.m_invI;
  m.iB = j.m_bodyB.m_invI;
}

/** A pivot (revolute joint) without limit or motor. */
export class RigidPivot extends RevoluteJoint {
  private readonly ms = newMasses();
  private rAx = 0;
  private rAy = 0;
  private rBx = 0;
  private rBy = 0;
  /** The 2x2 point-constraint mass matrix (planck's m_mass ex.x, ey.x = ex.y, ey.y). */
  private k11 = 0;
  private k12 = 0;
  private k22 = 0;

  private get st(): JointState {
    return this as unknown as JointState;
  }

  override initVelocityConstraints(step: TimeStep): void {
    const j = this.st;
    readMasses(j, this.ms);
    const A = j.m_bodyA, B = j.m_bodyB;
    armsInit(j, this.ms);
    const rAx = (this.rAx = R[R_RAX]), rAy = (this.rAy = R[R_RAY]), rBx = (this.rBx = R[R_RBX]), rBy = (this.rBy = R[R_RBY]);
    const ms = this.ms, mA = ms.mA, mB = ms.mB, iA = ms.iA, iB = ms.iB;
    this.k11 = mA + mB + rAy * rAy * iA + rBy * rBy * iB;
    this.k12 = -rAy * rAx * iA - rBy * rBx * iB;
    this.k22 = mA + mB + rAx * rAx * iA + rBx * rBx * iB;
    j.m_motorImpulse = 0;
    const I = j.m_impulse;
    if (step.warmStarting) {
      I.x *= step.dtRatio;
      I.y *= step.dtRatio;
      I.z *= step.dtRatio;
      j.m_motorImpulse *= step.dtRatio;
      const px = I.x, py = I.y;
      R[R_PX] = px;
      R[R_PY] = py;
      R[R_LA] = rAx * py - rAy * px + j.m_motorImpulse + I.z;
      R[R_LB] = rBx * py - rBy * px + j.m_motorImpulse + I.z;
      push(j, this.ms);
    } else {
      I.x = 0;
      I.y = 0;
      I.z = 0;
      j.m_motorImpulse = 0;
    }
  }

  override solveVelocityConstraints(): void {
    const j = this.st;
    const A = j.m_bodyA, B = j.m_bodyB;
    const vA = A.c_velocity.v, vB = B.c_velocity.v;
    const wA = A.c_velocity.w, wB = B.c_velocity.w;
    const { rAx, rAy, rBx, rBy } = this;
    let cx = 0, cy = 0;
    cx += 1 * vB.x + 1 * (-wB * rBy);
    cy += 1 * vB.y + 1 * (wB * rBx);
    cx -= 1 * vA.x + 1 * (-wA * rAy);
    cy -= 1 * vA.y + 1 * (wA * rAx);
    // Mat33.solve22 of -Cdot.
    const vx = -cx, vy = -cy;
    const a11 = this.k11, a12 = this.k12, a21 = this.k12, a22 = this.k22;
    let det = a11 * a22 - a12 * a21;
    if (det !== 0) det = 1 / det;
    const ix = det * (a22 * vx - a12 * vy);
    const iy = det * (a11 * vy - a21 * vx);
    j.m_impulse.x += ix;
    j.m_impulse.y += iy;
    R[R_PX] = ix;
    R[R_PY] = iy;
    R[R_LA] = rAx * iy - rAy * ix;
    R[R_LB] = rBx * iy - rBy * ix;
    push(j, this.ms);
  }

  override solvePositionConstraints(): boolean {
    const j = this.st;
    const A = j.m_bodyA, B = j.m_bodyB;
    const cA = A.c_position.c, cB = B.c_position.c;
    arms(j, this.ms);
    const rAx = R[R_RAX], rAy = R[R_RAY], rBx = R[R_RBX], rBy = R[R_RBY];
    let Cx = 0, Cy = 0;
    Cx += 1 * cB.x + 1 * rBx;
    Cy += 1 * cB.y + 1 * rBy;
    Cx -= 1 * cA.x + 1 * rAx;
    Cy -= 1 * cA.y + 1 * rAy;
    const positionError = Math.sqrt(Cx * Cx + Cy * Cy);
    const ms = this.ms, mA = ms.mA, mB = ms.mB, iA = ms.iA, iB = ms.iB;
    // Mat22.solve of C, negated.
    const a = mA + mB + iA * rAy * rAy + iB * rBy * rBy;
    const c = -iA * rAx * rAy - iB * rBx * rBy;
    const b = c;
    const d = mA + mB + iA * rAx * rAx + iB * rBx * rBx;
    let det = a * d - b * c;
    if (det !== 0) det = 1 / det;
    const ix = -(det * (d * Cx - b * Cy));
    const iy = -(det * (a * Cy - c * Cx));
    R[R_PX] = ix;
    R[R_PY] = iy;
    R[R_LA] = rAx * iy - rAy * ix;
    R[R_LB] = rBx * iy - rBy * ix;
    shift(j, this.ms);
    return positionError <= Settings.linearSlop * Settings.lengthUnitsPerMeter && 0 <= Settings.angularSlop;
  }
}

const INACTIVE = 0, AT_LOWER = 1, AT_UPPER = 2, EQUAL = 3;


/** planck's Mat33.solve33 of (R[R_VX], R[R_VY], R[R_VZ]), into R[R_OX..R_OZ] (same operations, same order). */
function solve33(K: M33): void {
  const vx = R[R_VX], vy = R[R_VY], vz = R[R_VZ];
  let cx = K[EYY] * K[EZZ] - K[EYZ] * K[EZY];
  let cy = K[EYZ] * K[EZX] - K[EYX] * K[EZZ];
  let cz = K[EYX] * K[EZY] - K[EYY] * K[EZX];
  let det = K[EXX] * cx + K[EXY] * cy + K[EXZ] * cz;
  if (det !== 0) det = 1 / det;
  R[R_OX] = det * (vx * cx + vy * cy + vz * cz);
  cx = vy * K[EZZ] - vz * K[EZY];
  cy = vz * K[EZX] - vx * K[EZZ];
  cz = vx * K[EZY] - vy * K[EZX];
  R[R_OY] = det * (K[EXX] * cx + K[EXY] * cy + K[EXZ] * cz);
  cx = K[EYY] * vz - K[EYZ] * vy;
  cy = K[EYZ] * vx - K[EYX] * vz;
  cz = K[EYX] * vy - K[EYY] * vx;
  R[R_OZ] = det * (K[EXX] * cx + K[EXY] * cy + K[EXZ] * cz);
}

/** A prismatic joint without motor (limits allowed). */
export class RigidPrismatic extends PrismaticJoint {
  private readonly ms = newMasses();
  /**
   * The velocity solve's 3x3 mass matrix, planck's m_K kept here instead (planck's own solver,
   * which reads m_K, runs only with the motor on, and then its own initVelocityConstraints
   * builds m_K).
   */
  private readonly K: M33 = new Float64Array(9);
  /** The position solve's own 3x3 matrix (planck builds a new one per call). */
  private readonly K3: M33 = new Float64Array(9);

  private get st(): PrismaticState {
    return this as unknown as PrismaticState;
  }

  override initVelocityConstraints(step: TimeStep): void {
    const j = this.st;
    // The position solve below reads the masses whichever velocity solver runs.
    readMasses(j, this.ms);
    if (j.m_enableMotor) return super.initVelocityConstraints(step);
    const A = j.m_bodyA, B = j.m_bodyB;
    const cA = A.c_position.c, cB = B.c_position.c;
    armsInit(j, this.ms);
    const sA = R[R_SA], qcA = R[R_CA], rAx = R[R_RAX], rAy = R[R_RAY], rBx = R[R_RBX], rBy = R[R_RBY];
    let dx = 0, dy = 0;
    dx += 1 * cB.x + 1 * rBx;
    dy += 1 * cB.y + 1 * rBy;
    dx -= 1 * cA.x + 1 * rAx;
    dy -= 1 * cA.y + 1 * rAy;
    const ms = this.ms, mA = ms.mA, mB = ms.mB, iA = ms.iA, iB = ms.iB;
    const X = j.m_localXAxisA, Y = j.m_localYAxisA;
    const axx = qcA * X.x - sA * X.y, axy = sA * X.x + qcA * X.y;
    j.m_axis.x = axx;
    j.m_axis.y = axy;
    const a1 = (j.m_a1 = (dx + rAx) * axy - (dy + rAy) * axx);
    const a2 = (j.m_a2 = rBx * axy - rBy * axx);
    j.m_motorMass = mA + mB + iA * a1 * a1 + iB * a2 * a2;
    if (j.m_motorMass > 0) j.m_motorMass = 1 / j.m_motorMass;
    const pxx = qcA * Y.x - sA * Y.y, pxy = sA * Y.x + qcA * Y.y;
    j.m_perp.x = pxx;
    j.m_perp.y = pxy;
    const s1 = (j.m_s1 = (dx + rAx) * pxy - (dy + rAy) * pxx);
    const s2 = (j.m_s2 = rBx * pxy - rBy * pxx);
    R[R_S1] = s1;
    R[R_S2] = s2;
    R[R_A1] = a1;
    R[R_A2] = a2;
    fillK(this.K, ms);
    const I = j.m_impulse;
    if (j.m_enableLimit) {
      const jointTranslation = axx * dx + axy * dy;
      if (Math.abs(j.m_upperTranslation - j.m_lowerTranslation) < 2 * (Settings.linearSlop * Settings.lengthUnitsPerMeter)) {
        j.m_limitState = EQUAL;
      } else if (jointTranslation <= j.m_lowerTranslation) {
        if (j.m_limitState != AT_LOWER) {
          j.m_limitState = AT_LOWER;
          I.z = 0;
        }
      } else if (jointTranslation >= j.m_upperTranslation) {
        if (j.m_limitState != AT_UPPER) {
          j.m_limitState = AT_UPPER;
          I.z = 0;
        }
      } else {
        j.m_limitState = INACTIVE;
        I.z = 0;
      }
    } else {
      j.m_limitState = INACTIVE;
      I.z = 0;
    }
    j.m_motorImpulse = 0;
    if (step.warmStarting) {
      I.x *= step.dtRatio;
      I.y *= step.dtRatio;
      I.z *= step.dtRatio;
      j.m_motorImpulse *= step.dtRatio;
      const axial = j.m_motorImpulse + I.z;
      const Px = I.x * pxx + axial * axx, Py = I.x * pxy + axial * axy;
      const LA = I.x * s1 + I.y + axial * a1;
      const LB = I.x * s2 + I.y + axial * a2;
      R[R_PX] = Px;
      R[R_PY] = Py;
      R[R_LA] = LA;
      R[R_LB] = LB;
      push(j, this.ms);
    } else {
      I.x = 0;
      I.y = 0;
      I.z = 0;
      j.m_motorImpulse = 0;
    }
  }

  override solveVelocityConstraints(step: TimeStep): void {
    const j = this.st;
    if (j.m_enableMotor) return super.solveVelocityConstraints(step);
    const A = j.m_bodyA, B = j.m_bodyB;
    const vA = A.c_velocity.v, vB = B.c_velocity.v;
    const wA = A.c_velocity.w, wB = B.c_velocity.w;
    const px = j.m_perp.x, py = j.m_perp.y, s1 = j.m_s1, s2 = j.m_s2;
    let c1x = 0;
    c1x += px * vB.x + py * vB.y + s2 * wB;
    c1x -= px * vA.x + py * vA.y + s1 * wA;
    const c1y = wB - wA;
    const K = this.K;
    if (j.m_enableLimit && j.m_limitState != INACTIVE) {
      let cdot2 = 0;
      cdot2 += j.m_axis.x * vB.x + j.m_axis.y * vB.y + j.m_a2 * wB;
      cdot2 -= j.m_axis.x * vA.x + j.m_axis.y * vA.y + j.m_a1 * wA;
      const I = j.m_impulse;
      const f1x = I.x, f1y = I.y, f1z = I.z;
      R[R_VX] = -c1x;
      R[R_VY] = -c1y;
      R[R_VZ] = -cdot2;
      solve33(K);
      I.x += R[R_OX];
      I.y += R[R_OY];
      I.z += R[R_OZ];
      if (j.m_limitState == AT_LOWER) I.z = Math.max(I.z, 0);
      else if (j.m_limitState == AT_UPPER) I.z = Math.min(I.z, 0);
      const b = -(I.z - f1z);
      const bx = -1 * c1x + b * K[EZX], by = -1 * c1y + b * K[EZY];
      const a11 = K[EXX], a12 = K[EYX], a21 = K[EXY], a22 = K[EYY];
      let det = a11 * a22 - a12 * a21;
      if (det !== 0) det = 1 / det;
      I.x = det * (a22 * bx - a12 * by) + f1x;
      I.y = det * (a11 * by - a21 * bx) + f1y;
      const dx = I.x - f1x, dy = I.y - f1y, dz = I.z - f1z;
      const Px = dx * px + dz * j.m_axis.x, Py = dx * py + dz * j.m_axis.y;
      const LA = dx * s1 + dy + dz * j.m_a1;
      const LB = dx * s2 + dy + dz * j.m_a2;
      R[R_PX] = Px;
      R[R_PY] = Py;
      R[R_LA] = LA;
      R[R_LB] = LB;
      push(j, this.ms);
      return;
    }
    // Mat33.solve22 of -Cdot1.
    const a11 = K[EXX], a12 = K[EYX], a21 = K[EXY], a22 = K[EYY];
    let det = a11 * a22 - a12 * a21;
    if (det !== 0) det = 1 / det;
    const vx = -c1x, vy = -c1y;
    const dfx = det * (a22 * vx - a12 * vy);
    const dfy = det * (a11 * vy - a21 * vx);
    j.m_impulse.x += dfx;
    j.m_impulse.y += dfy;
    const Px = dfx * px, Py = dfx * py;
    const LA = dfx * s1 + dfy;
    const LB = dfx * s2 + dfy;
    R[R_PX] = Px;
    R[R_PY] = Py;
    R[R_LA] = LA;
    R[R_LB] = LB;
    push(j, this.ms);
  }

  override solvePositionConstraints(): boolean {
    const j = this.st;
    const A = j.m_bodyA, B = j.m_bodyB;
    const cA = A.c_position.c, cB = B.c_position.c;
    const aA = A.c_position.a, aB = B.c_position.a;
    const ms = this.ms, mA = ms.mA, mB = ms.mB, iA = ms.iA, iB = ms.iB;
    arms(j, this.ms);
    const sA = R[R_SA], qcA = R[R_CA], rAx = R[R_RAX], rAy = R[R_RAY], rBx = R[R_RBX], rBy = R[R_RBY];
    const dx = cB.x + rBx - (cA.x + rAx), dy = cB.y + rBy - (cA.y + rAy);
    const X = j.m_localXAxisA, Y = j.m_localYAxisA;
    const axx = qcA * X.x - sA * X.y, axy = sA * X.x + qcA * X.y;
    const a1 = (dx + rAx) * axy - (dy + rAy) * axx;
    const a2 = rBx * axy - rBy * axx;
    const pxx = qcA * Y.x - sA * Y.y, pxy = sA * Y.x + qcA * Y.y;
    const s1 = (dx + rAx) * pxy - (dy + rAy) * pxx;
    const s2 = rBx * pxy - rBy * pxx;
    const C1x = pxx * dx + pxy * dy;
    const C1y = aB - aA - j.m_referenceAngle;
    let linearError = Math.abs(C1x);
    const angularError = Math.abs(C1y);
    let active = false;
    let C2 = 0;
    if (j.m_enableLimit) {
      const t = axx * dx + axy * dy;
      const slop = Settings.linearSlop * Settings.lengthUnitsPerMeter, maxCorrection = Settings.maxLinearCorrection * Settings.lengthUnitsPerMeter;
      if (Math.abs(j.m_upperTranslation - j.m_lowerTranslation) < 2 * slop) {
        C2 = t < -maxCorrection ? -maxCorrection : t > maxCorrection ? maxCorrection : t;
        linearError = Math.max(linearError, Math.abs(t));
        active = true;
      } else if (t <= j.m_lowerTranslation) {
        const x = t - j.m_lowerTranslation + slop;
        C2 = x < -maxCorrection ? -maxCorrection : x > 0 ? 0 : x;
        linearError = Math.max(linearError, j.m_lowerTranslation - t);
        active = true;
      } else if (t >= j.m_upperTranslation) {
        const x = t - j.m_upperTranslation - slop;
        C2 = x < 0 ? 0 : x > maxCorrection ? maxCorrection : x;
        linearError = Math.max(linearError, t - j.m_upperTranslation);
        active = true;
      }
    }
    let ix: number, iy: number, iz: number;
    const K = this.K3;
    R[R_S1] = s1;
    R[R_S2] = s2;
    R[R_A1] = a1;
    R[R_A2] = a2;
    fillK(K, ms);
    if (active) {
      R[R_VX] = -C1x;
      R[R_VY] = -C1y;
      R[R_VZ] = -C2;
      solve33(K);
      ix = R[R_OX];
      iy = R[R_OY];
      iz = R[R_OZ];
    } else {
      // Mat22.solve of -C1 (ex = (k11, k12), ey = (k12, k22)).
      const a = K[EXX], b = K[EXY], c = K[EXY], d = K[EYY];
      let det = a * d - b * c;
      if (det !== 0) det = 1 / det;
      const vx = -C1x, vy = -C1y;
      ix = det * (d * vx - b * vy);
      iy = det * (a * vy - c * vx);
      iz = 0;
    }
    const Px = ix * pxx + iz * axx, Py = ix * pxy + iz * axy;
    const LA = ix * s1 + iy + iz * a1;
    const LB = ix * s2 + iy + iz * a2;
    R[R_PX] = Px;
    R[R_PY] = Py;
    R[R_LA] = LA;
    R[R_LB] = LB;
    shift(j, this.ms);
    return linearError <= Settings.linearSlop * Settings.lengthUnitsPerMeter && angularError <= Settings.angularSlop;
  }
}
