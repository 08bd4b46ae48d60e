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
 * The class holds the definition and the solver state (`k`: the substep's constants and the
 * accumulated impulse); the solver steps are planck-joints-packed.ts's (initSoft, solveJoints),
 * which planck-island.ts runs over whole islands and the planck methods below over this joint
 * alone (planck's own solver, in worlds that may sleep).
 */
import { Joint, Vec2 as PVec2, type Body, type TimeStep } from 'planck';
import { ANGLE, AXIS, DISTANCE, IX, IY, J_SOFT, POINT, SOFT_OFF, UX, UY, initAlone, initSoft, newSoftK, solveAlone, type BodyInternals, type SoftDef } from './planck-joints-packed';

export type SoftMode = 'point' | 'distance' | 'axis' | 'angle';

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
const MODE_CODE: Record<SoftMode, number> = { point: POINT, distance: DISTANCE, axis: AXIS, angle: ANGLE };

export class SoftSpringJoint extends Joint implements SoftDef {
  readonly mode: SoftMode;
  /** No position correction (planck-island.ts leaves it out of the position iterations). */
  readonly softOnly = true;
  /** Which of our joints this is (planck-joints-packed.ts). */
  readonly smJoint = J_SOFT;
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
  private readonly A: BodyInternals;
  private readonly B: BodyInternals;
  /** The substep's constants and the accumulated impulse (planck-joints-packed.ts's layout). */
  readonly k = newSoftK();
  /** The kernel of this substep's iterations (planck-method path). */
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
    this.kind = initAlone(initSoft, this, this.A, this.B, step);
  }

  solveVelocityConstraints(step: TimeStep): void {
    solveAlone(this.kind, this.k, this.A, this.B, step);
  }

  solvePositionConstraints(): boolean {
    return true; // springs are soft: no position projection
  }
}
