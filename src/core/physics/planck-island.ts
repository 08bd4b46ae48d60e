/**
 * planck's island solver (Solver.solveWorld / solveIsland) redone for worlds that never sleep,
 * operation for operation in planck's order, so the results are the same to the last bit. The
 * algorithm is Box2D's (Erin Catto's sequential-impulse island solver, as planck.js, MIT, ports
 * it); this is our own scalar code for it, checked bit for bit against planck's in
 * tests/physics/planck-island.test.ts.
 *
 * What it saves: planck's loops call small methods per body and per joint (isAwake, isStatic,
 * isActive, addBody, copyVec2, the SettingsInternal getters for the translation and rotation
 * caps, twice per body per substep) and call solvePositionConstraints on soft springs, which do
 * nothing and always report "solved". Here the flags and vectors are read directly, the caps
 * are read once per island, and joints that declare `softOnly` (planck-joint.ts) are left out
 * of the position iterations (leaving them out changes no result: they move nothing and report
 * true). Worlds that allow sleeping keep planck's own solver.
 *
 * The islands are also kept from one step to the next: the depth-first search walks every body,
 * contact edge and joint edge of the world (linked lists, a cache miss per node), which cost as
 * much as integrating the bodies on jointed rigs. An island changes only when a body or joint is
 * created or destroyed, a contact starts or stops touching (planck reports both through
 * beginContact / endContact, also when a touching contact is destroyed), or a body's type,
 * activity or wakefulness changes (Body's setType / setActive / setAwake report it, and the kept
 * bodies are checked per step); any of these and the search runs again, giving the same islands
 * in the same order as planck's.
 *
 * Inside an island the contacts' velocity and position iterations run in planck-contact.ts's
 * scalar code, the end-of-step transform keeps its sin/cos for the next substep's joints
 * (planck-trig.ts). (The broad-phase synchronisation after the solve is planck-broadphase.ts's.)
 */
import { Body, Settings, type TimeStep, type World } from 'planck';
import { TRIG, addTrigSlots, trigOfSweepEnd } from './planck-trig';
import { SEPARATION, contactPositions, contactSolver, prepareContacts, solveVelocities, storeImpulses, type ContactState as SolverContact, type PositionContact } from './planck-contact';
import type { SweepState, V, XF } from './planck-internals';

interface BodyState {
  m_type: string;
  m_islandFlag: boolean;
  m_awakeFlag: boolean;
  m_activeFlag: boolean;
  m_sweep: SweepState;
  m_xf: XF;
  m_linearVelocity: V;
  m_angularVelocity: number;
  m_gravityScale: number;
  m_invMass: number;
  m_invI: number;
  m_force: V;
  m_torque: number;
  m_linearDamping: number;
  m_angularDamping: number;
  c_position: { c: V; a: number };
  c_velocity: { v: V; w: number };
  m_contactList: ContactEdge | null;
  m_jointList: JointEdge | null;
  m_next: BodyState | null;
  synchronizeTransform(): void;
}
interface ContactState {
  m_islandFlag: boolean;
  m_impulse: unknown;
  m_enabledFlag: boolean;
  m_touchingFlag: boolean;
  m_fixtureA: { m_isSensor: boolean };
  m_fixtureB: { m_isSensor: boolean };
  m_next: ContactState | null;
  initConstraint(step: TimeStep): void;
  initVelocityConstraint(step: TimeStep): void;
  warmStartConstraint(step: TimeStep): void;
  solveVelocityConstraint(step: TimeStep): void;
  storeConstraintImpulses(step: TimeStep): void;
  solvePositionConstraint(step: TimeStep): number;
}
interface JointState {
  m_islandFlag: boolean;
  m_next: JointState | null;
  /** Set by joints whose solvePositionConstraints does nothing and returns true. */
  softOnly?: boolean;
  initVelocityConstraints(step: TimeStep): void;
  solveVelocityConstraints(step: TimeStep): void;
  solvePositionConstraints(step: TimeStep): boolean;
}
interface ContactEdge {
  contact: ContactState;
  other: BodyState;
  next: ContactEdge | null;
}
interface JointEdge {
  joint: JointState;
  other: BodyState;
  next: JointEdge | null;
}
interface SolverState {
  m_world: WorldState;
  m_stack: BodyState[];
  m_bodies: BodyState[];
  m_contacts: ContactState[];
  m_joints: JointState[];
  clear(): void;
  postSolveIsland(): void;
  solveWorld(step: TimeStep): void;
}
interface WorldState {
  m_allowSleep: boolean;
  createBody(...a: unknown[]): unknown;
  destroyBody(...a: unknown[]): unknown;
  createJoint(...a: unknown[]): unknown;
  destroyJoint(...a: unknown[]): unknown;
  beginContact(c: unknown): void;
  endContact(c: unknown): void;
  postSolve(c: unknown, impulse: unknown): void;
  m_gravity: V;
  m_bodyList: BodyState | null;
  m_contactList: ContactState | null;
  m_jointList: JointState | null;
  m_solver: SolverState;
}

