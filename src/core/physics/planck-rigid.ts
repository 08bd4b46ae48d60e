/**
 * planck.js's RevoluteJoint (without limit or motor) and PrismaticJoint (without motor) with
 * allocation-free solver steps. planck's own solver code builds a few new Vec2/Rot/Mat objects
 * per joint per iteration (over 1 MB per frame on a rig of a hundred joints, and the garbage
 * collections that follow); these subclasses do the same arithmetic in scalars, operation for
 * operation in the same order, so the results are the same to the last bit (traces do not
 * change). A prismatic motor (unused here) is left to planck's code, which reads the same state
 * fields these keep up to date.
 *
 * As for the springs (planck-joint.ts), the velocity steps are module functions over the joint's
 * own Float64Array `k` (constants of the substep, accumulated impulses) and an array of solver
 * velocities at offsets a and b: planck-joints-packed.ts runs them over the island's velocities,
 * the methods over a copy of the two bodies' velocities. The accumulated impulse also stays in
 * planck's m_impulse (written back after the velocity iterations), which planck's reaction
 * force and motor code read. The position steps read and write the bodies' solver positions.
 */
import { PrismaticJoint, RevoluteJoint, Settings, Vec2, type TimeStep } from 'planck';
import { TRIG, trigOfPosition } from './planck-trig';
import { V6, loadPair, storePair, type BodyInternals } from './planck-joint';

