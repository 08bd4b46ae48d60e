/**
 * planck.js's RevoluteJoint (without limit or motor) and PrismaticJoint (without motor) with
 * allocation-free solver steps. planck's own solver code builds a few new Vec2/Rot/Mat objects
 * per joint per iteration (over 1 MB per frame on a rig of a hundred joints, and the garbage
 * collections that follow); these subclasses do the same arithmetic in scalars, operation for
 * operation in the same order, so the results are the same to the last bit (traces do not
 * change). A prismatic motor (unused here) is left to planck's code.
 *
 * The velocity steps are planck-joints-packed.ts's (initPivot, initPrismatic, solveJoints) over
 * the joint's own Float64Array `k` (the substep's constants, the accumulated impulse, also
 * written back into planck's m_impulse after the iterations); planck-island.ts runs them over
 * whole islands, the planck methods below over this joint alone. The position steps are here.
 */
import { PrismaticJoint, RevoluteJoint, Settings, Vec2, type TimeStep } from 'planck';
import {
  AXX, AXY, EXX, EXY, EXZ, EYX, EYY, EYZ, EZX, EZY, EZZ, IA, IB, J_PIVOT, J_PRISM, MA, MB, PIVOT, PIVOT_SIZE, PRISM, PRISM_SIZE, PXX, PXY,
  fillK, initAlone, initPivot, initPrismatic, solveAlone, storeImpulse, type BodyInternals,
} from './planck-joints-packed';

interface V {
  x: number;
  y: number;
}
interface V3 extends V {
  z: number;
}
/** The planck joint state these solvers read and write (untyped in planck's declarations). */
interface JointState {
  k: Float64Array;
  m_bodyA: BodyInternals;
  m_bodyB: BodyInternals;
  m_localAnchorA: V;
  m_localAnchorB: V;
  m_impulse: V3;
  m_motorImpulse: number;
  m_referenceAngle: number;
}
interface PrismaticState extends JointState {
  m_localXAxisA: V;
  m_localYAxisA: V;
  m_enableLimit: boolean;
  m_enableMotor: boolean;
  m_limitState: number;
  m_lowerTranslation: number;
  m_upperTranslation: number;
}

/**
 * Scratch of the position steps (one joint at a time). A double passed to, returned from or
 * stored by a function V8 does not inline is boxed into a new heap number; the helpers take
 * objects only and pass their numbers through here.
 */
const R = new Float64Array(22);
/** An impulse for shift: linear (R_PX, R_PY), angular parts R_LA, R_LB. */
const R_PX = 0, R_PY = 1, R_LA = 2, R_LB = 3;
/** arms' results. */
const R_SA = 4, R_CA = 5, R_SB = 6, R_CB = 7, R_RAX = 8, R_RAY = 9, R_RBX = 10, R_RBY = 11;
/** fillK's lever arms (s1, s2, a1, a2). */
const R_S = 12;
/** solve33's right-hand side and result. */
const R_VX = 16, R_VY = 17, R_VZ = 18, R_OX = 19, R_OY = 20, R_OZ = 21;
const S = R.subarray(R_S, R_S + 4);

/**
 * The bodies' rotations and the anchors relative to their centres of mass, rotated (planck:
 * Rot.neo(a) and Rot.mulVec2(q, localAnchor - localCenter)), at the solver positions' angles,
 * into R[R_SA..R_RBY].
 */
function arms(j: JointState): void {
  const aA = j.m_bodyA.c_position.a, aB = j.m_bodyB.c_position.a;
  const sA = (R[R_SA] = Math.sin(aA));
  const cA = (R[R_CA] = Math.cos(aA));
  const sB = (R[R_SB] = Math.sin(aB));
  const cB = (R[R_CB] = Math.cos(aB));
  const lcA = j.m_bodyA.m_sweep.localCenter, lcB = j.m_bodyB.m_sweep.localCenter;
  const pax = j.m_localAnchorA.x - lcA.x, pay = j.m_localAnchorA.y - lcA.y;
  const pbx = j.m_localAnchorB.x - lcB.x, pby = j.m_localAnchorB.y - lcB.y;
  R[R_RAX] = cA * pax - sA * pay;
  R[R_RAY] = sA * pax + cA * pay;
  R[R_RBX] = cB * pbx - sB * pby;
  R[R_RBY] = sB * pbx + cB * pby;
}

/** The impulse in R on the solver positions, as planck applies it (position correction). */
function shift(j: JointState, k: Float64Array): void {
  const A = j.m_bodyA.c_position, B = j.m_bodyB.c_position;
  const Px = R[R_PX], Py = R[R_PY];
  A.c.x -= k[MA] * Px;
  A.c.y -= k[MA] * Py;
  A.a -= k[IA] * R[R_LA];
  B.c.x += k[MB] * Px;
  B.c.y += k[MB] * Py;
  B.a += k[IB] * R[R_LB];
}

