/**
 * From head pose to control handle targets ("head follows my face"), in character space.
 * The head's offset from its calibrated neutral pose is measured in eye distances (so it does not
 * depend on the camera's resolution or how far the performer sits) and scaled by a gain per axis:
 *   position handles: rest + (gainX·dx, gainY·dy)        (character px per eye distance)
 *   tilt handles: turned by gainTilt·droll around the first position handle (moved with it), or,
 *   with no position handle, around a point 100 px below themselves (a head on a neck).
 * Mirrored (the default) the character moves and tilts as the performer's mirror image does.
 */
import type { HeadPose } from './pose';

export type FaceAxis = 'position' | 'tilt';

export interface FaceBinding {
  handle: string;
  axis: FaceAxis;
}

export interface FaceGains {
  x: number;
  y: number;
  tilt: number;
  mirror: boolean;
}

export const DEFAULT_GAINS: FaceGains = { x: 80, y: 80, tilt: 1, mirror: true };

/** Neutral pose: the head's pose when the performer sits as the character's rest pose. */
export type Neutral = HeadPose;

export interface HeadOffset {
  /** Eye distances, mirrored when asked (positive: the character's right on screen). */
  dx: number;
  dy: number;
  /** Radians, mirrored when asked (positive: clockwise on screen). */
  droll: number;
}

export function headOffset(pose: HeadPose, neutral: Neutral, mirror: boolean): HeadOffset {
  const s = mirror ? -1 : 1;
  let droll = pose.roll - neutral.roll;
  droll = Math.atan2(Math.sin(droll), Math.cos(droll));
  return { dx: (s * (pose.x - neutral.x)) / neutral.eyeDistance, dy: (pose.y - neutral.y) / neutral.eyeDistance, droll: s * droll };
}

/** Where each bound handle goes; `rest` gives handles' rest positions (character space). */
export function faceTargets(bindings: readonly FaceBinding[], rest: (id: string) => [number, number] | null, offset: HeadOffset, gains: FaceGains): Map<string, [number, number]> {
  const out = new Map<string, [number, number]>();
  const ox = gains.x * offset.dx;
  const oy = gains.y * offset.dy;
  let pivot: [number, number] | null = null;
  for (const b of bindings) {
    if (b.axis !== 'position') continue;
    const r = rest(b.handle);
    if (!r) continue;
    pivot ??= r;
    out.set(b.handle, [r[0] + ox, r[1] + oy]);
  }
  const a = gains.tilt * offset.droll;
  const c = Math.cos(a), s = Math.sin(a);
  for (const b of bindings) {
    if (b.axis !== 'tilt' || out.has(b.handle)) continue;
    const r = rest(b.handle);
    if (!r) continue;
    const p = pivot ?? [r[0], r[1] + 100];
    const vx = r[0] - p[0], vy = r[1] - p[1];
    out.set(b.handle, [p[0] + ox + c * vx - s * vy, p[1] + oy + s * vx + c * vy]);
  }
  return out;
}

/** Default bindings from handle names: a control handle named like "head"/"face" follows the position, one named like "tilt" the tilt. */
export function defaultBindings(controls: readonly { id: string; name?: string }[]): FaceBinding[] {
  const text = (h: { id: string; name?: string }) => `${h.id} ${h.name ?? ''}`.toLowerCase();
  const tilt = controls.filter((h) => /tilt/.test(text(h)));
  const pos = controls.filter((h) => !tilt.includes(h) && /head|face/.test(text(h)));
  return [...pos.slice(0, 1).map((h) => ({ handle: h.id, axis: 'position' as const })), ...tilt.map((h) => ({ handle: h.id, axis: 'tilt' as const }))];
}