/** One island as planck's search builds it; `rigid`: its joints with position constraints. */
interface Island {
  bodies: BodyState[];
  types: string[];
  contacts: ContactState[];
  joints: JointState[];
  rigid: JointState[];
}

interface IslandCache {
  valid: boolean;
  /** islands[0, count) are the world's; the rest are spare (their arrays are reused). */
  islands: Island[];
  count: number;
}

/** dst := src, element by element (keeps dst's storage: `length = 0` would drop it). */
function copyInto<T>(dst: T[], src: readonly T[]): void {
  for (let i = 0; i < src.length; i++) dst[i] = src[i];
  while (dst.length > src.length) dst.pop();
}

/** Records the island just found as the cache's next one. */
function keep(cache: IslandCache, bodies: BodyState[], contacts: ContactState[], joints: JointState[]): Island {
  if (cache.count === cache.islands.length) cache.islands.push({ bodies: [], types: [], contacts: [], joints: [], rigid: [] });
  const island = cache.islands[cache.count++];
  copyInto(island.bodies, bodies);
  copyInto(island.contacts, contacts);
  copyInto(island.joints, joints);
  const types = island.types, rigid = island.rigid;
  for (let i = 0; i < bodies.length; i++) types[i] = bodies[i].m_type;
  while (types.length > bodies.length) types.pop();
  let n = 0;
  for (let i = 0; i < joints.length; i++) if (!joints[i].softOnly) rigid[n++] = joints[i];
  while (rigid.length > n) rigid.pop();
  return island;
}

/** Whether the kept islands still hold: every body of the same type, active and awake. */
function stillValid(cache: IslandCache): boolean {
  if (!cache.valid) return false;
  for (let k = 0; k < cache.count; k++) {
    const island = cache.islands[k];
    const bodies = island.bodies, types = island.types;
    for (let i = 0; i < bodies.length; ++i) {
      const b = bodies[i];
      if (b.m_type !== types[i] || !b.m_activeFlag || (!b.m_awakeFlag && b.m_type !== 'static')) return false;
    }
  }
  return true;
}

/**
 * planck's solveWorld: islands by depth-first search from each unvisited awake non-static body,
 * or the kept islands with the flags the search would have left.
 */
function solveWorld(solver: SolverState, step: TimeStep, cache: IslandCache): void {
  const world = solver.m_world;
  if (stillValid(cache)) {
    for (let k = 0; k < cache.count; k++) {
      const island = cache.islands[k];
      const bodies = island.bodies;
      for (let i = 0; i < bodies.length; ++i) {
        const b = bodies[i];
        b.m_awakeFlag = true;
        b.m_islandFlag = b.m_type !== 'static';
      }
      solveIsland(world, step, island);
    }
    return;
  }
  cache.count = 0;
  for (let b = world.m_bodyList; b; b = b.m_next) b.m_islandFlag = false;
  for (let c = world.m_contactList; c; c = c.m_next) c.m_islandFlag = false;
  for (let j = world.m_jointList; j; j = j.m_next) j.m_islandFlag = false;
  const stack = solver.m_stack;
  const bodies = solver.m_bodies, contacts = solver.m_contacts, joints = solver.m_joints;
  for (let seed = world.m_bodyList; seed; seed = seed.m_next) {
    if (seed.m_islandFlag) continue;
    if (!seed.m_awakeFlag || !seed.m_activeFlag) continue;
    if (seed.m_type === 'static') continue;
    solver.clear();
    stack.push(seed);
    seed.m_islandFlag = true;
    while (stack.length > 0) {
      const b = stack.pop()!;
      bodies.push(b);
      b.m_awakeFlag = true;
      if (b.m_type === 'static') continue;
      for (let ce = b.m_contactList; ce; ce = ce.next) {
        const contact = ce.contact;
        if (contact.m_islandFlag) continue;
        if (!contact.m_enabledFlag || !contact.m_touchingFlag) continue;
        if (contact.m_fixtureA.m_isSensor || contact.m_fixtureB.m_isSensor) continue;
        contacts.push(contact);
        contact.m_islandFlag = true;
        const other = ce.other;
        if (other.m_islandFlag) continue;
        stack.push(other);
        other.m_islandFlag = true;
      }
      for (let je = b.m_jointList; je; je = je.next) {
        if (je.joint.m_islandFlag) continue;
        const other = je.other;
        if (!other.m_activeFlag) continue;
        joints.push(je.joint);
        je.joint.m_islandFlag = true;
        if (other.m_islandFlag) continue;
        stack.push(other);
        other.m_islandFlag = true;
      }
    }
    const island = keep(cache, bodies, contacts, joints);
    solveIsland(world, step, island);
    for (let i = 0; i < bodies.length; ++i) {
      const b = bodies[i];
      if (b.m_type === 'static') b.m_islandFlag = false;
    }
  }
  cache.valid = true;
}

