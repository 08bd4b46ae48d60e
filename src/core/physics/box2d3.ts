/**
 * Box2D v3 backend via box2d3-wasm (float32, soft-step solver with native substepping).
 * Zero-length and angular springs are b2MotorJoint springs, rest-length springs are
 * b2DistanceJoint springs, pivots b2RevoluteJoint, prismatic springs b2PrismaticJoint with
 * enableSpring; kinematic bodies use b2Body_SetTargetTransform. step(dt, n) is one
 * b2World_Step(dt, n).
 *
 * The JS/WASM boundary is the cost here, not Box2D: every getter of the binding returning a
 * vector allocates a C++ copy and a JS handle that must be deleted (~4 µs), and every b2BodyId
 * argument is marshalled field by field (~1 µs). So state is read in one batch per step, straight
 * from the WASM heap through typed-array views: every awake body's move event (b2BodyMoveEvent,
 * Box2D's public types.h: all our non-static bodies, sleep is off) for its transform, and the
 * awake solver set's body states beside them for its velocity (Box2D's internal layout, found
 * once per world and checked every step against the move events). Each body keeps that state
 * until the next step, and a write or a creation sets it to what Box2D stores, so getPosition,
 * getAngle, getVelocity and the batched reads make no binding call. Scratch vectors and
 * transforms passed to setters are written into the heap directly, and joint parameters are only
 * sent when they change. The layout is probed once per module against the getters; where it does
 * not match, reads fall back to the getters. The per-frame calls themselves (setters, step, body
 * creation) go through embind's invokers without embind's per-call garbage, and Box2D's profiling
 * clock is replaced at instantiation (box2d3-direct.ts), so the setters and the step allocate
 * nothing on the JS heap here.
 *
 * Loading: the module is created once per page/worker/process (cached). In Node the package
 * finds its .wasm next to its .mjs; in a Vite build `new URL('Box2D.deluxe.wasm',
 * import.meta.url)` in the package is rewritten to the emitted asset. Pass
 * WorldOptions.box2d3.locateFile / wasmBinary when the file lives elsewhere. The default build
 * ("deluxe") needs SharedArrayBuffer, i.e. cross-origin isolation in browsers (the app's Vite
 * config sends COOP/COEP); elsewhere pass box2d3.factory (e.g. the compat build).
 */
import Box2DFactory from 'box2d3-wasm';
import { HeapView, ptrOf, rawCallsFrom, withLoadHooks, type LoadCapture, type RawCalls, type RawName } from './box2d3-direct';
import { wrapAngle } from './soft';
import type { NormalizedBody, NormalizedFilter } from './validate';
import { DEFAULT_POINT_RADIUS_PX, WorldBase, type BodyRecBase, type JointRecBase, type NormalizedSpring } from './worldBase';
import type { Box2D3LoadOptions, BodyId, JointId, PivotDef, PrismaticDef, Vec2, WorldOptions } from './types';

export type Box2DModule = Awaited<ReturnType<typeof Box2DFactory>>;
type B2BodyId = ReturnType<Box2DModule['b2CreateBody']>;
type B2JointId = ReturnType<Box2DModule['b2CreateMotorJoint']>;
type B2ShapeId = ReturnType<Box2DModule['b2CreateCircleShape']>;
type B2WorldId = ReturnType<Box2DModule['b2CreateWorld']>;
type B2Vec2 = InstanceType<Box2DModule['b2Vec2']>;
type B2Rot = ReturnType<Box2DModule['b2MakeRot']>;
type B2Transform = InstanceType<Box2DModule['b2Transform']>;
type B2JointDefBase = InstanceType<Box2DModule['b2JointDef']>;
type B2BodyDef = ReturnType<Box2DModule['b2DefaultBodyDef']>;
type B2ShapeDef = ReturnType<Box2DModule['b2DefaultShapeDef']>;
type B2Circle = InstanceType<Box2DModule['b2Circle']>;
type B2MassData = ReturnType<Box2DModule['b2Body_GetMassData']>;

/**
 * Word offsets in b2BodyDef (Box2D's public types.h, wasm32): type, position (x, y), rotation
 * (c, s), linearVelocity (x, y), angularVelocity; in b2MassData: mass, center (x, y),
 * rotationalInertia. Checked once per module against the binding's property setters.
 */
const BD_POS = 1, BD_ROT = 3, BD_VEL = 5, BD_W = 7;
const MD_MASS = 0, MD_CX = 1, MD_CY = 2, MD_I = 3;

/** The values last written into a world's reused body and shape defs and circle, so unchanged ones are not sent again. */
interface DefValues {
  type: unknown;
  linearDamping: number;
  angularDamping: number;
  gravityScale: number;
  bullet: boolean | null;
  lockRotation: boolean | null;
  density: number;
  friction: number;
  restitution: number;
  category: number;
  mask: number;
  group: number;
  radius: number;
  cx: number;
  cy: number;
}

const sameValue = Object.is;

/** A force/torque limit that never binds. */
const HUGE = 1e30;
/**
 * Stand-in for "spring off". Box2D warm-starts a spring's stored impulse even when its hertz is
 * 0 (then never solves it again), so a spring switched off in place would keep pushing. A tiny
 * hertz instead cancels the stored impulse on the next solve and then exerts ~1e-17 of the force.
 */
const OFF_HZ = 1e-9;
const hzOf = (hz: number): number => (hz > 0 ? hz : OFF_HZ);

let cached: Promise<Box2DModule> | null = null;
/** What the load hooks saw of each module loaded here (box2d3-direct.ts). */
const captures = new WeakMap<Box2DModule, LoadCapture>();

/**
 * Load (once) the Box2D v3 WASM module. Later calls return the first module whatever the options.
 * The module is instantiated with Box2D's profiling clock made allocation-free (box2d3-direct.ts).
 */
export function loadBox2D3(options: Box2D3LoadOptions = {}): Promise<Box2DModule> {
  if (!cached) {
    const moduleOptions: Record<string, unknown> = { pthreadCount: 0 };
    if (options.locateFile) moduleOptions.locateFile = options.locateFile;
    if (options.wasmBinary) moduleOptions.wasmBinary = options.wasmBinary;
    const factory = options.factory ?? (Box2DFactory as unknown as (o: Record<string, unknown>) => Promise<unknown>);
    cached = withLoadHooks(() => factory(moduleOptions) as Promise<Box2DModule>).then(
      ({ module, capture }) => {
        if (capture) captures.set(module, capture);
        return module;
      },
      (err: unknown) => {
        cached = null; // allow a retry with other options
        throw err instanceof Error ? err : new Error(`physics: box2d3-wasm failed to load: ${String(err)}`);
      },
    );
  }
  return cached;
}

