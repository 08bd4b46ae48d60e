/**
 * Allocation-free calls into box2d3-wasm (Box2D v3 compiled with Emscripten and embind).
 *
 * Two costs of the binding are paid on every frame and allocate on the JS heap, so the garbage
 * collector runs during play:
 *
 * 1. Box2D times the stages of every b2World_Step for its profile (b2GetTicks →
 *    clock_gettime(CLOCK_MONOTONIC) → the WASI import clock_time_get, ~50 calls per step). The
 *    glue's clock_time_get receives its i64 precision argument as a BigInt and writes the time
 *    with `HEAP64[…] = BigInt(…)`: ≈ 80 B per call. Box2D writes those times only into
 *    b2World.profile (timer.c, physics_world.c, solver.c, island.c at the binding's Box2D
 *    commit), which nothing here reads. The load hooks below replace the import, for the
 *    monotonic clock only, with a WebAssembly function of the same signature that stores 0 (a
 *    wasm-to-wasm call: no BigInt), so the profile reads 0 ms and the simulation is untouched;
 *    other clocks go to the glue's function.
 * 2. Every embind call with a b2BodyId/b2JointId/b2WorldId argument (an embind value_object)
 *    builds a destructor list and one array per field in JS and mallocs/frees a copy of the id in
 *    WASM (≈ 100-180 B of JS garbage per call). `RawCalls` calls the binding's own C++ invokers
 *    (the functions embind registers, with the same target function pointers) with ids written
 *    into a scratch struct in the WASM heap, for the calls made every frame.
 *
 * Both need the module's imports before it is instantiated. The Emscripten glue builds them
 * itself and hands them to WebAssembly.instantiate / instantiateStreaming, so `withLoadHooks`
 * wraps those two functions while the factory runs and restores them after: the first module
 * whose import section has exactly one import of clock_time_get's wasm type and one of embind's
 * _embind_register_function's (the glue's own names do not survive a bundler's minifier) is
 * instantiated from its bytes with those two imports hooked. The raw calls are used only where
 * each registered function's wasm signature and argument types (their RTTI names) are exactly
 * those expected, and after a probe against the embind calls (box2d3.ts `probeRaw`); otherwise
 * the binding is called as before.
 */

// ---------------------------------------------------------------- the WebAssembly API

/** The parts of the WebAssembly JS API used here (the core is type-checked without the DOM library). */
export interface WasmMemory {
  readonly buffer: ArrayBufferLike;
}
interface WasmInstance {
  readonly exports: Record<string, unknown>;
}
interface WasmTable {
  get(index: number): unknown;
}
interface WasmApi {
  Memory: abstract new (...args: never[]) => WasmMemory;
  Table: abstract new (...args: never[]) => WasmTable;
  Instance: new (module: unknown, imports: Record<string, Record<string, unknown>>) => WasmInstance;
  Module: new (bytes: Uint8Array) => unknown;
}
const WA = (globalThis as unknown as { WebAssembly: WasmApi }).WebAssembly;

// ---------------------------------------------------------------- the WASM heap

/** The embind handle's pointer into the WASM heap (0 when the binding does not expose it). */
export function ptrOf(handle: unknown): number {
  const rec = (handle as { $$?: { ptr?: unknown } }).$$;
  return rec && typeof rec.ptr === 'number' ? rec.ptr : 0;
}

/** What the module offers for heap access: its memory views (renewed by the glue when memory grows). */
interface HeapSource {
  HEAPU8: Uint8Array;
}

