/**
 * planck's broad phase (BroadPhase + DynamicTree, the dynamic AABB tree of Box2D, after
 * Nathanael Presson's btDbvt, as planck.js, MIT, ports it) redone in scalar code per world, with
 * planck's results to the last bit: the same tree (nodes, links, heights, AABBs, ids), the same
 * move buffer, the same pairs in the same order. Checked against planck's own code in
 * tests/physics/planck-broadphase.test.ts.
 *
 * What it saves, per substep, for every moving body (World.step's `synchronizeFixtures`):
 *
 * - planck sweeps each fixture's AABB through two shape.computeAABB calls into scratch AABBs,
 *   AABB.combine, subVec2 for the displacement and BroadPhase.moveProxy → DynamicTree.moveProxy,
 *   which looks the leaf up in `m_nodes` (a dictionary: ids only grow) and tests containment in
 *   the leaf's fat AABB. Here the same arithmetic runs on locals (Box2D's
 *   b2Fixture::Synchronize), the leaf is held by the fixture proxy, and the start-of-sweep
 *   rotation comes from the sines planck-trig.ts kept at the end of the previous substep.
 * - when a proxy escapes its fat AABB (rain: ~12 of ~80 per substep), planck removes and
 *   reinserts the leaf: every insertion allocates a new parent node (a pooled TreeNode whose
 *   pool shifts from the front of an array) and indexes it in `m_nodes`, every removal frees one
 *   and deletes it there; the dictionary rehashes as ids grow. Here insertLeaf / removeLeaf /
 *   balance (Box2D's surface-area heuristic descent and AVL-like rotations, operation for
 *   operation in planck's order) recycle internal nodes through a per-tree free list and do not
 *   index them: only leaves (proxies) are in `m_nodes`, the only ids anything looks up. Internal
 *   nodes still take `++m_lastProxyId` exactly when planck's would, so every proxy id (which
 *   orders the pairs below) is planck's.
 * - findNewContacts: planck's updatePairs queries the tree for each buffered proxy through
 *   closures (the query's stack array from a pool, emptied with `length = 0` and regrown each
 *   query), looks both proxies up in `m_nodes` per overlapping leaf and calls createContact,
 *   which walks a contact list before rejecting pairs whose filters or body types never collide
 *   (rain's drops touch only the umbrella, never each other). Here the query walks a kept stack
 *   in planck's order (child2 first) and pairs that createContact would reject without any side
 *   effect (the same body, both bodies non-dynamic, Fixture.shouldCollide false) are skipped;
 *   every other pair goes to the world's createContact with planck's arguments, in planck's order.
 *
 * BroadPhase.testOverlap (each contact, each substep, in World.updateContacts) reads the two fat
 * AABBs from the index directly.
 *
 * Worlds keep planck's own code for anything else: edge and chain fixtures go through planck's
 * Fixture.synchronize (with this file's tree underneath), and a world without the install keeps
 * planck's broad phase entirely. Non-finite positions flow exactly as in planck (the engine's
 * guard resets bodies that go non-finite); nothing here makes a NaN or Infinity of its own.
 */
import { Body, Settings, TreeNode, type World } from 'planck';
import type { TrigBody } from './planck-trig';
import type { ShapeState, SweepState, V, XF } from './planck-internals';