/** How this module was instantiated: the monotonic clock replaced ('wasm', 'js') or not (null); raw calls in use. */
export function box2d3LoadInfo(B: Box2DModule): { clock: 'wasm' | 'js' | null; raw: boolean } {
  return { clock: captures.get(B)?.clock ?? null, raw: rawFor(B) !== null };
}

/** The per-frame binding calls the world makes, either the binding's own or RawCalls. */
type HotCalls = Pick<Box2DModule, Exclude<RawName, 'b2Body_GetMassData'>>;

// ---------------------------------------------------------------- the WASM heap

/**
 * b2BodyMoveEvent (Box2D's public types.h) in wasm32, in 4-byte words: userData, transform
 * (p.x, p.y, q.c, q.s), bodyId (index1; world0 and generation as uint16), fellAsleep.
 */
const EV_WORDS = 8;
const EV_PX = 1, EV_PY = 2, EV_QC = 3, EV_QS = 4, EV_INDEX = 5, EV_GEN_U16 = 13;
/**
 * Box2D's internal layout at the binding's commit (physics_world.h, solver_set.h, body.h) in
 * wasm32 words, for velocities: b2World.bodyMoveEvents {data, count} lies 47 words after
 * b2World.solverSets {data, count}; a b2SolverSet is 16 words, the awake set is set 2, its
 * bodySims {data, count} at word 0 and bodyStates at word 3, both parallel to the move events; a
 * b2BodySim is 24 words, transform at 0 and bodyId (index1 - 1) at 22; a b2BodyState is 8 words,
 * linear velocity at 0. Each step checks it (counts, every sim's body and transform against its
 * move event) before taking a value.
 */
const WORLD_MOVES = 47, SET_WORDS = 16, AWAKE_SET = 2, SET_SIMS = 0, SET_STATES = 3, SIM_WORDS = 24, SIM_BODY = 22, STATE_WORDS = 8;

/** Word index of the awake solver set if `w` (word of b2World.solverSets) looks like one, else -1. */
function awakeSet(h: HeapView, w: number): number {
  const ptr = h.i32[w];
  if (!(ptr > 0) || (ptr & 3) !== 0 || !(h.i32[w + 1] > AWAKE_SET)) return -1;
  return (ptr >> 2) + AWAKE_SET * SET_WORDS;
}

/** Does the awake set hold exactly the bodies of the move events at `base` (words), in order and pose? */
function simsMatch(h: HeapView, awake: number, base: number, count: number): boolean {
  const i32 = h.i32;
  if (i32[awake + SET_SIMS + 1] !== count || i32[awake + SET_STATES + 1] !== count) return false;
  const sims = i32[awake + SET_SIMS] >> 2;
  for (let k = 0, e = base, m = sims; k < count; k++, e += EV_WORDS, m += SIM_WORDS) {
    if (i32[m + SIM_BODY] + 1 !== i32[e + EV_INDEX] || i32[m] !== i32[e + EV_PX] || i32[m + 1] !== i32[e + EV_PY] || i32[m + 2] !== i32[e + EV_QC] || i32[m + 3] !== i32[e + EV_QS]) return false;
  }
  return true;
}

/** Finds the world whose `count` move events start at byte address `events`: the word of its solverSets, or 0. */
function findWorld(h: HeapView, events: number, count: number): number {
  const i32 = h.i32;
  for (let i = WORLD_MOVES, n = i32.length - 1; i < n; i++) {
    if (i32[i] !== events || i32[i + 1] !== count) continue;
    const w = i - WORLD_MOVES;
    const awake = awakeSet(h, w);
    if (awake >= 0 && simsMatch(h, awake, events >> 2, count)) return w;
  }
  return 0;
}

/** The step's move events through the binding: out = [word index, count]. */
function bodyEvents(B: Box2DModule, h: HeapView, wid: B2WorldId, out: Int32Array): void {
  const ev = B.b2World_GetBodyEvents(wid);
  const at = ptrOf(ev) >> 2;
  h.sync();
  out[0] = at === 0 ? 0 : h.i32[at] >> 2;
  out[1] = at === 0 ? -1 : h.i32[at + 1];
  ev.delete();
}

/** Heap views per module when its layout passed the probe, null when reads must use the getters. */
const heaps = new WeakMap<Box2DModule, HeapView | null>();

function heapFor(B: Box2DModule): HeapView | null {
  let h = heaps.get(B);
  if (h === undefined) {
    h = new HeapView(B as unknown as { HEAPU8: Uint8Array }, captures.get(B)?.memory ?? null);
    try {
      if (!probeHeap(B, h)) h = null;
    } catch {
      h = null;
    }
    heaps.set(B, h);
  }
  return h;
}

/** Raw calls per module when the load hooks found the binding's invokers and the probe passed, else null. */
const raws = new WeakMap<Box2DModule, RawCalls | null>();

function rawFor(B: Box2DModule): RawCalls | null {
  let r = raws.get(B);
  if (r === undefined) {
    const cap = captures.get(B);
    r = null;
    try {
      const candidate = cap ? rawCallsFrom(B as unknown as Parameters<typeof rawCallsFrom>[0], cap) : null;
      if (candidate && probeRaw(B, candidate)) r = candidate;
    } catch {
      r = null;
    }
    raws.set(B, r);
  }
  return r;
}

/**
 * Checks the raw calls against the binding's: two identical probe worlds, one driven through the
 * binding and one through the raw calls (body, joint and world ids, vectors, transforms, floats
 * and bools), must end in the same state bit for bit, and the raw writes must read back through
 * the binding's getters.
 */
