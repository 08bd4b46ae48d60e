/**
 * planck-narrow.ts redoes planck's Contact.update (the collide functions for circle–circle,
 * polygon–circle and polygon–polygon, the impulse carry-over by feature id, wake-ups and
 * begin/end reports), and planck-contact.ts the contacts' constraint set-up (initConstraint,
 * initVelocityConstraint, warm start, storing impulses) into packed arrays. With both switched
 * off the same worlds run planck's own methods; the two must agree to the last bit on every
 * manifold field (type, local normal and point, every point's local point, impulses and feature
 * ids), every touching flag, every begin/end report and every body's pose and velocity, after
 * every step, on worlds where circles, boxes, triangles and hexagons land, slide, stack, are
 * thrown apart, filtered out, destroyed, and hit at bullet speed (the TOI solver's updates);
 * also the impulses planck reports to post-solve listeners. And one contact at a time: random
 * manifolds (circles, faceA, faceB; one or two points, some two points a hair apart, where
 * planck's block solver drops the second) set up, warm-started, solved and stored by both.
 */
import { describe, expect, it } from 'vitest';
import { Box, Circle, Edge, Polygon, TimeStep, Vec2, World, type Body, type Contact, type Shape } from 'planck';
import { installIslandSolver } from '../../src/core/physics/planck-island';
import { contactSolver, prepareContacts, solveVelocities, storeImpulses } from '../../src/core/physics/planck-contact';
import { installNarrowPhase, narrowPhase } from '../../src/core/physics/planck-narrow';
import { Random } from '../../src/core/util/random';
import { BitHash as Hash, hashBodies } from './helpers';

interface V {
  x: number;
  y: number;
}
interface IdInternals {
  key: number;
  indexA: number;
  indexB: number;
  typeA: number;
  typeB: number;
}
interface ContactInternals {
  m_next: ContactInternals | null;
  m_touchingFlag: boolean;
  m_enabledFlag: boolean;
  m_fixtureA: { m_shape: { m_type: string } };
  m_fixtureB: { m_shape: { m_type: string } };
  m_manifold: {
    type: number;
    localNormal: V;
    localPoint: V;
    pointCount: number;
    points: { localPoint: V; normalImpulse: number; tangentImpulse: number; id: IdInternals }[];
  };
}
interface WorldInternals {
  m_contactList: ContactInternals | null;
}

/** What the worlds' contacts went through (the scenes must exercise every case). */
interface Seen {
  pairs: Record<string, number>;
  faceB: number;
  twoPoint: number;
  circles: number;
}

/** Every contact's manifold, all fields, both point slots; every body's state. */
function hashWorld(world: World, h: Hash, seen: Seen): void {
  const w = world as unknown as WorldInternals;
  hashBodies(world, h, true);
  for (let c = w.m_contactList; c; c = c.m_next) {
    const m = c.m_manifold;
    h.add(c.m_touchingFlag ? 1 : 0);
    h.add(c.m_enabledFlag ? 1 : 0);
    // A contact not yet updated has the manifold planck's pool left (made fresh or recycled:
    // the runs share planck's contact pool): no type yet, its unset ids' indices -1 or 0.
    h.add(m.type ?? -1);
    h.add(m.pointCount);
    h.add(m.localNormal.x);
    h.add(m.localNormal.y);
    h.add(m.localPoint.x);
    h.add(m.localPoint.y);
    for (const p of m.points) {
      h.add(p.localPoint.x);
      h.add(p.localPoint.y);
      h.add(p.normalImpulse);
      h.add(p.tangentImpulse);
      h.add(p.id.key);
      if (p.id.key === -1) continue;
      h.add(p.id.indexA);
      h.add(p.id.indexB);
      h.add(p.id.typeA);
      h.add(p.id.typeB);
    }
    if (m.pointCount > 0) {
      const pair = `${c.m_fixtureA.m_shape.m_type}-${c.m_fixtureB.m_shape.m_type}`;
      seen.pairs[pair] = (seen.pairs[pair] ?? 0) + 1;
      if (m.type === 2) seen.faceB++;
      if (m.type === 0) seen.circles++;
      if (m.pointCount === 2) seen.twoPoint++;
    }
  }
}

function regular(n: number, r: number): Shape {
  const vs = [];
  for (let i = 0; i < n; i++) vs.push(Vec2(r * Math.cos((2 * Math.PI * i) / n + 0.3), r * Math.sin((2 * Math.PI * i) / n + 0.3)));
  return new Polygon(vs);
}

