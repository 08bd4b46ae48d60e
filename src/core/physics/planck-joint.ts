/**
 * A soft spring joint for planck.js, which lacks zero-length, angular and prismatic-axis springs.
 * It plugs into planck's island solver (init/solve velocity constraints with warm starting) and
 * uses Box2D v3's soft-constraint coefficients (soft.ts makeSoft), so its maths matches the
 * box2d3 backend's motor/distance/prismatic springs. Modes:
 *   point    – zero-length 2D spring between two anchors (direction defined at any distance);
 *   distance – 1D spring along the anchor-to-anchor line with a rest length;
 *   axis     – 1D spring along an axis fixed in body A (prismatic joint's spring);
 *   angle    – angular spring on angle(B) - angle(A) - reference (wrapped to [-π, π]).
 * Lengths are in metres here; planck.ts converts.
 *
 * The solver steps are module functions over the joint's own Float64Array `k` (its per-substep
 * constants and accumulated impulses) and a Float64Array of solver velocities (v.x, v.y, w of a
 * body at offsets a and b): planck-joints-packed.ts runs them over one array holding the whole
 * island's velocities; the planck methods below (planck's own solver, in worlds that may sleep)
 * copy the two bodies' velocities into a 6-double scratch, run the same functions and copy them
 * back (copies are exact, so both paths give the same bits).
 */
import { Joint, Vec2 as PVec2, type Body, type TimeStep } from 'planck';
import { softInto, wrapAngle } from './soft';
import { TRIG, trigOfPosition } from './planck-trig';

export type SoftMode = 'point' | 'distance' | 'axis' | 'angle';

/** The planck body internals the solver exposes to joints (stripped from planck's typings). */
export interface BodyInternals {
  m_invMass: number;
  m_invI: number;
  m_sweep: { localCenter: { x: number; y: number } };
  c_position: { c: { x: number; y: number }; a: number };
  c_velocity: { v: { x: number; y: number }; w: number };
}

export interface SoftJointOptions {
  mode: SoftMode;
  hz: number;
  zeta: number;
  /** Rest length (distance), rest translation (axis), reference angle (angle); metres/radians. */
  rest: number;
  localAnchorA?: { x: number; y: number };
  localAnchorB?: { x: number; y: number };
  /** Unit axis in A's local frame (axis mode). */
  localAxisA?: { x: number; y: number };
}

const internals = (b: Body): BodyInternals => b as unknown as BodyInternals;

/** The modes as small integers for the solver's branches. */
const POINT = 0, DISTANCE = 1, AXIS = 2, ANGLE = 3;
const MODE_CODE: Record<SoftMode, number> = { point: POINT, distance: DISTANCE, axis: AXIS, angle: ANGLE };

/**
 * What a joint's velocity iterations run this substep, as its init returns it (planck-rigid.ts
 * continues the numbering): nothing (an inactive spring), or one of the spring kernels.
 */
export const SOFT_OFF = 0, SOFT_POINT = 1, SOFT_LINE = 2, SOFT_ANGLE = 3;

/**
 * The spring's `k`: inverse masses, arms rA/rB, direction u and its lever arms a1/a2 (distance,
 * axis), the scalar effective mass or the 2x2 inverse (point: k11, k12, k22), bias, the soft
 * coefficients, the accumulated impulse (x, y for point; x only for the scalar modes), and the
 * impulse handed to the apply step (px, py).
 */
const MA = 0, MB = 1, IA = 2, IB = 3, RAX = 4, RAY = 5, RBX = 6, RBY = 7, UX = 8, UY = 9, A1 = 10, A2 = 11;
const MASS = 12, K11 = 13, K12 = 14, K22 = 15, BX = 16, BY = 17, MS = 18, IS = 19, IX = 20, IY = 21, PX = 22, PY = 23;
const SOFT_SIZE = 24;

/** softInto's output (massScale, impulseScale), copied into `k`. */
const SOFT = { massScale: 0.5, impulseScale: 0.5 };

/**
 * The impulse in k[PX], k[PY] (k[PX] only for the scalar modes) on the velocities at a and b, as
 * planck applies an impulse: vA -= mA·P, wA -= iA·LA, vB += mB·P, wB += iB·LB (LA, LB: the
 * angular parts). The impulse goes through `k`: a double passed to a function V8 does not inline
 * is boxed (octopus: 4 substeps × 8 iterations × 393 springs a frame).
 */