function probeRaw(B: Box2DModule, raw: RawCalls): boolean {
  const v = new B.b2Vec2(0, 0);
  const v2 = new B.b2Vec2(0, 0);
  const q = B.b2MakeRot(0.3);
  const xf = new B.b2Transform();
  const worlds: B2WorldId[] = [];
  try {
    const states: number[][] = [];
    for (const calls of [B as HotCalls, raw as HotCalls]) {
      const wd = B.b2DefaultWorldDef();
      wd.enableSleep = false;
      const wid = B.b2CreateWorld(wd);
      wd.delete();
      worlds.push(wid);
      const ids: B2BodyId[] = [];
      for (let i = 0; i < 3; i++) {
        const bd = B.b2DefaultBodyDef();
        bd.type = i === 0 ? B.b2BodyType.b2_kinematicBody : B.b2BodyType.b2_dynamicBody;
        v.x = i;
        v.y = 0.5 * i;
        bd.position = v;
        bd.enableSleep = false;
        ids.push(B.b2CreateBody(wid, bd));
        bd.delete();
        if (i > 0) {
          const sd = B.b2DefaultShapeDef();
          const c = new B.b2Circle();
          c.radius = 0.25;
          B.b2CreateCircleShape(ids[i], sd, c);
          c.delete();
          sd.delete();
        }
      }
      const jd = B.b2DefaultDistanceJointDef();
      jd.base.bodyIdA = ids[1];
      jd.base.bodyIdB = ids[2];
      jd.length = 1;
      jd.enableSpring = true;
      jd.hertz = 2;
      const jid = B.b2CreateDistanceJoint(wid, jd);
      jd.delete();
      const out: number[] = [];
      for (let f = 0; f < 4; f++) {
        v.x = 0.5 + f;
        v.y = -0.25;
        xf.p = v;
        xf.q = q;
        calls.b2Body_SetTargetTransform(ids[0], xf, 1 / 30);
        calls.b2Body_SetAngularVelocity(ids[0], 0.7);
        v.x = 3;
        v.y = -1 - f;
        v2.x = 1.25;
        v2.y = 0.5;
        calls.b2Body_ApplyForce(ids[1], v, v2, true);
        calls.b2Body_ApplyForceToCenter(ids[2], v2, true);
        calls.b2Body_ApplyTorque(ids[2], 0.125 * f, true);
        calls.b2DistanceJoint_SetLength(jid, 1 + 0.1 * f);
        calls.b2DistanceJoint_SetSpringHertz(jid, 2 + f);
        calls.b2World_Step(wid, 1 / 30, 3);
        if (f === 2) {
          calls.b2Body_SetLinearVelocity(ids[2], v2);
          calls.b2Body_SetTransform(ids[1], v, q);
          const lv = B.b2Body_GetLinearVelocity(ids[2]);
          const ok = lv.x === v2.x && lv.y === v2.y && B.b2DistanceJoint_GetLength(jid) === Math.fround(1.2);
          lv.delete();
          if (!ok) return false;
        }
      }
      for (const id of ids) {
        const p = B.b2Body_GetPosition(id);
        const r = B.b2Body_GetRotation(id);
        out.push(p.x, p.y, r.c, r.s, B.b2Body_GetAngularVelocity(id), calls.b2Body_GetAngularVelocity(id));
        p.delete();
        r.delete();
      }
      states.push(out);
    }
    const [a, b] = states;
    return a.length === b.length && a.every((x, i) => Object.is(x, b[i])) && a.some((x) => x !== 0);
  } finally {
    for (const wid of worlds) B.b2DestroyWorld(wid);
    v.delete();
    v2.delete();
    q.delete();
    xf.delete();
  }
}

/**
 * Checks the raw layout against the binding's own accessors: a scratch vector written through
 * the heap reads back through its properties, and in a probe world every body's move event equals
 * its position and rotation getters, and its state in the world its velocity getters, bit for
 * bit. A mismatch (another binding build) turns velocities (h.states) or the whole heap path off.
 */
function probeHeap(B: Box2DModule, h: HeapView): boolean {
  const v = new B.b2Vec2(0, 0);
  const wd = B.b2DefaultWorldDef();
  wd.enableSleep = false;
  const wid = B.b2CreateWorld(wd);
  wd.delete();
  try {
    const pv = ptrOf(v) >> 2;
    if (pv === 0) return false;
    h.sync();
    h.f32[pv] = 1.25;
    h.f32[pv + 1] = -3.5;
    if (v.x !== 1.25 || v.y !== -3.5) return false;
    const ids: B2BodyId[] = [];
    for (let i = 0; i < 3; i++) {
      const bd = B.b2DefaultBodyDef();
      bd.type = i === 2 ? B.b2BodyType.b2_kinematicBody : B.b2BodyType.b2_dynamicBody;
      v.x = 0.1 + i;
      v.y = -0.7 * i;
      bd.position = v;
      v.x = 3 - i;
      v.y = 1 + 0.5 * i;
      bd.linearVelocity = v;
      bd.angularVelocity = 0.3 + i;
      bd.enableSleep = false;
      ids.push(B.b2CreateBody(wid, bd));
      bd.delete();
    }
    B.b2World_Step(wid, 1 / 60, 2);
    const ev = new Int32Array(2);
    bodyEvents(B, h, wid, ev);
    const [base, count] = ev;
    if (base === 0 || count !== ids.length) return false;
    const w = findWorld(h, base << 2, count);
    const states = w > 0 ? h.i32[awakeSet(h, w) + SET_STATES] >> 2 : 0;
    let statesMatch = w > 0;
    for (let k = 0; k < count; k++) {
      const o = base + k * EV_WORDS;
      const id = ids.find((b) => b.index1 === h.i32[o + EV_INDEX] && b.generation === h.u16[2 * o + EV_GEN_U16]);
      if (!id) return false;
      const p = B.b2Body_GetPosition(id);
      const q = B.b2Body_GetRotation(id);
      const lv = B.b2Body_GetLinearVelocity(id);
      const av = B.b2Body_GetAngularVelocity(id);
      const same = p.x === h.f32[o + EV_PX] && p.y === h.f32[o + EV_PY] && q.c === h.f32[o + EV_QC] && q.s === h.f32[o + EV_QS];
      const st = states + k * STATE_WORDS;
      if (!(lv.x !== 0 && lv.x === h.f32[st] && lv.y === h.f32[st + 1] && av === h.f32[st + 2])) statesMatch = false;
      p.delete();
      q.delete();
      lv.delete();
      if (!same) return false;
    }
    h.states = statesMatch;
    return true;
  } finally {
    B.b2DestroyWorld(wid);
    v.delete();
  }
}

