/**
 * 2D rigid poses and the few transforms the deformation pipeline needs.
 * A handle pose is (x, y, angle): the handle moved to (x, y) and rotated by `angle` about itself,
 * relative to its rest pose (rest angle is 0 by definition).
 */

export interface Pose {
  x: number;
  y: number;
  angle: number;
}

/**
 * The one angle wrap of the engine: to (−π, π], the range of the principal argument with −π
 * itself mapped to π, so every direction has exactly one representative. An angle already in
 * range is returned unchanged (bit for bit); NaN and ±Infinity give NaN.
 */
export function wrapAngle(a: number): number {
  if (a > -Math.PI && a <= Math.PI) return a;
  const t = a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
  // t lies in [−π, π) up to rounding.
  if (t <= -Math.PI) return t + 2 * Math.PI;
  return t > Math.PI ? t - 2 * Math.PI : t;
}

/**
 * Angle of the rotation closest (in the Frobenius sense) to the 2x2 matrix [[a, b], [c, d]]:
 * the rotation factor of its polar decomposition.
 */
export function polarAngle(a: number, b: number, c: number, d: number): number {
  return Math.atan2(c - b, a + d);
}

/** How `fitRotation` measures: weights, fixed centres instead of the centroids, the undefined case. */
export interface RotationFitOptions {
  /** Per-point weights (default all 1). */
  weights?: ArrayLike<number>;
  /** Rotate about these points (rest, then current) instead of the (weighted) centroids. */
  about?: { rest: readonly [number, number]; cur: readonly [number, number] };
  /** Returned when the rotation is undefined (default 0). */
  fallback?: number;
}

/**
 * Best-fit rotation (2D Procrustes / Kabsch) taking the rest points to the current points (x, y
 * interleaved), each about its own centroid or about `options.about`, optionally weighted:
 * atan2(Σ w a×b, Σ w a·b) over the centred pairs (a, b). Returns `options.fallback` (0) when it
 * is undefined: no weight, or |Σ a·b| + |Σ a×b| ≤ 1e-9 (coincident points, or a cancelling
 * configuration).
 */
export function fitRotation(rest: ArrayLike<number>, cur: ArrayLike<number>, count: number, options: RotationFitOptions = {}): number {
  const { weights, about, fallback = 0 } = options;
  let rx: number, ry: number, cx: number, cy: number;
  if (about) {
    [rx, ry] = about.rest;
    [cx, cy] = about.cur;
  } else {
    let sw = 0;
    rx = ry = cx = cy = 0;
    for (let i = 0; i < count; i++) {
      const w = weights ? weights[i] : 1;
      sw += w;
      rx += w * rest[2 * i]; ry += w * rest[2 * i + 1];
      cx += w * cur[2 * i]; cy += w * cur[2 * i + 1];
    }
    if (!(sw > 0)) return fallback;
    rx /= sw; ry /= sw; cx /= sw; cy /= sw;
  }
  let dot = 0, cross = 0;
  for (let i = 0; i < count; i++) {
    const w = weights ? weights[i] : 1;
    const ax = rest[2 * i] - rx, ay = rest[2 * i + 1] - ry;
    const bx = cur[2 * i] - cx, by = cur[2 * i + 1] - cy;
    dot += w * (ax * bx + ay * by);
    cross += w * (ax * by - ay * bx);
  }
  return Math.abs(dot) + Math.abs(cross) > 1e-9 ? Math.atan2(cross, dot) : fallback;
}

/**
 * A rigid motion of the plane: x -> R(angle) (x - from) + to. Used for carrying a child layer's
 * handles with its attachment point.
 */
export interface Rigid {
  fromX: number;
  fromY: number;
  toX: number;
  toY: number;
  angle: number;
}

export const IDENTITY_RIGID: Rigid = Object.freeze({ fromX: 0, fromY: 0, toX: 0, toY: 0, angle: 0 });

export function applyRigid(t: Rigid, x: number, y: number, out: [number, number] = [0, 0]): [number, number] {
  const c = Math.cos(t.angle), s = Math.sin(t.angle);
  const dx = x - t.fromX, dy = y - t.fromY;
  out[0] = c * dx - s * dy + t.toX;
  out[1] = s * dx + c * dy + t.toY;
  return out;
}

export function invertRigidApply(t: Rigid, x: number, y: number, out: [number, number] = [0, 0]): [number, number] {
  const c = Math.cos(t.angle), s = Math.sin(t.angle);
  const dx = x - t.toX, dy = y - t.toY;
  out[0] = c * dx + s * dy + t.fromX;
  out[1] = -s * dx + c * dy + t.fromY;
  return out;
}

export function isFiniteNumber(v: number): boolean {
  return Number.isFinite(v);
}
