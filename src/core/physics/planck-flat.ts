/**
 * The velocity iterations of an island (planck's Solver.solveIsland: velocityIterations rounds of
 * every joint's solveVelocityConstraints, then every contact's solveVelocityConstraint) run over
 * flat arrays: the bodies' solver velocities in one Float64Array, each joint's and contact's
 * per-step constants and accumulated impulses in another, a small integer per constraint saying
 * which kernel solves it. The algorithm is Box2D's sequential impulses (Erin Catto), as planck.js
 * (MIT) and our own joints (planck-joint.ts, planck-rigid.ts) do it; this is our own code doing
 * the same arithmetic, operation for operation in the same order, so the results are the same to
 * the last bit (tests/physics/planck-flat.test.ts: against the object path on random worlds and
 * on every example scene).
 *
 * Why: a joint solve on objects reads each body's velocity through two or three pointers, and the
 * call per constraint per iteration goes through a polymorphic site (three joint classes and
 * planck's contacts) that V8 often does not inline; a rig of 400 joints does that 32 times per
 * frame at four substeps. Here each constraint's numbers are copied once per substep (after its
 * own initVelocityConstraints, which stays on the object) and copied back after the iterations.
 *
 * Constraints without a flat kernel (planck's own joints, the prismatic with an active limit or a
 * motor, contacts that need another solver path) are solved by their own method inside the same
 * loop, in their place: their two bodies' velocities are written to the objects first and read
 * back afterwards, so the order of all updates is planck's.
 */
import type { TimeStep } from 'planck';