/** Do the binding's b2BodyDef and b2MassData setters write the words BD_* and MD_* name? */
function defLayoutOk(B: Box2DModule, h: HeapView, bd: B2BodyDef, md: B2MassData): boolean {
  const v = new B.b2Vec2(1.5, -2.25);
  const q = B.b2MakeRot(0.7);
  try {
    bd.position = v;
    bd.rotation = q;
    v.x = 3.5;
    v.y = 4.75;
    bd.linearVelocity = v;
    bd.angularVelocity = 0.375;
    md.mass = 2.5;
    v.x = -0.125;
    v.y = 0.0625;
    md.center = v;
    md.rotationalInertia = 7.25;
    h.sync();
    const f = h.f32, b = ptrOf(bd) >> 2, m = ptrOf(md) >> 2;
    return (
      b > 0 && m > 0 &&
      f[b + BD_POS] === 1.5 && f[b + BD_POS + 1] === -2.25 && f[b + BD_ROT] === q.c && f[b + BD_ROT + 1] === q.s &&
      f[b + BD_VEL] === 3.5 && f[b + BD_VEL + 1] === 4.75 && f[b + BD_W] === 0.375 &&
      f[m + MD_MASS] === 2.5 && f[m + MD_CX] === -0.125 && f[m + MD_CY] === 0.0625 && f[m + MD_I] === 7.25
    );
  } finally {
    v.delete();
    q.delete();
  }
}

interface B2Body extends BodyRecBase {
  bid: B2BodyId;
  shapes: B2ShapeId[];
  /** Last known angle of a kinematic body (only we move it), radians. */
  angle: number;
  /** Pose as Box2D stores it (float32 metres, rotation cosine/sine), valid while poseAt === the world's step count. */
  px: number;
  py: number;
  qc: number;
  qs: number;
  poseAt: number;
  /** Linear velocity (float32 m/s), valid while velAt === the world's step count. */
  vx: number;
  vy: number;
  velAt: number;
  /** The filter applyFilter last gave all shapes (null: never, shapes have their creation filters). */
  filter: { category: number; mask: number; group: number } | null;
}

interface B2Joint extends JointRecBase {
  jid: B2JointId;
  /** Parameters last sent to Box2D (NaN: never), so unchanged ones are not sent again. */
  sentHz: number;
  sentZeta: number;
  sentRef: number;
  sentLength: number;
}

export class Box2D3World extends WorldBase<B2Body, B2Joint> {
  readonly backend = 'box2d3' as const;
  private readonly B: Box2DModule;
  /** The per-frame calls: raw (box2d3-direct.ts) where the binding's invokers were found and probed, else the binding. */
  private readonly c: HotCalls;
  private readonly wid: B2WorldId;
  private readonly s: number;
  private readonly tv: B2Vec2;
  private readonly tv2: B2Vec2;
  private readonly tr: B2Rot;
  private readonly txf: B2Transform;
  /** RawCalls when in use (mass data is read through it), else null. */
  private readonly raw: RawCalls | null;
  /** A body def, shape def, circle and mass data reused by every makeBody (only changed fields are sent). */
  private readonly bd: B2BodyDef;
  private readonly sd: B2ShapeDef;
  private readonly circle: B2Circle;
  private readonly md: B2MassData;
  private readonly defs: DefValues = { type: null, linearDamping: NaN, angularDamping: NaN, gravityScale: NaN, bullet: null, lockRotation: null, density: NaN, friction: NaN, restitution: NaN, category: NaN, mask: NaN, group: NaN, radius: NaN, cx: NaN, cy: NaN };
  /** Word addresses of bd and md when their layout checked out (writes go straight into the heap), else 0. */
  private readonly bdAt: number;
  private readonly mdAt: number;
  /** Heap views when the layout probe passed, else null (getters only). */
  private readonly heap: HeapView | null;
  /** Word offsets of the scratch objects in the heap (tv, tv2: x, y; tr: c, s; txf: p.x, p.y, q.c, q.s). */
  private readonly tvAt: number;
  private readonly tv2At: number;
  private readonly trAt: number;
  private readonly txfAt: number;
  /** Our body records by Box2D body index (Box2D reuses an index after a destroy, with a new generation). */
  private readonly byIndex: (B2Body | undefined)[] = [];
  /** b2World_Step calls so far: cached poses and velocities are valid for one value. */
  private steps = 0;
  /** Word of this world's b2World.solverSets in the heap: 0 not looked for yet, -1 not usable. */
  private worldAt = 0;
  /** Scratch for bodyEvents: word index and count. */
  private readonly ev = new Int32Array(2);

  constructor(B: Box2DModule, options: WorldOptions = {}) {
    super(options.gravity, options.pixelsPerMeter);
    this.B = B;
    this.raw = rawFor(B);
    this.c = this.raw ?? B;
    this.s = this.pixelsPerMeter;
    this.tv = new B.b2Vec2(0, 0);
    this.tv2 = new B.b2Vec2(0, 0);
    this.tr = B.b2MakeRot(0);
    this.txf = new B.b2Transform();
    this.bd = B.b2DefaultBodyDef();
    this.bd.enableSleep = false;
    this.sd = B.b2DefaultShapeDef();
    this.circle = new B.b2Circle();
    this.md = new B.b2MassData();
    this.heap = heapFor(B);
    const inHeap = this.heap !== null && defLayoutOk(B, this.heap, this.bd, this.md);
    this.bdAt = inHeap ? ptrOf(this.bd) >> 2 : 0;
    this.mdAt = inHeap ? ptrOf(this.md) >> 2 : 0;
    this.tvAt = ptrOf(this.tv) >> 2;
    this.tv2At = ptrOf(this.tv2) >> 2;
    this.trAt = ptrOf(this.tr) >> 2;
    this.txfAt = ptrOf(this.txf) >> 2;
    if (this.heap && (!this.tvAt || !this.tv2At || !this.trAt || !this.txfAt)) throw new Error('physics: box2d3 scratch objects have no heap address');
    const wd = B.b2DefaultWorldDef();
    wd.gravity = this.vec(this.gravity[0], this.gravity[1]);
    wd.enableSleep = false;
    wd.enableContinuous = true;
    this.wid = B.b2CreateWorld(wd);
    wd.delete();
  }

  /** Scratch vector in metres from pixels (valid until the next vec() call). */
  private vec(x: number, y: number, v: B2Vec2 = this.tv): B2Vec2 {
    const h = this.heap;
    if (h) {
      // A float32 store rounds as the property setter does.
      h.sync();
      const at = v === this.tv ? this.tvAt : this.tv2At;
      h.f32[at] = x / this.s;
      h.f32[at + 1] = y / this.s;
    } else {
      v.x = x / this.s;
      v.y = y / this.s;
    }
    return v;
  }
  private rot(a: number): B2Rot {
    const h = this.heap;
    if (h) {
      h.sync();
      h.f32[this.trAt] = Math.cos(a);
      h.f32[this.trAt + 1] = Math.sin(a);
    } else {
      this.tr.c = Math.cos(a);
      this.tr.s = Math.sin(a);
    }
    return this.tr;
  }
  private xf(x: number, y: number, a: number): B2Transform {
    const h = this.heap;
    if (h) {
      h.sync();
      const f = h.f32, at = this.txfAt;
      f[at] = x / this.s;
      f[at + 1] = y / this.s;
      f[at + 2] = Math.cos(a);
      f[at + 3] = Math.sin(a);
    } else {
      this.txf.p = this.vec(x, y);
      this.txf.q = this.rot(a);
    }
    return this.txf;
  }

