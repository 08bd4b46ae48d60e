/**
 * What a SecondaryMotion simulates, read-only, for overlays, tests and tools outside the engine:
 * its springs with their endpoints, the reference points, collision geometry, emitters,
 * particles and what the guard did. A snapshot: plain data, positions of the current frame,
 * nothing that reaches back into the physics world.
 */
import type { RigDef } from '../format/types';

export type Point = [number, number];

/**
 * One connection the physics holds, in handle terms:
 * - `stretch`: a sprung distance between two handles (a lattice or chain spring, or the sprung
 *   slider of a rope link or collision segment, with the bodies between the two handles);
 * - `reference`: a zero-length spring pulling handle `a` to a reference point (`from`);
 * - `bend`: an angular spring between two neighbouring links (rope rigs); `a`/`b` are the
 *   handles at its ends where known.
 */
export interface SpringDescription {
  /** The rig that made it. */
  rig: string;
  kind: 'stretch' | 'reference' | 'bend';
  /** Handle ids at the two ends (`b` is null for a reference spring, and where an end holds no handle). */
  a: string | null;
  b: string | null;
  /** World positions of the two ends this frame. */
  from: Point;
  to: Point;
}

export interface MotionDescription {
  /** The rigs that run (enabled, nothing missing), with the parameters they use. */
  rigs: { id: string; type: RigDef['type']; params: RigDef['params'] }[];
  /** Rigs left out, and why. */
  warnings: { rig: string; message: string }[];
  springs: SpringDescription[];
  /** Reference point of each driven response handle. */
  references: { handle: string; at: Point }[];
  /** Collision rectangles, each four corners as x0,y0,...,x3,y3. */
  collision: Float64Array[];
  emitters: { index: number; a: Point; b: Point; enabled: boolean }[];
  /** Live particles, with the index (in the document's emitters) of the emitter each came from. */
  particles: { at: Point; emitter: number }[];
  guard: { recoveries: number; last: { frame: number; why: 'runaway' | 'torn' | 'jammed'; rigs: string[]; handle: string | null } | null };
}