interface AABBState {
  lowerBound: V;
  upperBound: V;
}
interface NodeState {
  aabb: AABBState;
  userData: ProxyState | null;
  parent: NodeState | null;
  child1: NodeState | null;
  child2: NodeState | null;
  height: number;
  id: number;
}
interface ProxyState {
  aabb: AABBState;
  fixture: FixtureState;
  childIndex: number;
  proxyId: number;
  /** The proxy's leaf (set by createProxy below; checked against proxyId before use). */
  sm_node?: NodeState;
}
interface FixtureState {
  m_body: BodyState;
  m_shape: ShapeState;
  m_next: FixtureState | null;
  m_proxies: ProxyState[];
  m_proxyCount: number;
  m_filterGroupIndex: number;
  m_filterCategoryBits: number;
  m_filterMaskBits: number;
  synchronize(broadPhase: unknown, xf1: unknown, xf2: unknown): void;
}
interface BodyState {
  m_type: string;
  m_world: WorldState;
  m_fixtureList: FixtureState | null;
  m_sweep: SweepState;
  m_xf: XF;
}
interface TreeState {
  m_root: NodeState | null;
  m_nodes: Record<number, NodeState>;
  m_lastProxyId: number;
  /** Set on installed trees: their free internal nodes. */
  sm_free?: NodeState[];
  allocateNode(): NodeState;
  freeNode(node: NodeState): void;
  createProxy(aabb: AABBState, userData: ProxyState): number;
  destroyProxy(id: number): void;
  moveProxy(id: number, aabb: AABBState, d: V): boolean;
  insertLeaf(leaf: NodeState): void;
  removeLeaf(leaf: NodeState): void;
  balance(node: NodeState): NodeState;
}
interface BroadPhaseState {
  m_tree: TreeState;
  m_moveBuffer: (number | null)[];
  bufferMove(id: number): void;
  testOverlap(idA: number, idB: number): boolean;
}
interface WorldState {
  m_broadPhase: BroadPhaseState;
  findNewContacts(): void;
  createContact(a: ProxyState, b: ProxyState): void;
}

// ---------------------------------------------------------------------------------------------
// The tree (DynamicTree's insertLeaf, removeLeaf, balance, moveProxy, createProxy, destroyProxy)

/** An internal node from the tree's free list (or new), with the id planck's allocateNode gives. */
function allocInternal(tree: TreeState): NodeState {
  const free = tree.sm_free!;
  const node = free.length > 0 ? free.pop()! : (new TreeNode() as unknown as NodeState);
  node.id = ++tree.m_lastProxyId;
  return node;
}

/** Back to the free list, cleared as planck's node pool clears it. */
function release(tree: TreeState, node: NodeState): void {
  node.userData = null;
  node.parent = null;
  node.child1 = null;
  node.child2 = null;
  node.height = -1;
  node.id = -1;
  tree.sm_free!.push(node);
}

/** out := the union of a and b (AABB.combine(a, b): min of the lower bounds, max of the upper). */
function combine(out: AABBState, a: AABBState, b: AABBState): void {
  const lx = Math.min(a.lowerBound.x, b.lowerBound.x);
  const ly = Math.min(a.lowerBound.y, b.lowerBound.y);
  const ux = Math.max(b.upperBound.x, a.upperBound.x);
  const uy = Math.max(b.upperBound.y, a.upperBound.y);
  out.lowerBound.x = lx;
  out.lowerBound.y = ly;
  out.upperBound.x = ux;
  out.upperBound.y = uy;
}

/**
 * Box2D's InsertLeaf: descend from the root towards the child whose enlargement costs less
 * (perimeter heuristic), stop where making a new parent here is cheaper, splice a new parent in
 * and refit (with rotations) up to the root. The perimeters are written out inline, in planck's
 * evaluation order: a double returned by a helper V8 does not inline would be boxed.
 */