  protected makeBody(id: BodyId, d: NormalizedBody): B2Body {
    const B = this.B;
    const s = this.s;
    const bd = this.bd, last = this.defs;
    const awake = d.kind !== 'static';
    const type = d.kind === 'dynamic' ? B.b2BodyType.b2_dynamicBody : d.kind === 'kinematic' ? B.b2BodyType.b2_kinematicBody : B.b2BodyType.b2_staticBody;
    if (type !== last.type) bd.type = last.type = type;
    // Position, rotation and velocities every time (a static body's velocities are 0 as by default).
    const vx = awake ? d.vx : 0, vy = awake ? d.vy : 0, w = awake ? d.w : 0;
    const at = this.bdAt;
    if (at > 0) {
      const h = this.heap!;
      h.sync();
      const f = h.f32;
      f[at + BD_POS] = d.x / s;
      f[at + BD_POS + 1] = d.y / s;
      f[at + BD_ROT] = Math.cos(d.angle);
      f[at + BD_ROT + 1] = Math.sin(d.angle);
      f[at + BD_VEL] = vx / s;
      f[at + BD_VEL + 1] = vy / s;
      f[at + BD_W] = w;
    } else {
      bd.position = this.vec(d.x, d.y);
      bd.rotation = this.rot(d.angle);
      bd.linearVelocity = this.vec(vx, vy);
      bd.angularVelocity = w;
    }
    if (!sameValue(d.linearDamping, last.linearDamping)) bd.linearDamping = last.linearDamping = d.linearDamping;
    if (!sameValue(d.angularDamping, last.angularDamping)) bd.angularDamping = last.angularDamping = d.angularDamping;
    if (!sameValue(d.gravityScale, last.gravityScale)) bd.gravityScale = last.gravityScale = d.gravityScale;
    if (d.bullet !== last.bullet) bd.isBullet = last.bullet = d.bullet;
    if (d.fixedRotation !== last.lockRotation) {
      const locks = bd.motionLocks;
      locks.angularZ = last.lockRotation = d.fixedRotation;
      bd.motionLocks = locks;
    }
    const bid = this.c.b2CreateBody(this.wid, bd);

    const shapes: B2ShapeId[] = [];
    let dense = false;
    const sd = this.sd;
    for (const sh of d.shapes) {
      const density = sh.density * s * s;
      if (!sameValue(density, last.density)) sd.density = last.density = density;
      if (!sameValue(sh.friction, last.friction) || !sameValue(sh.restitution, last.restitution)) {
        const mat = sd.material;
        mat.friction = last.friction = sh.friction;
        mat.restitution = last.restitution = sh.restitution;
        sd.material = mat;
      }
      const fl = sh.filter;
      if (!sameValue(fl.category, last.category) || !sameValue(fl.mask, last.mask) || !sameValue(fl.group, last.group)) {
        const f = sd.filter;
        f.categoryBits = last.category = fl.category;
        f.maskBits = last.mask = fl.mask;
        f.groupIndex = last.group = fl.group;
        sd.filter = f;
      }
      if (sh.type === 'box') {
        const poly = B.b2MakeOffsetBox(sh.hx / s, sh.hy / s, this.vec(sh.ox, sh.oy), this.rot(sh.angle));
        shapes.push(B.b2CreatePolygonShape(bid, sd, poly));
        poly.delete();
      } else {
        const c = this.circle;
        if (!sameValue(sh.ox, last.cx) || !sameValue(sh.oy, last.cy)) {
          c.center = this.vec(sh.ox, sh.oy);
          last.cx = sh.ox;
          last.cy = sh.oy;
        }
        const r = sh.hx / s;
        if (!sameValue(r, last.radius)) c.radius = last.radius = r;
        shapes.push(this.c.b2CreateCircleShape(bid, sd, c));
      }
      if (sh.density > 0) dense = true;
    }

    let mass = 0;
    let inertia = 0;
    if (d.kind === 'dynamic') {
      // Through the reused b2MassData in the heap where the raw calls and its layout check out.
      const at = this.mdAt;
      const reuse = this.raw !== null && at > 0;
      let md = this.md, shapeMass: number, shapeInertia: number;
      if (reuse) {
        this.raw!.massDataInto(bid, md);
        const h = this.heap!;
        h.sync();
        shapeMass = h.f32[at + MD_MASS];
        shapeInertia = h.f32[at + MD_I];
      } else {
        md = B.b2Body_GetMassData(bid);
        shapeMass = md.mass;
        shapeInertia = md.rotationalInertia;
      }
      if (dense) {
        mass = d.mass ?? shapeMass;
        inertia = shapeInertia * (mass / shapeMass) * s * s;
      } else {
        mass = d.mass ?? 1;
        inertia = d.inertia ?? 0.5 * mass * DEFAULT_POINT_RADIUS_PX * DEFAULT_POINT_RADIUS_PX;
      }
      if (reuse) {
        const h = this.heap!;
        h.sync();
        h.f32[at + MD_MASS] = mass;
        h.f32[at + MD_I] = inertia / (s * s);
        if (!dense) h.f32[at + MD_CX] = h.f32[at + MD_CY] = 0;
      } else {
        md.mass = mass;
        md.rotationalInertia = inertia / (s * s);
        if (!dense) md.center = this.vec(0, 0);
      }
      this.c.b2Body_SetMassData(bid, md);
      if (!reuse) md.delete();
      if (d.fixedRotation) inertia = 0;
    }
    // b2CreateBody stores the def's position, rotation and (awake set: every non-static body, sleep
    // is off) linear velocity as given, float32; b2Body_SetMassData leaves the origin. The getters
    // return these until the next step.
    const f = Math.fround;
    const rec: B2Body = {
      id,
      kind: d.kind,
      mass,
      inertia,
      joints: new Set(),
      target: null,
      moving: false,
      bid,
      shapes,
      angle: d.angle,
      px: f(d.x / s),
      py: f(d.y / s),
      qc: f(Math.cos(d.angle)),
      qs: f(Math.sin(d.angle)),
      poseAt: this.steps,
      vx: awake ? f(d.vx / s) : 0,
      vy: awake ? f(d.vy / s) : 0,
      velAt: this.steps,
      filter: null,
    };
    this.byIndex[bid.index1] = rec;
    return rec;
  }

