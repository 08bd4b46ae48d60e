/**
 * sqrt(x² + y²) as V8's Math.hypot computes it for two numbers (math.tq: both scaled by the
 * larger magnitude, then sqrt(a² + b²) times it), bit for bit, so results are unchanged where it
 * replaces Math.hypot. Why: Math.hypot takes its arguments as a list, and V8 allocates that list
 * and the result on every call (about 90 bytes) even in optimised code; the rig step calls it
 * per handle per frame. This allocates nothing once inlined. Non-finite arguments (rare: the
 * guard resets the rigs then) go to Math.hypot itself; handling Infinity and NaN here made
 * TurboFan box the result.
 */
export function hypot(x: number, y: number): number {
  if (!Number.isFinite(x) || !Number.isFinite(y)) return Math.hypot(x, y);
  const ax = Math.abs(x), ay = Math.abs(y);
  const m = ax > ay ? ax : ay;
  if (m === 0) return 0;
  const a = ax / m, b = ay / m;
  return Math.sqrt(a * a + b * b) * m;
}
