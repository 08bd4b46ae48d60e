/**
 * sqrt(x² + y²) as V8's Math.hypot computes it for two numbers (math.tq: both scaled by the
 * larger magnitude, then sqrt(a² + b²) times it), bit for bit, so results are unchanged where it
 * replaces Math.hypot. Why: Math.hypot takes its arguments as a list, and V8 allocates that list
 * and the result on every call (about 90 bytes) even in optimised code; the rig step calls it
 * per handle per frame. This allocates nothing once inlined.
 */
export function hypot(x: number, y: number): number {
  const ax = Math.abs(x), ay = Math.abs(y);
  if (ax === Infinity || ay === Infinity) return Infinity;
  if (ax !== ax || ay !== ay) return NaN;
  const m = ax > ay ? ax : ay;
  if (m === 0) return 0;
  const a = ax / m, b = ay / m;
  return Math.sqrt(a * a + b * b) * m;
}