function applySoft(k: Float64Array, V: Float64Array, a: number, b: number, kind: number): void {
  const px = k[PX];
  if (kind === SOFT_ANGLE) {
    V[a + 2] -= k[IA] * px;
    V[b + 2] += k[IB] * px;
    return;
  }
  let Px = px, Py = k[PY], LA: number, LB: number;
  if (kind === SOFT_POINT) {
    LA = k[RAX] * Py - k[RAY] * Px;
    LB = k[RBX] * Py - k[RBY] * Px;
  } else {
    Px = px * k[UX];
    Py = px * k[UY];
    LA = px * k[A1];
    LB = px * k[A2];
  }
  const mA = k[MA], mB = k[MB];
  V[a] -= mA * Px;
  V[a + 1] -= mA * Py;
  V[a + 2] -= k[IA] * LA;
  V[b] += mB * Px;
  V[b + 1] += mB * Py;
  V[b + 2] += k[IB] * LB;
}

/**
 * The spring's initVelocityConstraints: its constants for this substep into j.k, the warm start
 * (the last impulse, scaled by dtRatio) on the velocities at a and b. Returns the kernel its
 * velocity iterations run.
 */
export function initSoft(j: SoftSpringJoint, step: TimeStep, V: Float64Array, a: number, b: number): number {
  const k = j.k;
  const A = j.A, B = j.B;
  const mA = (k[MA] = A.m_invMass);
  const mB = (k[MB] = B.m_invMass);
  const iA = (k[IA] = A.m_invI);
  const iB = (k[IB] = B.m_invI);
  const biasRate = softInto(j.hz, j.zeta, step.dt, SOFT);
  k[MS] = SOFT.massScale;
  k[IS] = SOFT.impulseScale;
  if (!(j.hz > 0 && mA + mB > 0)) {
    k[IX] = 0;
    k[IY] = 0;
    return SOFT_OFF;
  }
  const m = j.m;
  let kind: number;
  if (m === ANGLE) {
    const kk = iA + iB;
    k[MASS] = kk > 0 ? 1 / kk : 0;
    // An angular spring between bodies that cannot turn still warm-starts (planck-style: with
    // zero inverse inertias it changes nothing) but is left out of the iterations.
    kind = kk > 0 ? SOFT_ANGLE : SOFT_OFF;
    k[BX] = biasRate * wrapAngle(B.c_position.a - A.c_position.a - j.rest);
  } else {
    // Math.cos / Math.sin of the solver angles, remembered per body (planck-trig.ts).
    trigOfPosition(A);
    const ca = TRIG[1];
    const sa = TRIG[0];
    trigOfPosition(B);
    const cb = TRIG[1];
    const sb = TRIG[0];
    const lcA = A.m_sweep.localCenter;
    const lcB = B.m_sweep.localCenter;
    const pax = j.lax - lcA.x;
    const pay = j.lay - lcA.y;
    const pbx = j.lbx - lcB.x;
    const pby = j.lby - lcB.y;
    const rAx = (k[RAX] = ca * pax - sa * pay);
    const rAy = (k[RAY] = sa * pax + ca * pay);
    const rBx = (k[RBX] = cb * pbx - sb * pby);
    const rBy = (k[RBY] = sb * pbx + cb * pby);
    const cA = A.c_position.c;
    const cB = B.c_position.c;
    const dx = cB.x + rBx - cA.x - rAx;
    const dy = cB.y + rBy - cA.y - rAy;
    if (m === POINT) {
      // The 2x2 point-constraint mass matrix, inverted (Box2D's b2MotorJoint linear part).
      const a11 = mA + mB + rAy * rAy * iA + rBy * rBy * iB;
      const a12 = -rAy * rAx * iA - rBy * rBx * iB;
      const a22 = mA + mB + rAx * rAx * iA + rBx * rBx * iB;
      let det = a11 * a22 - a12 * a12;
      det = det !== 0 ? 1 / det : 0;
      k[K11] = det * a22;
      k[K12] = -det * a12;
      k[K22] = det * a11;
      k[BX] = biasRate * dx;
      k[BY] = biasRate * dy;
      kind = SOFT_POINT;
    } else {
      let C: number, ux: number, uy: number, a1: number;
      if (m === DISTANCE) {
        // b2Length's sqrt (Math.hypot is slower and allocates its result).
        const len = Math.sqrt(dx * dx + dy * dy);
        if (len < 1e-9) {
          k[IX] = 0;
          return SOFT_OFF;
        }
        ux = k[UX] = dx / len;
        uy = k[UY] = dy / len;
        a1 = k[A1] = rAx * uy - rAy * ux;
        C = len - j.rest;
      } else {
        ux = k[UX] = ca * j.axx - sa * j.axy;
        uy = k[UY] = sa * j.axx + ca * j.axy;
        // Lever arm of A includes the separation d (the axis is attached to A).
        a1 = k[A1] = (dx + rAx) * uy - (dy + rAy) * ux;
        C = dx * ux + dy * uy - j.rest;
      }
      const a2 = (k[A2] = rBx * uy - rBy * ux);
      const kk = mA + mB + iA * a1 * a1 + iB * a2 * a2;
      k[MASS] = kk > 0 ? 1 / kk : 0;
      k[BX] = biasRate * C;
      kind = SOFT_LINE;
    }
  }
  if (step.warmStarting) {
    k[IX] *= step.dtRatio;
    k[IY] *= step.dtRatio;
    k[PX] = k[IX];
    k[PY] = k[IY];
    applySoft(k, V, a, b, m === ANGLE ? SOFT_ANGLE : m === POINT ? SOFT_POINT : SOFT_LINE);
  } else {
    k[IX] = 0;
    k[IY] = 0;
  }
  return kind;
}