/** Typed-array views of the module's heap, renewed when the memory grows. */
export class HeapView {
  private src: ArrayBufferLike | null = null;
  f32: Float32Array<ArrayBufferLike> = new Float32Array(0);
  i32: Int32Array<ArrayBufferLike> = new Int32Array(0);
  u16: Uint16Array<ArrayBufferLike> = new Uint16Array(0);
  u8: Uint8Array<ArrayBufferLike> = new Uint8Array(0);
  /** Velocities can be read from the world's body states (the probe found and checked them). */
  states = false;
  /** `memory`: the module's WasmMemory when known (its buffer is current even before the glue renews HEAPU8). */
  constructor(
    private readonly B: HeapSource,
    private readonly memory: WasmMemory | null = null,
  ) {}
  /** Call before reading or writing through the views (any binding call may have grown the heap). */
  sync(): void {
    const buf = this.memory ? this.memory.buffer : this.B.HEAPU8.buffer;
    if (buf === this.src) return;
    this.src = buf;
    this.f32 = new Float32Array(buf);
    this.i32 = new Int32Array(buf);
    this.u16 = new Uint16Array(buf);
    this.u8 = new Uint8Array(buf);
  }
}

// ---------------------------------------------------------------- load hooks

/** One embind function registration: C-string pointers and the invoker's table index and target. */
interface Registration {
  name: number;
  argCount: number;
  argTypes: number;
  signature: number;
  invoker: number;
  fn: number;
}

/** What the hooks saw of one module's instantiation. */
export interface LoadCapture {
  registrations: Registration[];
  instance: WasmInstance | null;
  memory: WasmMemory | null;
  /** How the monotonic clock was replaced: 'wasm' (no JS on the path), 'js' (a JS function, the BigInt argument still made), or not. */
  clock: 'wasm' | 'js' | null;
}

type Fn = (...args: never[]) => unknown;
type ImportNamespace = Record<string, unknown>;

const WASI_CLOCK_MONOTONIC = 1;

/**
 * A module of one function clock_time_get(id: i32, precision: i64, out: i32) -> i32 (WASI) that
 * stores 0 at `out` for the monotonic clock and returns 0, and calls the imported `fallback`
 * (same signature) for any other clock. It imports `memory` (shared or not, any size).
 */
function clockModuleBytes(shared: boolean): Uint8Array {
  const name = (s: string) => [s.length, ...Array.from(s, (c) => c.charCodeAt(0))];
  const section = (id: number, body: number[]) => [id, body.length, ...body];
  const I32 = 0x7f, I64 = 0x7e;
  // Memory limits: shared needs a maximum (65536 pages accepts any wasm32 memory), minimum 0.
  const limits = shared ? [0x03, 0x00, 0x80, 0x80, 0x04] : [0x00, 0x00];
  const body = [
    0x00, // no locals
    0x20, 0x00, 0x41, WASI_CLOCK_MONOTONIC, 0x46, // local.get 0; i32.const 1; i32.eq
    0x04, I32, // if (result i32)
    0x20, 0x02, 0x42, 0x00, 0x37, 0x03, 0x00, //   local.get 2; i64.const 0; i64.store align=8 offset=0
    0x41, 0x00, //   i32.const 0 (success)
    0x05, // else
    0x20, 0x00, 0x20, 0x01, 0x20, 0x02, 0x10, 0x00, //   the fallback (function 0) with the same arguments
    0x0b, // end if
    0x0b, // end function
  ];
  return new Uint8Array([
    0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00, // "\0asm", version 1
    ...section(1, [1, 0x60, 3, I32, I64, I32, 1, I32]), // type 0: (i32, i64, i32) -> i32
    ...section(2, [2, ...name('m'), ...name('memory'), 0x02, ...limits, ...name('m'), ...name('fallback'), 0x00, 0x00]),
    ...section(3, [1, 0x00]), // function 1 has type 0
    ...section(7, [1, ...name('clock_time_get'), 0x00, 0x01]),
    ...section(10, [1, body.length, ...body]),
  ]);
}

/** The WebAssembly replacement of `original` for this memory, or null where it cannot be built. */
export function wasmClock(memory: WasmMemory, original: Fn): Fn | null {
  try {
    const shared = typeof SharedArrayBuffer !== 'undefined' && memory.buffer instanceof SharedArrayBuffer;
    const mod = new WA.Module(clockModuleBytes(shared));
    const inst = new WA.Instance(mod, { m: { memory, fallback: original } });
    const f = inst.exports.clock_time_get;
    return typeof f === 'function' ? (f as Fn) : null;
  } catch {
    return null;
  }
}

