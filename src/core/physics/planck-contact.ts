/**
 * planck's contact constraints (Contact.initConstraint, initVelocityConstraint,
 * warmStartConstraint, solveVelocityConstraint, storeConstraintImpulses, solvePositionConstraint)
 * redone in scalars over packed arrays. prepareContacts reads each contact's manifold and bodies
 * once per substep and writes the per-step constants (normal, friction, the points' arms,
 * normal and tangent masses, restitution biases, warm-start impulses, the block solver's K and
 * its inverse; for the position iterations the manifold's local geometry, radii, centres and
 * masses) straight into Float64Arrays, then applies the warm start; the velocity iterations read
 * them from there and the bodies' solver velocities straight from their objects; storeImpulses
 * writes the accumulated impulses back into the manifold's points. The algorithm is Box2D's
 * (Erin Catto's sequential impulses with the two-point block solver by Dirk Gregorius, its
 * world manifold and non-linear Gauss-Seidel position correction) as planck.js (MIT) ports it;
 * this is our own code doing the same arithmetic, operation for operation in planck's order (its
 * world manifold's midpoints, its relative velocity 0 + vB + wB × rB − vA − wA × rA, its clamps,
 * its condition-number test that drops a two-point contact to one point), so the results are the
 * same to the last bit (tests/physics/planck-contact.test.ts: against planck's own methods on a
 * busy world and on every example scene).
 *
 * What it saves: planck copies the manifold into the contact's v_ and p_ fields, recycles them
 * first, builds a WorldManifold and every intermediate through module Vec2s and small vector
 * helpers, and copies the velocities into Vec2s and back per contact per iteration. Of planck's
 * v_ / p_ fields only the points' impulses are written here (planck's ContactImpulse reads them
 * for post-solve listeners; nothing else reads the rest, planck's TOI solver sets them again for
 * its own sub-steps). Islands this cannot take (planck's block solver off, a manifold
 * with no points) run planck's methods, all of them.
 *
 * Joints stay on their own methods (planck-joint.ts, planck-rigid.ts), in planck's order:
 * every iteration all joints, then all contacts.
 */
import { Settings, type TimeStep } from 'planck';
import { TRIG, trigOfPosition } from './planck-trig';
import type { SolverBodyState, V } from './planck-internals';

/** A body's solver velocity (planck's Velocity: v, w). */
interface Vel {
  v: V;
  w: number;
}
type BodyState = SolverBodyState;
interface ManifoldPointState {
  localPoint: V;
  normalImpulse: number;
  tangentImpulse: number;
}
/** The planck contact fields read here (untyped in planck's declarations). */
export interface ContactState {
  m_fixtureA: { m_body: BodyState; m_shape: { m_radius: number } };
  m_fixtureB: { m_body: BodyState; m_shape: { m_radius: number } };
  m_manifold: { type: number; localNormal: V; localPoint: V; points: ManifoldPointState[]; pointCount: number };
  m_friction: number;
  m_restitution: number;
  m_tangentSpeed: number;
  /** planck's velocity constraint points: only their impulses are kept up (for ContactImpulse). */
  v_points: { normalImpulse: number; tangentImpulse: number }[];
}
export interface JointState {
  solveVelocityConstraints(step: TimeStep): void;
}

/** Switch for the tests (planck's methods are the reference). */
export const contactSolver = { enabled: true };

/** Kernels: one point; two points with the block solver. */
const C_ONE = 1, C_BLOCK = 2;

/** Doubles per contact and the offsets inside one: masses, normal, friction, tangent speed. */
const CS = 34;
const C_MA = 0, C_MB = 1, C_IA = 2, C_IB = 3, C_NX = 4, C_NY = 5, C_FR = 6, C_TS = 7;
/** Point j starts at C_P0 + j * C_PS: rA, rB, normal mass, tangent mass, bias, impulses. */
const C_P0 = 8, C_PS = 9;
const P_RAX = 0, P_RAY = 1, P_RBX = 2, P_RBY = 3, P_NM = 4, P_TM = 5, P_VB = 6, P_NI = 7, P_TI = 8;
/** The block solver's K and its inverse (ex.x, ex.y, ey.x, ey.y). */
const C_K = 26, C_NMM = 30;

