/**
 * planck-broadphase.ts redoes planck's broad phase (fixture synchronisation, the dynamic tree's
 * insert / remove / balance, pair finding) and must leave everything as planck's own code does.
 * Two identical worlds, one with planck's broad phase and one with ours, stepped side by side:
 * bullet drops (filtered so they never collide with each other) raining onto a spinning
 * kinematic paddle, tumbling boxes and circles, an offset circle and a rotated box on one body, a
 * static ground and an edge (planck's own path), a group that never collides, bodies created and
 * destroyed mid-run, a teleport (setTransform) and a body switched off and on. After every step
 * the tree (every node's id, height, AABB bits and proxy, the links), the ids handed out, the
 * move buffer, the fixture AABBs, the contact list in order and the bodies' poses must match to
 * the last bit; the run must make proxies escape their fat AABBs and create and end contacts.
 */
import { describe, expect, it } from 'vitest';
import { Box, Circle, Edge, Vec2, World, type Body, type Fixture, type FixtureDef } from 'planck';
import { Random } from '../../src/core/util/random';
import { installBroadPhase } from '../../src/core/physics/planck-broadphase';

interface V {
  x: number;
  y: number;
}
interface Node {
  id: number;
  height: number;
  aabb: { lowerBound: V; upperBound: V };
  userData: { fixture: Fixture; childIndex: number } | null;
  parent: Node | null;
  child1: Node | null;
  child2: Node | null;
}
interface Tree {
  m_root: Node | null;
  m_nodes: Record<number, Node>;
  m_lastProxyId: number;
}
interface Internals {
  m_broadPhase: { m_tree: Tree; m_moveBuffer: (number | null)[] };
  m_contactList: { m_fixtureA: Fixture; m_fixtureB: Fixture; m_next: unknown; m_touchingFlag: boolean } | null;
}

const PARTICLE = 2, SOLID = 1;

interface Scene {
  world: World;
  /** Every fixture made, in order (its index names it across the two worlds). */
  fixtures: Fixture[];
  step(i: number): void;
}

function build(ours: boolean): Scene {
  const world = new World({ gravity: Vec2(0, 9.8), allowSleep: false, warmStarting: true, continuousPhysics: true, subStepping: false, blockSolve: true });
  if (ours) installBroadPhase(world);
  const r = new Random(11);
  const fixtures: Fixture[] = [];
  const fix = (b: Body, def: FixtureDef): Fixture => {
    const f = b.createFixture(def);
    fixtures.push(f);
    return f;
  };
  const ground = world.createBody({ type: 'static', position: Vec2(0, 8) });
  fix(ground, { shape: new Box(12, 0.1), friction: 0.4, filterCategoryBits: SOLID });
  fix(ground, { shape: new Edge(Vec2(-12, -6), Vec2(-10, 0)), filterCategoryBits: SOLID });
  const paddle = world.createBody({ type: 'kinematic', position: Vec2(0, 4), angularVelocity: 2.5, linearVelocity: Vec2(0.8, 0) });
  fix(paddle, { shape: new Box(2, 0.06), filterCategoryBits: SOLID });
  fix(paddle, { shape: new Box(0.1, 0.6, Vec2(1.9, -0.5), 0.3), filterCategoryBits: SOLID });
  const loose: Body[] = [];
  for (let i = 0; i < 14; i++) {
    const b = world.createBody({ type: 'dynamic', position: Vec2(r.range(-5, 5), r.range(0, 5)), angle: r.range(0, 3), angularVelocity: r.range(-5, 5) });
    if (i % 3 === 0) fix(b, { shape: new Circle(Vec2(0.05, -0.02), 0.2), density: 1, friction: 0.3 });
    else fix(b, { shape: new Box(0.3, 0.12), density: 1, friction: 0.3, restitution: 0.2, filterGroupIndex: i % 4 === 1 ? -3 : 0 });
    if (i === 5) fix(b, { shape: new Circle(Vec2(0.3, 0.1), 0.08), density: 1 });
    // A moving edge (planck's own Fixture.synchronize under our tree).
    if (i === 7) fix(b, { shape: new Edge(Vec2(-0.3, 0.2), Vec2(0.3, 0.2)), density: 0 });
    loose.push(b);
  }
  const drops: Body[] = [];
  return {
    world,
    fixtures,
    step(i: number): void {
      if (i % 3 === 0) {
        const b = world.createBody({ type: 'dynamic', position: Vec2(r.range(-5, 5), -1), linearVelocity: Vec2(r.range(-2, 2), r.range(10, 30)), bullet: true, fixedRotation: true });
        fix(b, { shape: new Circle(0.03), density: 1, restitution: 0.3, filterCategoryBits: PARTICLE, filterMaskBits: SOLID });
        drops.push(b);
      }
      if (i % 5 === 4 && drops.length > 12) world.destroyBody(drops.splice(r.int(drops.length), 1)[0]);
      if (i === 90) loose[2].setTransform(Vec2(3, -2), 1.2);
      if (i === 120) loose[4].setActive(false);
      if (i === 150) loose[4].setActive(true);
      if (i === 200) world.destroyBody(loose[9]);
      world.step(1 / 96, 8, 3);
    },
  };
}