/**
 * A JS replacement (the module exports its memory, so a wasm function cannot reach it before
 * instantiation): no BigInt written, two 32-bit stores; the precision argument still arrives as a
 * BigInt.
 */
function jsClock(cap: LoadCapture, original: Fn): Fn {
  let words: Int32Array<ArrayBufferLike> | null = null;
  return ((id: number, precision: bigint, out: number): number => {
    const memory = cap.memory;
    if (id !== WASI_CLOCK_MONOTONIC || memory === null) return (original as (a: number, b: bigint, c: number) => number)(id, precision, out);
    const buf = memory.buffer;
    if (words === null || words.buffer !== buf) words = new Int32Array(buf);
    words[out >> 2] = 0;
    words[(out >> 2) + 1] = 0;
    return 0;
  }) as Fn;
}

/** The import (namespace, key) of a module's function imports with a given wasm type. */
interface ImportSlot {
  module: string;
  name: string;
}

/**
 * The two imports the hooks replace, found by their wasm function types in the binary's import
 * section (the glue's names do not survive a bundler's minifier): WASI clock_time_get, the one
 * import of type (i32, i64, i32) -> i32, and embind's _embind_register_function, the one of type
 * (i32 × 8) -> (). Null when the module has not exactly one of each (not Emscripten with embind).
 */
export function findImportSlots(bytes: Uint8Array): { clock: ImportSlot; register: ImportSlot } | null {
  let p = 8;
  const leb = (): number => {
    let r = 0, shift = 0, x: number;
    do {
      x = bytes[p++];
      r += (x & 0x7f) * 2 ** shift;
      shift += 7;
    } while (x & 0x80 && p < bytes.length);
    return r;
  };
  const name = (): string => {
    const n = leb();
    let out = '';
    for (let i = 0; i < n; i++) out += String.fromCharCode(bytes[p + i]);
    p += n;
    return out;
  };
  const limits = () => {
    const flags = bytes[p++];
    leb();
    if (flags & 1) leb();
  };
  if (bytes.length < 8 || bytes[0] !== 0x00 || bytes[1] !== 0x61 || bytes[2] !== 0x73 || bytes[3] !== 0x6d) return null;
  const types: string[] = [];
  const clocks: ImportSlot[] = [], registers: ImportSlot[] = [];
  while (p < bytes.length) {
    const id = bytes[p++];
    const size = leb();
    const end = p + size;
    if (id === 1) {
      for (let n = leb(), i = 0; i < n; i++) {
        if (bytes[p++] !== 0x60) return null; // only plain function types expected
        const params = leb();
        let t = '';
        for (let k = 0; k < params; k++) t += bytes[p++].toString(16);
        t += '>';
        for (let results = leb(), k = 0; k < results; k++) t += bytes[p++].toString(16);
        types.push(t);
      }
    } else if (id === 2) {
      for (let n = leb(), i = 0; i < n; i++) {
        const slot = { module: name(), name: name() };
        const kind = bytes[p++];
        if (kind === 0) {
          const t = types[leb()];
          if (t === '7f7e7f>7f') clocks.push(slot);
          else if (t === '7f'.repeat(8) + '>') registers.push(slot);
        } else if (kind === 1) {
          p++; // reftype
          limits();
        } else if (kind === 2) limits();
        else if (kind === 3) p += 2; // valtype, mutability
        else return null;
      }
      break; // the import section comes before everything the hooks need to see
    }
    p = end;
  }
  return clocks.length === 1 && registers.length === 1 ? { clock: clocks[0], register: registers[0] } : null;
}