function insertLeaf(tree: TreeState, leaf: NodeState): void {
  if (tree.m_root === null) {
    tree.m_root = leaf;
    leaf.parent = null;
    return;
  }
  const la = leaf.aabb;
  const llx = la.lowerBound.x, lly = la.lowerBound.y, lux = la.upperBound.x, luy = la.upperBound.y;
  let index = tree.m_root;
  while (index.child1 !== null) {
    const child1 = index.child1, child2 = index.child2!;
    const ia = index.aabb;
    const area = 2 * (ia.upperBound.x - ia.lowerBound.x + ia.upperBound.y - ia.lowerBound.y);
    const combinedArea =
      2 * (Math.max(ia.upperBound.x, lux) - Math.min(ia.lowerBound.x, llx) + Math.max(ia.upperBound.y, luy) - Math.min(ia.lowerBound.y, lly));
    const cost = 2 * combinedArea;
    const inheritanceCost = 2 * (combinedArea - area);
    const a1 = child1.aabb;
    let cost1 =
      2 * (Math.max(lux, a1.upperBound.x) - Math.min(llx, a1.lowerBound.x) + Math.max(luy, a1.upperBound.y) - Math.min(lly, a1.lowerBound.y)) +
      inheritanceCost;
    if (child1.child1 !== null) cost1 -= 2 * (a1.upperBound.x - a1.lowerBound.x + a1.upperBound.y - a1.lowerBound.y);
    const a2 = child2.aabb;
    let cost2 =
      2 * (Math.max(lux, a2.upperBound.x) - Math.min(llx, a2.lowerBound.x) + Math.max(luy, a2.upperBound.y) - Math.min(lly, a2.lowerBound.y)) +
      inheritanceCost;
    if (child2.child1 !== null) cost2 -= 2 * (a2.upperBound.x - a2.lowerBound.x + a2.upperBound.y - a2.lowerBound.y);
    if (cost < cost1 && cost < cost2) break;
    index = cost1 < cost2 ? child1 : child2;
  }
  const sibling = index;
  const oldParent = sibling.parent;
  const newParent = allocInternal(tree);
  newParent.parent = oldParent;
  newParent.userData = null;
  combine(newParent.aabb, la, sibling.aabb);
  newParent.height = sibling.height + 1;
  if (oldParent !== null) {
    if (oldParent.child1 === sibling) oldParent.child1 = newParent;
    else oldParent.child2 = newParent;
  } else {
    tree.m_root = newParent;
  }
  newParent.child1 = sibling;
  newParent.child2 = leaf;
  sibling.parent = newParent;
  leaf.parent = newParent;
  refit(tree, leaf.parent, true);
}

/** From `index` up to the root: rotate where unbalanced, then the height and the AABB of the children. */
function refit(tree: TreeState, from: NodeState | null, heightFirst: boolean): void {
  let index = from;
  while (index !== null) {
    index = balance(tree, index);
    const child1 = index.child1!, child2 = index.child2!;
    // (planck sets the height before the AABB when inserting and after it when removing; the
    // two are independent, the order is kept only to read like planck.)
    if (heightFirst) {
      index.height = 1 + Math.max(child1.height, child2.height);
      combine(index.aabb, child1.aabb, child2.aabb);
    } else {
      combine(index.aabb, child1.aabb, child2.aabb);
      index.height = 1 + Math.max(child1.height, child2.height);
    }
    index = index.parent;
  }
}

/** Box2D's RemoveLeaf: the leaf's sibling takes its parent's place, the parent is freed, refit upwards. */
function removeLeaf(tree: TreeState, leaf: NodeState): void {
  if (leaf === tree.m_root) {
    tree.m_root = null;
    return;
  }
  const parent = leaf.parent!;
  const grandParent = parent.parent;
  const sibling = parent.child1 === leaf ? parent.child2! : parent.child1!;
  if (grandParent !== null) {
    if (grandParent.child1 === parent) grandParent.child1 = sibling;
    else grandParent.child2 = sibling;
    sibling.parent = grandParent;
    release(tree, parent);
    refit(tree, grandParent, false);
  } else {
    tree.m_root = sibling;
    sibling.parent = null;
    release(tree, parent);
  }
}

/**
 * Box2D's Balance: if A's subtrees differ in height by more than one, the taller child rises to
 * A's place. Returns the subtree's new root.
 */
function balance(tree: TreeState, A: NodeState): NodeState {
  if (A.child1 === null || A.height < 2) return A;
  const B = A.child1, C = A.child2!;
  const bal = C.height - B.height;
  if (bal > 1) return rotateUp(tree, A, C, B, true);
  if (bal < -1) return rotateUp(tree, A, B, C, false);
  return A;
}

/**
 * One rotation of Balance: X (A's child2 when `right`, else child1) takes A's place with A as its
 * child1; of X's children the taller stays as X's child2, the other goes to A in X's old slot
 * beside `keep` (A's other child). planck writes the two mirror cases out; the steps, their
 * order and the tie rule (the taller is child1 only when strictly taller) are its.
 */
function rotateUp(tree: TreeState, A: NodeState, X: NodeState, keep: NodeState, right: boolean): NodeState {
  const P = X.child1!, Q = X.child2!;
  X.child1 = A;
  X.parent = A.parent;
  A.parent = X;
  if (X.parent !== null) {
    if (X.parent.child1 === A) X.parent.child1 = X;
    else X.parent.child2 = X;
  } else {
    tree.m_root = X;
  }
  const tall = P.height > Q.height ? P : Q;
  const short = tall === P ? Q : P;
  X.child2 = tall;
  if (right) A.child2 = short;
  else A.child1 = short;
  short.parent = A;
  combine(A.aabb, keep.aabb, short.aabb);
  combine(X.aabb, A.aabb, tall.aabb);
  A.height = 1 + Math.max(keep.height, short.height);
  X.height = 1 + Math.max(A.height, tall.height);
  return X;
}

