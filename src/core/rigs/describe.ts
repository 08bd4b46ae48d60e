/**
 * The rig system's read-only description (src/core/sim/description.ts). The springs come from
 * the physics world itself: a JointLog records every joint the rigs create (and which rig made
 * it), so the description lists exactly the connections that exist, never a re-derivation of
 * how a rig would connect its handles. Joints are translated into handle terms: a sprung
 * distance between two handle masses is one `stretch`; bodies between handles (a rope link, a
 * collision segment's two rectangles) are collapsed into one `stretch` between the handles they
 * join; a zero-length spring to a kinematic reference body is a `reference`; an angular spring
 * is a `bend`.
 */
import type { CharacterDocument } from '../format/types';
import type { BodyId, JointId, PhysicsWorld, Vec2 } from '../physics/types';
import type { MotionDescription, Point, SpringDescription } from '../sim/description';
import type { RigContext, RigRuntime, RigWarning } from './context';

interface JointRecord {
  id: JointId;
  rig: string;
  kind: 'spring' | 'angular' | 'pivot' | 'slider';
  a: BodyId;
  b: BodyId;
  /** Local anchors (linear springs; [0, 0] otherwise). */
  anchorA: Vec2;
  anchorB: Vec2;
  restLength: number;
}

const ORIGIN: Vec2 = [0, 0];

/** Records the joints created in a world, each with the rig being built (`rig`) at the time. */
export class JointLog {
  /** Set by the system before it builds each rig. */
  rig = '';
  readonly joints: JointRecord[] = [];

  constructor(world: PhysicsWorld) {
    const spring = world.createSpring.bind(world);
    const angular = world.createAngularSpring.bind(world);
    const pivot = world.createPivot.bind(world);
    const prismatic = world.createPrismatic.bind(world);
    const log = (id: JointId, kind: JointRecord['kind'], a: BodyId, b: BodyId, anchorA = ORIGIN, anchorB = ORIGIN, restLength = 0) => {
      this.joints.push({ id, rig: this.rig, kind, a, b, anchorA, anchorB, restLength });
      return id;
    };
    world.createSpring = (d) => log(spring(d), 'spring', d.bodyA, d.bodyB, d.localAnchorA, d.localAnchorB, d.restLength);
    world.createAngularSpring = (d) => log(angular(d), 'angular', d.bodyA, d.bodyB);
    world.createPivot = (d) => log(pivot(d), 'pivot', d.bodyA, d.bodyB);
    world.createPrismatic = (d) => log(prismatic(d), 'slider', d.bodyA, d.bodyB);
  }
}

function worldPoint(world: PhysicsWorld, body: BodyId, local: Vec2): Point {
  const [x, y] = world.getPosition(body);
  if (local[0] === 0 && local[1] === 0) return [x, y];
  const a = world.getAngle(body);
  const c = Math.cos(a), s = Math.sin(a);
  return [x + c * local[0] - s * local[1], y + s * local[0] + c * local[1]];
}

/** The springs in handle terms (see the file comment), in the order the rigs made them. */
export function describeSprings(world: PhysicsWorld, log: JointLog, ctx: RigContext): SpringDescription[] {
  const handleOf = new Map<BodyId, string>();
  for (const [hi, body] of [...ctx.originBodies, ...ctx.responseBodies]) handleOf.set(body, ctx.doc.handles[hi].id);
  const alive = log.joints.filter((j) => world.hasJoint(j.id));
  const out: SpringDescription[] = [];
  // Bodies between handles, merged by the pivots and sliders that join them (union-find).
  const parent = new Map<BodyId, BodyId>();
  const find = (b: BodyId): BodyId => {
    let r = b;
    while (parent.has(r) && parent.get(r) !== r) r = parent.get(r)!;
    parent.set(b, r);
    return r;
  };
  const ends = new Map<BodyId, { rig: string; handles: BodyId[] }>();
  const inner: [BodyId, BodyId, string][] = [];
  for (const j of alive) {
    if (j.kind !== 'pivot' && j.kind !== 'slider') continue;
    const ha = handleOf.has(j.a), hb = handleOf.has(j.b);
    if (ha && hb) out.push({ rig: j.rig, kind: 'stretch', a: handleOf.get(j.a)!, b: handleOf.get(j.b)!, from: world.getPosition(j.a), to: world.getPosition(j.b) });
    else if (!ha && !hb) {
      const [x, y] = [find(j.a), find(j.b)];
      if (x !== y) parent.set(x, y);
    } else inner.push(ha ? [j.b, j.a, j.rig] : [j.a, j.b, j.rig]);
  }
  for (const [body, handle, rig] of inner) {
    const root = find(body);
    const e = ends.get(root) ?? { rig, handles: [] };
    if (!e.handles.includes(handle)) e.handles.push(handle);
    ends.set(root, e);
  }
  for (const { rig, handles } of ends.values()) {
    for (let i = 1; i < handles.length; i++) out.push({ rig, kind: 'stretch', a: handleOf.get(handles[i - 1])!, b: handleOf.get(handles[i])!, from: world.getPosition(handles[i - 1]), to: world.getPosition(handles[i]) });
  }
  for (const j of alive) {
    const from = worldPoint(world, j.a, j.anchorA);
    const to = worldPoint(world, j.b, j.anchorB);
    const a = handleOf.get(j.a) ?? null, b = handleOf.get(j.b) ?? null;
    if (j.kind === 'angular') out.push({ rig: j.rig, kind: 'bend', a, b, from, to });
    else if (j.kind !== 'spring') continue;
    else if (j.restLength === 0 && (a === null) !== (b === null)) out.push(a === null ? { rig: j.rig, kind: 'reference', a: b, b: null, from, to } : { rig: j.rig, kind: 'reference', a, b: null, from: to, to: from });
    else out.push({ rig: j.rig, kind: 'stretch', a, b, from, to });
  }
  return out;
}

export interface SystemParts {
  world: PhysicsWorld;
  log: JointLog;
  ctx: RigContext;
  doc: CharacterDocument;
  rigs: readonly RigRuntime[];
  warnings: readonly RigWarning[];
  references: Record<string, [number, number]>;
  collision: Float64Array[];
  particles: [number, number][];
  particleEmitters: number[];
  recoveries: number;
  lastRecovery: MotionDescription['guard']['last'];
}

export function describeRigSystem(p: SystemParts): MotionDescription {
  return {
    rigs: p.rigs.map((r) => ({ id: r.def.id, type: r.def.type, params: { ...r.def.params } })),
    warnings: p.warnings.map((w) => ({ rig: w.rig, message: w.message })),
    springs: describeSprings(p.world, p.log, p.ctx),
    references: Object.entries(p.references).map(([handle, at]) => ({ handle, at: [at[0], at[1]] })),
    collision: p.collision,
    emitters: p.doc.emitters.map((e, index) => ({ index, a: [e.a[0], e.a[1]], b: [e.b[0], e.b[1]], enabled: e.enabled !== false })),
    particles: p.particles.map((at, i) => ({ at: [at[0], at[1]], emitter: p.particleEmitters.length === p.particles.length ? p.particleEmitters[i] : -1 })),
    guard: { recoveries: p.recoveries, last: p.lastRecovery ? { ...p.lastRecovery, rigs: [...p.lastRecovery.rigs] } : null },
  };
}