/**
 * One velocity iteration of a point spring: the soft 2D impulse
 * -massScale·K⁻¹·(Cdot + bias) - impulseScale·accumulated (Box2D v3's soft step).
 */
export function solveSoftPoint(k: Float64Array, V: Float64Array, a: number, b: number): void {
  const wA = V[a + 2], wB = V[b + 2];
  const cx = V[b] - wB * k[RBY] - V[a] + wA * k[RAY] + k[BX];
  const cy = V[b + 1] + wB * k[RBX] - V[a + 1] - wA * k[RAX] + k[BY];
  const bx = k[K11] * cx + k[K12] * cy;
  const by = k[K12] * cx + k[K22] * cy;
  const ms = k[MS], is = k[IS];
  const impX = -ms * bx - is * k[IX];
  const impY = -ms * by - is * k[IY];
  k[IX] += impX;
  k[IY] += impY;
  k[PX] = impX;
  k[PY] = impY;
  applySoft(k, V, a, b, SOFT_POINT);
}

/** One velocity iteration of a distance or axis spring (1D along u). */
export function solveSoftLine(k: Float64Array, V: Float64Array, a: number, b: number): void {
  const cdot = k[UX] * (V[b] - V[a]) + k[UY] * (V[b + 1] - V[a + 1]) + k[A2] * V[b + 2] - k[A1] * V[a + 2];
  const imp = -k[MS] * k[MASS] * (cdot + k[BX]) - k[IS] * k[IX];
  k[IX] += imp;
  k[PX] = imp;
  applySoft(k, V, a, b, SOFT_LINE);
}

/** One velocity iteration of an angular spring. */
export function solveSoftAngle(k: Float64Array, V: Float64Array, a: number, b: number): void {
  const cdot = V[b + 2] - V[a + 2];
  const imp = -k[MS] * k[MASS] * (cdot + k[BX]) - k[IS] * k[IX];
  k[IX] += imp;
  k[PX] = imp;
  applySoft(k, V, a, b, SOFT_ANGLE);
}

/** Scratch velocities of the two bodies for the planck-method path (A at 0, B at 3). */
export const V6 = new Float64Array(6);

/**
 * The two bodies' solver velocities into V (A at 0, B at 3); returns B's offset, 0 when both are
 * one body (then every step reads what the one before wrote, as on planck's objects).
 */