/** fat := aabb grown by aabbExtension on every side (AABB.set, then AABB.extend). */
function fatten(fat: AABBState, aabb: AABBState): void {
  const ext = Settings.aabbExtension * Settings.lengthUnitsPerMeter;
  fat.lowerBound.x = aabb.lowerBound.x - ext;
  fat.lowerBound.y = aabb.lowerBound.y - ext;
  fat.upperBound.x = aabb.upperBound.x + ext;
  fat.upperBound.y = aabb.upperBound.y + ext;
}

/**
 * The escape branch of DynamicTree.moveProxy (the caller has found `aabb` outside the leaf's fat
 * AABB): out of the tree, fattened by aabbExtension and stretched by aabbMultiplier times the
 * displacement (dx, dy, read from D) in its direction, back in.
 */
function reinsert(tree: TreeState, leaf: NodeState, aabb: AABBState): void {
  removeLeaf(tree, leaf);
  const fat = leaf.aabb;
  fatten(fat, aabb);
  const mult = Settings.aabbMultiplier;
  const dx = D[0], dy = D[1];
  if (dx < 0) fat.lowerBound.x += dx * mult;
  else fat.upperBound.x += dx * mult;
  if (dy < 0) fat.lowerBound.y += dy * mult;
  else fat.upperBound.y += dy * mult;
  insertLeaf(tree, leaf);
}

/** Whether `aabb` lies inside node's fat AABB (AABB.contains, bounds inclusive). */
function contains(node: NodeState, aabb: AABBState): boolean {
  const f = node.aabb;
  return (
    f.lowerBound.x <= aabb.lowerBound.x && f.lowerBound.y <= aabb.lowerBound.y && aabb.upperBound.x <= f.upperBound.x && aabb.upperBound.y <= f.upperBound.y
  );
}

/** A proxy's leaf: the one kept on it, or planck's index. */
function leafOf(tree: TreeState, proxy: ProxyState): NodeState {
  const node = proxy.sm_node;
  if (node !== undefined && node.id === proxy.proxyId) return node;
  return tree.m_nodes[proxy.proxyId];
}

/** Replaces the tree's node management with the code above (on this tree object only). */
function installTree(tree: TreeState): void {
  tree.sm_free = [];
  tree.allocateNode = function (): NodeState {
    return allocInternal(tree);
  };
  tree.freeNode = function (node: NodeState): void {
    if (node.child1 === null && tree.m_nodes[node.id] === node) delete tree.m_nodes[node.id];
    release(tree, node);
  };
  tree.insertLeaf = function (leaf: NodeState): void {
    insertLeaf(tree, leaf);
  };
  tree.removeLeaf = function (leaf: NodeState): void {
    removeLeaf(tree, leaf);
  };
  tree.balance = function (node: NodeState): NodeState {
    return balance(tree, node);
  };
  tree.createProxy = function (aabb: AABBState, userData: ProxyState): number {
    // planck's createProxy: a leaf (the one kind of node `m_nodes` indexes), the given AABB
    // fattened by aabbExtension, into the tree.
    const node = allocInternal(tree);
    tree.m_nodes[node.id] = node;
    fatten(node.aabb, aabb);
    node.userData = userData;
    node.height = 0;
    if (typeof userData === 'object' && userData !== null) userData.sm_node = node;
    insertLeaf(tree, node);
    return node.id;
  };
  tree.destroyProxy = function (id: number): void {
    const node = tree.m_nodes[id];
    removeLeaf(tree, node);
    delete tree.m_nodes[id];
    release(tree, node);
  };
  tree.moveProxy = function (id: number, aabb: AABBState, d: V): boolean {
    const node = tree.m_nodes[id];
    if (contains(node, aabb)) return false;
    D[0] = d.x;
    D[1] = d.y;
    reinsert(tree, node, aabb);
    return true;
  };
}

