/**
 * Sines and cosines of body angles, remembered per body. Within one planck substep the same
 * angle's sin and cos are computed many times: the body's transform at the end of the island
 * solve, then every joint on that body at the next substep's initVelocityConstraints (a rig
 * handle has three or four joints; octopus: ~1,300 sin/cos pairs per substep for 264 bodies).
 * Math.sin and Math.cos are pure, so the remembered value of the same angle is the same to the
 * last bit. Two slots per body (the angle before and after a substep), keyed by the angle's
 * value; 0 is never looked up (+0 and -0 compare equal but have different sines).
 *
 * The results come back through the scratch TRIG (sin at 0, cos at 1) and the functions take
 * the body, not the angle: a double passed to a function V8 does not inline is boxed.
 */

export interface TrigBody {
  c_position: { a: number };
  m_sweep: { a0: number; a: number };
  sm_k0: number;
  sm_s0: number;
  sm_c0: number;
  sm_k1: number;
  sm_s1: number;
  sm_c1: number;
  /** The slot the next new angle goes to. */
  sm_slot: number;
}

/** sin, cos of the last lookup. */
export const TRIG = new Float64Array(2);

/**
 * Gives a body its (empty) slots; called once, right after planck creates it, so every body of
 * the world has the same fields (one hidden class).
 */
export function addTrigSlots(body: object): void {
  const b = body as TrigBody;
  // NaN, not 0 or 1: a field that starts as a small integer changes representation (and the
  // bodies' hidden class) at its first double.
  b.sm_k0 = NaN;
  b.sm_s0 = NaN;
  b.sm_c0 = NaN;
  b.sm_k1 = NaN;
  b.sm_s1 = NaN;
  b.sm_c1 = NaN;
  b.sm_slot = 0;
}

/**
 * sin and cos of one of b's angles into TRIG, from b's slots or computed (and kept). The angle
 * is picked by `which` (0: the solver angle, 1: the sweep's end) and read here: passed in as a
 * double it would be boxed whenever V8 does not inline this function.
 */
function lookup(b: TrigBody, which: number): void {
  const a = which === 0 ? b.c_position.a : (1 - 1) * b.m_sweep.a0 + 1 * b.m_sweep.a;
  if (a !== 0) {
    if (a === b.sm_k0) {
      TRIG[0] = b.sm_s0;
      TRIG[1] = b.sm_c0;
      return;
    }
    if (a === b.sm_k1) {
      TRIG[0] = b.sm_s1;
      TRIG[1] = b.sm_c1;
      return;
    }
  }
  const s = Math.sin(a), c = Math.cos(a);
  TRIG[0] = s;
  TRIG[1] = c;
  if (b.sm_slot === undefined) return; // a body without slots (not made through an installed world)
  if (b.sm_slot === 0) {
    b.sm_k0 = a;
    b.sm_s0 = s;
    b.sm_c0 = c;
    b.sm_slot = 1;
  } else {
    b.sm_k1 = a;
    b.sm_s1 = s;
    b.sm_c1 = c;
    b.sm_slot = 0;
  }
}

/** sin, cos of the body's solver angle (c_position.a). */
export function trigOfPosition(body: object): void {
  lookup(body as TrigBody, 0);
}

/** sin, cos of planck's Sweep.getTransform(xf, 1) angle, (1 - 1)·a0 + 1·a. */
export function trigOfSweepEnd(body: object): void {
  lookup(body as TrigBody, 1);
}
