/**
 * The joints' part of planck's island solve, over packed arrays. The algorithm is Box2D's
 * sequential impulses as planck.js (MIT) ports it: per substep each joint's
 * initVelocityConstraints (its constants, the warm start with the last impulse scaled by
 * dtRatio), then every velocity iteration each joint's solveVelocityConstraints in island order,
 * each one seeing the velocities the one before left. This is our own code for the joints we use
 * (SoftSpringJoint in planck-joint.ts, RigidPivot and RigidPrismatic in planck-rigid.ts), doing
 * planck's operations in planck's order, so the results are the same to the last bit
 * (tests/physics/planck-joints-packed.test.ts).
 *
 * Layout: per substep the jointed bodies' solver state is copied once into two Float64Arrays
 * indexed by the body's index in the island: velocities V (v.x, v.y, w) and, for the inits,
 * position, angle, the angle's sin and cos (planck-trig.ts's remembered values), inverse mass,
 * inverse inertia and local centre (BD). Each joint's constants and accumulated impulses live in
 * its own Float64Array `k` (layouts below), the kernel of each joint in an Int32Array. The
 * velocity iterations are then one loop (solveJoints) with every kernel inline: no polymorphic
 * method call per joint and no reads through body objects. After the iterations the velocities
 * go back into the bodies and the rigid joints' impulses into planck's m_impulse.
 *
 * The joints' planck methods (planck's own solver, which worlds that may sleep keep) run the
 * same functions over a copy of their two bodies (copies are exact, so both paths agree).
 *
 * Contacts keep their bodies' velocities in planck's objects (planck-contact.ts reads them
 * there). planck's order inside an iteration is all joints, then all contacts; a body with both
 * joints and contacts ("shared") is copied from its object before the joints' pass and back
 * after it, so joints and contacts always see each other's last impulses. Joints of other kinds
 * (planck's own limited RevoluteJoint, a prismatic with motor) run their planck methods with
 * their two bodies' velocities copied out of V and back around the call.
 *
 * The packing of an island (the bodies' indices, which bodies are shared) is computed when
 * planck-island.ts keeps the island, not per step; all arrays grow and are reused.
 */
import { Settings, type TimeStep } from 'planck';
import { softInto, wrapAngle } from './soft';
import { TRIG, trigOfPosition } from './planck-trig';

/** The planck body fields the joints read (stripped from planck's typings). */
export interface BodyInternals {
  m_invMass: number;
  m_invI: number;
  m_sweep: { localCenter: { x: number; y: number } };
  c_position: { c: { x: number; y: number }; a: number };
  c_velocity: { v: { x: number; y: number }; w: number };
}
export interface PackedBody extends BodyInternals {
  /** The body's index in the island last packed (planck-island.ts gives every body the slot). */
  sm_island: number;
}
/** What the packed pass needs of planck's joints. */
export interface PackedJoint {
  m_bodyA: PackedBody;
  m_bodyB: PackedBody;
  /** J_SOFT, J_PIVOT, J_PRISM on our joint classes; absent on planck's own. */
  smJoint?: number;
  initVelocityConstraints(step: TimeStep): void;
  solveVelocityConstraints(step: TimeStep): void;
}
export interface PackedContact {
  m_fixtureA: { m_body: PackedBody };
  m_fixtureB: { m_body: PackedBody };
}
/** A soft spring's definition (planck-joint.ts's SoftSpringJoint). */
export interface SoftDef {
  k: Float64Array;
  /** POINT, DISTANCE, AXIS, ANGLE below. */
  m: number;
  hz: number;
  zeta: number;
  rest: number;
  lax: number;
  lay: number;
  lbx: number;
  lby: number;
  axx: number;
  axy: number;
}
interface V2 {
  x: number;
  y: number;
}
/** planck's RevoluteJoint / PrismaticJoint fields the inits read and write. */
interface RigidDef {
  k: Float64Array;
  m_localAnchorA: V2;
  m_localAnchorB: V2;
  m_impulse: V2 & { z: number };
  m_motorImpulse: number;
}
interface PrismaticDef extends RigidDef {
  m_localXAxisA: V2;
  m_localYAxisA: V2;
  m_enableLimit: boolean;
  m_enableMotor: boolean;
  m_limitState: number;
  m_lowerTranslation: number;
  m_upperTranslation: number;
}

/** Switch for the tests (the joints' planck methods are the reference). */
export const jointPacking = { enabled: true };

/** Our joint classes (their smJoint). */
export const J_SOFT = 1, J_PIVOT = 2, J_PRISM = 3;
/** Spring modes (SoftDef.m). */
export const POINT = 0, DISTANCE = 1, AXIS = 2, ANGLE = 3;

/** Kernels of the velocity iterations, as the inits return them. */
export const SOFT_OFF = 0, SOFT_POINT = 1, SOFT_LINE = 2, SOFT_ANGLE = 3, PIVOT = 4, PRISM = 5, PRISM_LIMIT = 6, OWN = 7;

/**
 * Every joint's `k` starts with the bodies' inverse masses and inverse inertias (planck's
 * m_invMassA, ...) and the accumulated impulse (the springs' x, y; planck's m_impulse x, y, z).
 */