/** A copy of `imports` with the clock replaced and embind's function registrations recorded into `cap`. */
function hookImports(imports: Record<string, unknown>, slots: { clock: ImportSlot; register: ImportSlot }, cap: LoadCapture): Record<string, unknown> | null {
  const clockNs = imports[slots.clock.module] as ImportNamespace | undefined;
  const regNs = imports[slots.register.module] as ImportNamespace | undefined;
  const clock = clockNs?.[slots.clock.name], register = regNs?.[slots.register.name];
  if (typeof clock !== 'function' || typeof register !== 'function') return null;
  const out: Record<string, unknown> = { ...imports };
  const copy = (m: string): ImportNamespace => (out[m] = out[m] === imports[m] ? { ...(imports[m] as ImportNamespace) } : out[m]) as ImportNamespace;
  const memory = Object.values(clockNs!).find((v): v is WasmMemory => v instanceof WA.Memory) ?? null;
  cap.memory = memory;
  const w = memory ? wasmClock(memory, clock as Fn) : null;
  copy(slots.clock.module)[slots.clock.name] = w ?? jsClock(cap, clock as Fn);
  cap.clock = w ? 'wasm' : 'js';
  const original = register as (...a: unknown[]) => unknown;
  copy(slots.register.module)[slots.register.name] = (name: number, argCount: number, argTypes: number, signature: number, invoker: number, fn: number, ...rest: unknown[]) => {
    cap.registrations.push({ name, argCount, argTypes, signature, invoker, fn });
    return original(name, argCount, argTypes, signature, invoker, fn, ...rest);
  };
  return out;
}

/** The bytes of a BufferSource, or null for anything else (a compiled WebAssembly.Module). */
function bytesOf(source: unknown): Uint8Array | null {
  if (source instanceof ArrayBuffer) return new Uint8Array(source);
  if (ArrayBuffer.isView(source)) return new Uint8Array(source.buffer, source.byteOffset, source.byteLength);
  return null;
}

/** Does `imports` look like an Emscripten module's (a namespace of many functions)? Only those are read and parsed. */
function manyFunctions(imports: unknown): boolean {
  if (!imports || typeof imports !== 'object') return false;
  for (const ns of Object.values(imports as Record<string, unknown>)) {
    if (ns && typeof ns === 'object' && Object.values(ns as ImportNamespace).filter((v) => typeof v === 'function').length >= 16) return true;
  }
  return false;
}

function takeInstance(cap: LoadCapture, result: unknown): void {
  const inst = result instanceof WA.Instance ? result : (result as { instance?: unknown } | null)?.instance;
  if (!(inst instanceof WA.Instance)) return;
  cap.instance = inst;
  if (!cap.memory) cap.memory = Object.values(inst.exports).find((v): v is WasmMemory => v instanceof WA.Memory) ?? null;
}

/**
 * Runs `load` (an Emscripten factory call) with WebAssembly.instantiate / instantiateStreaming
 * wrapped so the first module whose imports are Emscripten's and embind's is instantiated with
 * the hooked imports. Returns what `load` returns and the capture (null when no such module was
 * instantiated, e.g. a custom factory that instantiates otherwise).
 */
export async function withLoadHooks<T>(load: () => Promise<T>): Promise<{ module: T; capture: LoadCapture | null }> {
  const api = WA as unknown as Record<string, unknown>;
  const original = { instantiate: api.instantiate as Fn, instantiateStreaming: api.instantiateStreaming as Fn | undefined };
  let capture: LoadCapture | null = null;
  const restore = () => {
    if (api.instantiate === hookedInstantiate) api.instantiate = original.instantiate;
    if (original.instantiateStreaming && api.instantiateStreaming === hookedStreaming) api.instantiateStreaming = original.instantiateStreaming;
  };
  /**
   * The hooked instantiate: a module with Emscripten-like imports is read into bytes (a streamed
   * Response too), its import section parsed, and instantiated from the bytes with the hooked
   * imports; anything else goes to the original function unchanged.
   */
  const hooked = async (source: unknown, imports: Record<string, unknown>, streaming: boolean): Promise<unknown> => {
    const bytes = streaming ? new Uint8Array(await ((await source) as { arrayBuffer(): Promise<ArrayBuffer> }).arrayBuffer()) : bytesOf(source)!;
    const slots = capture ? null : findImportSlots(bytes);
    const cap: LoadCapture = { registrations: [], instance: null, memory: null, clock: null };
    const hookedImports = slots ? hookImports(imports, slots, cap) : null;
    if (hookedImports) {
      capture = cap;
      restore(); // one module only
    }
    const r = await (original.instantiate as (...a: unknown[]) => Promise<unknown>).call(WA, bytes, hookedImports ?? imports);
    if (hookedImports) takeInstance(cap, r);
    return r;
  };
  const wrap = (fn: Fn, streaming: boolean) =>
    function (this: unknown, source: unknown, imports?: Record<string, unknown>): unknown {
      if (capture || !imports || !manyFunctions(imports) || (!streaming && !bytesOf(source))) return (fn as (...a: unknown[]) => unknown).call(WA, source, imports);
      return hooked(source, imports, streaming);
    };
  const hookedInstantiate = wrap(original.instantiate, false);
  const hookedStreaming = original.instantiateStreaming ? wrap(original.instantiateStreaming, true) : undefined;
  api.instantiate = hookedInstantiate;
  if (hookedStreaming) api.instantiateStreaming = hookedStreaming;
  try {
    const module = await load();
    return { module, capture };
  } finally {
    restore();
  }
}