/**
 * Doubles per contact for the position iterations (planck's p_ fields): manifold type and point
 * count, local normal, local point, the two local points, both local centres, radii, masses.
 */
const PS = 20;
const Q_TYPE = 0, Q_N = 1, Q_LNX = 2, Q_LNY = 3, Q_LPX = 4, Q_LPY = 5, Q_P0 = 6;
const Q_LCA = 10, Q_LCB = 12, Q_RA = 14, Q_RB = 15, Q_MA = 16, Q_IA = 17, Q_MB = 18, Q_IB = 19;

/** planck's ManifoldType. */
const E_CIRCLES = 0, E_FACE_A = 1, E_FACE_B = 2;
/** planck's EPSILON. */
const EPSILON = 1e-9;

/** Scratch grown as needed, shared by every world (islands are solved one at a time). */
let CF = new Float64Array(CS * 32);
let PF = new Float64Array(PS * 32);
let CK = new Int32Array(32);
const VA: Vel[] = [];
const VB: Vel[] = [];
/** The step's dtRatio and velocity threshold (read once; a double argument would be boxed). */
const G = new Float64Array(2);
/** The world manifold's points (x, y) of the contact being set up. */
const W = new Float64Array(4);

/**
 * planck's initConstraint and initVelocityConstraint for the contact at F[o..], P[po..]: masses,
 * friction, the manifold's local data, then the world manifold (Manifold.getWorldManifold at
 * the bodies' solver poses) and per point the arms, effective masses, restitution bias and the
 * warm-start impulses (dtRatio times the manifold's). Returns the kernel.
 */