export const MA = 0, MB = 1, IA = 2, IB = 3, IX = 4, IY = 5, IZ = 6;
/**
 * Spring: the arms rA, rB (anchors minus local centres, rotated), direction u and its lever arms
 * a1, a2 (distance, axis), the scalar effective mass or the 2x2 inverse (point: k11, k12, k22),
 * bias, the soft coefficients (massScale, impulseScale), and softInto's last inputs and bias rate
 * (the same inputs give the same outputs: most substeps skip its divisions).
 */
export const RAX = 7, RAY = 8, RBX = 9, RBY = 10;
export const UX = 11, UY = 12, A1 = 13, A2 = 14, MASS = 15, K11 = 16, K12 = 17, K22 = 18, BX = 19, BY = 20, MS = 21, IS = 22;
const HZ0 = 23, ZETA0 = 24, DT0 = 25, RATE0 = 26;
const SOFT_SIZE = 27;
/** A spring's `k` (softInto's remembered inputs NaN: nothing remembered yet). */
export function newSoftK(): Float64Array {
  const k = new Float64Array(SOFT_SIZE);
  k[HZ0] = NaN;
  k[ZETA0] = NaN;
  k[DT0] = NaN;
  return k;
}
/** Pivot: the arms (as the spring's), planck's m_mass (ex.x, ey.x = ex.y, ey.y) and its inverse determinant. */
const PK11 = 11, PK12 = 12, PK22 = 13, PDET = 14;
export const PIVOT_SIZE = 15;
/**
 * Slider: planck's m_axis, m_perp, m_a1, m_a2, m_s1, m_s2, m_K (3x3 by columns, EXX.. below),
 * the inverse determinants of its upper 2x2 and of the 3x3, and the limit state.
 */
export const AXX = 7, AXY = 8, PXX = 9, PXY = 10, PA1 = 11, PA2 = 12, PS1 = 13, PS2 = 14, KM = 15, DET2 = 24, DET3 = 25, LIM = 26;
export const PRISM_SIZE = 27;
/** A 3x3 matrix by columns, planck's Mat33 ex, ey, ez: ex.x, ex.y, ex.z, ey.x, ... */
export const EXX = 0, EXY = 1, EXZ = 2, EYX = 3, EYY = 4, EYZ = 5, EZX = 6, EZY = 7, EZZ = 8;
/** planck's PrismaticJoint limit states. */
export const INACTIVE = 0, AT_LOWER = 1, AT_UPPER = 2, EQUAL = 3;

/** A body's solver state in BD: position, angle, sin, cos, inverse mass and inertia, local centre. */
const B_CX = 0, B_CY = 1, B_A = 2, B_SIN = 3, B_COS = 4, B_M = 5, B_I = 6, B_LX = 7, B_LY = 8;
const BSZ = 9;

/**
 * The impulse a kernel applies, (R_PX, R_PY) linear and R_LA, R_LB angular: a double passed to
 * a function V8 does not inline is boxed into a new heap number, these go through here.
 */
const R = new Float64Array(4);
const R_PX = 0, R_PY = 1, R_LA = 2, R_LB = 3;

/**
 * The impulse in R on the velocities of bodies ia, ib, as planck applies it: vA -= mA·P,
 * wA -= iA·LA, vB += mB·P, wB += iB·LB, one component after the other.
 */
function push(k: Float64Array, V: Float64Array, ia: number, ib: number): void {
  const a = 3 * ia, b = 3 * ib;
  const Px = R[R_PX], Py = R[R_PY];
  V[a] -= k[MA] * Px;
  V[a + 1] -= k[MA] * Py;
  V[a + 2] -= k[IA] * R[R_LA];
  V[b] += k[MB] * Px;
  V[b + 1] += k[MB] * Py;
  V[b + 2] += k[IB] * R[R_LB];
}

/** The bodies' inverse masses and inertias from BD into k. */
function readMasses(k: Float64Array, BD: Float64Array, ia: number, ib: number): void {
  k[MA] = BD[BSZ * ia + B_M];
  k[MB] = BD[BSZ * ib + B_M];
  k[IA] = BD[BSZ * ia + B_I];
  k[IB] = BD[BSZ * ib + B_I];
}

/**
 * The arms rA, rB at the solver angles: planck's Rot.mulVec2(q, localAnchor - localCenter) for
 * both bodies, into k[RAX..RBY] (springs and pivots) and R.
 */
function armsInto(k: Float64Array, BD: Float64Array, ia: number, ib: number, anchorA: V2, anchorB: V2): void {
  const oa = BSZ * ia, ob = BSZ * ib;
  const sA = BD[oa + B_SIN], cA = BD[oa + B_COS], sB = BD[ob + B_SIN], cB = BD[ob + B_COS];
  const pax = anchorA.x - BD[oa + B_LX], pay = anchorA.y - BD[oa + B_LY];
  const pbx = anchorB.x - BD[ob + B_LX], pby = anchorB.y - BD[ob + B_LY];
  k[RAX] = cA * pax - sA * pay;
  k[RAY] = sA * pax + cA * pay;
  k[RBX] = cB * pbx - sB * pby;
  k[RBY] = sB * pbx + cB * pby;
}