// ---------------------------------------------------------------- raw calls

/** The binding functions called every frame, with their embind argument types (return type first) and wasm invoker signatures. */
const RAW_SPECS = {
  b2World_Step: ['vppfi', 'void', 'b2WorldId', 'float', 'int'],
  b2CreateBody: ['pppp', 'b2BodyId', 'b2WorldId', 'const b2BodyDef*'],
  b2DestroyBody: ['vpp', 'void', 'b2BodyId'],
  b2CreateCircleShape: ['ppppp', 'b2ShapeId', 'b2BodyId', 'const b2ShapeDef*', 'const b2Circle*'],
  b2Body_GetMassData: ['ppp', 'b2MassData', 'b2BodyId'],
  b2Body_SetMassData: ['vppp', 'void', 'b2BodyId', 'b2MassData'],
  b2Body_SetTransform: ['vpppp', 'void', 'b2BodyId', 'b2Vec2', 'b2Rot'],
  b2Body_SetTargetTransform: ['vpppf', 'void', 'b2BodyId', 'b2Transform', 'float'],
  b2Body_SetLinearVelocity: ['vppp', 'void', 'b2BodyId', 'b2Vec2'],
  b2Body_SetAngularVelocity: ['vppf', 'void', 'b2BodyId', 'float'],
  b2Body_GetAngularVelocity: ['fpp', 'float', 'b2BodyId'],
  b2Body_SetLinearDamping: ['vppf', 'void', 'b2BodyId', 'float'],
  b2Body_SetGravityScale: ['vppf', 'void', 'b2BodyId', 'float'],
  b2Body_ApplyForce: ['vppppi', 'void', 'b2BodyId', 'b2Vec2', 'b2Vec2', 'bool'],
  b2Body_ApplyForceToCenter: ['vpppi', 'void', 'b2BodyId', 'b2Vec2', 'bool'],
  b2Body_ApplyTorque: ['vppfi', 'void', 'b2BodyId', 'float', 'bool'],
  b2Joint_SetLocalFrameA: ['vppp', 'void', 'b2JointId', 'b2Transform'],
  b2DistanceJoint_SetLength: ['vppf', 'void', 'b2JointId', 'float'],
  b2DistanceJoint_SetSpringHertz: ['vppf', 'void', 'b2JointId', 'float'],
  b2DistanceJoint_SetSpringDampingRatio: ['vppf', 'void', 'b2JointId', 'float'],
  b2MotorJoint_SetLinearHertz: ['vppf', 'void', 'b2JointId', 'float'],
  b2MotorJoint_SetLinearDampingRatio: ['vppf', 'void', 'b2JointId', 'float'],
  b2MotorJoint_SetAngularHertz: ['vppf', 'void', 'b2JointId', 'float'],
  b2MotorJoint_SetAngularDampingRatio: ['vppf', 'void', 'b2JointId', 'float'],
  b2PrismaticJoint_SetSpringHertz: ['vppf', 'void', 'b2JointId', 'float'],
  b2PrismaticJoint_SetSpringDampingRatio: ['vppf', 'void', 'b2JointId', 'float'],
} as const;

