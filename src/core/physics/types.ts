/**
 * Physics backend interface for the secondary-motion rigs (follow, rest pose, collision rigs and
 * particles). Everything here is in character space: pixels, y down, seconds, radians, and
 * "mass units" for mass. Backends (planck.ts, box2d3.ts) convert to metres internally.
 *
 * Springs are specified by natural frequency (Hz) and damping ratio, relative to the effective
 * mass of the two bodies they join, so the same numbers mean the same motion at any frame rate
 * and substep count (see docs/physics-backends.md).
 */

/** A 2D vector in pixels (or pixels per second, etc.). */
export type Vec2 = readonly [number, number];

/** Opaque handle of a body. Never reused within one world. */
export type BodyId = number;
/** Opaque handle of a joint or spring. Never reused within one world. */
export type JointId = number;

export type BackendName = 'planck' | 'box2d3';

/**
 * dynamic: simulated point mass / rigid body.
 * kinematic: moved by the caller with setKinematicTarget (infinite mass, pushes dynamics).
 * static: never moves.
 */
export type BodyKind = 'dynamic' | 'kinematic' | 'static';

/**
 * Collision filtering, Box2D semantics. Two shapes collide when
 *   (a.group === b.group && a.group !== 0) ? a.group > 0
 *   : (a.category & b.mask) !== 0 && (b.category & a.mask) !== 0.
 * So give all rectangles of one rig the same negative group to stop them colliding with each
 * other while still colliding with other rigs and particles. Bits are limited to 16 (0..0xffff).
 */
export interface CollisionFilter {
  /** Category bits of this shape. Default 0x0001. */
  category?: number;
  /** Categories this shape collides with. Default 0xffff. */
  mask?: number;
  /** Group index (integer, -32768..32767). Default 0 (no group). */
  group?: number;
}

interface ShapeCommon {
  /** Centre of the shape in body-local pixels. Default [0, 0]. */
  offset?: Vec2;
  /** Mass per square pixel. Default 0 (the shape adds no mass; use BodyDef.mass). */
  density?: number;
  /** Coulomb friction coefficient, default 0.3. */
  friction?: number;
  /** Restitution (bounciness) 0..1, default 0. */
  restitution?: number;
  filter?: CollisionFilter;
}

/** A rectangle; thin ones are the collision rig's segments. */
export interface BoxShapeDef extends ShapeCommon {
  type: 'box';
  halfWidth: number;
  halfHeight: number;
  /** Rotation of the box relative to the body, radians. Default 0. */
  angle?: number;
}

export interface CircleShapeDef extends ShapeCommon {
  type: 'circle';
  radius: number;
}

export type ShapeDef = BoxShapeDef | CircleShapeDef;

export interface BodyDef {
  kind: BodyKind;
  /** World position of the body origin, pixels. */
  position: Vec2;
  /** Radians (y down, so positive is clockwise on screen). Default 0. */
  angle?: number;
  /** Initial velocity, px/s. Default [0, 0]. */
  velocity?: Vec2;
  /** Initial angular velocity, rad/s. Default 0. */
  angularVelocity?: number;
  /**
   * Mass of a dynamic body. Overrides the mass from shape densities (inertia is scaled to
   * match). A dynamic body with neither mass nor dense shapes gets mass 1.
   */
  mass?: number;
  /**
   * Rotational inertia about the centre of mass, mass·px². Only used when the body has no dense
   * shapes; default that of a disc of radius 8 px.
   */
  inertia?: number;
  /** Lock rotation (point masses). Default false. */
  fixedRotation?: boolean;
  /** Linear damping, 1/s (v *= 1/(1 + h·d) each substep). Default 0. */
  linearDamping?: number;
  /** Angular damping, 1/s. Default 0. */
  angularDamping?: number;
  /** Multiplier on world gravity. Default 1. */
  gravityScale?: number;
  /** Continuous collision against other dynamic bodies too (fast particles). Default false. */
  bullet?: boolean;
  shapes?: readonly ShapeDef[];
}