/** softInto's output. */
const SOFT = { massScale: 0.5, impulseScale: 0.5 };

/**
 * A spring's initVelocityConstraints: its constants for the substep (Box2D v3's soft
 * coefficients, soft.ts) into k, the warm start on V. Returns its kernel.
 */
export function initSoft(j: SoftDef, step: TimeStep, V: Float64Array, BD: Float64Array, ia: number, ib: number): number {
  const k = j.k;
  readMasses(k, BD, ia, ib);
  const mA = k[MA], mB = k[MB], iA = k[IA], iB = k[IB];
  const h = step.dt;
  let biasRate: number;
  if (j.hz === k[HZ0] && j.zeta === k[ZETA0] && h === k[DT0]) biasRate = k[RATE0];
  else {
    biasRate = softInto(j.hz, j.zeta, h, SOFT);
    k[MS] = SOFT.massScale;
    k[IS] = SOFT.impulseScale;
    k[HZ0] = j.hz;
    k[ZETA0] = j.zeta;
    k[DT0] = h;
    k[RATE0] = biasRate;
  }
  if (!(j.hz > 0 && mA + mB > 0)) {
    k[IX] = 0;
    k[IY] = 0;
    return SOFT_OFF;
  }
  const oa = BSZ * ia, ob = BSZ * ib;
  const m = j.m;
  let kind: number;
  if (m === ANGLE) {
    const kk = iA + iB;
    k[MASS] = kk > 0 ? 1 / kk : 0;
    // Between bodies that cannot turn the spring still warm-starts (changing nothing: zero
    // inverse inertias) but is left out of the iterations.
    kind = kk > 0 ? SOFT_ANGLE : SOFT_OFF;
    k[BX] = biasRate * wrapAngle(BD[ob + B_A] - BD[oa + B_A] - j.rest);
  } else {
    const LA = ANCHOR_A, LB = ANCHOR_B;
    LA.x = j.lax;
    LA.y = j.lay;
    LB.x = j.lbx;
    LB.y = j.lby;
    armsInto(k, BD, ia, ib, LA, LB);
    const rAx = k[RAX], rAy = k[RAY], rBx = k[RBX], rBy = k[RBY];
    const dx = BD[ob + B_CX] + rBx - BD[oa + B_CX] - rAx;
    const dy = BD[ob + B_CY] + rBy - BD[oa + B_CY] - rAy;
    if (m === POINT) {
      // The 2x2 point-constraint mass matrix, inverted (Box2D's motor joint, linear part).
      const a11 = mA + mB + rAy * rAy * iA + rBy * rBy * iB;
      const a12 = -rAy * rAx * iA - rBy * rBx * iB;
      const a22 = mA + mB + rAx * rAx * iA + rBx * rBx * iB;
      let det = a11 * a22 - a12 * a12;
      det = det !== 0 ? 1 / det : 0;
      k[K11] = det * a22;
      k[K12] = -det * a12;
      k[K22] = det * a11;
      k[BX] = biasRate * dx;
      k[BY] = biasRate * dy;
      kind = SOFT_POINT;
    } else {
      let C: number, ux: number, uy: number, a1: number;
      if (m === DISTANCE) {
        // b2Length's sqrt (Math.hypot is slower and allocates its result).
        const len = Math.sqrt(dx * dx + dy * dy);
        if (len < 1e-9) {
          k[IX] = 0;
          return SOFT_OFF;
        }
        ux = k[UX] = dx / len;
        uy = k[UY] = dy / len;
        a1 = k[A1] = rAx * uy - rAy * ux;
        C = len - j.rest;
      } else {
        const sa = BD[oa + B_SIN], ca = BD[oa + B_COS];
        ux = k[UX] = ca * j.axx - sa * j.axy;
        uy = k[UY] = sa * j.axx + ca * j.axy;
        // Lever arm of A includes the separation d (the axis is attached to A).
        a1 = k[A1] = (dx + rAx) * uy - (dy + rAy) * ux;
        C = dx * ux + dy * uy - j.rest;
      }
      const a2 = (k[A2] = rBx * uy - rBy * ux);
      const kk = mA + mB + iA * a1 * a1 + iB * a2 * a2;
      k[MASS] = kk > 0 ? 1 / kk : 0;
      k[BX] = biasRate * C;
      kind = SOFT_LINE;
    }
  }
  if (!step.warmStarting) {
    k[IX] = 0;
    k[IY] = 0;
    return kind;
  }
  const px = (k[IX] *= step.dtRatio);
  const py = (k[IY] *= step.dtRatio);
  const a = 3 * ia, b = 3 * ib;
  if (m === ANGLE) {
    V[a + 2] -= k[IA] * px;
    V[b + 2] += k[IB] * px;
  } else if (m === POINT) {
    R[R_PX] = px;
    R[R_PY] = py;
    R[R_LA] = k[RAX] * py - k[RAY] * px;
    R[R_LB] = k[RBX] * py - k[RBY] * px;
    push(k, V, ia, ib);
  } else {
    R[R_PX] = px * k[UX];
    R[R_PY] = px * k[UY];
    R[R_LA] = px * k[A1];
    R[R_LB] = px * k[A2];
    push(k, V, ia, ib);
  }
  return kind;
}
const ANCHOR_A = { x: 0.5, y: 0.5 }, ANCHOR_B = { x: 0.5, y: 0.5 };

