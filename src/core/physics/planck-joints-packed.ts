/**
 * The joints' part of planck's island solve (Box2D's sequential impulses: initVelocityConstraints
 * with warm starting, then every velocity iteration each joint's solveVelocityConstraints in
 * island order), run over packed arrays: the island's solver velocities (v.x, v.y, w of the
 * jointed bodies, at 3 × the body's index in the island) in one Float64Array, each joint's
 * constants and impulses in its own Float64Array `k` (planck-joint.ts, planck-rigid.ts), the
 * kernel of each joint in an Int32Array, so the iterations are one loop over monomorphic
 * function calls instead of a polymorphic method call per joint reading through body objects.
 * The kernels are the joints' own velocity steps (the classes' planck methods run the same
 * functions over a copy of their two bodies' velocities), the operations and their order are
 * planck's, so the results are the same to the last bit (tests/physics/planck-joints-packed.test.ts).
 *
 * Contacts keep their bodies' velocities in planck's objects (planck-contact.ts reads them
 * there). planck's order inside an iteration is all joints, then all contacts; a body that has
 * both joints and contacts ("shared") is copied from its object before the joints' pass and back
 * after it, so the contacts and joints always see each other's last impulses. Joints of other
 * kinds (planck's own limited revolute joints, a prismatic with motor) run their planck methods
 * with their two bodies copied out and back around the call.
 *
 * Per island the packing (bodies' offsets, which bodies are shared) is computed when
 * planck-island.ts keeps the island, not per step; the arrays grow and are reused.
 */
import type { TimeStep } from 'planck';
import { SOFT_ANGLE, SOFT_LINE, SOFT_POINT, SoftSpringJoint, initSoft, solveSoftAngle, solveSoftLine, solveSoftPoint, type BodyInternals } from './planck-joint';
import { PIVOT, PRISM, PRISM_LIMIT, RigidPivot, RigidPrismatic, initPivot, initPrismatic, solvePivot, solvePrismatic, solvePrismaticLimit, storeRigidImpulse } from './planck-rigid';

/** What the packed pass needs of planck's joints and bodies. */
export interface PackedJoint {
  m_bodyA: PackedBody;
  m_bodyB: PackedBody;
  initVelocityConstraints(step: TimeStep): void;
  solveVelocityConstraints(step: TimeStep): void;
}
export interface PackedBody extends BodyInternals {
  /** The body's index in the island last packed (planck-island.ts gives every body the slot). */
  sm_island: number;
}
export interface PackedContact {
  m_fixtureA: { m_body: PackedBody };
  m_fixtureB: { m_body: PackedBody };
}

/** Switch for the tests (the joints' planck methods are the reference). */
export const jointPacking = { enabled: true };

/** The joints' classes, as found when the island is kept. */
const T_SOFT = 0, T_PIVOT = 1, T_PRISM = 2, T_OWN = 3;
/** The kernel of a joint whose planck methods run (planck-joint.ts and planck-rigid.ts use 0..6). */
const OWN = 9;

