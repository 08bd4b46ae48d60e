/**
 * Step maths shared by the backends: Box2D v3's soft-constraint coefficients (the planck spring
 * joint uses them, so its springs match the box2d3 backend's), angle wrapping, and how many
 * substeps a spring needs.
 */
import { checkNonNegative, checkPositive } from './validate';

export const MAX_SUBSTEPS = 64;

export interface Softness {
  biasRate: number;
  massScale: number;
  impulseScale: number;
}

/**
 * Box2D v3 soft-constraint coefficients for a spring of natural frequency hz and damping ratio
 * zeta over a substep h. Solving  impulse = -massScale·m·(Cdot + biasRate·C) - impulseScale·acc
 * is an implicit-Euler step of  m·x'' = -m·ω²·x - 2·m·ζ·ω·x'  (m = effective mass), hence
 * unconditionally stable and with exact static equilibria at any h.
 */
export function makeSoft(hz: number, zeta: number, h: number): Softness {
  if (hz <= 0) return { biasRate: 0, massScale: 0, impulseScale: 0 };
  const omega = 2 * Math.PI * hz;
  const a1 = 2 * zeta + h * omega;
  const a2 = h * omega * a1;
  const a3 = 1 / (1 + a2);
  return { biasRate: omega / a1, massScale: a2 * a3, impulseScale: a3 };
}

/**
 * makeSoft without allocating, for the solver's hot path: writes massScale and impulseScale into
 * `out` and returns the bias rate (the same arithmetic as makeSoft).
 */
export function softInto(hz: number, zeta: number, h: number, out: { massScale: number; impulseScale: number }): number {
  if (hz <= 0) {
    out.massScale = 0;
    out.impulseScale = 0;
    return 0;
  }
  const omega = 2 * Math.PI * hz;
  const a1 = 2 * zeta + h * omega;
  const a2 = h * omega * a1;
  const a3 = 1 / (1 + a2);
  out.massScale = a2 * a3;
  out.impulseScale = a3;
  return omega / a1;
}

/** The engine's one angle wrap, to (−π, π] (src/core/math/pose.ts). */
export { wrapAngle } from '../math/pose';

/** Substeps so that ω·h stays below `maxOmegaH` for the stiffest spring (see the docs). */
export function recommendedSubsteps(dt: number, maxSpringHz: number, maxOmegaH = 0.5): number {
  checkPositive('dt', dt);
  checkNonNegative('maxSpringHz', maxSpringHz);
  const n = Math.ceil((2 * Math.PI * maxSpringHz * dt) / maxOmegaH);
  return Math.max(1, Math.min(MAX_SUBSTEPS, n));
}