interface Options {
  ours: boolean;
  allowSleep?: boolean;
  preSolve?: boolean;
  postSolve?: boolean;
}
interface Run {
  hashes: number[];
  events: number[];
  nonFinite: number;
  seen: Seen;
  preSolves: number;
}

/**
 * A kinematic paddle of boxes swinging over static ground and an edge, loose circles, boxes,
 * triangles and hexagons (some sensors, some bullets) dropped on it; half-way some bodies are
 * destroyed, some fixtures filtered apart, an explosion throws everything apart.
 */
function run(opts: Options): Run {
  contactSolver.enabled = opts.ours;
  narrowPhase.enabled = opts.ours;
  const allowSleep = opts.allowSleep ?? false;
  const world = new World({ gravity: Vec2(0, 9.8), allowSleep, warmStarting: true, continuousPhysics: true, subStepping: false, blockSolve: true });
  installIslandSolver(world);
  installNarrowPhase(world);
  const events: number[] = [];
  let preSolves = 0;
  world.on('begin-contact', (c: Contact) => events.push(1, c.getManifold().pointCount));
  world.on('end-contact', (c: Contact) => events.push(2, c.getManifold().pointCount));
  if (opts.preSolve) {
    world.on('pre-solve', (_c: Contact, old: { pointCount: number }) => {
      preSolves++;
      events.push(3, old.pointCount);
    });
  }
  let postHash = new Hash();
  if (opts.postSolve) {
    world.on('post-solve', (_c: Contact, impulse: { normalImpulses: number[]; tangentImpulses: number[] }) => {
      for (const x of impulse.normalImpulses) postHash.add(x);
      for (const x of impulse.tangentImpulses) postHash.add(x);
    });
  }
  const r = new Random(7);
  const ground = world.createBody({ type: 'static', position: Vec2(0, 8) });
  ground.createFixture({ shape: new Box(14, 0.3), friction: 0.5 });
  ground.createFixture({ shape: new Edge(Vec2(-7, -3), Vec2(-3.5, -0.5)), friction: 0.5 });
  const paddle = world.createBody({ type: 'kinematic', position: Vec2(0, 2) });
  for (let i = -3; i <= 3; i++) paddle.createFixture({ shape: new Box(0.5, 0.1, Vec2(i * 0.9, 0.03 * i * i), 0.1 * i), friction: 0.3 });
  const loose: Body[] = [];
  for (let i = 0; i < 70; i++) {
    const bullet = i % 7 === 0;
    const b = world.createBody({ type: 'dynamic', bullet, position: Vec2(r.range(-6, 6), r.range(-8, 0)), angle: r.range(0, 6), angularVelocity: r.range(-3, 3), linearVelocity: Vec2(0, bullet ? 40 : r.range(0, 4)) });
    const k = i % 5;
    const shape = k === 0 || bullet ? new Circle(r.range(0.05, 0.2)) : k === 1 ? new Box(r.range(0.1, 0.4), r.range(0.05, 0.2)) : k === 2 ? regular(3, 0.25) : k === 3 ? regular(6, 0.2) : new Circle(Vec2(0.05, 0), 0.15);
    b.createFixture({ shape, density: 1, friction: r.range(0, 0.8), restitution: i % 4 === 0 ? 0.4 : 0, isSensor: i % 23 === 5 });
    loose.push(b);
  }
  const hashes: number[] = [];
  const seen: Seen = { pairs: {}, faceB: 0, twoPoint: 0, circles: 0 };
  let nonFinite = 0;
  for (let step = 0; step < 480; step++) {
    const t = step / 60;
    paddle.setLinearVelocity(Vec2(3 * Math.cos(1.3 * t), 2 * Math.sin(2.1 * t)));
    paddle.setAngularVelocity(0.8 * Math.sin(t));
    if (step === 200) {
      for (let i = 0; i < loose.length; i += 9) world.destroyBody(loose[i]);
      for (let i = 1; i < loose.length; i += 11) if (i % 9) loose[i].getFixtureList()!.setFilterData({ groupIndex: 0, categoryBits: 2, maskBits: 0xfffd });
    }
    if (step === 300) {
      for (let i = 2; i < loose.length; i += 3) {
        if (i % 9 === 0) continue;
        const b = loose[i];
        const p = b.getPosition();
        b.setLinearVelocity(Vec2(6 * Math.sign(p.x || 1), -12));
      }
    }
    world.step(1 / 60, 8, 3);
    const h = new Hash();
    hashWorld(world, h, seen);
    nonFinite += h.nonFinite;
    hashes.push(h.h);
    if (opts.postSolve) {
      hashes.push(postHash.h);
      postHash = new Hash();
    }
  }
  return { hashes, events, nonFinite, seen, preSolves };
}