/** Spring softness. frequencyHz <= 0 switches the spring off (no force). */
export interface SpringParams {
  /** Natural frequency of the two bodies on this spring alone, Hz. */
  frequencyHz: number;
  /** 0 = undamped, 1 = critically damped. */
  dampingRatio: number;
}

/**
 * A linear spring between anchor points of two bodies. restLength 0 makes a zero-length
 * (point-to-point, 2D) spring, e.g. a response handle pulled to its reference point; it has a
 * well-defined direction at any distance. restLength > 0 makes a 1D spring along the line
 * between the anchors (undefined direction when the anchors coincide).
 */
export interface LinearSpringDef extends SpringParams {
  bodyA: BodyId;
  bodyB: BodyId;
  /** Anchor on A in A's local pixels. Default [0, 0] (the body origin). */
  localAnchorA?: Vec2;
  /** Anchor on B in B's local pixels. Default [0, 0]. */
  localAnchorB?: Vec2;
  /** Rest length, pixels. 0 = zero-length spring (fixed at creation: 0 stays 0). */
  restLength: number;
}

/** Keeps angle(B) - angle(A) near referenceAngle; no positional constraint. */
export interface AngularSpringDef extends SpringParams {
  bodyA: BodyId;
  bodyB: BodyId;
  /** Rest relative angle, radians. Default: the relative angle at creation. */
  referenceAngle?: number;
}

/** Revolute joint ("pivot"): the two bodies share a world point and rotate freely about it. */
export interface PivotDef {
  bodyA: BodyId;
  bodyB: BodyId;
  /** The shared point in world pixels at creation. */
  anchor: Vec2;
  /** Let the two bodies' shapes collide. Default false. */
  collideConnected?: boolean;
  /** Optional limits on angle(B) - angle(A) relative to the creation pose, radians. */
  lowerAngle?: number;
  upperAngle?: number;
}

/**
 * Prismatic joint with a spring along the axis: B slides along an axis fixed in A, relative
 * rotation locked. The collision rig joins its two thin rectangles with this.
 */
export interface PrismaticDef extends SpringParams {
  bodyA: BodyId;
  bodyB: BodyId;
  /** A world point on both bodies at creation (pixels). */
  anchor: Vec2;
  /** World direction of the axis at creation (any length > 0). */
  axis: Vec2;
  /** Spring rest translation along the axis relative to the creation pose, pixels. Default 0. */
  restTranslation?: number;
  /** Optional translation limits relative to the creation pose, pixels. */
  lowerTranslation?: number;
  upperTranslation?: number;
  collideConnected?: boolean;
}

/** In-place parameter update for springs (linear, angular, prismatic). Omitted fields keep. */
export interface SpringUpdate {
  frequencyHz?: number;
  dampingRatio?: number;
  /** Linear springs with restLength > 0 only. */
  restLength?: number;
  /** Angular springs only. */
  referenceAngle?: number;
}

export interface WorldOptions {
  /** Gravity, px/s². Default [0, 0]. */
  gravity?: Vec2;
  /** Internal scale. Default 64 px = 1 m, which suits Box2D's tolerances for 10..1000 px parts. */
  pixelsPerMeter?: number;
  /** planck only: velocity iterations per substep (default 8). */
  velocityIterations?: number;
  /** planck only: position iterations per substep (default 3). */
  positionIterations?: number;
  /** box2d3 only: how to find and load the WASM module (see box2d3.ts). */
  box2d3?: Box2D3LoadOptions;
}

export interface Box2D3LoadOptions {
  /**
   * Emscripten locateFile(path, scriptDirectory) → URL of the .wasm file. Use it when a bundler
   * moves the file, e.g. with Vite: `locateFile: () => wasmUrl` where wasmUrl comes from a
   * `?url` import. Default: the package's own `new URL('Box2D.*.wasm', import.meta.url)`.
   */
  locateFile?: (path: string, scriptDirectory: string) => string;
  /** Bytes of the .wasm file, to skip fetching altogether. */
  wasmBinary?: ArrayBuffer | Uint8Array;
  /** Replace the module factory (e.g. the compat build when not cross-origin isolated). */
  factory?: (options: Record<string, unknown>) => Promise<unknown>;
}