// ---------------------------------------------------------------------------------------------
// synchronizeFixtures (Body.synchronizeFixtures → Fixture.synchronize → BroadPhase.moveProxy)

/**
 * Scratch: the start-of-sweep transform (cos, sin, x, y) at Q1, the end transform at Q2, the
 * displacement at D. Doubles live here, not in arguments or returns (those box).
 */
const D = new Float64Array(2);
const X = new Float64Array(8);
const C1 = 0, S1 = 1, X1 = 2, Y1 = 3, C2 = 4, S2 = 5, X2 = 6, Y2 = 7;
/** The start transform as an object, for planck's own Fixture.synchronize (edge, chain). */
const xf1: XF = { p: { x: 0, y: 0 }, q: { c: 1, s: 0 } };

/** cos and sin of sweepRotation's angle. */
export const ROT = new Float64Array(2);

/**
 * cos and sin of the angle of planck's Sweep.getTransform(xf, beta) for beta = `which` (0 or 1):
 * (1 - 0)·a0 + 0·a or (1 - 1)·a0 + 1·a, into ROT. ±0 has sine ±0 and cosine 1 (exactly, by the
 * spec); other angles are looked up in the body's planck-trig slots (the island solver looked
 * up each body's end angle last, which is also the next substep's start angle) and computed when
 * not there. The slots are read, never written. The angle is read here, not passed: a double
 * argument is boxed whenever V8 does not inline the call.
 */
export function sweepRotation(body: object, which: number): void {
  const sw = (body as BodyState).m_sweep;
  const angle = which === 0 ? (1 - 0) * sw.a0 + 0 * sw.a : (1 - 1) * sw.a0 + 1 * sw.a;
  if (angle === 0) {
    ROT[0] = 1;
    ROT[1] = angle;
    return;
  }
  const t = body as TrigBody;
  if (angle === t.sm_k0) {
    ROT[0] = t.sm_c0;
    ROT[1] = t.sm_s0;
  } else if (angle === t.sm_k1) {
    ROT[0] = t.sm_c1;
    ROT[1] = t.sm_s1;
  } else {
    ROT[0] = Math.cos(angle);
    ROT[1] = Math.sin(angle);
  }
}

/**
 * Sweep.getTransform(xf, 0) into X[C1..Y1]: sweepRotation's start angle, and the origin
 * (1 - 0)·c0 + 0·c less the rotated local centre, in planck's arithmetic.
 */
function startTransform(body: BodyState): void {
  sweepRotation(body, 0);
  const c = ROT[0], s = ROT[1];
  const sw = body.m_sweep;
  const lc = sw.localCenter;
  let x = (1 - 0) * sw.c0.x + 0 * sw.c.x;
  let y = (1 - 0) * sw.c0.y + 0 * sw.c.y;
  x -= c * lc.x - s * lc.y;
  y -= s * lc.x + c * lc.y;
  X[C1] = c;
  X[S1] = s;
  X[X1] = x;
  X[Y1] = y;
}

/**
 * Fixture.synchronize for a circle or polygon fixture (one child): the shape's AABB at both
 * transforms, their union into the proxy's AABB, then DynamicTree.moveProxy's containment test
 * and, when the proxy escapes, its reinsertion and BroadPhase.bufferMove.
 */