export type RawName = keyof typeof RAW_SPECS;

/** An embind invoker (wasm) and the C++ function it calls. */
interface Invoker {
  run: (...args: number[]) => number;
  fn: number;
}

/** The ids as the binding hands them out (embind value objects). */
export interface BodyIdLike {
  index1: number;
  world0: number;
  generation: number;
}
export interface WorldIdLike {
  index1: number;
  generation: number;
}

/** The module's parts RawCalls needs. */
export interface RawHost extends HeapSource {
  _malloc(size: number): number;
  _free(at: number): void;
}

/**
 * The per-frame binding calls through embind's invokers: the same C++ invoker and target, ids
 * from a scratch struct in the WASM heap (b2BodyId/b2JointId: int32 index1, uint16 world0,
 * uint16 generation; b2WorldId: uint16 index1, uint16 generation, Box2D's id.h), vectors and
 * transforms by their heap address (embind passes classes by pointer). Named and typed like the
 * binding's functions, so a world calls either.
 */
export class RawCalls {
  private readonly inv: Record<RawName, Invoker>;
  private readonly free: Destructors;
  private readonly heap: HeapView;
  /** Byte address of the scratch id (8 bytes, 8-aligned). */
  private readonly id: number;

  constructor(host: RawHost, memory: WasmMemory | null, inv: Record<RawName, Invoker>, free: Destructors) {
    this.inv = inv;
    this.free = free;
    this.heap = new HeapView(host, memory);
    this.id = host._malloc(16);
    if (!(this.id > 0) || (this.id & 7) !== 0) throw new Error('physics: box2d3 scratch id not allocated');
  }

  private body(b: BodyIdLike): number {
    const h = this.heap;
    h.sync();
    const at = this.id;
    h.i32[at >> 2] = b.index1;
    h.u16[(at + 4) >> 1] = b.world0;
    h.u16[(at + 6) >> 1] = b.generation;
    return at;
  }
  private world(w: WorldIdLike): number {
    const h = this.heap;
    h.sync();
    const at = this.id;
    h.u16[at >> 1] = w.index1;
    h.u16[(at + 2) >> 1] = w.generation;
    return at;
  }

  /** An id the invoker returned (a C++ copy at `at`) as a plain object, the copy freed. */
  private takeId(at: number, free: (at: number) => void): BodyIdLike {
    const h = this.heap;
    h.sync();
    const id = { index1: h.i32[at >> 2], world0: h.u16[(at + 4) >> 1], generation: h.u16[(at + 6) >> 1] };
    free(at);
    return id;
  }

  b2CreateBody(w: WorldIdLike, def: unknown): BodyIdLike {
    const f = this.inv.b2CreateBody;
    return this.takeId(f.run(f.fn, this.world(w), ptrOf(def)), this.free.b2BodyId);
  }
  b2DestroyBody(b: BodyIdLike): void {
    const f = this.inv.b2DestroyBody;
    f.run(f.fn, this.body(b));
  }
  b2CreateCircleShape(b: BodyIdLike, def: unknown, circle: unknown): BodyIdLike {
    const f = this.inv.b2CreateCircleShape;
    return this.takeId(f.run(f.fn, this.body(b), ptrOf(def), ptrOf(circle)), this.free.b2ShapeId);
  }
  /** b2Body_GetMassData copied into the b2MassData handle `into` (no handle made). */
  massDataInto(b: BodyIdLike, into: unknown): void {
    const f = this.inv.b2Body_GetMassData;
    const at = f.run(f.fn, this.body(b));
    const h = this.heap;
    h.sync();
    const dst = ptrOf(into) >> 2, src = at >> 2;
    for (let k = 0; k < MASS_DATA_WORDS; k++) h.i32[dst + k] = h.i32[src + k];
    this.free.b2MassData(at);
  }
  b2Body_SetMassData(b: BodyIdLike, md: unknown): void {
    const f = this.inv.b2Body_SetMassData;
    f.run(f.fn, this.body(b), ptrOf(md));
  }