/** Everything the broad phase leaves, as numbers (fixtures by index, doubles as they are). */
function snapshot(s: Scene): number[] {
  const w = s.world as unknown as Internals;
  const tree = w.m_broadPhase.m_tree;
  const fi = (f: Fixture | undefined): number => s.fixtures.indexOf(f!);
  const out: number[] = [tree.m_lastProxyId];
  const walk = (n: Node | null, parentId: number): void => {
    if (n === null) {
      out.push(-2);
      return;
    }
    expect(n.parent ? n.parent.id : -1).toBe(parentId);
    const a = n.aabb;
    out.push(n.id, n.height, a.lowerBound.x, a.lowerBound.y, a.upperBound.x, a.upperBound.y);
    if (n.child1 === null) {
      out.push(fi(n.userData?.fixture), n.userData!.childIndex);
      // Leaves are indexed by id (planck's getUserData / getFatAABB).
      expect(tree.m_nodes[n.id]).toBe(n);
    } else {
      walk(n.child1, n.id);
      walk(n.child2, n.id);
    }
  };
  walk(tree.m_root, -1);
  out.push(-3, ...w.m_broadPhase.m_moveBuffer.map((id) => (id === null ? -1 : id)));
  out.push(-4);
  for (let c = w.m_contactList; c; c = c.m_next as typeof c) out.push(fi(c.m_fixtureA), fi(c.m_fixtureB), c.m_touchingFlag ? 1 : 0);
  out.push(-5);
  for (let b = s.world.getBodyList(); b; b = b.getNext()) {
    out.push(b.getPosition().x, b.getPosition().y, b.getAngle(), b.getLinearVelocity().x, b.getLinearVelocity().y, b.getAngularVelocity());
    for (let f = b.getFixtureList(); f; f = f.getNext()) {
      const fp = (f as unknown as { m_proxies: { aabb: { lowerBound: V; upperBound: V } }[]; m_proxyCount: number });
      for (let k = 0; k < fp.m_proxyCount; k++) {
        const a = fp.m_proxies[k].aabb;
        out.push(a.lowerBound.x, a.lowerBound.y, a.upperBound.x, a.upperBound.y);
      }
    }
  }
  return out;
}

function leafCount(s: Scene): number {
  return Object.keys((s.world as unknown as Internals).m_broadPhase.m_tree.m_nodes).length;
}

describe('planck broad phase (ours vs planck)', () => {
  it('keeps the tree, the pairs and the motion bit for bit', () => {
    const plain = build(false), fast = build(true);
    let escapes = 0, created = 0, ended = 0, maxContacts = 0;
    let prevIds = -1, prevContacts = 0;
    for (let i = 0; i < 300; i++) {
      plain.step(i);
      fast.step(i);
      const a = snapshot(plain), b = snapshot(fast);
      expect(b.length, `step ${i}: snapshot length`).toBe(a.length);
      let diff = -1;
      for (let k = 0; k < a.length; k++) if (!Object.is(a[k], b[k])) {
        diff = k;
        break;
      }
      expect(diff, `step ${i}: first difference at ${diff} (${a[diff]} vs ${b[diff]})`).toBe(-1);
      // Ids handed out: each new proxy and each reinsertion's parent takes one.
      const ids = (plain.world as unknown as Internals).m_broadPhase.m_tree.m_lastProxyId;
      if (prevIds >= 0) escapes += ids - prevIds;
      prevIds = ids;
      const contacts = plain.world.getContactCount();
      if (contacts > prevContacts) created += contacts - prevContacts;
      else ended += prevContacts - contacts;
      prevContacts = contacts;
      maxContacts = Math.max(maxContacts, contacts);
    }
    // The run exercised what it is meant to: many reinsertions, contacts coming and going.
    expect(escapes).toBeGreaterThan(1000);
    expect(created).toBeGreaterThan(50);
    expect(ended).toBeGreaterThan(20);
    expect(maxContacts).toBeGreaterThan(10);
    // Our index holds the leaves only (planck's also the internal nodes).
    expect(leafCount(fast)).toBe(plain.fixtures.filter((f) => (f as unknown as { m_proxyCount: number }).m_proxyCount > 0).length);
  });

  it('answers planck queries and ray casts on its tree as planck does', () => {
    const plain = build(false), fast = build(true);
    for (let i = 0; i < 60; i++) {
      plain.step(i);
      fast.step(i);
    }
    const hits = (s: Scene): number[] => {
      const out: number[] = [];
      s.world.queryAABB({ lowerBound: Vec2(-3, 0), upperBound: Vec2(3, 6) } as never, (f) => {
        out.push(s.fixtures.indexOf(f));
        return true;
      });
      s.world.rayCast(Vec2(-6, 2), Vec2(6, 7), (f, _p, _n, fraction) => {
        out.push(s.fixtures.indexOf(f), fraction);
        return -1;
      });
      return out;
    };
    const a = hits(plain), b = hits(fast);
    expect(a.length).toBeGreaterThan(4);
    expect(b).toEqual(a);
  });
});
