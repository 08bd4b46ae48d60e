/**
 * Input validation for the physics layer: NaN/Infinity and out-of-range values throw an Error that
 * names the parameter; body, shape and filter definitions are normalised (defaults filled in) for
 * the backends.
 */
import type { BodyDef, BodyKind, CollisionFilter, ShapeDef, Vec2 } from './types';

export const DEFAULT_FRICTION = 0.3;

export function checkFinite(name: string, v: unknown): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) {
    throw new Error(`physics: ${name} must be a finite number, got ${String(v)}`);
  }
  return v;
}

export function checkNonNegative(name: string, v: unknown): number {
  const x = checkFinite(name, v);
  if (x < 0) throw new Error(`physics: ${name} must be >= 0, got ${x}`);
  return x;
}

export function checkPositive(name: string, v: unknown): number {
  const x = checkFinite(name, v);
  if (x <= 0) throw new Error(`physics: ${name} must be > 0, got ${x}`);
  return x;
}

export function checkVec(name: string, v: unknown): Vec2 {
  const a = checkPair(name, v);
  return [a[0], a[1]];
}

/** checkVec without the copy (for the per-frame calls): `v` itself, checked. */
export function checkPair(name: string, v: unknown): ArrayLike<number> {
  if (!Array.isArray(v) && !(v instanceof Float64Array) && !(v instanceof Float32Array)) {
    throw new Error(`physics: ${name} must be an [x, y] pair, got ${String(v)}`);
  }
  const a = v as ArrayLike<unknown>;
  if (a.length < 2) throw new Error(`physics: ${name} must be an [x, y] pair`);
  if (typeof a[0] !== 'number' || !Number.isFinite(a[0])) checkFinite(`${name}[0]`, a[0]);
  if (typeof a[1] !== 'number' || !Number.isFinite(a[1])) checkFinite(`${name}[1]`, a[1]);
  return a as ArrayLike<number>;
}

function optional<T>(v: T | undefined, fallback: T, check: (name: string, x: unknown) => T, name: string): T {
  return v === undefined ? fallback : check(name, v);
}

export interface NormalizedFilter {
  category: number;
  mask: number;
  group: number;
}

export function normalizeFilter(name: string, f: CollisionFilter | undefined): NormalizedFilter {
  const bits = (n: string, v: unknown, dflt: number): number => {
    if (v === undefined) return dflt;
    const x = checkFinite(n, v);
    if (!Number.isInteger(x) || x < 0 || x > 0xffff) throw new Error(`physics: ${n} must be an integer in 0..0xffff, got ${x}`);
    return x;
  };
  const group = f?.group === undefined ? 0 : checkFinite(`${name}.group`, f.group);
  if (!Number.isInteger(group) || group < -32768 || group > 32767) {
    throw new Error(`physics: ${name}.group must be an integer in -32768..32767, got ${group}`);
  }
  return { category: bits(`${name}.category`, f?.category, 1), mask: bits(`${name}.mask`, f?.mask, 0xffff), group };
}

export interface NormalizedShape {
  type: 'box' | 'circle';
  /** Half extents (box) or radius in both (circle), px. */
  hx: number;
  hy: number;
  ox: number;
  oy: number;
  angle: number;
  density: number;
  friction: number;
  restitution: number;
  filter: NormalizedFilter;
}

export function normalizeShape(name: string, s: ShapeDef): NormalizedShape {
  if (s === null || typeof s !== 'object') throw new Error(`physics: ${name} must be a shape definition`);
  const [ox, oy] = s.offset === undefined ? [0, 0] : checkVec(`${name}.offset`, s.offset);
  const common = {
    ox,
    oy,
    density: optional(s.density, 0, checkNonNegative, `${name}.density`),
    friction: optional(s.friction, DEFAULT_FRICTION, checkNonNegative, `${name}.friction`),
    restitution: optional(s.restitution, 0, checkNonNegative, `${name}.restitution`),
    filter: normalizeFilter(`${name}.filter`, s.filter),
  };
  if (s.type === 'box') {
    return {
      type: 'box',
      hx: checkPositive(`${name}.halfWidth`, s.halfWidth),
      hy: checkPositive(`${name}.halfHeight`, s.halfHeight),
      angle: optional(s.angle, 0, checkFinite, `${name}.angle`),
      ...common,
    };
  }
  if (s.type === 'circle') {
    const r = checkPositive(`${name}.radius`, s.radius);
    return { type: 'circle', hx: r, hy: r, angle: 0, ...common };
  }
  throw new Error(`physics: ${name}.type must be 'box' or 'circle'`);
}

export interface NormalizedBody {
  kind: BodyKind;
  x: number;
  y: number;
  angle: number;
  vx: number;
  vy: number;
  w: number;
  mass: number | undefined;
  inertia: number | undefined;
  fixedRotation: boolean;
  linearDamping: number;
  angularDamping: number;
  gravityScale: number;
  bullet: boolean;
  shapes: NormalizedShape[];
}

export function normalizeBody(def: BodyDef): NormalizedBody {
  if (def === null || typeof def !== 'object') throw new Error('physics: body definition required');
  if (def.kind !== 'dynamic' && def.kind !== 'kinematic' && def.kind !== 'static') {
    throw new Error(`physics: body.kind must be 'dynamic', 'kinematic' or 'static', got ${String(def.kind)}`);
  }
  const [x, y] = checkVec('body.position', def.position);
  const [vx, vy] = def.velocity === undefined ? [0, 0] : checkVec('body.velocity', def.velocity);
  return {
    kind: def.kind,
    x,
    y,
    vx,
    vy,
    angle: optional(def.angle, 0, checkFinite, 'body.angle'),
    w: optional(def.angularVelocity, 0, checkFinite, 'body.angularVelocity'),
    mass: def.mass === undefined ? undefined : checkPositive('body.mass', def.mass),
    inertia: def.inertia === undefined ? undefined : checkPositive('body.inertia', def.inertia),
    fixedRotation: !!def.fixedRotation,
    linearDamping: optional(def.linearDamping, 0, checkNonNegative, 'body.linearDamping'),
    angularDamping: optional(def.angularDamping, 0, checkNonNegative, 'body.angularDamping'),
    gravityScale: optional(def.gravityScale, 1, checkFinite, 'body.gravityScale'),
    bullet: !!def.bullet,
    shapes: (def.shapes ?? []).map((s, i) => normalizeShape(`body.shapes[${i}]`, s)),
  };
}