/** A pivot (revolute joint) without limit or motor. */
export class RigidPivot extends RevoluteJoint {
  /** Which of our joints this is (planck-joints-packed.ts). */
  readonly smJoint = J_PIVOT;
  /** The substep's constants and the accumulated impulse (planck-joints-packed.ts's layout). */
  readonly k = new Float64Array(PIVOT_SIZE);

  private get st(): JointState {
    return this as unknown as JointState;
  }

  override initVelocityConstraints(step: TimeStep): void {
    const j = this.st;
    initAlone(initPivot, j, j.m_bodyA, j.m_bodyB, step);
    storeImpulse(j);
  }

  override solveVelocityConstraints(step: TimeStep): void {
    const j = this.st;
    solveAlone(PIVOT, this.k, j.m_bodyA, j.m_bodyB, step);
    storeImpulse(j);
  }

  override solvePositionConstraints(): boolean {
    const j = this.st, k = this.k;
    const A = j.m_bodyA, B = j.m_bodyB;
    const cA = A.c_position.c, cB = B.c_position.c;
    arms(j);
    const rAx = R[R_RAX], rAy = R[R_RAY], rBx = R[R_RBX], rBy = R[R_RBY];
    let Cx = 0, Cy = 0;
    Cx += 1 * cB.x + 1 * rBx;
    Cy += 1 * cB.y + 1 * rBy;
    Cx -= 1 * cA.x + 1 * rAx;
    Cy -= 1 * cA.y + 1 * rAy;
    const positionError = Math.sqrt(Cx * Cx + Cy * Cy);
    const mA = k[MA], mB = k[MB], iA = k[IA], iB = k[IB];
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
    shift(j, k);
    return positionError <= Settings.linearSlop * Settings.lengthUnitsPerMeter && 0 <= Settings.angularSlop;
  }
}

/** planck's Mat33.solve33 of K (at offset 0) and (R[R_VX], R[R_VY], R[R_VZ]), into R[R_OX..R_OZ] (same operations, same order). */
function solve33(K: Float64Array): void {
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
  /** Which of our joints this is (planck-joints-packed.ts). */
  readonly smJoint = J_PRISM;
  /** The substep's constants and the accumulated impulse (planck-joints-packed.ts's layout). */
  readonly k = new Float64Array(PRISM_SIZE);
  /** The position solve's own 3x3 matrix (planck builds a new one per call). */
  private readonly K3 = new Float64Array(9);
  /** The kernel of this substep's iterations (planck-method path). */
  private kind = PRISM;

  private get st(): PrismaticState {
    return this as unknown as PrismaticState;
  }

  /** planck's reaction force, from the axis and perpendicular kept in k (planck's m_axis, m_perp are left alone). */
  override getReactionForce(inv_dt: number): Vec2 {
    const j = this.st, k = this.k, I = j.m_impulse;
    if (j.m_enableMotor) return super.getReactionForce(inv_dt);
    const axial = j.m_motorImpulse + I.z;
    return Vec2((I.x * k[PXX] + axial * k[AXX]) * inv_dt, (I.x * k[PXY] + axial * k[AXY]) * inv_dt);
  }

  override initVelocityConstraints(step: TimeStep): void {
    const j = this.st;
    if (j.m_enableMotor) {
      // The position solve below reads the masses whichever velocity solver runs.
      const k = this.k;
      k[MA] = j.m_bodyA.m_invMass;
      k[MB] = j.m_bodyB.m_invMass;
      k[IA] = j.m_bodyA.m_invI;
      k[IB] = j.m_bodyB.m_invI;
      return super.initVelocityConstraints(step);
    }
    this.kind = initAlone(initPrismatic, j, j.m_bodyA, j.m_bodyB, step);
    storeImpulse(j);
  }

  override solveVelocityConstraints(step: TimeStep): void {
    const j = this.st;
    if (j.m_enableMotor) return super.solveVelocityConstraints(step);
    solveAlone(this.kind, this.k, j.m_bodyA, j.m_bodyB, step);
    storeImpulse(j);
  }

  override solvePositionConstraints(): boolean {
    const j = this.st, k = this.k;
    const A = j.m_bodyA, B = j.m_bodyB;
    const cA = A.c_position.c, cB = B.c_position.c;
    const aA = A.c_position.a, aB = B.c_position.a;
    arms(j);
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
    S[0] = s1;
    S[1] = s2;
    S[2] = a1;
    S[3] = a2;
    fillK(K, 0, k, S);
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
    R[R_PX] = ix * pxx + iz * axx;
    R[R_PY] = ix * pxy + iz * axy;
    R[R_LA] = ix * s1 + iy + iz * a1;
    R[R_LB] = ix * s2 + iy + iz * a2;
    shift(j, k);
    return linearError <= Settings.linearSlop * Settings.lengthUnitsPerMeter && angularError <= Settings.angularSlop;
  }
}