/** One island's packing. */
export interface JointPack {
  /** False when a joint's body is not among the island's bodies (then the planck methods run). */
  ok: boolean;
  /** Per joint: class, offsets of bodies A and B in the velocity array, the constants array. */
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
/** Per island body: 1 with joints, 2 also shared (scratch of packJoints). */
let MARK = new Uint8Array(64);

function trim<T>(a: T[], n: number): void {
  while (a.length > n) a.pop();
}

/** The index of body in the island, or -1 if it is not one of them. */
function indexIn(bodies: readonly PackedBody[], body: PackedBody): number {
  const i = body.sm_island;
  return i >= 0 && i < bodies.length && bodies[i] === body ? i : -1;
}

/** Packs one island's joints (when planck-island.ts keeps it). */
export function packJoints(pack: JointPack, bodies: readonly PackedBody[], joints: readonly PackedJoint[], contacts: readonly PackedContact[]): void {
  for (let i = 0; i < bodies.length; i++) bodies[i].sm_island = i;
  if (MARK.length < bodies.length) MARK = new Uint8Array(bodies.length * 2);
  const mark = MARK;
  mark.fill(0, 0, bodies.length);
  pack.ok = true;
  let nb = 0;
  for (let j = 0; j < joints.length; j++) {
    const joint = joints[j];
    const ia = indexIn(bodies, joint.m_bodyA), ib = indexIn(bodies, joint.m_bodyB);
    if (ia < 0 || ib < 0) pack.ok = false;
    pack.a[j] = 3 * ia;
    pack.b[j] = 3 * ib;
    if (joint instanceof SoftSpringJoint) {
      pack.type[j] = T_SOFT;
      pack.k[j] = joint.k;
    } else if (joint instanceof RigidPivot) {
      pack.type[j] = T_PIVOT;
      pack.k[j] = joint.k;
    } else if (joint instanceof RigidPrismatic) {
      pack.type[j] = T_PRISM;
      pack.k[j] = joint.k;
    } else {
      pack.type[j] = T_OWN;
      pack.k[j] = NO_K;
    }
    if (ia >= 0 && mark[ia] === 0) {
      mark[ia] = 1;
      pack.bodies[nb++] = ia;
    }
    if (ib >= 0 && mark[ib] === 0) {
      mark[ib] = 1;
      pack.bodies[nb++] = ib;
    }
  }
  trim(pack.type, joints.length);
  trim(pack.a, joints.length);
  trim(pack.b, joints.length);
  trim(pack.k, joints.length);
  trim(pack.bodies, nb);
  let ns = 0;
  for (let c = 0; c < contacts.length; c++) {
    for (let side = 0; side < 2; side++) {
      const body = side === 0 ? contacts[c].m_fixtureA.m_body : contacts[c].m_fixtureB.m_body;
      const i = indexIn(bodies, body);
      if (i < 0) {
        // A contact body outside the island would miss the copies; planck's methods instead.
        pack.ok = false;
        continue;
      }
      if (mark[i] === 1) {
        mark[i] = 2;
        pack.shared[ns++] = i;
      }
    }
  }
  trim(pack.shared, ns);
}

/** The island's velocities (3 per body) and the joints' kernels, grown as needed. */
let V = new Float64Array(3 * 64);
let KIND = new Int32Array(64);
/** The island in the packed pass (islands are solved one at a time). */
let curPack: JointPack = newJointPack();
let curBodies: readonly PackedBody[] = [];
let curJoints: readonly PackedJoint[] = [];

/** The body's solver velocity into V at o. */
function pull(body: BodyInternals, o: number): void {
  const v = body.c_velocity;
  V[o] = v.v.x;
  V[o + 1] = v.v.y;
  V[o + 2] = v.w;
}

/** V at o into the body's solver velocity. */
function put(body: BodyInternals, o: number): void {
  const v = body.c_velocity;
  v.v.x = V[o];
  v.v.y = V[o + 1];
  v.w = V[o + 2];
}

/** A joint's own planck method with its bodies' velocities copied out of V and back. */
function runOwn(joint: PackedJoint, j: number, step: TimeStep, init: boolean): void {
  const a = curPack.a[j], b = curPack.b[j];
  put(joint.m_bodyA, a);
  put(joint.m_bodyB, b);
  if (init) joint.initVelocityConstraints(step);
  else joint.solveVelocityConstraints(step);
  pull(joint.m_bodyA, a);
  pull(joint.m_bodyB, b);
}

/**
 * planck's joint init of the island (after the contacts' warm start): the jointed bodies'
 * velocities into V, each joint's initVelocityConstraints on them, the shared bodies back.
 */
export function initJointsPacked(step: TimeStep, pack: JointPack, bodies: readonly PackedBody[], joints: readonly PackedJoint[]): void {
  if (V.length < 3 * bodies.length) V = new Float64Array(6 * bodies.length);
  if (KIND.length < joints.length) KIND = new Int32Array(2 * joints.length);
  curPack = pack;
  curBodies = bodies;
  curJoints = joints;
  const list = pack.bodies;
  for (let i = 0; i < list.length; i++) pull(bodies[list[i]], 3 * list[i]);
  const type = pack.type, A = pack.a, B = pack.b;
  for (let j = 0; j < joints.length; j++) {
    const joint = joints[j];
    const t = type[j];
    if (t === T_SOFT) KIND[j] = initSoft(joint as unknown as SoftSpringJoint, step, V, A[j], B[j]);
    else if (t === T_PIVOT) KIND[j] = initPivot(joint as unknown as RigidPivot, step, V, A[j], B[j]);
    else if (t === T_PRISM && !(joint as unknown as { m_enableMotor: boolean }).m_enableMotor) KIND[j] = initPrismatic(joint as unknown as RigidPrismatic, step, V, A[j], B[j]);
    else {
      KIND[j] = OWN;
      runOwn(joint, j, step, true);
    }
  }
  const shared = pack.shared;
  for (let i = 0; i < shared.length; i++) put(bodies[shared[i]], 3 * shared[i]);
}

/** One velocity iteration of the island's joints, in island order. */
export function iterateJointsPacked(step: TimeStep): void {
  const pack = curPack, bodies = curBodies, joints = curJoints;
  const shared = pack.shared;
  for (let i = 0; i < shared.length; i++) pull(bodies[shared[i]], 3 * shared[i]);
  const K = pack.k, A = pack.a, B = pack.b, kinds = KIND, v = V;
  for (let j = 0; j < joints.length; j++) {
    const kind = kinds[j];
    if (kind === SOFT_POINT) solveSoftPoint(K[j], v, A[j], B[j]);
    else if (kind === SOFT_LINE) solveSoftLine(K[j], v, A[j], B[j]);
    else if (kind === PIVOT) solvePivot(K[j], v, A[j], B[j]);
    else if (kind === SOFT_ANGLE) solveSoftAngle(K[j], v, A[j], B[j]);
    else if (kind === PRISM) solvePrismatic(K[j], v, A[j], B[j]);
    else if (kind === PRISM_LIMIT) solvePrismaticLimit(K[j], v, A[j], B[j]);
    else if (kind === OWN) runOwn(joints[j], j, step, false);
    // SOFT_OFF: an inactive spring does nothing.
  }
  for (let i = 0; i < shared.length; i++) put(bodies[shared[i]], 3 * shared[i]);
}

/** After the iterations: the velocities back into the bodies, the rigid joints' impulses into planck's fields. */
export function finishJointsPacked(): void {
  const pack = curPack, bodies = curBodies, joints = curJoints;
  const shared = pack.shared;
  for (let i = 0; i < shared.length; i++) pull(bodies[shared[i]], 3 * shared[i]);
  const list = pack.bodies;
  for (let i = 0; i < list.length; i++) put(bodies[list[i]], 3 * list[i]);
  const type = pack.type;
  for (let j = 0; j < joints.length; j++) {
    const t = type[j];
    if ((t === T_PIVOT || t === T_PRISM) && KIND[j] !== OWN) storeRigidImpulse(joints[j] as unknown as RigidPivot);
  }
  // Let go of the island (the scratch outlives the world).
  curBodies = NONE;
  curJoints = NONE;
  curPack = EMPTY_PACK;
}
const EMPTY_PACK = newJointPack();
const NONE: readonly never[] = [];

/** The joints' pass as planck-contact.ts's solveVelocities calls it, once per iteration before the contacts. */
export const PACKED_PASS: readonly { solveVelocityConstraints(step: TimeStep): void }[] = [{ solveVelocityConstraints: iterateJointsPacked }];