interface V {
  x: number;
  y: number;
}
interface V3 extends V {
  z: number;
}
/** The planck joint state these solvers read and write (untyped in planck's declarations). */
interface JointState {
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

/** Iteration kernels, after planck-joint.ts's SOFT_*: pivot, slider, slider at its limit. */
export const PIVOT = 4, PRISM = 5, PRISM_LIMIT = 6;

/**
 * `k` of both joints starts with the bodies' inverse masses and the accumulated impulse (planck's
 * m_impulse x, y, z). Pivot: the arms rA, rB, the 2x2 point-constraint mass matrix (planck's
 * m_mass ex.x, ey.x = ex.y, ey.y) and the inverse of its determinant. Slider: axis, perpendicular,
 * their lever arms (planck's m_axis, m_perp, m_a1, m_a2, m_s1, m_s2), the 3x3 mass matrix
 * (planck's m_K by columns), the inverse determinant of its upper 2x2, the limit state, and for
 * the limit kernel the inverse determinant of the 3x3.
 */
const MA = 0, MB = 1, IA = 2, IB = 3, IX = 4, IY = 5, IZ = 6;
const RAX = 7, RAY = 8, RBX = 9, RBY = 10, K11 = 11, K12 = 12, K22 = 13, DET = 14;
const PIVOT_SIZE = 15;
const AXX = 7, AXY = 8, PXX = 9, PXY = 10, PA1 = 11, PA2 = 12, PS1 = 13, PS2 = 14, KM = 15, DET2 = 24, LIM = 25;
const DET3 = 26;
const PRISM_SIZE = 27;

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
function arms(j: JointState): void {
  const aA = j.m_bodyA.c_position.a, aB = j.m_bodyB.c_position.a;
  R[R_SA] = Math.sin(aA);
  R[R_CA] = Math.cos(aA);
  R[R_SB] = Math.sin(aB);
  R[R_CB] = Math.cos(aB);
  armsFrom(j);
}

/**
 * arms at the start of a substep (initVelocityConstraints): the angles' sin and cos as
 * planck-trig.ts remembers them (every joint of a body asks for the same angle then).
 */
function armsInit(j: JointState): void {
  trigOfPosition(j.m_bodyA);
  R[R_SA] = TRIG[0];
  R[R_CA] = TRIG[1];
  trigOfPosition(j.m_bodyB);
  R[R_SB] = TRIG[0];
  R[R_CB] = TRIG[1];
  armsFrom(j);
}

/** The rest of arms, from the rotations in R[R_SA..R_CB]. */
function armsFrom(j: JointState): void {
  const sA = R[R_SA], cA = R[R_CA], sB = R[R_SB], cB = R[R_CB];
  const lcA = j.m_bodyA.m_sweep.localCenter, lcB = j.m_bodyB.m_sweep.localCenter;
  const pax = j.m_localAnchorA.x - lcA.x, pay = j.m_localAnchorA.y - lcA.y;
  const pbx = j.m_localAnchorB.x - lcB.x, pby = j.m_localAnchorB.y - lcB.y;
  R[R_RAX] = cA * pax - sA * pay;
  R[R_RAY] = sA * pax + cA * pay;
  R[R_RBX] = cB * pbx - sB * pby;
  R[R_RBY] = sB * pbx + cB * pby;
}

/** The bodies' inverse masses into k (planck's initVelocityConstraints copies them into the joint). */
function readMasses(j: JointState, k: Float64Array): void {
  k[MA] = j.m_bodyA.m_invMass;
  k[MB] = j.m_bodyB.m_invMass;
  k[IA] = j.m_bodyA.m_invI;
  k[IB] = j.m_bodyB.m_invI;
}

/** The accumulated impulse of k into planck's m_impulse. */
function storeImpulse(j: JointState, k: Float64Array): void {
  const I = j.m_impulse;
  I.x = k[IX];
  I.y = k[IY];
  I.z = k[IZ];
}

/**
 * A 3x3 matrix by columns, planck's Mat33 ex, ey, ez: K[o + 0..2] = ex.x, ex.y, ex.z, and so on.
 * In a Float64Array: stored into planck's Mat33 (Vec3 columns) or into a {x, y, z} literal (a
 * hidden class the whole program shares), a double could be boxed anew.
 */
const EXX = 0, EXY = 1, EXZ = 2, EYX = 3, EYY = 4, EYZ = 5, EZX = 6, EZY = 7, EZZ = 8;

/** The prismatic joint's 3x3 mass matrix (planck's m_K, built the same way) into K at o, from the masses in k and R[R_S1..R_A2]. */
function fillK(K: Float64Array, o: number, k: Float64Array): void {
  const mA = k[MA], mB = k[MB], iA = k[IA], iB = k[IB];
  const s1 = R[R_S1], s2 = R[R_S2], a1 = R[R_A1], a2 = R[R_A2];
  const k11 = mA + mB + iA * s1 * s1 + iB * s2 * s2;
  const k12 = iA * s1 + iB * s2;
  const k13 = iA * s1 * a1 + iB * s2 * a2;
  let k22 = iA + iB;
  if (k22 == 0) k22 = 1;
  const k23 = iA * a1 + iB * a2;
  const k33 = mA + mB + iA * a1 * a1 + iB * a2 * a2;
  K[o + EXX] = k11;
  K[o + EXY] = k12;
  K[o + EXZ] = k13;
  K[o + EYX] = k12;
  K[o + EYY] = k22;
  K[o + EYZ] = k23;
  K[o + EZX] = k13;
  K[o + EZY] = k23;
  K[o + EZZ] = k33;
}

/**
 * The impulse in R (linear R_PX, R_PY, angular parts R_LA, R_LB) on the velocities at a and b, as
 * planck applies it: vA.subMul(mA, P), wA -= iA·LA, vB.addMul(mB, P), wB += iB·LB.
 */
function push(k: Float64Array, V: Float64Array, a: number, b: number): void {
  const Px = R[R_PX], Py = R[R_PY];
  V[a] -= k[MA] * Px;
  V[a + 1] -= k[MA] * Py;
  V[a + 2] -= k[IA] * R[R_LA];
  V[b] += k[MB] * Px;
  V[b + 1] += k[MB] * Py;
  V[b + 2] += k[IB] * R[R_LB];
}

/** The same on the solver positions (position correction). */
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

/** planck's RevoluteJoint.initVelocityConstraints without limit and motor, warm start on V at a, b. */
export function initPivot(p: RigidPivot, step: TimeStep, V: Float64Array, a: number, b: number): number {
  const j = p as unknown as JointState, k = p.k;
  readMasses(j, k);
  armsInit(j);
  const rAx = (k[RAX] = R[R_RAX]), rAy = (k[RAY] = R[R_RAY]), rBx = (k[RBX] = R[R_RBX]), rBy = (k[RBY] = R[R_RBY]);
  const mA = k[MA], mB = k[MB], iA = k[IA], iB = k[IB];
  const k11 = (k[K11] = mA + mB + rAy * rAy * iA + rBy * rBy * iB);
  const k12 = (k[K12] = -rAy * rAx * iA - rBy * rBx * iB);
  const k22 = (k[K22] = mA + mB + rAx * rAx * iA + rBx * rBx * iB);
  // Mat33.solve22's determinant, the same every iteration of the substep.
  let det = k11 * k22 - k12 * k12;
  if (det !== 0) det = 1 / det;
  k[DET] = det;
  j.m_motorImpulse = 0;
  const I = j.m_impulse;
  if (step.warmStarting) {
    const px = (k[IX] = I.x * step.dtRatio);
    const py = (k[IY] = I.y * step.dtRatio);
    k[IZ] = I.z * step.dtRatio;
    j.m_motorImpulse *= step.dtRatio;
    R[R_PX] = px;
    R[R_PY] = py;
    R[R_LA] = rAx * py - rAy * px + j.m_motorImpulse + k[IZ];
    R[R_LB] = rBx * py - rBy * px + j.m_motorImpulse + k[IZ];
    push(k, V, a, b);
  } else {
    k[IX] = 0;
    k[IY] = 0;
    k[IZ] = 0;
    j.m_motorImpulse = 0;
  }
  return PIVOT;
}

/** One velocity iteration of a pivot: the point constraint's impulse -K⁻¹·Cdot (Mat33.solve22). */
export function solvePivot(k: Float64Array, V: Float64Array, a: number, b: number): void {
  const vAx = V[a], vAy = V[a + 1], wA = V[a + 2];
  const vBx = V[b], vBy = V[b + 1], wB = V[b + 2];
  const rAx = k[RAX], rAy = k[RAY], rBx = k[RBX], rBy = k[RBY];
  // Cdot = 0 + vB + wB × rB - vA - wA × rA, as planck sums it.
  let cx = 0, cy = 0;
  cx += 1 * vBx + 1 * (-wB * rBy);
  cy += 1 * vBy + 1 * (wB * rBx);
  cx -= 1 * vAx + 1 * (-wA * rAy);
  cy -= 1 * vAy + 1 * (wA * rAx);
  const vx = -cx, vy = -cy;
  const a11 = k[K11], a12 = k[K12], a22 = k[K22], det = k[DET];
  const ix = det * (a22 * vx - a12 * vy);
  const iy = det * (a11 * vy - a12 * vx);
  k[IX] += ix;
  k[IY] += iy;
  R[R_PX] = ix;
  R[R_PY] = iy;
  R[R_LA] = rAx * iy - rAy * ix;
  R[R_LB] = rBx * iy - rBy * ix;
  push(k, V, a, b);
}

/** A pivot (revolute joint) without limit or motor. */
export class RigidPivot extends RevoluteJoint {
  /** Per-substep constants and the accumulated impulse (layout above). */
  readonly k = new Float64Array(PIVOT_SIZE);