function initContact(c: ContactState, F: Float64Array, o: number, P: Float64Array, po: number, warm: boolean): number {
  const bodyA = c.m_fixtureA.m_body, bodyB = c.m_fixtureB.m_body;
  const m = c.m_manifold;
  const n = m.pointCount;
  const mA = bodyA.m_invMass, mB = bodyB.m_invMass, iA = bodyA.m_invI, iB = bodyB.m_invI;
  const radiusA = c.m_fixtureA.m_shape.m_radius, radiusB = c.m_fixtureB.m_shape.m_radius;
  const lcA = bodyA.m_sweep.localCenter, lcB = bodyB.m_sweep.localCenter;
  const type = m.type;
  const ln = m.localNormal, lp = m.localPoint;
  F[o + C_MA] = mA;
  F[o + C_MB] = mB;
  F[o + C_IA] = iA;
  F[o + C_IB] = iB;
  F[o + C_FR] = c.m_friction;
  F[o + C_TS] = c.m_tangentSpeed;
  P[po + Q_TYPE] = type;
  P[po + Q_N] = n;
  P[po + Q_LNX] = ln.x;
  P[po + Q_LNY] = ln.y;
  P[po + Q_LPX] = lp.x;
  P[po + Q_LPY] = lp.y;
  for (let j = 0; j < 2; j++) {
    const v = m.points[j].localPoint;
    P[po + Q_P0 + 2 * j] = j < n ? v.x : 0;
    P[po + Q_P0 + 2 * j + 1] = j < n ? v.y : 0;
  }
  P[po + Q_LCA] = lcA.x;
  P[po + Q_LCA + 1] = lcA.y;
  P[po + Q_LCB] = lcB.x;
  P[po + Q_LCB + 1] = lcB.y;
  P[po + Q_RA] = radiusA;
  P[po + Q_RB] = radiusB;
  P[po + Q_MA] = mA;
  P[po + Q_IA] = iA;
  P[po + Q_MB] = mB;
  P[po + Q_IB] = iB;

  // The bodies' transforms at their solver poses (planck's getTransform).
  const posA = bodyA.c_position, posB = bodyB.c_position;
  const cAx = posA.c.x, cAy = posA.c.y, cBx = posB.c.x, cBy = posB.c.y;
  trigOfPosition(bodyA);
  const qAs = TRIG[0], qAc = TRIG[1];
  trigOfPosition(bodyB);
  const qBs = TRIG[0], qBc = TRIG[1];
  const pAx = cAx - (qAc * lcA.x - qAs * lcA.y), pAy = cAy - (qAs * lcA.x + qAc * lcA.y);
  const pBx = cBx - (qBc * lcB.x - qBs * lcB.y), pBy = cBy - (qBs * lcB.x + qBc * lcB.y);

  // The world manifold: normal and the points midway between the two surfaces.
  let nx = 0, ny = 0;
  if (type === E_CIRCLES) {
    nx = 1;
    ny = 0;
    const v = m.points[0].localPoint;
    const ax = qAc * lp.x - qAs * lp.y + pAx, ay = qAs * lp.x + qAc * lp.y + pAy;
    const bx = qBc * v.x - qBs * v.y + pBx, by = qBs * v.x + qBc * v.y + pBy;
    const dx = bx - ax, dy = by - ay;
    const lengthSqr = dx * dx + dy * dy;
    if (lengthSqr > EPSILON * EPSILON) {
      const inv = 1 / Math.sqrt(lengthSqr);
      nx = inv * dx;
      ny = inv * dy;
    }
    const sAx = ax + radiusA * nx, sAy = ay + radiusA * ny;
    const sBx = bx + -radiusB * nx, sBy = by + -radiusB * ny;
    W[0] = 0.5 * sAx + 0.5 * sBx;
    W[1] = 0.5 * sAy + 0.5 * sBy;
  } else {
    // faceA: the plane on A, the clip points on B; faceB the other way round, normal flipped after.
    const faceA = type === E_FACE_A;
    const fc = faceA ? qAc : qBc, fs = faceA ? qAs : qBs, fpx = faceA ? pAx : pBx, fpy = faceA ? pAy : pBy;
    const oc = faceA ? qBc : qAc, os = faceA ? qBs : qAs, opx = faceA ? pBx : pAx, opy = faceA ? pBy : pAy;
    const rPlane = faceA ? radiusA : radiusB, rClip = faceA ? radiusB : radiusA;
    nx = fc * ln.x - fs * ln.y;
    ny = fs * ln.x + fc * ln.y;
    const planeX = fc * lp.x - fs * lp.y + fpx, planeY = fs * lp.x + fc * lp.y + fpy;
    for (let j = 0; j < n; j++) {
      const v = m.points[j].localPoint;
      const clipX = oc * v.x - os * v.y + opx, clipY = os * v.x + oc * v.y + opy;
      const d = (clipX - planeX) * nx + (clipY - planeY) * ny;
      const k = rPlane - d;
      const sPx = clipX + k * nx, sPy = clipY + k * ny;
      const sCx = clipX + -rClip * nx, sCy = clipY + -rClip * ny;
      // planck's midpoint is 0.5·cA + 0.5·cB: the plane side is A's on faceA, B's on faceB.
      W[2 * j] = faceA ? 0.5 * sPx + 0.5 * sCx : 0.5 * sCx + 0.5 * sPx;
      W[2 * j + 1] = faceA ? 0.5 * sPy + 0.5 * sCy : 0.5 * sCy + 0.5 * sPy;
    }
    if (!faceA) {
      nx = -nx;
      ny = -ny;
    }
  }
  F[o + C_NX] = nx;
  F[o + C_NY] = ny;

  const velA = bodyA.c_velocity, velB = bodyB.c_velocity;
  const vAx = velA.v.x, vAy = velA.v.y, wA = velA.w;
  const vBx = velB.v.x, vBy = velB.v.y, wB = velB.w;
  const tx = 1 * ny, ty = -1 * nx;
  const restitution = c.m_restitution;
  const dtRatio = G[0], threshold = G[1];
  for (let j = 0; j < n; j++) {
    const q = o + C_P0 + j * C_PS;
    const rAx = W[2 * j] - cAx, rAy = W[2 * j + 1] - cAy;
    const rBx = W[2 * j] - cBx, rBy = W[2 * j + 1] - cBy;
    F[q + P_RAX] = rAx;
    F[q + P_RAY] = rAy;
    F[q + P_RBX] = rBx;
    F[q + P_RBY] = rBy;
    const rnA = rAx * ny - rAy * nx;
    const rnB = rBx * ny - rBy * nx;
    const kNormal = mA + mB + iA * rnA * rnA + iB * rnB * rnB;
    F[q + P_NM] = kNormal > 0 ? 1 / kNormal : 0;
    const rtA = rAx * ty - rAy * tx;
    const rtB = rBx * ty - rBy * tx;
    const kTangent = mA + mB + iA * rtA * rtA + iB * rtB * rtB;
    F[q + P_TM] = kTangent > 0 ? 1 / kTangent : 0;
    let vRel = 0;
    vRel += nx * vBx + ny * vBy;
    vRel += nx * (-wB * rBy) + ny * (wB * rBx);
    vRel -= nx * vAx + ny * vAy;
    vRel -= nx * (-wA * rAy) + ny * (wA * rAx);
    F[q + P_VB] = vRel < -threshold ? -restitution * vRel : 0;
    const mp = m.points[j];
    F[q + P_NI] = warm ? dtRatio * mp.normalImpulse : 0;
    F[q + P_TI] = warm ? dtRatio * mp.tangentImpulse : 0;
  }
  if (n === 1) return C_ONE;
  // Two points: the block solver's K, kept only while well conditioned (else one point).
  const q1 = o + C_P0, q2 = o + C_P0 + C_PS;
  const rn1A = F[q1 + P_RAX] * ny - F[q1 + P_RAY] * nx;
  const rn1B = F[q1 + P_RBX] * ny - F[q1 + P_RBY] * nx;
  const rn2A = F[q2 + P_RAX] * ny - F[q2 + P_RAY] * nx;
  const rn2B = F[q2 + P_RBX] * ny - F[q2 + P_RBY] * nx;
  const k11 = mA + mB + iA * rn1A * rn1A + iB * rn1B * rn1B;
  const k22 = mA + mB + iA * rn2A * rn2A + iB * rn2B * rn2B;
  const k12 = mA + mB + iA * rn1A * rn2A + iB * rn1B * rn2B;
  if (!(k11 * k11 < 1000 * (k11 * k22 - k12 * k12))) return C_ONE;
  F[o + C_K] = k11;
  F[o + C_K + 1] = k12;
  F[o + C_K + 2] = k12;
  F[o + C_K + 3] = k22;
  let det = k11 * k22 - k12 * k12;
  if (det !== 0) det = 1 / det;
  F[o + C_NMM] = det * k22;
  F[o + C_NMM + 1] = -det * k12;
  F[o + C_NMM + 2] = -det * k12;
  F[o + C_NMM + 3] = det * k11;
  return C_BLOCK;
}