function synchronizeFixture(bp: BroadPhaseState, f: FixtureState): void {
  const shape = f.m_shape;
  const c1 = X[C1], s1 = X[S1], x1 = X[X1], y1 = X[Y1];
  const c2 = X[C2], s2 = X[S2], x2 = X[X2], y2 = X[Y2];
  const r = shape.m_radius;
  let lx: number, ly: number, ux: number, uy: number;
  if (shape.m_type === 'circle') {
    // CircleShape.computeAABB at both transforms, then AABB.combine.
    const p = shape.m_p;
    const ax = c1 * p.x - s1 * p.y + x1, ay = s1 * p.x + c1 * p.y + y1;
    const bx = c2 * p.x - s2 * p.y + x2, by = s2 * p.x + c2 * p.y + y2;
    lx = Math.min(ax - r, bx - r);
    ly = Math.min(ay - r, by - r);
    ux = Math.max(bx + r, ax + r);
    uy = Math.max(by + r, ay + r);
  } else {
    // PolygonShape.computeAABB at both transforms, then AABB.combine.
    const vs = shape.m_vertices, n = shape.m_count;
    let aMinX = Infinity, aMinY = Infinity, aMaxX = -Infinity, aMaxY = -Infinity;
    let bMinX = Infinity, bMinY = Infinity, bMaxX = -Infinity, bMaxY = -Infinity;
    for (let i = 0; i < n; ++i) {
      const v = vs[i];
      const ax = c1 * v.x - s1 * v.y + x1, ay = s1 * v.x + c1 * v.y + y1;
      aMinX = Math.min(aMinX, ax);
      aMaxX = Math.max(aMaxX, ax);
      aMinY = Math.min(aMinY, ay);
      aMaxY = Math.max(aMaxY, ay);
      const bx = c2 * v.x - s2 * v.y + x2, by = s2 * v.x + c2 * v.y + y2;
      bMinX = Math.min(bMinX, bx);
      bMaxX = Math.max(bMaxX, bx);
      bMinY = Math.min(bMinY, by);
      bMaxY = Math.max(bMaxY, by);
    }
    lx = Math.min(aMinX - r, bMinX - r);
    ly = Math.min(aMinY - r, bMinY - r);
    ux = Math.max(bMaxX + r, aMaxX + r);
    uy = Math.max(bMaxY + r, aMaxY + r);
  }
  const tree = bp.m_tree;
  // One child (circle, polygon): m_proxyCount is 1, or 0 on an inactive body.
  for (let i = 0; i < f.m_proxyCount; ++i) {
    const proxy = f.m_proxies[i];
    const aabb = proxy.aabb;
    aabb.lowerBound.x = lx;
    aabb.lowerBound.y = ly;
    aabb.upperBound.x = ux;
    aabb.upperBound.y = uy;
    const node = leafOf(tree, proxy);
    const fat = node.aabb;
    if (fat.lowerBound.x <= lx && fat.lowerBound.y <= ly && ux <= fat.upperBound.x && uy <= fat.upperBound.y) continue;
    D[0] = x2 - x1;
    D[1] = y2 - y1;
    reinsert(tree, node, aabb);
    bp.bufferMove(proxy.proxyId);
  }
}