/** A rigid joint's impulse and motor impulse set to zero (no warm start). */
function clearRigid(j: RigidDef, k: Float64Array): void {
  k[IX] = 0;
  k[IY] = 0;
  k[IZ] = 0;
  j.m_motorImpulse = 0;
}

/** planck's RevoluteJoint.initVelocityConstraints without limit and motor. */
export function initPivot(j: RigidDef, step: TimeStep, V: Float64Array, BD: Float64Array, ia: number, ib: number): number {
  const k = j.k;
  readMasses(k, BD, ia, ib);
  armsInto(k, BD, ia, ib, j.m_localAnchorA, j.m_localAnchorB);
  const rAx = k[RAX], rAy = k[RAY], rBx = k[RBX], rBy = k[RBY];
  const mA = k[MA], mB = k[MB], iA = k[IA], iB = k[IB];
  const k11 = (k[PK11] = mA + mB + rAy * rAy * iA + rBy * rBy * iB);
  const k12 = (k[PK12] = -rAy * rAx * iA - rBy * rBx * iB);
  const k22 = (k[PK22] = mA + mB + rAx * rAx * iA + rBx * rBx * iB);
  // Mat33.solve22's determinant: the same every iteration of the substep.
  let det = k11 * k22 - k12 * k12;
  if (det !== 0) det = 1 / det;
  k[PDET] = det;
  j.m_motorImpulse = 0;
  if (!step.warmStarting) {
    clearRigid(j, k);
    return PIVOT;
  }
  const I = j.m_impulse;
  const px = (k[IX] = I.x * step.dtRatio);
  const py = (k[IY] = I.y * step.dtRatio);
  k[IZ] = I.z * step.dtRatio;
  j.m_motorImpulse *= step.dtRatio;
  R[R_PX] = px;
  R[R_PY] = py;
  R[R_LA] = rAx * py - rAy * px + j.m_motorImpulse + k[IZ];
  R[R_LB] = rBx * py - rBy * px + j.m_motorImpulse + k[IZ];
  push(k, V, ia, ib);
  return PIVOT;
}

/**
 * The prismatic joint's 3x3 mass matrix (planck's m_K, built the same way) into K at o, from the
 * inverse masses in k and the lever arms s1, s2, a1, a2 (in S at 0..3).
 */