  b2World_Step(w: WorldIdLike, dt: number, substeps: number): void {
    const f = this.inv.b2World_Step;
    f.run(f.fn, this.world(w), dt, substeps);
  }
  b2Body_SetTransform(b: BodyIdLike, p: unknown, q: unknown): void {
    const f = this.inv.b2Body_SetTransform;
    f.run(f.fn, this.body(b), ptrOf(p), ptrOf(q));
  }
  b2Body_SetTargetTransform(b: BodyIdLike, xf: unknown, dt: number): void {
    const f = this.inv.b2Body_SetTargetTransform;
    f.run(f.fn, this.body(b), ptrOf(xf), dt);
  }
  b2Body_SetLinearVelocity(b: BodyIdLike, v: unknown): void {
    const f = this.inv.b2Body_SetLinearVelocity;
    f.run(f.fn, this.body(b), ptrOf(v));
  }
  b2Body_SetAngularVelocity(b: BodyIdLike, w: number): void {
    const f = this.inv.b2Body_SetAngularVelocity;
    f.run(f.fn, this.body(b), w);
  }
  b2Body_GetAngularVelocity(b: BodyIdLike): number {
    const f = this.inv.b2Body_GetAngularVelocity;
    return f.run(f.fn, this.body(b));
  }
  b2Body_SetLinearDamping(b: BodyIdLike, d: number): void {
    const f = this.inv.b2Body_SetLinearDamping;
    f.run(f.fn, this.body(b), d);
  }
  b2Body_SetGravityScale(b: BodyIdLike, s: number): void {
    const f = this.inv.b2Body_SetGravityScale;
    f.run(f.fn, this.body(b), s);
  }
  b2Body_ApplyForce(b: BodyIdLike, force: unknown, point: unknown, wake: boolean): void {
    const f = this.inv.b2Body_ApplyForce;
    f.run(f.fn, this.body(b), ptrOf(force), ptrOf(point), wake ? 1 : 0);
  }
  b2Body_ApplyForceToCenter(b: BodyIdLike, force: unknown, wake: boolean): void {
    const f = this.inv.b2Body_ApplyForceToCenter;
    f.run(f.fn, this.body(b), ptrOf(force), wake ? 1 : 0);
  }
  b2Body_ApplyTorque(b: BodyIdLike, t: number, wake: boolean): void {
    const f = this.inv.b2Body_ApplyTorque;
    f.run(f.fn, this.body(b), t, wake ? 1 : 0);
  }
  b2Joint_SetLocalFrameA(j: BodyIdLike, xf: unknown): void {
    const f = this.inv.b2Joint_SetLocalFrameA;
    f.run(f.fn, this.body(j), ptrOf(xf));
  }
  b2DistanceJoint_SetLength(j: BodyIdLike, v: number): void {
    this.jointFloat(this.inv.b2DistanceJoint_SetLength, j, v);
  }
  b2DistanceJoint_SetSpringHertz(j: BodyIdLike, v: number): void {
    this.jointFloat(this.inv.b2DistanceJoint_SetSpringHertz, j, v);
  }
  b2DistanceJoint_SetSpringDampingRatio(j: BodyIdLike, v: number): void {
    this.jointFloat(this.inv.b2DistanceJoint_SetSpringDampingRatio, j, v);
  }
  b2MotorJoint_SetLinearHertz(j: BodyIdLike, v: number): void {
    this.jointFloat(this.inv.b2MotorJoint_SetLinearHertz, j, v);
  }
  b2MotorJoint_SetLinearDampingRatio(j: BodyIdLike, v: number): void {
    this.jointFloat(this.inv.b2MotorJoint_SetLinearDampingRatio, j, v);
  }
  b2MotorJoint_SetAngularHertz(j: BodyIdLike, v: number): void {
    this.jointFloat(this.inv.b2MotorJoint_SetAngularHertz, j, v);
  }
  b2MotorJoint_SetAngularDampingRatio(j: BodyIdLike, v: number): void {
    this.jointFloat(this.inv.b2MotorJoint_SetAngularDampingRatio, j, v);
  }
  b2PrismaticJoint_SetSpringHertz(j: BodyIdLike, v: number): void {
    this.jointFloat(this.inv.b2PrismaticJoint_SetSpringHertz, j, v);
  }
  b2PrismaticJoint_SetSpringDampingRatio(j: BodyIdLike, v: number): void {
    this.jointFloat(this.inv.b2PrismaticJoint_SetSpringDampingRatio, j, v);
  }
  private jointFloat(f: Invoker, j: BodyIdLike, v: number): void {
    f.run(f.fn, this.body(j), v);
  }
}

