/**
 * Which springs the stage's spring overlay draws: exactly the connections the engine has
 * (SecondaryMotion.describe()), between the handles they join — never a re-derivation of how a
 * rig would connect its handles. Reference springs are shown by the references overlay (points).
 * Pure, so tests compare it with the engine in Node.
 */
import type { MotionDescription } from '../core/sim/description';

export interface OverlaySpring {
  rig: string;
  a: string;
  b: string;
}

export function overlaySprings(d: MotionDescription | null | undefined): OverlaySpring[] {
  const out: OverlaySpring[] = [];
  for (const s of d?.springs ?? []) if (s.kind === 'stretch' && s.a !== null && s.b !== null) out.push({ rig: s.rig, a: s.a, b: s.b });
  return out;
}