  protected freeBody(rec: B2Body): void {
    if (this.byIndex[rec.bid.index1] === rec) this.byIndex[rec.bid.index1] = undefined;
    this.c.b2DestroyBody(rec.bid);
  }

  /** Fill a joint def's base (bodies, local frames in px/rad, collideConnected). */
  private base(base: B2JointDefBase, a: B2Body, b: B2Body, fa: [number, number, number], fb: [number, number, number], collide: boolean): B2JointDefBase {
    base.bodyIdA = a.bid;
    base.bodyIdB = b.bid;
    base.localFrameA = this.xf(fa[0], fa[1], fa[2]);
    base.localFrameB = this.xf(fb[0], fb[1], fb[2]);
    base.collideConnected = collide;
    return base;
  }

  private rec(id: JointId, kind: B2Joint['kind'], a: B2Body, b: B2Body, jid: B2JointId, hz: number, zeta: number, rest: number, ref: number): B2Joint {
    return { id, kind, bodyA: a.id, bodyB: b.id, jid, hz, zeta, restLength: rest, referenceAngle: ref, sentHz: hz, sentZeta: zeta, sentRef: ref, sentLength: rest };
  }

  private toLocal(rec: B2Body, p: Vec2): [number, number] {
    const [x, y] = this.position(rec);
    const a = this.angle(rec);
    const c = Math.cos(a);
    const sn = Math.sin(a);
    const dx = p[0] - x;
    const dy = p[1] - y;
    return [c * dx + sn * dy, -sn * dx + c * dy];
  }

  protected makeSpring(id: JointId, d: NormalizedSpring): B2Joint {
    const B = this.B;
    const a = this.bodies.get(d.bodyA)!;
    const b = this.bodies.get(d.bodyB)!;
    if (d.restLength === 0) {
      const jd = B.b2DefaultMotorJointDef();
      jd.base = this.base(jd.base, a, b, [d.ax, d.ay, 0], [d.bx, d.by, 0], true);
      jd.linearHertz = hzOf(d.hz);
      jd.linearDampingRatio = d.zeta;
      jd.maxSpringForce = HUGE;
      jd.angularHertz = 0;
      jd.maxSpringTorque = 0;
      jd.maxVelocityForce = 0;
      jd.maxVelocityTorque = 0;
      const jid = B.b2CreateMotorJoint(this.wid, jd);
      jd.delete();
      return this.rec(id, 'pointSpring', a, b, jid, d.hz, d.zeta, 0, 0);
    }
    const jd = B.b2DefaultDistanceJointDef();
    jd.base = this.base(jd.base, a, b, [d.ax, d.ay, 0], [d.bx, d.by, 0], true);
    jd.length = d.restLength / this.s;
    jd.enableSpring = true;
    jd.hertz = hzOf(d.hz);
    jd.dampingRatio = d.zeta;
    jd.enableLimit = false;
    jd.enableMotor = false;
    jd.minLength = 0;
    jd.maxLength = HUGE;
    const jid = B.b2CreateDistanceJoint(this.wid, jd);
    jd.delete();
    return this.rec(id, 'spring', a, b, jid, d.hz, d.zeta, d.restLength, 0);
  }

  protected makeAngularSpring(id: JointId, A: B2Body, Bd: B2Body, hz: number, zeta: number, reference: number | undefined): B2Joint {
    const B = this.B;
    const ref = reference ?? wrapAngle(this.angle(Bd) - this.angle(A));
    const jd = B.b2DefaultMotorJointDef();
    // The motor spring drives angle(qA·frameA⁻¹·qB·frameB) to 0, i.e. angle(B) - angle(A) to ref.
    jd.base = this.base(jd.base, A, Bd, [0, 0, ref], [0, 0, 0], true);
    jd.angularHertz = hzOf(hz);
    jd.angularDampingRatio = zeta;
    jd.maxSpringTorque = HUGE;
    jd.linearHertz = 0;
    jd.maxSpringForce = 0;
    jd.maxVelocityForce = 0;
    jd.maxVelocityTorque = 0;
    const jid = B.b2CreateMotorJoint(this.wid, jd);
    jd.delete();
    return this.rec(id, 'angularSpring', A, Bd, jid, hz, zeta, 0, ref);
  }

  protected makePivot(id: JointId, A: B2Body, Bd: B2Body, def: PivotDef, anchor: Vec2): B2Joint {
    const B = this.B;
    const la = this.toLocal(A, anchor);
    const lb = this.toLocal(Bd, anchor);
    const rel = this.angle(Bd) - this.angle(A);
    const jd = B.b2DefaultRevoluteJointDef();
    // Frame B is rotated so the joint angle is 0 in the creation pose.
    jd.base = this.base(jd.base, A, Bd, [la[0], la[1], 0], [lb[0], lb[1], -rel], !!def.collideConnected);
    const limit = def.lowerAngle !== undefined || def.upperAngle !== undefined;
    jd.enableLimit = limit;
    if (limit) {
      jd.lowerAngle = def.lowerAngle ?? -Math.PI;
      jd.upperAngle = def.upperAngle ?? Math.PI;
    }
    jd.enableSpring = false;
    jd.enableMotor = false;
    const jid = B.b2CreateRevoluteJoint(this.wid, jd);
    jd.delete();
    return this.rec(id, 'pivot', A, Bd, jid, 0, 0, 0, 0);
  }

  protected makePrismatic(id: JointId, A: B2Body, Bd: B2Body, def: PrismaticDef, anchor: Vec2, axis: Vec2, hz: number, zeta: number): B2Joint {
    const B = this.B;
    const la = this.toLocal(A, anchor);
    const lb = this.toLocal(Bd, anchor);
    const axisAngle = Math.atan2(axis[1], axis[0]);
    const jd = B.b2DefaultPrismaticJointDef();
    // Both frames' x axes lie along the world axis at creation; the joint keeps them aligned.
    jd.base = this.base(jd.base, A, Bd, [la[0], la[1], axisAngle - this.angle(A)], [lb[0], lb[1], axisAngle - this.angle(Bd)], !!def.collideConnected);
    jd.enableSpring = true;
    jd.hertz = hzOf(hz);
    jd.dampingRatio = zeta;
    jd.targetTranslation = (def.restTranslation ?? 0) / this.s;
    const limit = def.lowerTranslation !== undefined || def.upperTranslation !== undefined;
    jd.enableLimit = limit;
    if (limit) {
      jd.lowerTranslation = (def.lowerTranslation ?? -1e9) / this.s;
      jd.upperTranslation = (def.upperTranslation ?? 1e9) / this.s;
    }
    jd.enableMotor = false;
    const jid = B.b2CreatePrismaticJoint(this.wid, jd);
    jd.delete();
    return this.rec(id, 'prismatic', A, Bd, jid, hz, zeta, def.restTranslation ?? 0, 0);
  }