export function fillK(K: Float64Array, o: number, k: Float64Array, S: Float64Array): void {
  const mA = k[MA], mB = k[MB], iA = k[IA], iB = k[IB];
  const s1 = S[0], s2 = S[1], a1 = S[2], a2 = S[3];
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
/** fillK's lever arms. */
const S4 = new Float64Array(4);

/**
 * planck's PrismaticJoint.initVelocityConstraints without motor, the limit's state machine
 * included. Returns PRISM, or PRISM_LIMIT while the limit is active.
 */
export function initPrismatic(j: PrismaticDef, step: TimeStep, V: Float64Array, BD: Float64Array, ia: number, ib: number): number {
  const k = j.k;
  readMasses(k, BD, ia, ib);
  const oa = BSZ * ia, ob = BSZ * ib;
  // The arms (planck's rA, rB) and the separation d = 0 + cB + rB - cA - rA, as planck sums it.
  const sA = BD[oa + B_SIN], qcA = BD[oa + B_COS], sB = BD[ob + B_SIN], qcB = BD[ob + B_COS];
  const LA = j.m_localAnchorA, LB = j.m_localAnchorB;
  const pax = LA.x - BD[oa + B_LX], pay = LA.y - BD[oa + B_LY];
  const pbx = LB.x - BD[ob + B_LX], pby = LB.y - BD[ob + B_LY];
  const rAx = qcA * pax - sA * pay, rAy = sA * pax + qcA * pay;
  const rBx = qcB * pbx - sB * pby, rBy = sB * pbx + qcB * pby;
  let dx = 0, dy = 0;
  dx += 1 * BD[ob + B_CX] + 1 * rBx;
  dy += 1 * BD[ob + B_CY] + 1 * rBy;
  dx -= 1 * BD[oa + B_CX] + 1 * rAx;
  dy -= 1 * BD[oa + B_CY] + 1 * rAy;
  const X = j.m_localXAxisA, Y = j.m_localYAxisA;
  const axx = (k[AXX] = qcA * X.x - sA * X.y), axy = (k[AXY] = sA * X.x + qcA * X.y);
  const a1 = (k[PA1] = (dx + rAx) * axy - (dy + rAy) * axx);
  const a2 = (k[PA2] = rBx * axy - rBy * axx);
  // planck's m_motorMass serves the motor only (planck's own code, which computes it itself).
  const pxx = (k[PXX] = qcA * Y.x - sA * Y.y), pxy = (k[PXY] = sA * Y.x + qcA * Y.y);
  const s1 = (k[PS1] = (dx + rAx) * pxy - (dy + rAy) * pxx);
  const s2 = (k[PS2] = rBx * pxy - rBy * pxx);
  S4[0] = s1;
  S4[1] = s2;
  S4[2] = a1;
  S4[3] = a2;
  fillK(k, KM, k, S4);
  // Mat33.solve22's (upper 2x2 of K) and solve33's determinants: the same every iteration.
  const o = KM;
  let det = k[o + EXX] * k[o + EYY] - k[o + EYX] * k[o + EXY];
  if (det !== 0) det = 1 / det;
  k[DET2] = det;
  const cx = k[o + EYY] * k[o + EZZ] - k[o + EYZ] * k[o + EZY];
  const cy = k[o + EYZ] * k[o + EZX] - k[o + EYX] * k[o + EZZ];
  const cz = k[o + EYX] * k[o + EZY] - k[o + EYY] * k[o + EZX];
  let det3 = k[o + EXX] * cx + k[o + EXY] * cy + k[o + EXZ] * cz;
  if (det3 !== 0) det3 = 1 / det3;
  k[DET3] = det3;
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
  j.m_motorImpulse = 0;
  if (!step.warmStarting) {
    clearRigid(j, k);
    return kind;
  }
  const ix = (k[IX] = I.x * step.dtRatio);
  const iy = (k[IY] = I.y * step.dtRatio);
  iz = k[IZ] = iz * step.dtRatio;
  j.m_motorImpulse *= step.dtRatio;
  const axial = j.m_motorImpulse + iz;
  R[R_PX] = ix * pxx + axial * axx;
  R[R_PY] = ix * pxy + axial * axy;
  R[R_LA] = ix * s1 + iy + axial * a1;
  R[R_LB] = ix * s2 + iy + axial * a2;
  push(k, V, ia, ib);
  return kind;
}

/** The accumulated impulse of k into planck's m_impulse. */
export function storeImpulse(j: RigidDef): void {
  const I = j.m_impulse, k = j.k;
  I.x = k[IX];
  I.y = k[IY];
  I.z = k[IZ];
}

/**
 * One velocity iteration of n joints in order: kernel kinds[j] of the joint with constants K[j]
 * between bodies A[j] and B[j] (indices into V, 3 doubles each). The kernels, each planck's (or,
 * for the springs, Box2D v3's soft) solveVelocityConstraints:
 *   SOFT_POINT  impulse = -massScale·K⁻¹·(Cdot + bias) - impulseScale·accumulated (2D);
 *   SOFT_LINE   the same along u (distance and axis springs);
 *   SOFT_ANGLE  the same on the relative angular velocity;
 *   PIVOT       the point constraint's -K⁻¹·Cdot (Mat33.solve22, determinant from the init);
 *   PRISM       the perpendicular and angular rows' 2x2 block;
 *   PRISM_LIMIT the 3x3 block with the axial impulse clamped to the limit's side, then the 2x2
 *               block re-solved with it (planck's order);
 *   OWN         the joint's planck method (runOwn);
 * SOFT_OFF does nothing. Velocities are read before the impulse is applied, the impulse applied
 * by push (one component after the other, as planck's vector steps do).
 */
export function solveJoints(n: number, kinds: Int32Array, K: readonly Float64Array[], A: readonly number[], B: readonly number[], V: Float64Array, step: TimeStep): void {
  for (let j = 0; j < n; j++) {
    const kind = kinds[j];
    if (kind === SOFT_OFF) continue;
    if (kind === OWN) {
      runOwn(j, step, false);
      continue;
    }
    const k = K[j];
    const ia = A[j], ib = B[j];
    const a = 3 * ia, b = 3 * ib;
    const wA = V[a + 2], wB = V[b + 2];
    if (kind === SOFT_ANGLE) {
      const cdot = wB - wA;
      const imp = -k[MS] * k[MASS] * (cdot + k[BX]) - k[IS] * k[IX];
      k[IX] += imp;
      V[a + 2] -= k[IA] * imp;
      V[b + 2] += k[IB] * imp;
      continue;
    }
    const vAx = V[a], vAy = V[a + 1];
    const vBx = V[b], vBy = V[b + 1];
    if (kind === SOFT_POINT || kind === PIVOT) {
      // A 2D impulse at the arms rA, rB: the spring's soft one or the pivot's rigid one.
      const rAx = k[RAX], rAy = k[RAY], rBx = k[RBX], rBy = k[RBY];
      let px: number, py: number;
      if (kind === SOFT_POINT) {
        const cx = vBx - wB * rBy - vAx + wA * rAy + k[BX];
        const cy = vBy + wB * rBx - vAy - wA * rAx + k[BY];
        const bx = k[K11] * cx + k[K12] * cy;
        const by = k[K12] * cx + k[K22] * cy;
        const ms = k[MS], is = k[IS];
        px = -ms * bx - is * k[IX];
        py = -ms * by - is * k[IY];
      } else {
        // Cdot = 0 + vB + wB × rB - vA - wA × rA, as planck sums it; Mat33.solve22 of -Cdot.
        let cx = 0, cy = 0;
        cx += 1 * vBx + 1 * (-wB * rBy);
        cy += 1 * vBy + 1 * (wB * rBx);
        cx -= 1 * vAx + 1 * (-wA * rAy);
        cy -= 1 * vAy + 1 * (wA * rAx);
        const vx = -cx, vy = -cy;
        const a12 = k[PK12], det = k[PDET];
        px = det * (k[PK22] * vx - a12 * vy);
        py = det * (k[PK11] * vy - a12 * vx);
      }
      k[IX] += px;
      k[IY] += py;
      R[R_PX] = px;
      R[R_PY] = py;
      R[R_LA] = rAx * py - rAy * px;
      R[R_LB] = rBx * py - rBy * px;
    } else if (kind === SOFT_LINE) {
      const ux = k[UX], uy = k[UY];
      const cdot = ux * (vBx - vAx) + uy * (vBy - vAy) + k[A2] * wB - k[A1] * wA;
      const imp = -k[MS] * k[MASS] * (cdot + k[BX]) - k[IS] * k[IX];
      k[IX] += imp;
      R[R_PX] = imp * ux;
      R[R_PY] = imp * uy;
      R[R_LA] = imp * k[A1];
      R[R_LB] = imp * k[A2];
    } else {
      // A slider: Cdot1 = (perp·(vB - vA) + s2·wB - s1·wA, wB - wA), as planck sums it.
      const px = k[PXX], py = k[PXY], s1 = k[PS1], s2 = k[PS2];
      let c1x = 0;
      c1x += px * vBx + py * vBy + s2 * wB;
      c1x -= px * vAx + py * vAy + s1 * wA;
      const c1y = wB - wA;
      const a11 = k[KM + EXX], a12 = k[KM + EYX], a21 = k[KM + EXY], a22 = k[KM + EYY], det2 = k[DET2];
      if (kind === PRISM) {
        // Mat33.solve22 of -Cdot1.
        const vx = -c1x, vy = -c1y;
        const dfx = det2 * (a22 * vx - a12 * vy);
        const dfy = det2 * (a11 * vy - a21 * vx);
        k[IX] += dfx;
        k[IY] += dfy;
        R[R_PX] = dfx * px;
        R[R_PY] = dfx * py;
        R[R_LA] = dfx * s1 + dfy;
        R[R_LB] = dfx * s2 + dfy;
      } else {
        const axx = k[AXX], axy = k[AXY], a1 = k[PA1], a2 = k[PA2];
        let cdot2 = 0;
        cdot2 += axx * vBx + axy * vBy + a2 * wB;
        cdot2 -= axx * vAx + axy * vAy + a1 * wA;
        const f1x = k[IX], f1y = k[IY], f1z = k[IZ];
        // Mat33.solve33 of -(Cdot1, Cdot2). Only its axial component is needed: planck adds the
        // other two to the impulse and then overwrites them with the 2x2 re-solve below.
        const vx = -c1x, vy = -c1y, vz = -cdot2;
        const o = KM;
        const cx = k[o + EYY] * vz - k[o + EYZ] * vy;
        const cy = k[o + EYZ] * vx - k[o + EYX] * vz;
        const cz = k[o + EYX] * vy - k[o + EYY] * vx;
        let iz = f1z + k[DET3] * (k[o + EXX] * cx + k[o + EXY] * cy + k[o + EXZ] * cz);
        const lim = k[LIM];
        if (lim == AT_LOWER) iz = Math.max(iz, 0);
        else if (lim == AT_UPPER) iz = Math.min(iz, 0);
        const bb = -(iz - f1z);
        const bx = -1 * c1x + bb * k[o + EZX], by = -1 * c1y + bb * k[o + EZY];
        const ix = det2 * (a22 * bx - a12 * by) + f1x;
        const iy = det2 * (a11 * by - a21 * bx) + f1y;
        k[IX] = ix;
        k[IY] = iy;
        k[IZ] = iz;
        const dx = ix - f1x, dy = iy - f1y, dz = iz - f1z;
        R[R_PX] = dx * px + dz * axx;
        R[R_PY] = dx * py + dz * axy;
        R[R_LA] = dx * s1 + dy + dz * a1;
        R[R_LB] = dx * s2 + dy + dz * a2;
      }
    }
    push(k, V, ia, ib);
  }
}

/* ---- One joint on its own (the joints' planck methods) ---- */

/** Two bodies' velocities and solver state (A at 0, B at 1). */
const PAIR_V = new Float64Array(6);
const PAIR_BD = new Float64Array(2 * BSZ);
const PAIR_KIND = new Int32Array(1);
const PAIR_K: Float64Array[] = [PAIR_V];
const PAIR_A = [0];
const PAIR_B = [0];

/** A body's solver state into BD at index i (its angle's sin and cos from planck-trig.ts). */
function bodyInto(BD: Float64Array, i: number, body: BodyInternals): void {
  const o = BSZ * i;
  const p = body.c_position, lc = body.m_sweep.localCenter;
  BD[o + B_CX] = p.c.x;
  BD[o + B_CY] = p.c.y;
  BD[o + B_A] = p.a;
  trigOfPosition(body);
  BD[o + B_SIN] = TRIG[0];
  BD[o + B_COS] = TRIG[1];
  BD[o + B_M] = body.m_invMass;
  BD[o + B_I] = body.m_invI;
  BD[o + B_LX] = lc.x;
  BD[o + B_LY] = lc.y;
}

/** The body's solver velocity into V at index i. */
function pull(V: Float64Array, i: number, body: BodyInternals): void {
  const v = body.c_velocity, o = 3 * i;
  V[o] = v.v.x;
  V[o + 1] = v.v.y;
  V[o + 2] = v.w;
}

/** V at index i into the body's solver velocity. */
function put(V: Float64Array, i: number, body: BodyInternals): void {
  const v = body.c_velocity, o = 3 * i;
  v.v.x = V[o];
  v.v.y = V[o + 1];
  v.w = V[o + 2];
}

/**
 * The two bodies into the pair scratch (velocities; the solver state too for an init). Returns
 * B's index: 0 when both are one body (then each step reads what the one before wrote, as on
 * planck's objects).
 */
function loadPair(A: BodyInternals, B: BodyInternals, init: boolean): number {
  pull(PAIR_V, 0, A);
  if (init) bodyInto(PAIR_BD, 0, A);
  if (A === B) return 0;
  pull(PAIR_V, 1, B);
  if (init) bodyInto(PAIR_BD, 1, B);
  return 1;
}

function storePair(A: BodyInternals, B: BodyInternals): void {
  put(PAIR_V, 0, A);
  if (A !== B) put(PAIR_V, 1, B);
}

/** An init of one joint on its own (planck's initVelocityConstraints). */
export type JointInit<J> = (j: J, step: TimeStep, V: Float64Array, BD: Float64Array, ia: number, ib: number) => number;

/** initVelocityConstraints of one joint between A and B: returns its kernel. */
export function initAlone<J>(init: JointInit<J>, j: J, A: BodyInternals, B: BodyInternals, step: TimeStep): number {
  const ib = loadPair(A, B, true);
  const kind = init(j, step, PAIR_V, PAIR_BD, 0, ib);
  storePair(A, B);
  return kind;
}

/** solveVelocityConstraints of one joint between A and B with kernel `kind` and constants k. */
export function solveAlone(kind: number, k: Float64Array, A: BodyInternals, B: BodyInternals, step: TimeStep): void {
  if (kind === SOFT_OFF) return;
  PAIR_B[0] = loadPair(A, B, false);
  PAIR_KIND[0] = kind;
  PAIR_K[0] = k;
  solveJoints(1, PAIR_KIND, PAIR_K, PAIR_A, PAIR_B, PAIR_V, step);
  storePair(A, B);
  PAIR_K[0] = PAIR_V;
}

/* ---- An island's joints ---- */

/** The joints' classes as found when the island is kept (T_OWN: planck's methods). */
const T_SOFT = J_SOFT, T_PIVOT = J_PIVOT, T_PRISM = J_PRISM, T_OWN = 0;

/** One island's packing. */
export interface JointPack {
  /** False when a joint's or contact's body is not among the island's (then planck's methods run). */
  ok: boolean;
  /** Per joint: class, island indices of bodies A and B, constants array. */
  type: number[];
  a: number[];
  b: number[];
  k: Float64Array[];
  /** Island indices of the bodies with joints (each once); of those, the ones with contacts too. */
  bodies: number[];
  shared: number[];
}

export const newJointPack = (): JointPack => ({ ok: false, type: [], a: [], b: [], k: [], bodies: [], shared: [] });

const NO_K = new Float64Array(0);
/** Per island body: 1 with joints, 2 also in a contact (scratch of packJoints). */
let MARK = new Uint8Array(64);

function trim<T>(a: T[], n: number): void {
  while (a.length > n) a.pop();
}

/** The index of body in the island, or -1 if it is not one of them. */
function indexIn(bodies: readonly PackedBody[], body: PackedBody): number {
  const i = body.sm_island;
  return i >= 0 && i < bodies.length && bodies[i] === body ? i : -1;
}

/** Marks body i of the island as jointed (listing it once). */
function markJointed(pack: JointPack, i: number, n: number): number {
  if (i < 0 || MARK[i] !== 0) return n;
  MARK[i] = 1;
  pack.bodies[n] = i;
  return n + 1;
}

/** Packs one island's joints (planck-island.ts, when it keeps the island). */
export function packJoints(pack: JointPack, bodies: readonly PackedBody[], joints: readonly PackedJoint[], contacts: readonly PackedContact[]): void {
  for (let i = 0; i < bodies.length; i++) bodies[i].sm_island = i;
  if (MARK.length < bodies.length) MARK = new Uint8Array(bodies.length * 2);
  MARK.fill(0, 0, bodies.length);
  pack.ok = true;
  let nb = 0;
  for (let j = 0; j < joints.length; j++) {
    const joint = joints[j];
    const ia = indexIn(bodies, joint.m_bodyA), ib = indexIn(bodies, joint.m_bodyB);
    if (ia < 0 || ib < 0) pack.ok = false;
    pack.a[j] = ia;
    pack.b[j] = ib;
    const t = joint.smJoint;
    pack.type[j] = t === T_SOFT || t === T_PIVOT || t === T_PRISM ? t : T_OWN;
    pack.k[j] = t === undefined ? NO_K : (joint as unknown as { k: Float64Array }).k;
    nb = markJointed(pack, ia, nb);
    nb = markJointed(pack, ib, nb);
  }
  trim(pack.type, joints.length);
  trim(pack.a, joints.length);
  trim(pack.b, joints.length);
  trim(pack.k, joints.length);
  trim(pack.bodies, nb);
  let ns = 0;
  for (let c = 0; c < contacts.length; c++) {
    for (let side = 0; side < 2; side++) {
      const i = indexIn(bodies, side === 0 ? contacts[c].m_fixtureA.m_body : contacts[c].m_fixtureB.m_body);
      // A contact body outside the island would miss the copies: planck's methods instead.
      if (i < 0) pack.ok = false;
      else if (MARK[i] === 1) {
        MARK[i] = 2;
        pack.shared[ns++] = i;
      }
    }
  }
  trim(pack.shared, ns);
}

/** The island's velocities and solver state, the joints' kernels; grown as needed. */
let V = new Float64Array(3 * 64);
let BD = new Float64Array(BSZ * 64);
let KIND = new Int32Array(64);
/** The island in the packed pass (islands are solved one at a time). */
const NONE: readonly never[] = [];
const EMPTY_PACK = newJointPack();
let curPack: JointPack = EMPTY_PACK;
let curBodies: readonly PackedBody[] = NONE;
let curJoints: readonly PackedJoint[] = NONE;

/** A joint's own planck method, its bodies' velocities copied out of V and back around it. */
function runOwn(j: number, step: TimeStep, init: boolean): void {
  const joint = curJoints[j];
  const a = curPack.a[j], b = curPack.b[j];
  put(V, a, joint.m_bodyA);
  put(V, b, joint.m_bodyB);
  if (init) joint.initVelocityConstraints(step);
  else joint.solveVelocityConstraints(step);
  pull(V, a, joint.m_bodyA);
  pull(V, b, joint.m_bodyB);
}

/**
 * The island's joint init (after the contacts' warm start): the jointed bodies into V and BD,
 * each joint's initVelocityConstraints, the shared bodies' velocities back into their objects.
 */
export function initJointsPacked(step: TimeStep, pack: JointPack, bodies: readonly PackedBody[], joints: readonly PackedJoint[]): void {
  if (V.length < 3 * bodies.length) {
    V = new Float64Array(6 * bodies.length);
    BD = new Float64Array(2 * BSZ * bodies.length);
  }
  if (KIND.length < joints.length) KIND = new Int32Array(2 * joints.length);
  curPack = pack;
  curBodies = bodies;
  curJoints = joints;
  const list = pack.bodies;
  for (let n = 0; n < list.length; n++) {
    const i = list[n];
    pull(V, i, bodies[i]);
    bodyInto(BD, i, bodies[i]);
  }
  const type = pack.type, A = pack.a, B = pack.b;
  for (let j = 0; j < joints.length; j++) {
    const joint = joints[j];
    const t = type[j];
    if (t === T_SOFT) KIND[j] = initSoft(joint as unknown as SoftDef, step, V, BD, A[j], B[j]);
    else if (t === T_PIVOT) KIND[j] = initPivot(joint as unknown as RigidDef, step, V, BD, A[j], B[j]);
    else if (t === T_PRISM && !(joint as unknown as PrismaticDef).m_enableMotor) KIND[j] = initPrismatic(joint as unknown as PrismaticDef, step, V, BD, A[j], B[j]);
    else {
      KIND[j] = OWN;
      runOwn(j, step, true);
    }
  }
  const shared = pack.shared;
  for (let n = 0; n < shared.length; n++) put(V, shared[n], bodies[shared[n]]);
}

/** One velocity iteration of the island's joints, in island order. */
export function iterateJointsPacked(step: TimeStep): void {
  const pack = curPack, bodies = curBodies;
  const shared = pack.shared;
  for (let n = 0; n < shared.length; n++) pull(V, shared[n], bodies[shared[n]]);
  solveJoints(curJoints.length, KIND, pack.k, pack.a, pack.b, V, step);
  for (let n = 0; n < shared.length; n++) put(V, shared[n], bodies[shared[n]]);
}

/** After the iterations: the velocities back into the bodies, the rigid joints' impulses into planck's m_impulse. */
export function finishJointsPacked(): void {
  const pack = curPack, bodies = curBodies, joints = curJoints;
  const shared = pack.shared;
  for (let n = 0; n < shared.length; n++) pull(V, shared[n], bodies[shared[n]]);
  const list = pack.bodies;
  for (let n = 0; n < list.length; n++) put(V, list[n], bodies[list[n]]);
  const type = pack.type;
  for (let j = 0; j < joints.length; j++) {
    if ((type[j] === T_PIVOT || type[j] === T_PRISM) && KIND[j] !== OWN) storeImpulse(joints[j] as unknown as RigidDef);
  }
  // Let go of the island (the scratch outlives the world).
  curPack = EMPTY_PACK;
  curBodies = NONE;
  curJoints = NONE;
}

/** The joints' pass as planck-contact.ts's solveVelocities calls it, once per iteration before the contacts. */
export const PACKED_PASS: readonly { solveVelocityConstraints(step: TimeStep): void }[] = [{ solveVelocityConstraints: iterateJointsPacked }];