/** planck's solveIsland without the sleep pass (the world never sleeps). */
function solveIsland(world: WorldState, step: TimeStep, island: Island): void {
  const bodies = island.bodies, contacts = island.contacts, joints = island.joints, rigid = island.rigid;
  const gravity = world.m_gravity;
  const h = step.dt;
  for (let i = 0; i < bodies.length; ++i) {
    const body = bodies[i];
    const sweep = body.m_sweep;
    let cx = sweep.c.x, cy = sweep.c.y;
    const a = sweep.a;
    let vx = body.m_linearVelocity.x, vy = body.m_linearVelocity.y;
    let w = body.m_angularVelocity;
    sweep.c0.x = sweep.c.x;
    sweep.c0.y = sweep.c.y;
    sweep.a0 = sweep.a;
    if (body.m_type === 'dynamic') {
      const g = h * body.m_gravityScale;
      vx += g * gravity.x;
      vy += g * gravity.y;
      const im = h * body.m_invMass;
      vx += im * body.m_force.x;
      vy += im * body.m_force.y;
      w += h * body.m_invI * body.m_torque;
      const ld = 1 / (1 + h * body.m_linearDamping);
      vx = ld * vx;
      vy = ld * vy;
      w *= 1 / (1 + h * body.m_angularDamping);
    }
    // The body's solver position (c, a) and velocity (v, w), written here: a helper taking the
    // six doubles as arguments boxed each one whenever V8 did not inline it.
    const p = body.c_position, v = body.c_velocity;
    p.c.x = cx;
    p.c.y = cy;
    p.a = a;
    v.v.x = vx;
    v.v.y = vy;
    v.w = w;
  }
  // The contacts' init and warm start: planck-contact.ts's, or planck's methods where it declines.
  const ours = contactSolver.enabled && prepareContacts(step, contacts as unknown as SolverContact[]);
  if (!ours) {
    for (let i = 0; i < contacts.length; ++i) contacts[i].initConstraint(step);
    for (let i = 0; i < contacts.length; ++i) contacts[i].initVelocityConstraint(step);
    if (step.warmStarting) {
      for (let i = 0; i < contacts.length; ++i) contacts[i].warmStartConstraint(step);
    }
  }
  for (let i = 0; i < joints.length; ++i) joints[i].initVelocityConstraints(step);
  if (contacts.length > 0 && ours) solveVelocities(step, joints, contacts as unknown as SolverContact[]);
  else {
    for (let i = 0; i < step.velocityIterations; ++i) {
      for (let j = 0; j < joints.length; ++j) joints[j].solveVelocityConstraints(step);
      for (let j = 0; j < contacts.length; ++j) contacts[j].solveVelocityConstraint(step);
    }
  }
  if (ours) storeImpulses(contacts as unknown as SolverContact[]);
  else for (let i = 0; i < contacts.length; ++i) contacts[i].storeConstraintImpulses(step);
  // SettingsInternal's caps, as its getters compute them.
  const L = Settings.lengthUnitsPerMeter;
  const maxTranslation = Settings.maxTranslation * L;
  const maxTranslationSquared = Settings.maxTranslation * L * Settings.maxTranslation * L;
  const maxRotation = Settings.maxRotation;
  const maxRotationSquared = Settings.maxRotation * Settings.maxRotation;
  for (let i = 0; i < bodies.length; ++i) {
    const body = bodies[i];
    const p = body.c_position, v = body.c_velocity;
    let cx = p.c.x, cy = p.c.y;
    let a = p.a;
    let vx = v.v.x, vy = v.v.y;
    let w = v.w;
    const tx = h * vx, ty = h * vy;
    const tl = tx * tx + ty * ty;
    if (tl > maxTranslationSquared) {
      const ratio = maxTranslation / Math.sqrt(tl);
      vx *= ratio;
      vy *= ratio;
    }
    const rotation = h * w;
    if (rotation * rotation > maxRotationSquared) {
      const ratio = maxRotation / Math.abs(rotation);
      w *= ratio;
    }
    cx += h * vx;
    cy += h * vy;
    a += h * w;
    p.c.x = cx;
    p.c.y = cy;
    p.a = a;
    v.v.x = vx;
    v.v.y = vy;
    v.w = w;
  }
  const linearSlop = Settings.linearSlop * L;
  for (let i = 0; i < step.positionIterations; ++i) {
    let minSeparation = 0;
    if (ours) {
      contactPositions(contacts as unknown as PositionContact[]);
      minSeparation = SEPARATION[0];
    } else {
      for (let j = 0; j < contacts.length; ++j) {
        const separation = contacts[j].solvePositionConstraint(step);
        minSeparation = Math.min(minSeparation, separation);
      }
    }
    const contactsOkay = minSeparation >= -3 * linearSlop;
    let jointsOkay = true;
    for (let j = 0; j < rigid.length; ++j) {
      const jointOkay = rigid[j].solvePositionConstraints(step);
      jointsOkay = jointsOkay && jointOkay;
    }
    if (contactsOkay && jointsOkay) break;
  }
  for (let i = 0; i < bodies.length; ++i) {
    const body = bodies[i];
    const p = body.c_position, v = body.c_velocity;
    body.m_sweep.c.x = p.c.x;
    body.m_sweep.c.y = p.c.y;
    body.m_sweep.a = p.a;
    body.m_linearVelocity.x = v.v.x;
    body.m_linearVelocity.y = v.v.y;
    body.m_angularVelocity = v.w;
    // body.synchronizeTransform() (Sweep.getTransform(m_xf, 1)), with the angle's sin and cos
    // kept for the next substep's joints (planck-trig.ts).
    trigOfSweepEnd(body);
    const s = TRIG[0], c = TRIG[1];
    const xf = body.m_xf, sw = body.m_sweep, lc = sw.localCenter;
    xf.q.c = c;
    xf.q.s = s;
    let px = (1 - 1) * sw.c0.x + 1 * sw.c.x;
    let py = (1 - 1) * sw.c0.y + 1 * sw.c.y;
    px -= c * lc.x - s * lc.y;
    py -= s * lc.x + c * lc.y;
    xf.p.x = px;
    xf.p.y = py;
  }
  // planck's postSolveIsland.
  for (let i = 0; i < contacts.length; ++i) world.postSolve(contacts[i], contacts[i].m_impulse);
}