/** b2MassData (Box2D's public math_functions.h / types.h): mass, center (x, y), rotationalInertia, all float. */
const MASS_DATA_WORDS = 4;

/**
 * Frees of the copies the invokers return by value (embind's `new T(result)`: b2BodyId,
 * b2ShapeId, b2MassData, trivially destructible, so C++ delete is the allocator's free).
 */
interface Destructors {
  b2BodyId: (at: number) => void;
  b2ShapeId: (at: number) => void;
  b2MassData: (at: number) => void;
}

/** The Itanium-ABI mangled name embind's type ids carry (std::type_info: vtable, then the name): 'v', 'f', '8b2BodyId', 'PK9b2BodyDef'. */
function mangled(type: string): string {
  const builtin: Record<string, string> = { void: 'v', float: 'f', int: 'i', bool: 'b' };
  if (type in builtin) return builtin[type];
  const m = /^const (\w+)\*$/.exec(type);
  return m ? `PK${m[1].length}${m[1]}` : `${type.length}${type}`;
}

/** A NUL-terminated ASCII string at `at` in the heap. */
function cString(u8: Uint8Array<ArrayBufferLike>, at: number): string {
  let s = '';
  for (let i = at; i < u8.length && u8[i] !== 0; i++) s += String.fromCharCode(u8[i]);
  return s;
}

/**
 * The invokers of RAW_SPECS from what the load hooks saw, or null when any is missing or its
 * wasm signature or embind argument types differ from the spec (another build of the binding).
 */
export function rawCallsFrom(host: RawHost, cap: LoadCapture): RawCalls | null {
  const inst = cap.instance;
  if (!inst) return null;
  const table = Object.values(inst.exports).find((v): v is WasmTable => v instanceof WA.Table);
  if (!table) return null;
  const h = new HeapView(host, cap.memory);
  h.sync();
  const u8 = h.u8, u32 = new Uint32Array(u8.buffer);
  const byName = new Map<string, Registration>();
  for (const r of cap.registrations) {
    const n = cString(u8, r.name);
    // Overloads register one name several times; such a name is not called raw.
    byName.set(n, byName.has(n) ? { ...r, argCount: -1 } : r);
  }
  const inv = {} as Record<RawName, Invoker>;
  for (const [name, [sig, ...types]] of Object.entries(RAW_SPECS) as [RawName, readonly string[]][]) {
    const r = byName.get(name);
    if (!r || r.argCount !== types.length || cString(u8, r.signature) !== sig) return null;
    for (let i = 0; i < types.length; i++) {
      // An embind type id is the address of the type's std::type_info (RTTI), its name pointer the word after the vtable.
      const typeInfo = u32[(r.argTypes >> 2) + i];
      if (!(typeInfo > 0) || cString(u8, u32[(typeInfo >> 2) + 1]) !== mangled(types[i])) return null;
    }
    const call = table.get(r.invoker) as unknown;
    if (typeof call !== 'function') return null;
    inv[name] = { run: call as Invoker['run'], fn: r.fn };
  }
  if (typeof host._free !== 'function') return null;
  const release = (at: number) => host._free(at);
  return new RawCalls(host, cap.memory, inv, { b2BodyId: release, b2ShapeId: release, b2MassData: release });
}