  /**
   * Sends only what changed. b2DistanceJoint_SetLength also clears the joint's accumulated
   * impulses (its warm start), so it is sent only when the length changed by more than a
   * millionth: the lattice sets its edges' lengths every frame from the primary pose, whose
   * differences change in the last bits as a layer moves, and clearing the warm start every frame
   * made the motion depend on the frame rate (a lattice flag at 120 FPS differed from 24 FPS by
   * 12 % of its swing; planck's setLength keeps its impulses). b2Joint_WakeBodies is not needed:
   * sleep is off for every body.
   */
  protected updateSpring(rec: B2Joint): void {
    const c = this.c;
    const hz = rec.hz !== rec.sentHz;
    const zeta = rec.zeta !== rec.sentZeta;
    rec.sentHz = rec.hz;
    rec.sentZeta = rec.zeta;
    switch (rec.kind) {
      case 'pointSpring':
        if (hz) c.b2MotorJoint_SetLinearHertz(rec.jid, hzOf(rec.hz));
        if (zeta) c.b2MotorJoint_SetLinearDampingRatio(rec.jid, rec.zeta);
        break;
      case 'spring':
        if (hz) c.b2DistanceJoint_SetSpringHertz(rec.jid, hzOf(rec.hz));
        if (zeta) c.b2DistanceJoint_SetSpringDampingRatio(rec.jid, rec.zeta);
        if (Math.abs(rec.restLength - rec.sentLength) > 1e-6 * rec.sentLength) {
          c.b2DistanceJoint_SetLength(rec.jid, rec.restLength / this.s);
          rec.sentLength = rec.restLength;
        }
        break;
      case 'angularSpring':
        if (hz) c.b2MotorJoint_SetAngularHertz(rec.jid, hzOf(rec.hz));
        if (zeta) c.b2MotorJoint_SetAngularDampingRatio(rec.jid, rec.zeta);
        if (rec.referenceAngle !== rec.sentRef) c.b2Joint_SetLocalFrameA(rec.jid, this.xf(0, 0, rec.referenceAngle));
        rec.sentRef = rec.referenceAngle;
        break;
      case 'prismatic':
        if (hz) c.b2PrismaticJoint_SetSpringHertz(rec.jid, hzOf(rec.hz));
        if (zeta) c.b2PrismaticJoint_SetSpringDampingRatio(rec.jid, rec.zeta);
        break;
      default:
        break;
    }
  }

  protected freeJoint(rec: B2Joint): void {
    this.B.b2DestroyJoint(rec.jid, true);
  }

  /**
   * Box2D's b2Shape_SetFilter returns at once when the filter equals the shape's, so a filter
   * equal to the one this call last gave all of the body's shapes is not sent again (rigs toggle
   * pass-through every frame; each send costs a getter, a value object and a setter).
   */
  protected applyFilter(rec: B2Body, f: NormalizedFilter): void {
    const last = rec.filter;
    if (last && last.category === f.category && last.mask === f.mask && last.group === f.group) return;
    rec.filter = { category: f.category, mask: f.mask, group: f.group };
    for (const sid of rec.shapes) {
      const filter = this.B.b2Shape_GetFilter(sid);
      filter.categoryBits = f.category;
      filter.maskBits = f.mask;
      filter.groupIndex = f.group;
      this.B.b2Shape_SetFilter(sid, filter);
      filter.delete();
    }
  }

  /** Makes rec's cached pose current (a getter only when no move event brought it this step). */
  private pose(rec: B2Body): B2Body {
    if (rec.poseAt === this.steps) return rec;
    const p = this.B.b2Body_GetPosition(rec.bid);
    const q = this.B.b2Body_GetRotation(rec.bid);
    rec.px = p.x;
    rec.py = p.y;
    rec.qc = q.c;
    rec.qs = q.s;
    p.delete();
    q.delete();
    rec.poseAt = this.steps;
    return rec;
  }
  /** Makes rec's cached linear velocity current. */
  private vel(rec: B2Body): B2Body {
    if (rec.velAt === this.steps) return rec;
    const v = this.B.b2Body_GetLinearVelocity(rec.bid);
    rec.vx = v.x;
    rec.vy = v.y;
    v.delete();
    rec.velAt = this.steps;
    return rec;
  }

  protected position(rec: B2Body): [number, number] {
    this.pose(rec);
    return [rec.px * this.s, rec.py * this.s];
  }
  protected angle(rec: B2Body): number {
    this.pose(rec);
    return Math.atan2(rec.qs, rec.qc);
  }
  protected velocity(rec: B2Body): [number, number] {
    this.vel(rec);
    return [rec.vx * this.s, rec.vy * this.s];
  }
  protected angularVelocity(rec: B2Body): number {
    return this.c.b2Body_GetAngularVelocity(rec.bid);
  }
  /** b2Body_SetTransform stores the position and rotation given (float32), which the getters return. */
  protected teleport(rec: B2Body, x: number, y: number, angle: number): void {
    rec.angle = angle;
    const p = this.vec(x, y), q = this.rot(angle);
    this.c.b2Body_SetTransform(rec.bid, p, q);
    this.storedPose(rec);
  }
  /** b2Body_SetLinearVelocity stores the velocity given in the (awake: sleep is off) body's state. */
  protected writeVelocity(rec: B2Body, vx: number, vy: number): void {
    this.c.b2Body_SetLinearVelocity(rec.bid, this.vec(vx, vy));
    this.storedVelocity(rec);
  }
  /** rec's pose := the float32 values in the scratch vector and rotation (what vec() and rot() last wrote), current until the next step. */
  private storedPose(rec: B2Body): void {
    const h = this.heap;
    if (h) {
      h.sync();
      rec.px = h.f32[this.tvAt];
      rec.py = h.f32[this.tvAt + 1];
      rec.qc = h.f32[this.trAt];
      rec.qs = h.f32[this.trAt + 1];
      rec.poseAt = this.steps;
    } else rec.poseAt = -1; // the getters then
  }
  /** rec's velocity := the float32 values in the scratch vector. */
  private storedVelocity(rec: B2Body): void {
    const h = this.heap;
    if (h) {
      h.sync();
      rec.vx = h.f32[this.tvAt];
      rec.vy = h.f32[this.tvAt + 1];
      rec.velAt = this.steps;
    } else rec.velAt = -1;
  }
  protected writeAngularVelocity(rec: B2Body, w: number): void {
    this.c.b2Body_SetAngularVelocity(rec.bid, w);
  }
  protected writeLinearDamping(rec: B2Body, d: number): void {
    this.c.b2Body_SetLinearDamping(rec.bid, d);
  }
  protected writeGravityScale(rec: B2Body, s: number): void {
    this.c.b2Body_SetGravityScale(rec.bid, s);
  }
  protected addForce(rec: B2Body, fx: number, fy: number, point: Vec2 | undefined): void {
    // Box2D v3 keeps forces for the whole b2World_Step (all substeps), then clears them.
    if (point) this.c.b2Body_ApplyForce(rec.bid, this.vec(fx, fy), this.vec(point[0], point[1], this.tv2), true);
    else this.c.b2Body_ApplyForceToCenter(rec.bid, this.vec(fx, fy), true);
  }
  protected addTorque(rec: B2Body, t: number): void {
    this.c.b2Body_ApplyTorque(rec.bid, t / (this.s * this.s), true);
  }

