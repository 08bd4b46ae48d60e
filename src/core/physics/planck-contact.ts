/**
 * planck's contact velocity solve (Contact.solveVelocityConstraint) redone in scalars: each
 * contact's per-step constants (normal, friction, the points' arms, masses, biases, impulses;
 * set by planck's own initConstraint / initVelocityConstraint / warmStartConstraint) are copied
 * once per substep into a Float64Array, the velocity iterations read them from there and the
 * bodies' solver velocities straight from their objects, and the accumulated impulses go back
 * to the contact after the iterations. The algorithm is Box2D's sequential impulses with the
 * two-point block solver (Erin Catto, Dirk Gregorius), as planck.js (MIT) ports it; this is our
 * own code doing the same arithmetic, operation for operation in planck's order (its relative
 * velocity 0 + vB + wB × rB − vA − wA × rA, its clamps), so the results are the same to the last
 * bit (tests/physics/planck-contact.test.ts: against planck's own method on a busy world and on
 * every example scene).
 *
 * What it saves: planck copies the velocities into module Vec2s and back per contact per
 * iteration, and builds the relative velocity and the impulse through small vector helpers;
 * on the rain scene the contact solve took half of the velocity iterations' time.
 *
 * Joints stay on their own methods (planck-joint.ts, planck-rigid.ts), in planck's order:
 * every iteration all joints, then all contacts. Contacts with one point, or two with the block
 * solver, get the kernels below; any other (planck's block solver off) keeps planck's method.
 */
import { Settings, type TimeStep } from 'planck';

interface V {
  x: number;
  y: number;
}
/** A body's solver velocity (planck's Velocity: v, w). */
interface Vel {
  v: V;
  w: number;
}
interface VelocityPoint {
  rA: V;
  rB: V;
  normalImpulse: number;
  tangentImpulse: number;
  normalMass: number;
  tangentMass: number;
  velocityBias: number;
}
interface Mat22State {
  ex: V;
  ey: V;
}
/** The planck contact fields read here (untyped in planck's declarations). */
export interface ContactState {
  m_fixtureA: { m_body: { c_velocity: Vel } };
  m_fixtureB: { m_body: { c_velocity: Vel } };
  v_points: VelocityPoint[];
  v_normal: V;
  v_normalMass: Mat22State;
  v_K: Mat22State;
  v_pointCount: number;
  v_tangentSpeed: number;
  v_friction: number;
  v_invMassA: number;
  v_invMassB: number;
  v_invIA: number;
  v_invIB: number;
  solveVelocityConstraint(step: TimeStep): void;
}
export interface JointState {
  solveVelocityConstraints(step: TimeStep): void;
}

/** Switch for the tests (planck's method is the reference). */
export const contactSolver = { enabled: true };

/** Kernels: one point; two points with the block solver; planck's own method. */
const C_ONE = 1, C_BLOCK = 2, C_OWN = 9;

/** Doubles per contact and the offsets inside one: masses, normal, friction, tangent speed. */
const CS = 34;
const C_MA = 0, C_MB = 1, C_IA = 2, C_IB = 3, C_NX = 4, C_NY = 5, C_FR = 6, C_TS = 7;
/** Point j starts at C_P0 + j * C_PS: rA, rB, normal mass, tangent mass, bias, impulses. */
const C_P0 = 8, C_PS = 9;
const P_RAX = 0, P_RAY = 1, P_RBX = 2, P_RBY = 3, P_NM = 4, P_TM = 5, P_VB = 6, P_NI = 7, P_TI = 8;
/** The block solver's K and its inverse (ex.x, ex.y, ey.x, ey.y). */
const C_K = 26, C_NMM = 30;

/** Scratch grown as needed, shared by every world (islands are solved one at a time). */
let CF = new Float64Array(CS * 32);
let CK = new Int32Array(32);
const VA: Vel[] = [];
const VB: Vel[] = [];