describe('planck narrow phase and contact set-up', () => {
  it("matches planck's Contact.update and constraint set-up bit for bit", () => {
    try {
      const planck = run({ ours: false });
      const ours = run({ ours: true });
      expect(ours.hashes).toEqual(planck.hashes);
      expect(ours.events).toEqual(planck.events);
      expect(ours.nonFinite).toBe(0);
      // Every pair kind touched, both reference faces, two-point manifolds; contacts began and ended.
      expect(ours.seen.pairs['circle-circle']).toBeGreaterThan(200);
      expect(ours.seen.pairs['polygon-circle']).toBeGreaterThan(500);
      expect(ours.seen.pairs['polygon-polygon']).toBeGreaterThan(500);
      // Edges keep planck's update (and share the constraint set-up).
      expect((ours.seen.pairs['edge-polygon'] ?? 0) + (ours.seen.pairs['edge-circle'] ?? 0)).toBeGreaterThan(20);
      expect(ours.seen.faceB).toBeGreaterThan(100);
      expect(ours.seen.twoPoint).toBeGreaterThan(200);
      expect(ours.seen.circles).toBeGreaterThan(200);
      expect(ours.events.filter((e, i) => i % 2 === 0 && e === 1).length).toBeGreaterThan(100);
      expect(ours.events.filter((e, i) => i % 2 === 0 && e === 2).length).toBeGreaterThan(50);
    } finally {
      contactSolver.enabled = true;
      narrowPhase.enabled = true;
    }
  });

  it('leaves a world that sleeps, and one with pre-solve listeners, as planck leaves them; reports the same post-solve impulses', () => {
    try {
      const sleepy = [run({ ours: false, allowSleep: true }), run({ ours: true, allowSleep: true })];
      expect(sleepy[1].hashes).toEqual(sleepy[0].hashes);
      expect(sleepy[1].events).toEqual(sleepy[0].events);
      const pre = [run({ ours: false, preSolve: true }), run({ ours: true, preSolve: true })];
      expect(pre[1].hashes).toEqual(pre[0].hashes);
      expect(pre[1].events).toEqual(pre[0].events);
      expect(pre[1].preSolves).toBeGreaterThan(1000);
      const post = [run({ ours: false, postSolve: true }), run({ ours: true, postSolve: true })];
      expect(post[1].hashes).toEqual(post[0].hashes);
    } finally {
      contactSolver.enabled = true;
      narrowPhase.enabled = true;
    }
  });
});

interface SolverBody {
  m_sweep: { c: V; a: number };
  c_position: { c: V; a: number };
  c_velocity: { v: V; w: number };
}
interface PlanckContact {
  m_manifold: ContactInternals['m_manifold'];
  m_fixtureA: { m_body: SolverBody };
  m_fixtureB: { m_body: SolverBody };
  v_pointCount: number;
  v_points: { normalImpulse: number; tangentImpulse: number }[];
  initConstraint(step: TimeStep): void;
  initVelocityConstraint(step: TimeStep): void;
  warmStartConstraint(step: TimeStep): void;
  solveVelocityConstraint(step: TimeStep): void;
  storeConstraintImpulses(step: TimeStep): void;
}