  protected driveKinematic(rec: B2Body, target: [number, number, number] | null, dt: number, substeps: number): void {
    rec.velAt = -1;
    if (!target) {
      this.c.b2Body_SetLinearVelocity(rec.bid, this.vec(0, 0));
      this.c.b2Body_SetAngularVelocity(rec.bid, 0);
      return;
    }
    this.c.b2Body_SetTargetTransform(rec.bid, this.xf(target[0], target[1], target[2]), dt);
    // Box2D integrates rotation as normalize(q + h·ω·q⊥), i.e. atan(h·ω) per substep; pick ω so
    // the n substeps add up to the exact angle change (SetTargetTransform assumes h·ω).
    const delta = wrapAngle(target[2] - rec.angle);
    if (delta !== 0) {
      const h = dt / substeps;
      if (Math.abs(delta / substeps) < 1.5) this.c.b2Body_SetAngularVelocity(rec.bid, Math.tan(delta / substeps) / h);
    }
    rec.angle = target[2];
  }

  protected override kinematicAngle(rec: B2Body): number {
    return rec.angle;
  }

  protected advance(dt: number, substeps: number): void {
    this.c.b2World_Step(this.wid, dt, substeps);
    this.steps++;
    if (this.heap) this.takeMoves(this.heap);
  }

  /**
   * After a step: every awake body's pose from the move events, and its velocity from the body
   * states beside them while this world's structure is found and matches. No binding call once
   * the world is found; one (b2World_GetBodyEvents) otherwise.
   */
  private takeMoves(h: HeapView): void {
    h.sync();
    let base = 0, count = 0, states = -1;
    const w = this.worldAt;
    if (w > 0) {
      base = h.i32[w + WORLD_MOVES] >> 2;
      count = h.i32[w + WORLD_MOVES + 1];
      const awake = awakeSet(h, w);
      if (awake >= 0 && simsMatch(h, awake, base, count)) states = h.i32[awake + SET_STATES] >> 2;
      else this.worldAt = -1; // no longer matches: the binding's events from now on
    }
    if (states < 0) {
      bodyEvents(this.B, h, this.wid, this.ev);
      base = this.ev[0];
      count = this.ev[1];
      if (base === 0 || count < 0) return;
      if (this.worldAt === 0 && h.states && count > 0) {
        this.worldAt = findWorld(h, base << 2, count) || -1;
        if (this.worldAt > 0) states = h.i32[awakeSet(h, this.worldAt) + SET_STATES] >> 2;
      }
    }
    const i32 = h.i32, f32 = h.f32, u16 = h.u16;
    const steps = this.steps;
    for (let k = 0, o = base; k < count; k++, o += EV_WORDS) {
      const rec = this.byIndex[i32[o + EV_INDEX]];
      if (rec === undefined || rec.bid.generation !== u16[2 * o + EV_GEN_U16]) continue;
      rec.px = f32[o + EV_PX];
      rec.py = f32[o + EV_PY];
      rec.qc = f32[o + EV_QC];
      rec.qs = f32[o + EV_QS];
      rec.poseAt = steps;
      if (states >= 0) {
        const st = states + k * STATE_WORDS;
        rec.vx = f32[st];
        rec.vy = f32[st + 1];
        rec.velAt = steps;
      }
    }
  }

  protected finishStep(): void {
    // Kinematic bodies arrive on target up to float32 rounding; forces are cleared by Box2D.
  }

  protected writeGravity(): void {
    this.B.b2World_SetGravity(this.wid, this.vec(this.gravity[0], this.gravity[1]));
  }

  protected readMany(ids: ArrayLike<BodyId>, out: Float64Array, what: 'pos' | 'xf' | 'vel'): void {
    const s = this.s;
    const bodies = this.bodies;
    if (what === 'vel') {
      for (let i = 0; i < ids.length; i++) {
        const rec = this.vel(bodies.get(ids[i])!);
        out[2 * i] = rec.vx * s;
        out[2 * i + 1] = rec.vy * s;
      }
    } else if (what === 'pos') {
      for (let i = 0; i < ids.length; i++) {
        const rec = this.pose(bodies.get(ids[i])!);
        out[2 * i] = rec.px * s;
        out[2 * i + 1] = rec.py * s;
      }
    } else {
      for (let i = 0; i < ids.length; i++) {
        const rec = this.pose(bodies.get(ids[i])!);
        out[3 * i] = rec.px * s;
        out[3 * i + 1] = rec.py * s;
        out[3 * i + 2] = Math.atan2(rec.qs, rec.qc);
      }
    }
  }

  protected kineticEnergyImpl(): number {
    let e = 0;
    const s = this.s;
    for (const rec of this.bodies.values()) {
      if (rec.kind !== 'dynamic') continue;
      this.vel(rec);
      const w = this.c.b2Body_GetAngularVelocity(rec.bid);
      e += 0.5 * rec.mass * (rec.vx * rec.vx + rec.vy * rec.vy) * s * s + 0.5 * rec.inertia * w * w;
    }
    return e;
  }

  protected freeWorld(): void {
    this.B.b2DestroyWorld(this.wid);
    this.tv.delete();
    this.bd.delete();
    this.sd.delete();
    this.circle.delete();
    this.md.delete();
    this.tv2.delete();
    this.tr.delete();
    this.txf.delete();
  }
}