/** The contact's per-step constants (after planck's initVelocityConstraint and warm start) into CF. */
function loadContact(c: ContactState, F: Float64Array, o: number, blockSolve: boolean): number {
  const n = c.v_pointCount;
  if (n !== 1 && !(n === 2 && blockSolve)) return C_OWN;
  F[o + C_MA] = c.v_invMassA;
  F[o + C_IA] = c.v_invIA;
  F[o + C_MB] = c.v_invMassB;
  F[o + C_IB] = c.v_invIB;
  F[o + C_NX] = c.v_normal.x;
  F[o + C_NY] = c.v_normal.y;
  F[o + C_FR] = c.v_friction;
  F[o + C_TS] = c.v_tangentSpeed;
  for (let j = 0; j < n; j++) {
    const p = c.v_points[j];
    const q = o + C_P0 + j * C_PS;
    F[q + P_RAX] = p.rA.x;
    F[q + P_RAY] = p.rA.y;
    F[q + P_RBX] = p.rB.x;
    F[q + P_RBY] = p.rB.y;
    F[q + P_NM] = p.normalMass;
    F[q + P_TM] = p.tangentMass;
    F[q + P_VB] = p.velocityBias;
    F[q + P_NI] = p.normalImpulse;
    F[q + P_TI] = p.tangentImpulse;
  }
  if (n === 1) return C_ONE;
  const K = c.v_K, M = c.v_normalMass;
  F[o + C_K] = K.ex.x;
  F[o + C_K + 1] = K.ex.y;
  F[o + C_K + 2] = K.ey.x;
  F[o + C_K + 3] = K.ey.y;
  F[o + C_NMM] = M.ex.x;
  F[o + C_NMM + 1] = M.ex.y;
  F[o + C_NMM + 2] = M.ey.x;
  F[o + C_NMM + 3] = M.ey.y;
  return C_BLOCK;
}

function storeContact(c: ContactState, F: Float64Array, o: number): void {
  for (let j = 0; j < c.v_pointCount; j++) {
    const p = c.v_points[j];
    const q = o + C_P0 + j * C_PS;
    p.normalImpulse = F[q + P_NI];
    p.tangentImpulse = F[q + P_TI];
  }
}

/**
 * The impulse P = (Q[0], Q[1]) on both bodies as planck applies it: vA -= mA·P, wA -= iA·(rA × P),
 * vB += mB·P, wB += iB·(rB × P), with the masses at F[o..o+3] and the arms at F[r..r+3].
 */
const Q = new Float64Array(2);
function pushArms(F: Float64Array, o: number, r: number, A: Vel, B: Vel): void {
  const Px = Q[0], Py = Q[1];
  const LA = F[r] * Py - F[r + 1] * Px;
  const LB = F[r + 2] * Py - F[r + 3] * Px;
  const mA = F[o + C_MA], mB = F[o + C_MB];
  A.v.x -= mA * Px;
  A.v.y -= mA * Py;
  A.w -= F[o + C_IA] * LA;
  B.v.x += mB * Px;
  B.v.y += mB * Py;
  B.w += F[o + C_IB] * LB;
}

/**
 * The relative velocity at the point at q into DV, as planck builds it: dv = 0, += vB,
 * += wB × rB, -= vA, -= wA × rA (component by component, in that order).
 */
const DV = new Float64Array(2);
function relativeVelocity(F: Float64Array, q: number, A: Vel, B: Vel): void {
  const wA = A.w, wB = B.w;
  let dvx = 0, dvy = 0;
  dvx += B.v.x;
  dvy += B.v.y;
  dvx += -wB * F[q + P_RBY];
  dvy += wB * F[q + P_RBX];
  dvx -= A.v.x;
  dvy -= A.v.y;
  dvx -= -wA * F[q + P_RAY];
  dvy -= wA * F[q + P_RAX];
  DV[0] = dvx;
  DV[1] = dvy;
}

/** The friction part of solveVelocityConstraint for the point at q. */
function solveTangent(F: Float64Array, o: number, q: number, A: Vel, B: Vel): void {
  const nx = F[o + C_NX], ny = F[o + C_NY];
  const tx = 1 * ny, ty = -1 * nx;
  relativeVelocity(F, q, A, B);
  const dvx = DV[0], dvy = DV[1];
  const vt = dvx * tx + dvy * ty - F[o + C_TS];
  let lambda = F[q + P_TM] * -vt;
  const maxFriction = F[o + C_FR] * F[q + P_NI];
  const ti = F[q + P_TI];
  const sum = ti + lambda;
  const lo = -maxFriction;
  const newT = sum < lo ? lo : sum > maxFriction ? maxFriction : sum;
  lambda = newT - ti;
  F[q + P_TI] = newT;
  Q[0] = lambda * tx;
  Q[1] = lambda * ty;
  pushArms(F, o, q + P_RAX, A, B);
}