/** planck's warmStartConstraint: the kept impulses applied to both bodies' solver velocities. */
function warmStart(F: Float64Array, o: number, n: number, A: Vel, B: Vel): void {
  const mA = F[o + C_MA], iA = F[o + C_IA], mB = F[o + C_MB], iB = F[o + C_IB];
  const nx = F[o + C_NX], ny = F[o + C_NY];
  const tx = 1 * ny, ty = -1 * nx;
  let vAx = A.v.x, vAy = A.v.y, wA = A.w;
  let vBx = B.v.x, vBy = B.v.y, wB = B.w;
  for (let j = 0; j < n; j++) {
    const q = o + C_P0 + j * C_PS;
    const ni = F[q + P_NI], ti = F[q + P_TI];
    const Px = ni * nx + ti * tx, Py = ni * ny + ti * ty;
    wA -= iA * (F[q + P_RAX] * Py - F[q + P_RAY] * Px);
    vAx -= mA * Px;
    vAy -= mA * Py;
    wB += iB * (F[q + P_RBX] * Py - F[q + P_RBY] * Px);
    vBx += mB * Px;
    vBy += mB * Py;
  }
  A.v.x = vAx;
  A.v.y = vAy;
  A.w = wA;
  B.v.x = vBx;
  B.v.y = vBy;
  B.w = wB;
}