/** The islands kept per world, for the Body hooks below. */
const caches = new WeakMap<object, IslandCache>();

/**
 * Once per module: Body's setType, setActive and setAwake mark their world's islands stale when
 * they change the body's type or flags (a body outside every kept island, e.g. a lone static
 * one made dynamic, is seen by no per-step check). planck calls setAwake(true) on awake bodies
 * all the time; that changes nothing and keeps the islands.
 */
let bodyHooks = false;
function hookBodies(): void {
  if (bodyHooks) return;
  bodyHooks = true;
  const proto = Body.prototype as unknown as Record<string, (...a: unknown[]) => unknown>;
  for (const name of ['setType', 'setActive', 'setAwake']) {
    const planckMethod = proto[name];
    if (typeof planckMethod !== 'function') continue;
    proto[name] = function (this: BodyState & { m_world: object }, ...a: unknown[]): unknown {
      const type = this.m_type, active = this.m_activeFlag, awake = this.m_awakeFlag;
      const out = planckMethod.apply(this, a);
      if (this.m_type !== type || this.m_activeFlag !== active || this.m_awakeFlag !== awake) {
        const cache = caches.get(this.m_world);
        if (cache) cache.valid = false;
      }
      return out;
    };
  }
}

/** Installs the solver on a world that never sleeps (else leaves planck's). */
export function installIslandSolver(w: World): void {
  const world = w as unknown as WorldState;
  const solver = world.m_solver;
  if (!solver || world.m_allowSleep !== false || !Array.isArray(solver.m_bodies) || typeof world.beginContact !== 'function') return;
  const cache: IslandCache = { valid: false, islands: [], count: 0 };
  caches.set(world, cache);
  hookBodies();
  const planckSolveWorld = solver.solveWorld;
  solver.solveWorld = function (step: TimeStep): void {
    // Sleeping switched on later: planck's own solver, with its sleep pass.
    if (world.m_allowSleep) {
      cache.valid = false;
      return planckSolveWorld.call(this, step);
    }
    solveWorld(solver, step, cache);
  };
  // What changes islands: bodies and joints made or removed, contacts starting or stopping to touch.
  for (const name of ['createBody', 'destroyBody', 'createJoint', 'destroyJoint', 'beginContact', 'endContact'] as const) {
    const planckMethod = world[name] as (...a: unknown[]) => unknown;
    (world as unknown as Record<string, unknown>)[name] = function (this: unknown, ...a: unknown[]): unknown {
      cache.valid = false;
      const out = planckMethod.apply(this, a);
      // Every body of the world gets its sin/cos slots at once (one hidden class for all).
      if (name === 'createBody' && out) addTrigSlots(out);
      return out;
    };
  }
}