/** Body.synchronizeFixtures on an installed world. */
function synchronizeBody(body: BodyState, bp: BroadPhaseState): void {
  startTransform(body);
  const xf = body.m_xf;
  X[C2] = xf.q.c;
  X[S2] = xf.q.s;
  X[X2] = xf.p.x;
  X[Y2] = xf.p.y;
  for (let f = body.m_fixtureList; f; f = f.m_next) {
    const type = f.m_shape.m_type;
    if (type === 'circle' || type === 'polygon') {
      synchronizeFixture(bp, f);
    } else {
      // Edge and chain shapes: planck's Fixture.synchronize (its moveProxy is the tree's above).
      xf1.q.c = X[C1];
      xf1.q.s = X[S1];
      xf1.p.x = X[X1];
      xf1.p.y = X[Y1];
      f.synchronize(bp, xf1, xf);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// findNewContacts (BroadPhase.updatePairs → DynamicTree.query → World.createContact)

/** The query stack, kept between queries (grows to the tree's depth, never shrinks). */
const STACK: (NodeState | null)[] = [];

/**
 * Whether World.createContact would return at once, without touching anything, for the pair:
 * the same body, both bodies non-dynamic (Body.shouldCollide's first test) or the fixtures'
 * filters (Fixture.shouldCollide, symmetric) keep them apart.
 */
function neverPaired(pa: ProxyState, pb: ProxyState): boolean {
  const fa = pa.fixture, fb = pb.fixture;
  const ba = fa.m_body, bb = fb.m_body;
  if (ba === bb) return true;
  if (ba.m_type !== 'dynamic' && bb.m_type !== 'dynamic') return true;
  if (fa.m_filterGroupIndex === fb.m_filterGroupIndex && fa.m_filterGroupIndex !== 0) return !(fa.m_filterGroupIndex > 0);
  return (fa.m_filterMaskBits & fb.m_filterCategoryBits) === 0 || (fa.m_filterCategoryBits & fb.m_filterMaskBits) === 0;
}

/**
 * DynamicTree.query of the leaf's fat AABB with BroadPhase's query callback: depth first from
 * the root, child2 before child1 (planck pushes child1 then child2 and pops), every overlapping
 * leaf but the query's own paired as (lower id, higher id).
 */
function queryPairs(world: WorldState, tree: TreeState, qid: number): void {
  const q = tree.m_nodes[qid];
  const qa = q.aabb;
  const qlx = qa.lowerBound.x, qly = qa.lowerBound.y, qux = qa.upperBound.x, quy = qa.upperBound.y;
  const pq = q.userData!;
  let top = 0;
  STACK[top++] = tree.m_root;
  while (top > 0) {
    const node = STACK[--top];
    if (node === null) continue;
    const a = node.aabb;
    // AABB.testOverlap(node.aabb, query)
    if (qlx - a.upperBound.x > 0 || qly - a.upperBound.y > 0 || a.lowerBound.x - qux > 0 || a.lowerBound.y - quy > 0) continue;
    if (node.child1 === null) {
      if (node.id === qid) continue;
      const pn = node.userData!;
      if (neverPaired(pq, pn)) continue;
      if (node.id < qid) world.createContact(pn, pq);
      else world.createContact(pq, pn);
    } else {
      STACK[top++] = node.child1;
      STACK[top++] = node.child2;
    }
  }
}

/** World.findNewContacts: BroadPhase.updatePairs, the move buffer popped from its end. */
function findNewContacts(world: WorldState): void {
  const bp = world.m_broadPhase;
  const tree = bp.m_tree, buffer = bp.m_moveBuffer;
  while (buffer.length > 0) {
    const id = buffer.pop()!;
    if (id === null) continue;
    queryPairs(world, tree, id);
  }
}

// ---------------------------------------------------------------------------------------------
// Installing

/**
 * Once per module: Body.synchronizeFixtures takes the path above on installed worlds (their
 * tree has the free list) and planck's elsewhere. Bodies without fixtures (rig handles,
 * references) skip it everywhere: planck only computes their start transform into a scratch
 * transform nothing else reads.
 */
let bodyHook = false;
function hookBodies(): void {
  if (bodyHook) return;
  bodyHook = true;
  const proto = Body.prototype as unknown as { synchronizeFixtures: (this: BodyState) => void };
  const planckSync = proto.synchronizeFixtures;
  if (typeof planckSync !== 'function') return;
  proto.synchronizeFixtures = function (this: BodyState): void {
    if (this.m_fixtureList === null) return;
    const bp = this.m_world.m_broadPhase;
    if (bp.m_tree.sm_free !== undefined) synchronizeBody(this, bp);
    else planckSync.call(this);
  };
}

/**
 * Installs the broad phase above on a world (before it has fixtures). Does nothing if planck's
 * internals are not as expected, or if the world already has proxies.
 */
export function installBroadPhase(w: World): void {
  const world = w as unknown as WorldState;
  const bp = world.m_broadPhase;
  const tree = bp?.m_tree;
  if (!tree || tree.m_root !== null || !Array.isArray(bp.m_moveBuffer) || typeof tree.m_nodes !== 'object' || typeof world.createContact !== 'function') return;
  if (typeof TreeNode !== 'function' || typeof (Body.prototype as unknown as Record<string, unknown>).synchronizeFixtures !== 'function') return;
  installTree(tree);
  hookBodies();
  // BroadPhase.testOverlap (World.updateContacts, every contact every substep): the two fat
  // AABBs straight from the index (planck: two getFatAABB calls), then AABB.testOverlap.
  bp.testOverlap = function (idA: number, idB: number): boolean {
    const a = tree.m_nodes[idA].aabb, b = tree.m_nodes[idB].aabb;
    return !(
      b.lowerBound.x - a.upperBound.x > 0 ||
      b.lowerBound.y - a.upperBound.y > 0 ||
      a.lowerBound.x - b.upperBound.x > 0 ||
      a.lowerBound.y - b.upperBound.y > 0
    );
  };
  world.findNewContacts = function (): void {
    findNewContacts(world);
  };
}