interface V {
  x: number;
  y: number;
}
export interface FlatBody {
  c_velocity: { v: V; w: number };
}
/** A joint that can hand its velocity-solve state to the flat kernels (planck-joint.ts, planck-rigid.ts). */
export interface FlatJoint {
  m_bodyA: FlatBody;
  m_bodyB: FlatBody;
  solveVelocityConstraints(step: TimeStep): void;
  /** Writes the constants of this substep at F[o, o + STRIDE) and returns the kernel (K_*), or K_OWN. */
  loadFlat?(F: Float64Array, o: number): number;
  /** Takes the accumulated impulses back from F[o + IX], F[o + IY]. */
  storeFlat?(F: Float64Array, o: number): void;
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
export interface FlatContact {
  m_fixtureA: { m_body: FlatBody };
  m_fixtureB: { m_body: FlatBody };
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

/** Switch for the tests (the object path is the reference). */
export const flatSolver = { enabled: true };

/** Joint kernels. */
export const K_NONE = 0, K_POINT = 1, K_SCALAR = 2, K_ANGLE = 3, K_PIVOT = 4, K_PRISMATIC = 5, K_OWN = 9;
/** Contact kernels: one point; two points with the block solver. */
const C_ONE = 1, C_BLOCK = 2, C_OWN = 9;

/** Doubles per joint; the accumulated impulse is at IX, IY for every kernel. */
export const STRIDE = 20;
export const IX = 18, IY = 19;
/** Doubles per contact and the offsets inside one. */
const CS = 34;
const C_MA = 0, C_MB = 1, C_IA = 2, C_IB = 3, C_NX = 4, C_NY = 5, C_FR = 6, C_TS = 7;
/** Point j starts at C_P0 + j * C_PS: rA, rB, normal mass, tangent mass, bias, impulses. */
const C_P0 = 8, C_PS = 9;
const P_RAX = 0, P_RAY = 1, P_RBX = 2, P_RBY = 3, P_NM = 4, P_TM = 5, P_VB = 6, P_NI = 7, P_TI = 8;
/** The block solver's K and its inverse (ex.x, ex.y, ey.x, ey.y). */
const C_K = 26, C_NMM = 30;

/** Scratch grown as needed, shared by every world (islands are solved one at a time). */
let Vb = new Float64Array(3 * 64);
let JF = new Float64Array(STRIDE * 64);
let JK = new Int32Array(64);
let CF = new Float64Array(CS * 16);
let CK = new Int32Array(16);

/** The island as planck-island.ts keeps it, with each constraint's two bodies as offsets into V. */
export interface FlatIsland {
  bodies: FlatBody[];
  joints: FlatJoint[];
  contacts: FlatContact[];
  /** 2 per joint: 3 × the island index of m_bodyA, of m_bodyB. */
  jointBodies: number[];
  /** 2 per contact: the same for fixture A's and fixture B's bodies. */
  contactBodies: number[];
}

/** Makes sure the scratch holds nb bodies, nj joints, nc contacts. */
function reserve(nb: number, nj: number, nc: number): void {
  if (Vb.length < 3 * nb) Vb = new Float64Array(3 * nb * 2);
  if (JK.length < nj) {
    JK = new Int32Array(nj * 2);
    JF = new Float64Array(STRIDE * nj * 2);
  }
  if (CK.length < nc) {
    CK = new Int32Array(nc * 2);
    CF = new Float64Array(CS * nc * 2);
  }
}

/** The contact's per-step constants (after planck's initVelocityConstraint and warm start) into CF. */
function loadContact(c: FlatContact, F: Float64Array, o: number, blockSolve: boolean): number {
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

function storeContact(c: FlatContact, F: Float64Array, o: number): void {
  for (let j = 0; j < c.v_pointCount; j++) {
    const p = c.v_points[j];
    const q = o + C_P0 + j * C_PS;
    p.normalImpulse = F[q + P_NI];
    p.tangentImpulse = F[q + P_TI];
  }
}

/** Body velocities at V[a..a+2] onto the body's solver velocity object, and back. */
function toBody(V: Float64Array, a: number, b: FlatBody): void {
  const cv = b.c_velocity;
  cv.v.x = V[a];
  cv.v.y = V[a + 1];
  cv.w = V[a + 2];
}
function fromBody(V: Float64Array, a: number, b: FlatBody): void {
  const cv = b.c_velocity;
  V[a] = cv.v.x;
  V[a + 1] = cv.v.y;
  V[a + 2] = cv.w;
}

/**
 * An impulse on both bodies as every solver here applies it: vA -= mA·P, wA -= iA·LA,
 * vB += mB·P, wB += iB·LB, with P = (Q[0], Q[1]), LA = Q[2], LB = Q[3] and the masses at
 * F[o..o+3] (mA, mB, iA, iB; the same layout for joints and contacts).
 */
const Q = new Float64Array(4);
function push(V: Float64Array, F: Float64Array, o: number, a: number, b: number): void {
  const Px = Q[0], Py = Q[1];
  const mA = F[o], mB = F[o + 1];
  V[a] -= mA * Px;
  V[a + 1] -= mA * Py;
  V[a + 2] -= F[o + 2] * Q[2];
  V[b] += mB * Px;
  V[b + 1] += mB * Py;
  V[b + 2] += F[o + 3] * Q[3];
}

/** push of P = (Q[0], Q[1]) with LA = rA × P, LB = rB × P for the arms at F[r..r+3] (rAx, rAy, rBx, rBy). */
function pushArms(V: Float64Array, F: Float64Array, o: number, r: number, a: number, b: number): void {
  const Px = Q[0], Py = Q[1];
  Q[2] = F[r] * Py - F[r + 1] * Px;
  Q[3] = F[r + 2] * Py - F[r + 3] * Px;
  push(V, F, o, a, b);
}

/** Soft point spring (planck-joint.ts, mode point). */
function solvePoint(V: Float64Array, F: Float64Array, o: number, a: number, b: number): void {
  const rAx = F[o + 4], rAy = F[o + 5], rBx = F[o + 6], rBy = F[o + 7];
  const wA = V[a + 2], wB = V[b + 2];
  const cx = V[b] - wB * rBy - V[a] + wA * rAy + F[o + 11];
  const cy = V[b + 1] + wB * rBx - V[a + 1] - wA * rAx + F[o + 12];
  const k12 = F[o + 9];
  const bx = F[o + 8] * cx + k12 * cy;
  const by = k12 * cx + F[o + 10] * cy;
  const ms = F[o + 13], is = F[o + 14];
  const Px = -ms * bx - is * F[o + IX];
  const Py = -ms * by - is * F[o + IY];
  F[o + IX] += Px;
  F[o + IY] += Py;
  Q[0] = Px;
  Q[1] = Py;
  pushArms(V, F, o, o + 4, a, b);
}

/** Soft spring along a direction (modes distance, axis): u at 4,5, lever arms a1, a2 at 6,7, mass 8, bias 11. */
function solveScalar(V: Float64Array, F: Float64Array, o: number, a: number, b: number): void {
  const ux = F[o + 4], uy = F[o + 5], a1 = F[o + 6], a2 = F[o + 7];
  const wA = V[a + 2], wB = V[b + 2];
  const cdot = ux * (V[b] - V[a]) + uy * (V[b + 1] - V[a + 1]) + a2 * wB - a1 * wA;
  const imp = -F[o + 13] * F[o + 8] * (cdot + F[o + 11]) - F[o + 14] * F[o + IX];
  F[o + IX] += imp;
  Q[0] = imp * ux;
  Q[1] = imp * uy;
  Q[2] = imp * a1;
  Q[3] = imp * a2;
  push(V, F, o, a, b);
}

/** Soft angular spring: mass 8, bias 11. */
function solveAngle(V: Float64Array, F: Float64Array, o: number, a: number, b: number): void {
  const wA = V[a + 2], wB = V[b + 2];
  const cdot = wB - wA;
  const imp = -F[o + 13] * F[o + 8] * (cdot + F[o + 11]) - F[o + 14] * F[o + IX];
  F[o + IX] += imp;
  V[a + 2] = wA - F[o + 2] * imp;
  V[b + 2] = wB + F[o + 3] * imp;
}

/**
 * The inverse determinant of the 2x2 block a11, a12, a21, a22 at F[o + 8..11] into F[o + 12],
 * as the rigid joints' solve22 computes it (the same every iteration, so computed once).
 */
export function inverseDeterminant(F: Float64Array, o: number): void {
  const a11 = F[o + 8], a12 = F[o + 9], a21 = F[o + 10], a22 = F[o + 11];
  let det = a11 * a22 - a12 * a21;
  if (det !== 0) det = 1 / det;
  F[o + 12] = det;
}

/** Pivot (planck-rigid.ts RigidPivot): arms 4..7, K 8..11 (k11, k12, k12, k22), inverse determinant 12. */
function solvePivot(V: Float64Array, F: Float64Array, o: number, a: number, b: number): void {
  const rAx = F[o + 4], rAy = F[o + 5], rBx = F[o + 6], rBy = F[o + 7];
  const wA = V[a + 2], wB = V[b + 2];
  let cx = 0, cy = 0;
  cx += 1 * V[b] + 1 * (-wB * rBy);
  cy += 1 * V[b + 1] + 1 * (wB * rBx);
  cx -= 1 * V[a] + 1 * (-wA * rAy);
  cy -= 1 * V[a + 1] + 1 * (wA * rAx);
  const vx = -cx, vy = -cy;
  const a11 = F[o + 8], a12 = F[o + 9], a21 = F[o + 10], a22 = F[o + 11];
  const det = F[o + 12];
  const ix = det * (a22 * vx - a12 * vy);
  const iy = det * (a11 * vy - a21 * vx);
  F[o + IX] += ix;
  F[o + IY] += iy;
  Q[0] = ix;
  Q[1] = iy;
  pushArms(V, F, o, o + 4, a, b);
}

/**
 * Prismatic without motor or active limit (planck-rigid.ts RigidPrismatic): perp 4,5, s1 6, s2 7,
 * K's 2x2 block 8..11 (a11, a12, a21, a22), inverse determinant 12.
 */
function solvePrismatic(V: Float64Array, F: Float64Array, o: number, a: number, b: number): void {
  const px = F[o + 4], py = F[o + 5], s1 = F[o + 6], s2 = F[o + 7];
  const wA = V[a + 2], wB = V[b + 2];
  let c1x = 0;
  c1x += px * V[b] + py * V[b + 1] + s2 * wB;
  c1x -= px * V[a] + py * V[a + 1] + s1 * wA;
  const c1y = wB - wA;
  const a11 = F[o + 8], a12 = F[o + 9], a21 = F[o + 10], a22 = F[o + 11];
  const det = F[o + 12];
  const vx = -c1x, vy = -c1y;
  const dfx = det * (a22 * vx - a12 * vy);
  const dfy = det * (a11 * vy - a21 * vx);
  F[o + IX] += dfx;
  F[o + IY] += dfy;
  Q[0] = dfx * px;
  Q[1] = dfx * py;
  Q[2] = dfx * s1 + dfy;
  Q[3] = dfx * s2 + dfy;
  push(V, F, o, a, b);
}

/**
 * planck's Contact.solveVelocityConstraint for one point: friction, then the normal impulse.
 * The relative velocity is built as planck builds it (0 + vB + wB × rB − vA − wA × rA).
 */
function solveContactOne(V: Float64Array, F: Float64Array, o: number, a: number, b: number): void {
  const q = o + C_P0;
  solveTangent(V, F, o, q, a, b);
  const nx = F[o + C_NX], ny = F[o + C_NY];
  const rAx = F[q + P_RAX], rAy = F[q + P_RAY], rBx = F[q + P_RBX], rBy = F[q + P_RBY];
  const wA = V[a + 2], wB = V[b + 2];
  let dvx = 0, dvy = 0;
  dvx += V[b];
  dvy += V[b + 1];
  dvx += -wB * rBy;
  dvy += wB * rBx;
  dvx -= V[a];
  dvy -= V[a + 1];
  dvx -= -wA * rAy;
  dvy -= wA * rAx;
  const vn = dvx * nx + dvy * ny;
  const ni = F[q + P_NI];
  let lambda = -F[q + P_NM] * (vn - F[q + P_VB]);
  const newN = Math.max(ni + lambda, 0);
  lambda = newN - ni;
  F[q + P_NI] = newN;
  Q[0] = lambda * nx;
  Q[1] = lambda * ny;
  pushArms(V, F, o, q + P_RAX, a, b);
}

/** The friction part of solveVelocityConstraint for the point at q, on V (block-solved contacts). */
function solveTangent(V: Float64Array, F: Float64Array, o: number, q: number, a: number, b: number): void {
  const nx = F[o + C_NX], ny = F[o + C_NY];
  const tx = 1 * ny, ty = -1 * nx;
  const rAx = F[q + P_RAX], rAy = F[q + P_RAY], rBx = F[q + P_RBX], rBy = F[q + P_RBY];
  const wA = V[a + 2], wB = V[b + 2];
  let dvx = 0, dvy = 0;
  dvx += V[b];
  dvy += V[b + 1];
  dvx += -wB * rBy;
  dvy += wB * rBx;
  dvx -= V[a];
  dvy -= V[a + 1];
  dvx -= -wA * rAy;
  dvy -= wA * rAx;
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
  pushArms(V, F, o, q + P_RAX, a, b);
}

/**
 * planck's two-point contact with the block solver: friction at both points, then the normal
 * impulses as the 2x2 LCP by total enumeration (Box2D's four cases, first valid one wins).
 */
function solveContactBlock(V: Float64Array, F: Float64Array, o: number, a: number, b: number): void {
  const q1 = o + C_P0, q2 = o + C_P0 + C_PS;
  solveTangent(V, F, o, q1, a, b);
  solveTangent(V, F, o, q2, a, b);
  const mA = F[o + C_MA], iA = F[o + C_IA], mB = F[o + C_MB], iB = F[o + C_IB];
  const nx = F[o + C_NX], ny = F[o + C_NY];
  const r1Ax = F[q1 + P_RAX], r1Ay = F[q1 + P_RAY], r1Bx = F[q1 + P_RBX], r1By = F[q1 + P_RBY];
  const r2Ax = F[q2 + P_RAX], r2Ay = F[q2 + P_RAY], r2Bx = F[q2 + P_RBX], r2By = F[q2 + P_RBY];
  const vAx = V[a], vAy = V[a + 1], wA = V[a + 2];
  const vBx = V[b], vBy = V[b + 1], wB = V[b + 2];
  const ax = F[q1 + P_NI], ay = F[q2 + P_NI];
  let d1x = 0, d1y = 0;
  d1x += vBx;
  d1y += vBy;
  d1x += -wB * r1By;
  d1y += wB * r1Bx;
  d1x -= vAx;
  d1y -= vAy;
  d1x -= -wA * r1Ay;
  d1y -= wA * r1Ax;
  let d2x = 0, d2y = 0;
  d2x += vBx;
  d2y += vBy;
  d2x += -wB * r2By;
  d2y += wB * r2Bx;
  d2x -= vAx;
  d2y -= vAy;
  d2x -= -wA * r2Ay;
  d2y -= wA * r2Ax;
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
  V[a] = -mA * P1x + -mA * P2x + 1 * vAx;
  V[a + 1] = -mA * P1y + -mA * P2y + 1 * vAy;
  V[a + 2] = wA - iA * (r1Ax * P1y - r1Ay * P1x + (r2Ax * P2y - r2Ay * P2x));
  V[b] = mB * P1x + mB * P2x + 1 * vBx;
  V[b + 1] = mB * P1y + mB * P2y + 1 * vBy;
  V[b + 2] = wB + iB * (r1Bx * P1y - r1By * P1x + (r2Bx * P2y - r2By * P2x));
  F[q1 + P_NI] = xx;
  F[q2 + P_NI] = xy;
}

/**
 * The velocity iterations of one island over the flat arrays. Called after the contacts' and
 * joints' initVelocityConstraints (warm starting included): reads the bodies' solver velocities,
 * iterates, writes them and the accumulated impulses back.
 */
export function solveVelocitiesFlat(step: TimeStep, island: FlatIsland): void {
  const bodies = island.bodies, joints = island.joints, contacts = island.contacts;
  const nb = bodies.length, nj = joints.length, nc = contacts.length;
  reserve(nb, nj, nc);
  const V = Vb, F = JF, K = JK, G = CF, H = CK;
  for (let i = 0; i < nb; i++) fromBody(V, 3 * i, bodies[i]);
  for (let j = 0; j < nj; j++) {
    const joint = joints[j];
    K[j] = joint.loadFlat ? joint.loadFlat(F, j * STRIDE) : K_OWN;
  }
  const blockSolve = !!step.blockSolve;
  for (let c = 0; c < nc; c++) H[c] = loadContact(contacts[c], G, c * CS, blockSolve);
  const jb = island.jointBodies, cb = island.contactBodies;
  const iterations = step.velocityIterations;
  for (let it = 0; it < iterations; ++it) {
    for (let j = 0; j < nj; ++j) {
      const a = jb[2 * j], b = jb[2 * j + 1], o = j * STRIDE;
      switch (K[j]) {
        case K_NONE:
          break;
        case K_POINT:
          solvePoint(V, F, o, a, b);
          break;
        case K_SCALAR:
          solveScalar(V, F, o, a, b);
          break;
        case K_ANGLE:
          solveAngle(V, F, o, a, b);
          break;
        case K_PIVOT:
          solvePivot(V, F, o, a, b);
          break;
        case K_PRISMATIC:
          solvePrismatic(V, F, o, a, b);
          break;
        default: {
          const joint = joints[j];
          toBody(V, a, joint.m_bodyA);
          toBody(V, b, joint.m_bodyB);
          joint.solveVelocityConstraints(step);
          fromBody(V, a, joint.m_bodyA);
          fromBody(V, b, joint.m_bodyB);
        }
      }
    }
    for (let c = 0; c < nc; ++c) {
      const a = cb[2 * c], b = cb[2 * c + 1];
      const kind = H[c];
      if (kind === C_ONE) solveContactOne(V, G, c * CS, a, b);
      else if (kind === C_BLOCK) solveContactBlock(V, G, c * CS, a, b);
      else {
        const contact = contacts[c];
        const A = contact.m_fixtureA.m_body, B = contact.m_fixtureB.m_body;
        toBody(V, a, A);
        toBody(V, b, B);
        contact.solveVelocityConstraint(step);
        fromBody(V, a, A);
        fromBody(V, b, B);
      }
    }
  }
  for (let i = 0; i < nb; i++) toBody(V, 3 * i, bodies[i]);
  for (let j = 0; j < nj; j++) {
    const k = K[j];
    if (k !== K_NONE && k !== K_OWN) joints[j].storeFlat!(F, j * STRIDE);
  }
  for (let c = 0; c < nc; c++) if (H[c] !== C_OWN) storeContact(contacts[c], G, c * CS);
}

/**
 * Fills island.jointBodies / contactBodies from the island's body order (when the island is
 * built): each body's offset is stamped on it (sm_index, given to every body of an installed
 * world when planck makes it) and read back per constraint; -1 where a body is not stamped for
 * this island.
 */
export function indexIsland(island: FlatIsland): void {
  const bodies = island.bodies as unknown as IndexedBody[];
  for (let i = 0; i < bodies.length; i++) bodies[i].sm_index = 3 * i;
  const jb = island.jointBodies, cb = island.contactBodies;
  let n = 0;
  const joints = island.joints;
  for (let j = 0; j < joints.length; j++) {
    jb[n++] = offsetIn(bodies, joints[j].m_bodyA);
    jb[n++] = offsetIn(bodies, joints[j].m_bodyB);
  }
  while (jb.length > n) jb.pop();
  n = 0;
  const contacts = island.contacts;
  for (let c = 0; c < contacts.length; c++) {
    cb[n++] = offsetIn(bodies, contacts[c].m_fixtureA.m_body);
    cb[n++] = offsetIn(bodies, contacts[c].m_fixtureB.m_body);
  }
  while (cb.length > n) cb.pop();
}

interface IndexedBody extends FlatBody {
  sm_index?: number;
}

/** The body's offset in this island's V, or -1. */
function offsetIn(bodies: IndexedBody[], body: FlatBody): number {
  const o = (body as IndexedBody).sm_index;
  return o !== undefined && o >= 0 && bodies[o / 3] === body ? o : -1;
}

/** Whether every constraint's bodies are in the island (the flat path needs their offsets). */
export function flatReady(island: FlatIsland): boolean {
  for (const x of island.jointBodies) if (x < 0) return false;
  for (const x of island.contactBodies) if (x < 0) return false;
  return true;
}