/**
 * planck's two-point contact with the block solver: friction at both points, then the normal
 * impulses as the 2x2 LCP by total enumeration (Box2D's four cases, first valid one wins).
 */
function solveContactBlock(F: Float64Array, o: number, A: Vel, B: Vel): void {
  const q1 = o + C_P0, q2 = o + C_P0 + C_PS;
  solveTangent(F, o, q1, A, B);
  solveTangent(F, o, q2, A, B);
  const mA = F[o + C_MA], iA = F[o + C_IA], mB = F[o + C_MB], iB = F[o + C_IB];
  const nx = F[o + C_NX], ny = F[o + C_NY];
  const r1Ax = F[q1 + P_RAX], r1Ay = F[q1 + P_RAY], r1Bx = F[q1 + P_RBX], r1By = F[q1 + P_RBY];
  const r2Ax = F[q2 + P_RAX], r2Ay = F[q2 + P_RAY], r2Bx = F[q2 + P_RBX], r2By = F[q2 + P_RBY];
  const vAx = A.v.x, vAy = A.v.y, wA = A.w;
  const vBx = B.v.x, vBy = B.v.y, wB = B.w;
  const ax = F[q1 + P_NI], ay = F[q2 + P_NI];
  relativeVelocity(F, q1, A, B);
  const d1x = DV[0], d1y = DV[1];
  relativeVelocity(F, q2, A, B);
  const d2x = DV[0], d2y = DV[1];
  const vn1 = d1x * nx + d1y * ny;
  const vn2 = d2x * nx + d2y * ny;
  let bx = vn1 - F[q1 + P_VB], by = vn2 - F[q2 + P_VB];
  const kxx = F[o + C_K], kxy = F[o + C_K + 1], kyx = F[o + C_K + 2];
  bx -= kxx * ax + kyx * ay;
  by -= kxy * ax + F[o + C_K + 3] * ay;
  let xx: number, xy: number;
  // Case 1: both impulses positive, both normal velocities zero.
  xx = -(F[o + C_NMM] * bx + F[o + C_NMM + 2] * by);
  xy = -(F[o + C_NMM + 1] * bx + F[o + C_NMM + 3] * by);
  if (!(xx >= 0 && xy >= 0)) {
    // Case 2: point 1 only.
    xx = -F[q1 + P_NM] * bx;
    xy = 0;
    const v2 = kxy * xx + by;
    if (!(xx >= 0 && v2 >= 0)) {
      // Case 3: point 2 only.
      xx = 0;
      xy = -F[q2 + P_NM] * by;
      const v1 = kyx * xy + bx;
      if (!(xy >= 0 && v1 >= 0)) {
        // Case 4: neither; else no solution (planck gives up for this iteration).
        xx = 0;
        xy = 0;
        if (!(bx >= 0 && by >= 0)) return;
      }
    }
  }
  const dx = xx - ax, dy = xy - ay;
  const P1x = dx * nx, P1y = dx * ny;
  const P2x = dy * nx, P2y = dy * ny;
  A.v.x = -mA * P1x + -mA * P2x + 1 * vAx;
  A.v.y = -mA * P1y + -mA * P2y + 1 * vAy;
  A.w = wA - iA * (r1Ax * P1y - r1Ay * P1x + (r2Ax * P2y - r2Ay * P2x));
  B.v.x = mB * P1x + mB * P2x + 1 * vBx;
  B.v.y = mB * P1y + mB * P2y + 1 * vBy;
  B.w = wB + iB * (r1Bx * P1y - r1By * P1x + (r2Bx * P2y - r2By * P2x));
  F[q1 + P_NI] = xx;
  F[q2 + P_NI] = xy;
}

/**
 * planck's Contact.solveVelocityConstraint for one point: friction, then the normal impulse.
 * The relative velocity is built as planck builds it (0 + vB + wB × rB − vA − wA × rA).
 */