/** Manifold types and point counts prepareContacts handles (planck's other cases do nothing or are unreachable). */
function supported(c: ContactState): boolean {
  const m = c.m_manifold;
  const t = m.type;
  return (m.pointCount === 1 || m.pointCount === 2) && (t === E_CIRCLES || t === E_FACE_A || t === E_FACE_B);
}

/**
 * An island's contacts set up for the velocity and position iterations (planck's
 * initConstraint and initVelocityConstraint for every contact, then warmStartConstraint for
 * every contact, as its solveIsland orders them). False, having changed nothing, when the island
 * needs planck's methods: its block solver off, or a contact without manifold points.
 */
export function prepareContacts(step: TimeStep, contacts: readonly ContactState[]): boolean {
  if (!step.blockSolve) return false;
  const nc = contacts.length;
  for (let c = 0; c < nc; c++) if (!supported(contacts[c])) return false;
  if (CK.length < nc) {
    CK = new Int32Array(nc * 2);
    CF = new Float64Array(CS * nc * 2);
    PF = new Float64Array(PS * nc * 2);
  }
  const F = CF, K = CK, P = PF;
  const warm = !!step.warmStarting;
  G[0] = step.dtRatio;
  G[1] = Settings.velocityThreshold * Settings.lengthUnitsPerMeter;
  for (let c = 0; c < nc; c++) {
    const contact = contacts[c];
    K[c] = initContact(contact, F, c * CS, P, c * PS, warm);
    VA[c] = contact.m_fixtureA.m_body.c_velocity;
    VB[c] = contact.m_fixtureB.m_body.c_velocity;
  }
  if (warm) for (let c = 0; c < nc; c++) warmStart(F, c * CS, K[c], VA[c], VB[c]);
  return true;
}

/**
 * planck's storeConstraintImpulses: the accumulated impulses into the manifold's points (only
 * the first when the block solver dropped the second), and the scratch lets go of the bodies.
 */
export function storeImpulses(contacts: readonly ContactState[]): void {
  const F = CF, K = CK, P = PF;
  for (let c = 0; c < contacts.length; c++) {
    const contact = contacts[c];
    const points = contact.m_manifold.points, vPoints = contact.v_points;
    const n = P[c * PS + Q_N];
    for (let j = 0; j < 2; j++) {
      const q = c * CS + C_P0 + j * C_PS;
      const ni = j < n ? F[q + P_NI] : 0, ti = j < n ? F[q + P_TI] : 0;
      if (j < K[c]) {
        points[j].normalImpulse = ni;
        points[j].tangentImpulse = ti;
      }
      // What planck's ContactImpulse reports to post-solve listeners: the solved impulses, a
      // dropped second point's warm-start value, 0 past the manifold's points.
      vPoints[j].normalImpulse = ni;
      vPoints[j].tangentImpulse = ti;
    }
    VA[c] = EMPTY;
    VB[c] = EMPTY;
  }
}
const EMPTY: Vel = { v: { x: 0, y: 0 }, w: 0 };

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
 * planck's velocity iterations of one island, after prepareContacts and the joints' init:
 * every iteration all joints' solveVelocityConstraints, then all contacts.
 */
export function solveVelocities(step: TimeStep, joints: readonly JointState[], contacts: readonly ContactState[]): void {
  const nc = contacts.length;
  const F = CF, K = CK;
  const nj = joints.length;
  const iterations = step.velocityIterations;
  for (let it = 0; it < iterations; ++it) {
    for (let j = 0; j < nj; ++j) joints[j].solveVelocityConstraints(step);
    for (let c = 0; c < nc; ++c) {
      if (K[c] === C_ONE) solveContactOne(F, c * CS, VA[c], VB[c]);
      else solveContactBlock(F, c * CS, VA[c], VB[c]);
    }
  }
}

/** The bodies of a contact, for the position solve. */
export interface PositionContact {
  m_fixtureA: { m_body: { c_position: { c: V; a: number } } };
  m_fixtureB: { m_body: { c_position: { c: V; a: number } } };
}