describe('planck contact set-up, one contact at a time', () => {
  it("gives planck's impulses and velocities for random manifolds, also where the block solver drops a point", () => {
    const r = new Random(5);
    const step = new TimeStep();
    step.reset(1 / 240);
    step.reset(1 / 240);
    step.velocityIterations = 8;
    step.warmStarting = true;
    step.blockSolve = true;
    let dropped = 0, blocks = 0, ones = 0;
    for (let trial = 0; trial < 600; trial++) {
      const world = new World({ gravity: Vec2(0, 0), allowSleep: false });
      const kind = trial % 3;
      const a = world.createBody({ type: trial % 4 === 0 ? 'static' : 'dynamic', position: Vec2(r.range(-1, 1), r.range(-1, 1)), angle: r.range(-3, 3) });
      const b = world.createBody({ type: 'dynamic', position: Vec2(r.range(-1, 1), r.range(-1, 1)), angle: r.range(-3, 3) });
      a.createFixture({ shape: kind === 0 ? new Circle(r.range(0.1, 0.5)) : new Box(r.range(0.05, 1), r.range(0.05, 1)), density: r.range(0.5, 2), friction: r.range(0, 1), restitution: r.range(0, 0.8) });
      b.createFixture({ shape: kind === 2 ? new Box(r.range(0.05, 1), r.range(0.05, 1)) : new Circle(Vec2(r.range(-0.1, 0.1), 0), r.range(0.1, 0.5)), density: r.range(0.5, 2), friction: r.range(0, 1) });
      world.step(0); // makes the contact (fat boxes overlap: the bodies are close)
      const c = (world as unknown as { m_contactList: PlanckContact | null }).m_contactList;
      if (!c) continue;
      // A manifold as the narrow phase would leave it: type by the pair, 1 or 2 points, sometimes
      // two points a hair apart (ill-conditioned K: planck drops the second).
      const m = c.m_manifold;
      m.type = kind === 0 ? 0 : r.next() < 0.5 ? 1 : 2;
      m.pointCount = kind === 0 ? 1 : r.next() < 0.3 ? 1 : 2;
      m.localNormal.x = Math.cos(trial);
      m.localNormal.y = Math.sin(trial);
      m.localPoint.x = r.range(-0.5, 0.5);
      m.localPoint.y = r.range(-0.5, 0.5);
      const close = trial % 5 === 0;
      for (let j = 0; j < 2; j++) {
        const p = m.points[j];
        p.localPoint.x = close && j === 1 ? m.points[0].localPoint.x + 1e-7 : r.range(-0.5, 0.5);
        p.localPoint.y = close && j === 1 ? m.points[0].localPoint.y : r.range(-0.5, 0.5);
        p.normalImpulse = r.range(0, 2);
        p.tangentImpulse = r.range(-1, 1);
      }
      const bodies = [c.m_fixtureA.m_body, c.m_fixtureB.m_body];
      const start = bodies.map(() => [r.range(-2, 2), r.range(-2, 2), r.range(-3, 3)]);
      const play = (ours: boolean): number[] => {
        bodies.forEach((body, i) => {
          body.c_position.c.x = body.m_sweep.c.x;
          body.c_position.c.y = body.m_sweep.c.y;
          body.c_position.a = body.m_sweep.a;
          body.c_velocity.v.x = start[i][0];
          body.c_velocity.v.y = start[i][1];
          body.c_velocity.w = start[i][2];
        });
        const saved = m.points.map((p) => [p.normalImpulse, p.tangentImpulse]);
        const contacts = [c] as unknown as Parameters<typeof prepareContacts>[1];
        for (const p of c.v_points) p.normalImpulse = p.tangentImpulse = NaN;
        if (ours) {
          expect(prepareContacts(step, contacts)).toBe(true);
          solveVelocities(step, [], contacts);
          storeImpulses(contacts);
        } else {
          c.initConstraint(step);
          c.initVelocityConstraint(step);
          c.warmStartConstraint(step);
          if (c.v_pointCount === 1 && m.pointCount === 2) dropped++;
          else if (c.v_pointCount === 2) blocks++;
          else ones++;
          for (let i = 0; i < step.velocityIterations; i++) c.solveVelocityConstraint(step);
          c.storeConstraintImpulses(step);
        }
        // The manifold's impulses, those planck's ContactImpulse reports, the velocities.
        const out = [...m.points.flatMap((p) => [p.normalImpulse, p.tangentImpulse]), ...c.v_points.flatMap((p) => [p.normalImpulse, p.tangentImpulse]), ...bodies.flatMap((body) => [body.c_velocity.v.x, body.c_velocity.v.y, body.c_velocity.w])];
        m.points.forEach((p, j) => {
          p.normalImpulse = saved[j][0];
          p.tangentImpulse = saved[j][1];
        });
        return out;
      };
      const planck = play(false);
      const ours = play(true);
      expect(ours.every((x) => Number.isFinite(x))).toBe(true);
      expect(ours, `trial ${trial}`).toEqual(planck);
    }
    expect(dropped).toBeGreaterThan(20);
    expect(blocks).toBeGreaterThan(50);
    expect(ones).toBeGreaterThan(100);
  });
});
