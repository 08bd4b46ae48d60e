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

// The checks of a definition's fields (shapes, filters: a body made per emitted particle): a value
// that passes costs no string; the field's name (`owner.key`) is built only to throw.
const finite = (v: unknown): v is number => typeof v === 'number' && Number.isFinite(v);

function finiteField(owner: string, key: string, v: unknown, fallback: number): number {
  if (v === undefined) return fallback;
  return finite(v) ? v : checkFinite(`${owner}.${key}`, v);
}

function nonNegativeField(owner: string, key: string, v: unknown, fallback: number): number {
  if (v === undefined) return fallback;
  return finite(v) && v >= 0 ? v : checkNonNegative(`${owner}.${key}`, v);
}

function positiveField(owner: string, key: string, v: unknown): number {
  return finite(v) && v > 0 ? v : checkPositive(`${owner}.${key}`, v);
}

function bitsField(owner: string, key: string, v: unknown, fallback: number): number {
  if (v === undefined) return fallback;
  if (finite(v) && Number.isInteger(v) && v >= 0 && v <= 0xffff) return v;
  const x = checkFinite(`${owner}.${key}`, v);
  throw new Error(`physics: ${owner}.${key} must be an integer in 0..0xffff, got ${x}`);
}

export interface NormalizedFilter {
  category: number;
  mask: number;
  group: number;
}

export function normalizeFilter(name: string, f: CollisionFilter | undefined): NormalizedFilter {
  const group = finiteField(name, 'group', f?.group, 0);
  if (!Number.isInteger(group) || group < -32768 || group > 32767) {
    throw new Error(`physics: ${name}.group must be an integer in -32768..32767, got ${group}`);
  }
  return { category: bitsField(name, 'category', f?.category, 1), mask: bitsField(name, 'mask', f?.mask, 0xffff), group };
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

/** `body.shapes[i]` and `body.shapes[i].filter`, made once per index. */
const shapeNames: string[] = [];
const filterNames: string[] = [];

function shapeName(i: number): string {
  while (shapeNames.length <= i) {
    const n = `body.shapes[${shapeNames.length}]`;
    shapeNames.push(n);
    filterNames.push(`${n}.filter`);
  }
  return shapeNames[i];
}

export function normalizeShape(name: string, s: ShapeDef, filterName = `${name}.filter`): NormalizedShape {
  if (s === null || typeof s !== 'object') throw new Error(`physics: ${name} must be a shape definition`);
  let ox = 0, oy = 0;
  if (s.offset !== undefined) {
    const o = checkPair(`${name}.offset`, s.offset);
    ox = o[0];
    oy = o[1];
  }
  const density = nonNegativeField(name, 'density', s.density, 0);
  const friction = nonNegativeField(name, 'friction', s.friction, DEFAULT_FRICTION);
  const restitution = nonNegativeField(name, 'restitution', s.restitution, 0);
  const filter = normalizeFilter(filterName, s.filter);
  if (s.type === 'box') {
    const hx = positiveField(name, 'halfWidth', s.halfWidth);
    const hy = positiveField(name, 'halfHeight', s.halfHeight);
    const angle = finiteField(name, 'angle', s.angle, 0);
    return { type: 'box', hx, hy, angle, ox, oy, density, friction, restitution, filter };
  }
  if (s.type === 'circle') {
    const r = positiveField(name, 'radius', s.radius);
    return { type: 'circle', hx: r, hy: r, angle: 0, ox, oy, density, friction, restitution, filter };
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
  const position = checkPair('body.position', def.position);
  const x = position[0], y = position[1];
  let vx = 0, vy = 0;
  if (def.velocity !== undefined) {
    const v = checkPair('body.velocity', def.velocity);
    vx = v[0];
    vy = v[1];
  }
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
    shapes: (def.shapes ?? []).map((s, i) => normalizeShape(shapeName(i), s, filterNames[i])),
  };
}