/** The smallest separation of the last contactPositions pass (planck's minSeparation, from 0). */
export const SEPARATION = new Float64Array(1);

/**
 * One position iteration over an island's contacts (after prepareContacts): planck's
 * Contact.solvePositionConstraint (the non-TOI path) for each, in order, from the packed p_
 * data, the bodies' solver positions read from and written to their objects; the island's smallest separation, Math.min over the contacts' from 0 as
 * planck's solveIsland takes it, into SEPARATION[0]. planck reads its three SettingsInternal
 * getters per point; here they are computed once per pass, the same way.
 */
export function contactPositions(contacts: readonly PositionContact[]): void {
  const baumgarte = Settings.baumgarte;
  const linearSlop = Settings.linearSlop * Settings.lengthUnitsPerMeter;
  const maxLinearCorrection = Settings.maxLinearCorrection * Settings.lengthUnitsPerMeter;
  let islandMin = 0;
  const P = PF;
  for (let k = 0; k < contacts.length; ++k) {
    const c = contacts[k];
    const positionA = c.m_fixtureA.m_body.c_position, positionB = c.m_fixtureB.m_body.c_position;
    const po = k * PS;
    const lcAx = P[po + Q_LCA], lcAy = P[po + Q_LCA + 1], lcBx = P[po + Q_LCB], lcBy = P[po + Q_LCB + 1];
    const mA = P[po + Q_MA], iA = P[po + Q_IA], mB = P[po + Q_MB], iB = P[po + Q_IB];
    let cAx = positionA.c.x, cAy = positionA.c.y, aA = positionA.a;
    let cBx = positionB.c.x, cBy = positionB.c.y, aB = positionB.a;
    let minSeparation = 0;
    const type = P[po + Q_TYPE];
    const lpx = P[po + Q_LPX], lpy = P[po + Q_LPY], lnx = P[po + Q_LNX], lny = P[po + Q_LNY];
    const rA_ = P[po + Q_RA], rB_ = P[po + Q_RB];
    // prepareContacts took only circles / faceA / faceB manifolds.
    const n = P[po + Q_N];
    for (let j = 0; j < n; ++j) {
      // planck's getTransform(xf, localCenter, c, a) for both bodies.
      const qAc = Math.cos(aA), qAs = Math.sin(aA);
      const pAx = cAx - (qAc * lcAx - qAs * lcAy), pAy = cAy - (qAs * lcAx + qAc * lcAy);
      const qBc = Math.cos(aB), qBs = Math.sin(aB);
      const pBx = cBx - (qBc * lcBx - qBs * lcBy), pBy = cBy - (qBs * lcBx + qBc * lcBy);
      let nx: number, ny: number, px: number, py: number, separation: number;
      if (type === E_CIRCLES) {
        const vx = P[po + Q_P0], vy = P[po + Q_P0 + 1];
        const ax = qAc * lpx - qAs * lpy + pAx, ay = qAs * lpx + qAc * lpy + pAy;
        const bx = qBc * vx - qBs * vy + pBx, by = qBs * vx + qBc * vy + pBy;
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
        const vx = P[po + Q_P0 + 2 * j], vy = P[po + Q_P0 + 2 * j + 1];
        // faceA: plane on A, clip point on B; faceB the other way round, normal flipped after.
        const faceA = type === E_FACE_A;
        const fc = faceA ? qAc : qBc, fs = faceA ? qAs : qBs, fpx = faceA ? pAx : pBx, fpy = faceA ? pAy : pBy;
        const oc = faceA ? qBc : qAc, os = faceA ? qBs : qAs, opx = faceA ? pBx : pAx, opy = faceA ? pBy : pAy;
        nx = fc * lnx - fs * lny;
        ny = fs * lnx + fc * lny;
        const planeX = fc * lpx - fs * lpy + fpx, planeY = fs * lpx + fc * lpy + fpy;
        px = oc * vx - os * vy + opx;
        py = os * vx + oc * vy + opy;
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