export function loadPair(A: BodyInternals, B: BodyInternals, V: Float64Array): number {
  const va = A.c_velocity, vb = B.c_velocity;
  V[0] = va.v.x;
  V[1] = va.v.y;
  V[2] = va.w;
  if (A === B) return 0;
  V[3] = vb.v.x;
  V[4] = vb.v.y;
  V[5] = vb.w;
  return 3;
}

/** V back into the two bodies' solver velocities. */
export function storePair(A: BodyInternals, B: BodyInternals, V: Float64Array): void {
  const va = A.c_velocity, vb = B.c_velocity;
  va.v.x = V[0];
  va.v.y = V[1];
  va.w = V[2];
  if (A === B) return;
  vb.v.x = V[3];
  vb.v.y = V[4];
  vb.w = V[5];
}

export class SoftSpringJoint extends Joint {
  readonly mode: SoftMode;
  /** No position correction (planck-island.ts leaves it out of the position iterations). */
  readonly softOnly = true;
  hz: number;
  zeta: number;
  rest: number;
  /** The anchors and the axis in the bodies' frames. */
  readonly lax: number;
  readonly lay: number;
  readonly lbx: number;
  readonly lby: number;
  readonly axx: number;
  readonly axy: number;
  /** The mode's code and the two bodies' solver state (fixed objects in planck). */
  readonly m: number;
  readonly A: BodyInternals;
  readonly B: BodyInternals;
  /** Per-substep constants and accumulated impulses (layout above). */
  readonly k = new Float64Array(SOFT_SIZE);
  /** The kernel of this substep's iterations on the planck-method path. */
  private kind = SOFT_OFF;

  constructor(bodyA: Body, bodyB: Body, o: SoftJointOptions) {
    super({ collideConnected: true }, bodyA, bodyB);
    this.m_type = 'sm-soft-spring';
    this.mode = o.mode;
    this.hz = o.hz;
    this.zeta = o.zeta;
    this.rest = o.rest;
    this.lax = o.localAnchorA?.x ?? 0;
    this.lay = o.localAnchorA?.y ?? 0;
    this.lbx = o.localAnchorB?.x ?? 0;
    this.lby = o.localAnchorB?.y ?? 0;
    this.axx = o.localAxisA?.x ?? 1;
    this.axy = o.localAxisA?.y ?? 0;
    this.m = MODE_CODE[o.mode];
    this.A = internals(bodyA);
    this.B = internals(bodyB);
  }

  /** planck's Joint declares m_type internal; keep it writable here. */
  private declare m_type: string;

  /** The accumulated impulse (x, y for point; x only for the scalar modes). */
  get ix(): number {
    return this.k[IX];
  }
  get iy(): number {
    return this.k[IY];
  }

  getAnchorA(): PVec2 {
    return this.getBodyA().getWorldPoint(PVec2(this.lax, this.lay));
  }
  getAnchorB(): PVec2 {
    return this.getBodyB().getWorldPoint(PVec2(this.lbx, this.lby));
  }
  getReactionForce(inv_dt: number): PVec2 {
    const k = this.k;
    if (this.mode === 'angle') return PVec2(0, 0);
    if (this.mode === 'point') return PVec2(k[IX] * inv_dt, k[IY] * inv_dt);
    return PVec2(k[IX] * k[UX] * inv_dt, k[IX] * k[UY] * inv_dt);
  }
  getReactionTorque(inv_dt: number): number {
    return this.mode === 'angle' ? this.k[IX] * inv_dt : 0;
  }
  _reset(): void {}

  initVelocityConstraints(step: TimeStep): void {
    const b = loadPair(this.A, this.B, V6);
    this.kind = initSoft(this, step, V6, 0, b);
    storePair(this.A, this.B, V6);
  }

  solveVelocityConstraints(): void {
    const kind = this.kind;
    if (kind === SOFT_OFF) return;
    const b = loadPair(this.A, this.B, V6);
    if (kind === SOFT_POINT) solveSoftPoint(this.k, V6, 0, b);
    else if (kind === SOFT_LINE) solveSoftLine(this.k, V6, 0, b);
    else solveSoftAngle(this.k, V6, 0, b);
    storePair(this.A, this.B, V6);
  }

  solvePositionConstraints(): boolean {
    return true; // springs are soft: no position projection
  }
}
