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

export class SoftSpringJoint extends Joint {
  readonly mode: SoftMode;
  /** No position correction (planck-island.ts leaves it out of the position iterations). */
  readonly softOnly = true;
  hz: number;
  zeta: number;
  rest: number;
  private readonly lax: number;
  private readonly lay: number;
  private readonly lbx: number;
  private readonly lby: number;
  private readonly axx: number;
  private readonly axy: number;
  /** The mode's code, the two bodies' solver state and their solver velocities (fixed objects in planck). */
  private readonly m: number;
  private readonly A: BodyInternals;
  private readonly B: BodyInternals;
  private readonly vA: BodyInternals['c_velocity'];
  private readonly vB: BodyInternals['c_velocity'];

  // Per-step solver state.
  private active = false;
  private mA = 0;
  private mB = 0;
  private iA = 0;
  private iB = 0;
  private rAx = 0;
  private rAy = 0;
  private rBx = 0;
  private rBy = 0;
  /** Direction (distance/axis) and its angular lever arms. */
  private ux = 0;
  private uy = 0;
  private a1 = 0;
  private a2 = 0;
  /** Scalar effective mass or the 2x2 inverse (point mode: k11, k12, k22). */
  private mass = 0;
  private k11 = 0;
  private k12 = 0;
  private k22 = 0;
  private biasX = 0;
  private biasY = 0;
  massScale = 0;
  impulseScale = 0;
  /** Accumulated impulses (x, y for point; x only for the scalar modes). */
  private ix = 0;
  private iy = 0;
  /**
   * The impulse apply() applies, handed over in fields: as arguments of a call TurboFan does not
   * inline, each double was boxed (≈ 44 kB a frame on the octopus, 4 substeps × 8 iterations × 393
   * springs). NaN at first so the fields hold doubles from the start.
   */
  private impulseX = NaN;
  private impulseY = NaN;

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
    this.vA = this.A.c_velocity;
    this.vB = this.B.c_velocity;
  }

  /** planck's Joint declares m_type internal; keep it writable here. */
  private declare m_type: string;

  getAnchorA(): PVec2 {
    return this.getBodyA().getWorldPoint(PVec2(this.lax, this.lay));
  }
  getAnchorB(): PVec2 {
    return this.getBodyB().getWorldPoint(PVec2(this.lbx, this.lby));
  }
  getReactionForce(inv_dt: number): PVec2 {
    if (this.mode === 'angle') return PVec2(0, 0);
    if (this.mode === 'point') return PVec2(this.ix * inv_dt, this.iy * inv_dt);
    return PVec2(this.ix * this.ux * inv_dt, this.ix * this.uy * inv_dt);
  }
  getReactionTorque(inv_dt: number): number {
    return this.mode === 'angle' ? this.ix * inv_dt : 0;
  }
  _reset(): void {}

  initVelocityConstraints(step: TimeStep): void {
    const A = this.A;
    const B = this.B;
    this.mA = A.m_invMass;
    this.mB = B.m_invMass;
    this.iA = A.m_invI;
    this.iB = B.m_invI;
    const h = step.dt;
    const biasRate = softInto(this.hz, this.zeta, h, this);
    this.active = this.hz > 0 && this.mA + this.mB > 0;
    if (!this.active) {
      this.ix = 0;
      this.iy = 0;
      return;
    }
    const aA = A.c_position.a;
    const aB = B.c_position.a;
    const cA = A.c_position.c;
    const cB = B.c_position.c;
    const m = this.m;

    if (m === ANGLE) {
      const k = this.iA + this.iB;
      this.mass = k > 0 ? 1 / k : 0;
      this.active = k > 0;
      this.biasX = biasRate * wrapAngle(aB - aA - this.rest);
    } else {
      // Math.cos / Math.sin of aA and aB, remembered per body (planck-trig.ts).
      trigOfPosition(A);
      const ca = TRIG[1];
      const sa = TRIG[0];
      trigOfPosition(B);
      const cb = TRIG[1];
      const sb = TRIG[0];
      const lcA = A.m_sweep.localCenter;
      const lcB = B.m_sweep.localCenter;
      const pax = this.lax - lcA.x;
      const pay = this.lay - lcA.y;
      const pbx = this.lbx - lcB.x;
      const pby = this.lby - lcB.y;
      const rAx = (this.rAx = ca * pax - sa * pay);
      const rAy = (this.rAy = sa * pax + ca * pay);
      const rBx = (this.rBx = cb * pbx - sb * pby);
      const rBy = (this.rBy = sb * pbx + cb * pby);
      const dx = cB.x + rBx - cA.x - rAx;
      const dy = cB.y + rBy - cA.y - rAy;
      const mA = this.mA, mB = this.mB, iA = this.iA, iB = this.iB;

      if (m === POINT) {
        const a11 = mA + mB + rAy * rAy * iA + rBy * rBy * iB;
        const a12 = -rAy * rAx * iA - rBy * rBx * iB;
        const a22 = mA + mB + rAx * rAx * iA + rBx * rBx * iB;
        let det = a11 * a22 - a12 * a12;
        det = det !== 0 ? 1 / det : 0;
        this.k11 = det * a22;
        this.k12 = -det * a12;
        this.k22 = det * a11;
        this.biasX = biasRate * dx;
        this.biasY = biasRate * dy;
      } else {
        let C: number;
        if (m === DISTANCE) {
          // b2Length's sqrt (Math.hypot is slower and allocates its result).
          const len = Math.sqrt(dx * dx + dy * dy);
          if (len < 1e-9) {
            this.active = false;
            this.ix = 0;
            return;
          }
          this.ux = dx / len;
          this.uy = dy / len;
          this.a1 = rAx * this.uy - rAy * this.ux;
          this.a2 = rBx * this.uy - rBy * this.ux;
          C = len - this.rest;
        } else {
          this.ux = ca * this.axx - sa * this.axy;
          this.uy = sa * this.axx + ca * this.axy;
          // Lever arm of A includes the separation d (the axis is attached to A).
          this.a1 = (dx + rAx) * this.uy - (dy + rAy) * this.ux;
          this.a2 = rBx * this.uy - rBy * this.ux;
          C = dx * this.ux + dy * this.uy - this.rest;
        }
        const k = mA + mB + iA * this.a1 * this.a1 + iB * this.a2 * this.a2;
        this.mass = k > 0 ? 1 / k : 0;
        this.biasX = biasRate * C;
      }
    }

    if (step.warmStarting) {
      this.ix *= step.dtRatio;
      this.iy *= step.dtRatio;
      this.impulseX = this.ix;
      this.impulseY = this.iy;
      this.apply();
    } else {
      this.ix = 0;
      this.iy = 0;
    }
  }

  /** Apply an impulse (scalar modes use only x) to both bodies' solver velocities. */
  /** Applies the impulse in impulseX/Y (impulseX only for the scalar modes) to both bodies. */
  private apply(): void {
    const px = this.impulseX, py = this.impulseY;
    const vA = this.vA;
    const vB = this.vB;
    const m = this.m;
    if (m === ANGLE) {
      vA.w -= this.iA * px;
      vB.w += this.iB * px;
      return;
    }
    let Px = px;
    let Py = py;
    let LA: number;
    let LB: number;
    if (m === POINT) {
      LA = this.rAx * Py - this.rAy * Px;
      LB = this.rBx * Py - this.rBy * Px;
    } else {
      Px = px * this.ux;
      Py = px * this.uy;
      LA = px * this.a1;
      LB = px * this.a2;
    }
    const a = vA.v, b = vB.v;
    a.x -= this.mA * Px;
    a.y -= this.mA * Py;
    vA.w -= this.iA * LA;
    b.x += this.mB * Px;
    b.y += this.mB * Py;
    vB.w += this.iB * LB;
  }

  solveVelocityConstraints(): void {
    if (!this.active) return;
    const vA = this.vA;
    const vB = this.vB;
    const m = this.m;
    if (m === ANGLE) {
      const cdot = vB.w - vA.w;
      const imp = -this.massScale * this.mass * (cdot + this.biasX) - this.impulseScale * this.ix;
      this.ix += imp;
      this.impulseX = imp;
      this.impulseY = 0;
      this.apply();
      return;
    }
    const a = vA.v, b = vB.v;
    if (m === POINT) {
      const cx = b.x - vB.w * this.rBy - a.x + vA.w * this.rAy + this.biasX;
      const cy = b.y + vB.w * this.rBx - a.y - vA.w * this.rAx + this.biasY;
      const bx = this.k11 * cx + this.k12 * cy;
      const by = this.k12 * cx + this.k22 * cy;
      const impX = -this.massScale * bx - this.impulseScale * this.ix;
      const impY = -this.massScale * by - this.impulseScale * this.iy;
      this.ix += impX;
      this.iy += impY;
      this.impulseX = impX;
      this.impulseY = impY;
      this.apply();
      return;
    }
    const cdot = this.ux * (b.x - a.x) + this.uy * (b.y - a.y) + this.a2 * vB.w - this.a1 * vA.w;
    const imp = -this.massScale * this.mass * (cdot + this.biasX) - this.impulseScale * this.ix;
    this.ix += imp;
    this.impulseX = imp;
    this.impulseY = 0;
    this.apply();
  }

  solvePositionConstraints(): boolean {
    return true; // springs are soft: no position projection
  }
}