  private get st(): JointState {
    return this as unknown as JointState;
  }

  override initVelocityConstraints(step: TimeStep): void {
    const j = this.st;
    const b = loadPair(j.m_bodyA, j.m_bodyB, V6);
    initPivot(this, step, V6, 0, b);
    storePair(j.m_bodyA, j.m_bodyB, V6);
    storeImpulse(j, this.k);
  }

  override solveVelocityConstraints(): void {
    const j = this.st;
    const b = loadPair(j.m_bodyA, j.m_bodyB, V6);
    solvePivot(this.k, V6, 0, b);
    storePair(j.m_bodyA, j.m_bodyB, V6);
    storeImpulse(j, this.k);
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

const INACTIVE = 0, AT_LOWER = 1, AT_UPPER = 2, EQUAL = 3;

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

/**
 * planck's PrismaticJoint.initVelocityConstraints without motor (the limit's state machine
 * included), warm start on V at a, b. Returns PRISM, or PRISM_LIMIT when the limit is active.
 */
export function initPrismatic(p: RigidPrismatic, step: TimeStep, V: Float64Array, a: number, b: number): number {
  const j = p as unknown as PrismaticState, k = p.k;
  readMasses(j, k);
  const A = j.m_bodyA, B = j.m_bodyB;
  const cA = A.c_position.c, cB = B.c_position.c;
  armsInit(j);
  const sA = R[R_SA], qcA = R[R_CA], rAx = R[R_RAX], rAy = R[R_RAY], rBx = R[R_RBX], rBy = R[R_RBY];
  let dx = 0, dy = 0;
  dx += 1 * cB.x + 1 * rBx;
  dy += 1 * cB.y + 1 * rBy;
  dx -= 1 * cA.x + 1 * rAx;
  dy -= 1 * cA.y + 1 * rAy;
  const X = j.m_localXAxisA, Y = j.m_localYAxisA;
  const axx = (k[AXX] = qcA * X.x - sA * X.y), axy = (k[AXY] = sA * X.x + qcA * X.y);
  const a1 = (k[PA1] = (dx + rAx) * axy - (dy + rAy) * axx);
  const a2 = (k[PA2] = rBx * axy - rBy * axx);
  // planck's m_motorMass is for the motor only (planck's own code, which computes it itself).
  const pxx = (k[PXX] = qcA * Y.x - sA * Y.y), pxy = (k[PXY] = sA * Y.x + qcA * Y.y);
  const s1 = (k[PS1] = (dx + rAx) * pxy - (dy + rAy) * pxx);
  const s2 = (k[PS2] = rBx * pxy - rBy * pxx);
  R[R_S1] = s1;
  R[R_S2] = s2;
  R[R_A1] = a1;
  R[R_A2] = a2;
  fillK(k, KM, k);
  // Mat33.solve22's determinant (upper 2x2 of K), the same every iteration.
  {
    const a11 = k[KM + EXX], a12 = k[KM + EYX], a21 = k[KM + EXY], a22 = k[KM + EYY];
    let det = a11 * a22 - a12 * a21;
    if (det !== 0) det = 1 / det;
    k[DET2] = det;
  }
  const I = j.m_impulse;
  let iz = I.z;
  if (j.m_enableLimit) {
    const jointTranslation = axx * dx + axy * dy;
    if (Math.abs(j.m_upperTranslation - j.m_lowerTranslation) < 2 * (Settings.linearSlop * Settings.lengthUnitsPerMeter)) {
      j.m_limitState = EQUAL;
    } else if (jointTranslation <= j.m_lowerTranslation) {
      if (j.m_limitState != AT_LOWER) {
        j.m_limitState = AT_LOWER;
        iz = 0;
      }
    } else if (jointTranslation >= j.m_upperTranslation) {
      if (j.m_limitState != AT_UPPER) {
        j.m_limitState = AT_UPPER;
        iz = 0;
      }
    } else {
      j.m_limitState = INACTIVE;
      iz = 0;
    }
  } else {
    j.m_limitState = INACTIVE;
    iz = 0;
  }
  k[LIM] = j.m_limitState;
  const kind = j.m_enableLimit && j.m_limitState != INACTIVE ? PRISM_LIMIT : PRISM;
  if (kind === PRISM_LIMIT) {
    // Mat33.solve33's inverse determinant depends on K only: once per substep.
    const o = KM;
    const cx = k[o + EYY] * k[o + EZZ] - k[o + EYZ] * k[o + EZY];
    const cy = k[o + EYZ] * k[o + EZX] - k[o + EYX] * k[o + EZZ];
    const cz = k[o + EYX] * k[o + EZY] - k[o + EYY] * k[o + EZX];
    let det = k[o + EXX] * cx + k[o + EXY] * cy + k[o + EXZ] * cz;
    if (det !== 0) det = 1 / det;
    k[DET3] = det;
  }
  j.m_motorImpulse = 0;
  if (step.warmStarting) {
    const ix = (k[IX] = I.x * step.dtRatio);
    k[IY] = I.y * step.dtRatio;
    iz = k[IZ] = iz * step.dtRatio;
    j.m_motorImpulse *= step.dtRatio;
    const axial = j.m_motorImpulse + iz;
    R[R_PX] = ix * pxx + axial * axx;
    R[R_PY] = ix * pxy + axial * axy;
    R[R_LA] = ix * s1 + k[IY] + axial * a1;
    R[R_LB] = ix * s2 + k[IY] + axial * a2;
    push(k, V, a, b);
  } else {
    k[IX] = 0;
    k[IY] = 0;
    k[IZ] = 0;
    j.m_motorImpulse = 0;
  }
  return kind;
}

/** The impulse (dx, dy, dz) of a slider iteration into R and on the velocities. */
function pushSlider(k: Float64Array, V: Float64Array, a: number, b: number, kind: number): void {
  const dx = R[R_OX], dy = R[R_OY];
  const px = k[PXX], py = k[PXY];
  if (kind === PRISM) {
    R[R_PX] = dx * px;
    R[R_PY] = dx * py;
    R[R_LA] = dx * k[PS1] + dy;
    R[R_LB] = dx * k[PS2] + dy;
  } else {
    const dz = R[R_OZ];
    R[R_PX] = dx * px + dz * k[AXX];
    R[R_PY] = dx * py + dz * k[AXY];
    R[R_LA] = dx * k[PS1] + dy + dz * k[PA1];
    R[R_LB] = dx * k[PS2] + dy + dz * k[PA2];
  }
  push(k, V, a, b);
}

/** One velocity iteration of a slider without active limit: the 2x2 block (perpendicular, angle). */
export function solvePrismatic(k: Float64Array, V: Float64Array, a: number, b: number): void {
  const vAx = V[a], vAy = V[a + 1], wA = V[a + 2];
  const vBx = V[b], vBy = V[b + 1], wB = V[b + 2];
  const px = k[PXX], py = k[PXY];
  let c1x = 0;
  c1x += px * vBx + py * vBy + k[PS2] * wB;
  c1x -= px * vAx + py * vAy + k[PS1] * wA;
  const c1y = wB - wA;
  // Mat33.solve22 of -Cdot1.
  const a11 = k[KM + EXX], a12 = k[KM + EYX], a21 = k[KM + EXY], a22 = k[KM + EYY], det = k[DET2];
  const vx = -c1x, vy = -c1y;
  const dfx = det * (a22 * vx - a12 * vy);
  const dfy = det * (a11 * vy - a21 * vx);
  k[IX] += dfx;
  k[IY] += dfy;
  R[R_OX] = dfx;
  R[R_OY] = dfy;
  pushSlider(k, V, a, b, PRISM);
}

/**
 * One velocity iteration of a slider at its limit: the 3x3 block, the axial impulse clamped to
 * the limit's side, the 2x2 block re-solved with it (planck's order of operations).
 */
export function solvePrismaticLimit(k: Float64Array, V: Float64Array, a: number, b: number): void {
  const vAx = V[a], vAy = V[a + 1], wA = V[a + 2];
  const vBx = V[b], vBy = V[b + 1], wB = V[b + 2];
  const px = k[PXX], py = k[PXY], axx = k[AXX], axy = k[AXY];
  let c1x = 0;
  c1x += px * vBx + py * vBy + k[PS2] * wB;
  c1x -= px * vAx + py * vAy + k[PS1] * wA;
  const c1y = wB - wA;
  let cdot2 = 0;
  cdot2 += axx * vBx + axy * vBy + k[PA2] * wB;
  cdot2 -= axx * vAx + axy * vAy + k[PA1] * wA;
  const f1x = k[IX], f1y = k[IY], f1z = k[IZ];
  // Mat33.solve33 of -(Cdot1, Cdot2), its determinant precomputed (initPrismatic). Only the
  // axial component is kept: planck adds the other two to the impulse and then overwrites it
  // with the 2x2 re-solve below, so they reach nothing.
  const vx = -c1x, vy = -c1y, vz = -cdot2;
  const o = KM;
  const cx = k[o + EYY] * vz - k[o + EYZ] * vy;
  const cy = k[o + EYZ] * vx - k[o + EYX] * vz;
  const cz = k[o + EYX] * vy - k[o + EYY] * vx;
  let iz = f1z + k[DET3] * (k[o + EXX] * cx + k[o + EXY] * cy + k[o + EXZ] * cz);
  const lim = k[LIM];
  if (lim == AT_LOWER) iz = Math.max(iz, 0);
  else if (lim == AT_UPPER) iz = Math.min(iz, 0);
  k[IZ] = iz;
  const bb = -(iz - f1z);
  const bx = -1 * c1x + bb * k[o + EZX], by = -1 * c1y + bb * k[o + EZY];
  const a11 = k[o + EXX], a12 = k[o + EYX], a21 = k[o + EXY], a22 = k[o + EYY], det2 = k[DET2];
  const ix = det2 * (a22 * bx - a12 * by) + f1x;
  const iy = det2 * (a11 * by - a21 * bx) + f1y;
  k[IX] = ix;
  k[IY] = iy;
  R[R_OX] = ix - f1x;
  R[R_OY] = iy - f1y;
  R[R_OZ] = iz - f1z;
  pushSlider(k, V, a, b, PRISM_LIMIT);
}

/** A prismatic joint without motor (limits allowed). */
export class RigidPrismatic extends PrismaticJoint {
  /** Per-substep constants and the accumulated impulse (layout above). */
  readonly k = new Float64Array(PRISM_SIZE);
  /** The position solve's own 3x3 matrix (planck builds a new one per call). */
  private readonly K3 = new Float64Array(9);
  /** The kernel of this substep's iterations on the planck-method path. */
  private kind = PRISM;

  private get st(): PrismaticState {
    return this as unknown as PrismaticState;
  }

  /** planck's reaction force, from the axis and perpendicular kept in k (planck's m_axis, m_perp are not updated). */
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
      readMasses(j, this.k);
      return super.initVelocityConstraints(step);
    }
    const b = loadPair(j.m_bodyA, j.m_bodyB, V6);
    this.kind = initPrismatic(this, step, V6, 0, b);
    storePair(j.m_bodyA, j.m_bodyB, V6);
    storeImpulse(j, this.k);
  }

  override solveVelocityConstraints(step: TimeStep): void {
    const j = this.st;
    if (j.m_enableMotor) return super.solveVelocityConstraints(step);
    const b = loadPair(j.m_bodyA, j.m_bodyB, V6);
    if (this.kind === PRISM_LIMIT) solvePrismaticLimit(this.k, V6, 0, b);
    else solvePrismatic(this.k, V6, 0, b);
    storePair(j.m_bodyA, j.m_bodyB, V6);
    storeImpulse(j, this.k);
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
    R[R_S1] = s1;
    R[R_S2] = s2;
    R[R_A1] = a1;
    R[R_A2] = a2;
    fillK(K, 0, k);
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

/** Writes the joint's accumulated impulse back into planck's m_impulse (after the packed iterations). */
export function storeRigidImpulse(j: RigidPivot | RigidPrismatic): void {
  storeImpulse(j as unknown as JointState, j.k);
}