function solveContactOne(F: Float64Array, o: number, A: Vel, B: Vel): void {
  const q = o + C_P0;
  solveTangent(F, o, q, A, B);
  const nx = F[o + C_NX], ny = F[o + C_NY];
  relativeVelocity(F, q, A, B);
  const dvx = DV[0], dvy = DV[1];
  const vn = dvx * nx + dvy * ny;
  const ni = F[q + P_NI];
  let lambda = -F[q + P_NM] * (vn - F[q + P_VB]);
  const newN = Math.max(ni + lambda, 0);
  lambda = newN - ni;
  F[q + P_NI] = newN;
  Q[0] = lambda * nx;
  Q[1] = lambda * ny;
  pushArms(F, o, q + P_RAX, A, B);
}

/**
 * planck's velocity iterations of one island (after the contacts' and joints' init and warm
 * start): every iteration all joints' solveVelocityConstraints, then all contacts.
 */
export function solveVelocities(step: TimeStep, joints: readonly JointState[], contacts: readonly ContactState[]): void {
  const nc = contacts.length;
  if (CK.length < nc) {
    CK = new Int32Array(nc * 2);
    CF = new Float64Array(CS * nc * 2);
  }
  const F = CF, K = CK;
  const blockSolve = !!step.blockSolve;
  for (let c = 0; c < nc; c++) {
    const contact = contacts[c];
    K[c] = loadContact(contact, F, c * CS, blockSolve);
    VA[c] = contact.m_fixtureA.m_body.c_velocity;
    VB[c] = contact.m_fixtureB.m_body.c_velocity;
  }
  const nj = joints.length;
  const iterations = step.velocityIterations;
  for (let it = 0; it < iterations; ++it) {
    for (let j = 0; j < nj; ++j) joints[j].solveVelocityConstraints(step);
    for (let c = 0; c < nc; ++c) {
      const kind = K[c];
      if (kind === C_ONE) solveContactOne(F, c * CS, VA[c], VB[c]);
      else if (kind === C_BLOCK) solveContactBlock(F, c * CS, VA[c], VB[c]);
      else contacts[c].solveVelocityConstraint(step);
    }
  }
  for (let c = 0; c < nc; c++) if (K[c] !== C_OWN) storeContact(contacts[c], F, c * CS);
  // Let go of the bodies (the scratch outlives the world).
  for (let c = 0; c < nc; c++) {
    VA[c] = EMPTY;
    VB[c] = EMPTY;
  }
}
const EMPTY: Vel = { v: { x: 0, y: 0 }, w: 0 };

/** The planck contact fields the position solve reads (set by planck's initConstraint). */
export interface PositionContact {
  m_fixtureA: { m_body: { c_position: { c: V; a: number } } };
  m_fixtureB: { m_body: { c_position: { c: V; a: number } } };
  p_localPoints: V[];
  p_localNormal: V;
  p_localPoint: V;
  p_localCenterA: V;
  p_localCenterB: V;
  p_type: number;
  p_radiusA: number;
  p_radiusB: number;
  p_pointCount: number;
  p_invMassA: number;
  p_invMassB: number;
  p_invIA: number;
  p_invIB: number;
}

/** planck's ManifoldType. */
const E_CIRCLES = 0, E_FACE_A = 1, E_FACE_B = 2;

/** The smallest separation of the last contactPositions pass (planck's minSeparation, from 0). */
export const SEPARATION = new Float64Array(1);

/**
 * One position iteration over an island's contacts: planck's Contact.solvePositionConstraint
 * (the non-TOI path) for each, in order, the bodies' solver positions read from and written to
 * their objects; the island's smallest separation, Math.min over the contacts' from 0 as
 * planck's solveIsland takes it, into SEPARATION[0]. planck reads its three SettingsInternal
 * getters per point; here they are computed once per pass, the same way.
 */
