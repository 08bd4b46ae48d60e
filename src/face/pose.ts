/**
 * Head pose from the 68 facial landmarks (iBUG 300-W numbering, as face-api gives them): the
 * point between the eyes, the roll of the line through both eye centres, and the distance between
 * them (the face's size in the image, to make movement independent of how far the face is).
 * Image coordinates, y down; roll in radians, positive when the line tilts clockwise on screen.
 */
export interface HeadPose {
  x: number;
  y: number;
  roll: number;
  eyeDistance: number;
}

function mean(points: readonly { x: number; y: number }[], from: number, to: number): [number, number] {
  let sx = 0, sy = 0;
  for (let i = from; i <= to; i++) {
    sx += points[i].x;
    sy += points[i].y;
  }
  const n = to - from + 1;
  return [sx / n, sy / n];
}

/** Null when the landmarks are not 68 finite points or the eyes coincide. */
export function headPose(points: readonly { x: number; y: number }[]): HeadPose | null {
  if (points.length !== 68 || points.some((p) => !Number.isFinite(p.x) || !Number.isFinite(p.y))) return null;
  // 36–41: the eye on the image's left; 42–47: the eye on the image's right.
  const [lx, ly] = mean(points, 36, 41);
  const [rx, ry] = mean(points, 42, 47);
  const eyeDistance = Math.hypot(rx - lx, ry - ly);
  if (!(eyeDistance > 1e-6)) return null;
  return { x: (lx + rx) / 2, y: (ly + ry) / 2, roll: Math.atan2(ry - ly, rx - lx), eyeDistance };
}