/** Counts and last-step timing, for HUDs and tests. */
export interface WorldStats {
  bodies: number;
  joints: number;
  /** Wall time of the last step() call, ms. */
  lastStepMs: number;
}

export interface PhysicsWorld {
  readonly backend: BackendName;
  readonly pixelsPerMeter: number;

  // ---- bodies ----
  createBody(def: BodyDef): BodyId;
  /** Destroys the body, its shapes and every joint attached to it. */
  destroyBody(id: BodyId): void;
  hasBody(id: BodyId): boolean;
  /** Replace the collision filter of all the body's shapes. */
  setFilter(id: BodyId, filter: CollisionFilter): void;

  getPosition(id: BodyId): [number, number];
  getAngle(id: BodyId): number;
  getVelocity(id: BodyId): [number, number];
  getAngularVelocity(id: BodyId): number;
  getMass(id: BodyId): number;
  /** Teleport a body (any kind); keeps velocity. */
  setTransform(id: BodyId, position: Vec2, angle?: number): void;
  setVelocity(id: BodyId, velocity: Vec2): void;
  setAngularVelocity(id: BodyId, omega: number): void;
  setLinearDamping(id: BodyId, damping: number): void;
  setGravityScale(id: BodyId, scale: number): void;
  /**
   * Constant force (mass·px/s²) during the next step() call only, all substeps. Applied at a
   * world point (pixels) when given, else at the centre of mass. Accumulates within a frame.
   */
  applyForce(id: BodyId, force: Vec2, point?: Vec2): void;
  /** Constant torque during the next step() call, mass·px²/s². */
  applyTorque(id: BodyId, torque: number): void;
  /**
   * Kinematic bodies: during the next step(dt) the body moves at constant velocity so that it
   * arrives exactly at this pose at the end of the frame. teleport = jump there now with zero
   * velocity (scene cuts). A kinematic body with no new target in a frame stays where it is.
   */
  setKinematicTarget(id: BodyId, position: Vec2, angle?: number, teleport?: boolean): void;

  /**
   * Batched reads (cheap on box2d3 compared to per-body getters): writes x, y per body into out
   * (length >= 2n) / x, y, angle per body (length >= 3n) / vx, vy per body. Returns out.
   */
  readPositions(ids: ArrayLike<BodyId>, out: Float64Array): Float64Array;
  readTransforms(ids: ArrayLike<BodyId>, out: Float64Array): Float64Array;
  readVelocities(ids: ArrayLike<BodyId>, out: Float64Array): Float64Array;
  /** Total kinetic energy of dynamic bodies, mass·px²/s² (runaway detection). */
  kineticEnergy(): number;

  // ---- joints and springs ----
  createSpring(def: LinearSpringDef): JointId;
  createAngularSpring(def: AngularSpringDef): JointId;
  createPivot(def: PivotDef): JointId;
  createPrismatic(def: PrismaticDef): JointId;
  /** Change spring parameters in place; takes effect on the next step. */
  setSpringParams(id: JointId, update: SpringUpdate): void;
  /**
   * setSpringParams(ids[i], { restLength: lengths[i] }) for each i in order, for the per-frame
   * updates of many springs: the numbers come in an array, so the call allocates nothing.
   */
  setSpringRestLengths(ids: ArrayLike<JointId>, lengths: ArrayLike<number>): void;
  /** setSpringParams(ids[i], { referenceAngle: angles[i] }) for each i in order, likewise. */
  setSpringReferenceAngles(ids: ArrayLike<JointId>, angles: ArrayLike<number>): void;
  destroyJoint(id: JointId): void;
  hasJoint(id: JointId): boolean;

  // ---- world ----
  setGravity(gravity: Vec2): void;
  getGravity(): [number, number];
  /** Advance one animation frame of dt seconds (e.g. 1/24) in `substeps` equal substeps. */
  step(dt: number, substeps: number): void;
  stats(): WorldStats;
  /** Free everything (WASM memory on box2d3). The world is unusable afterwards. */
  destroy(): void;
}