export function contactPositions(contacts: readonly PositionContact[]): void {
  const baumgarte = Settings.baumgarte;
  const linearSlop = Settings.linearSlop * Settings.lengthUnitsPerMeter;
  const maxLinearCorrection = Settings.maxLinearCorrection * Settings.lengthUnitsPerMeter;
  let islandMin = 0;
  for (let k = 0; k < contacts.length; ++k) {
    const c = contacts[k];
    const positionA = c.m_fixtureA.m_body.c_position, positionB = c.m_fixtureB.m_body.c_position;
    const lcA = c.p_localCenterA, lcB = c.p_localCenterB;
    const mA = c.p_invMassA, iA = c.p_invIA, mB = c.p_invMassB, iB = c.p_invIB;
    let cAx = positionA.c.x, cAy = positionA.c.y, aA = positionA.a;
    let cBx = positionB.c.x, cBy = positionB.c.y, aB = positionB.a;
    let minSeparation = 0;
    const type = c.p_type;
    const lp = c.p_localPoint, ln = c.p_localNormal;
    const rA_ = c.p_radiusA, rB_ = c.p_radiusB;
    const n = type === E_CIRCLES || type === E_FACE_A || type === E_FACE_B ? c.p_pointCount : 0;
    for (let j = 0; j < n; ++j) {
      // planck's getTransform(xf, localCenter, c, a) for both bodies.
      const qAc = Math.cos(aA), qAs = Math.sin(aA);
      const pAx = cAx - (qAc * lcA.x - qAs * lcA.y), pAy = cAy - (qAs * lcA.x + qAc * lcA.y);
      const qBc = Math.cos(aB), qBs = Math.sin(aB);
      const pBx = cBx - (qBc * lcB.x - qBs * lcB.y), pBy = cBy - (qBs * lcB.x + qBc * lcB.y);
      let nx: number, ny: number, px: number, py: number, separation: number;
      if (type === E_CIRCLES) {
        const v = c.p_localPoints[0];
        const ax = qAc * lp.x - qAs * lp.y + pAx, ay = qAs * lp.x + qAc * lp.y + pAy;
        const bx = qBc * v.x - qBs * v.y + pBx, by = qBs * v.x + qBc * v.y + pBy;
        nx = bx - ax;
        ny = by - ay;
        const length = Math.sqrt(nx * nx + ny * ny);
        if (length > 0) {
          const inv = 1 / length;
          nx *= inv;
          ny *= inv;
        }
        px = 0.5 * ax + 0.5 * bx;
        py = 0.5 * ay + 0.5 * by;
        separation = bx * nx + by * ny - (ax * nx + ay * ny) - rA_ - rB_;
      } else {
        const v = c.p_localPoints[j];
        // faceA: plane on A, clip point on B; faceB the other way round, normal flipped after.
        const faceA = type === E_FACE_A;
        const fc = faceA ? qAc : qBc, fs = faceA ? qAs : qBs, fpx = faceA ? pAx : pBx, fpy = faceA ? pAy : pBy;
        const oc = faceA ? qBc : qAc, os = faceA ? qBs : qAs, opx = faceA ? pBx : pAx, opy = faceA ? pBy : pAy;
        nx = fc * ln.x - fs * ln.y;
        ny = fs * ln.x + fc * ln.y;
        const planeX = fc * lp.x - fs * lp.y + fpx, planeY = fs * lp.x + fc * lp.y + fpy;
        px = oc * v.x - os * v.y + opx;
        py = os * v.x + oc * v.y + opy;
        separation = px * nx + py * ny - (planeX * nx + planeY * ny) - rA_ - rB_;
        if (!faceA) {
          nx = -nx;
          ny = -ny;
        }
      }
      const rAx = px - cAx, rAy = py - cAy;
      const rBx = px - cBx, rBy = py - cBy;
      minSeparation = Math.min(minSeparation, separation);
      // clamp(baumgarte * (separation + linearSlop), -maxLinearCorrection, 0)
      const x = baumgarte * (separation + linearSlop);
      const lo = -maxLinearCorrection;
      const C = x < lo ? lo : x > 0 ? 0 : x;
      const rnA = rAx * ny - rAy * nx;
      const rnB = rBx * ny - rBy * nx;
      const K = mA + mB + iA * rnA * rnA + iB * rnB * rnB;
      const impulse = K > 0 ? -C / K : 0;
      const Px = impulse * nx, Py = impulse * ny;
      cAx -= mA * Px;
      cAy -= mA * Py;
      aA -= iA * (rAx * Py - rAy * Px);
      cBx += mB * Px;
      cBy += mB * Py;
      aB += iB * (rBx * Py - rBy * Px);
    }
    positionA.c.x = cAx;
    positionA.c.y = cAy;
    positionA.a = aA;
    positionB.c.x = cBx;
    positionB.c.y = cBy;
    positionB.a = aB;
    islandMin = Math.min(islandMin, minSeparation);
  }
  SEPARATION[0] = islandMin;
}
