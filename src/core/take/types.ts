/**
 * A take: what the performer's hands did, frame by frame at the animation rate, plus everything
 * needed to turn it back into the same animation (docs/takes.md). Plain JSON, like the document.
 *
 * Primary motion is the performance (`controls` + `frames` + `releases`); secondary motion comes
 * from the physics inputs (`rigs`, `groups`, `forces`, `emitters`, `seed`, `backend`,
 * `substeps`, `fps`) applied to the character the take was recorded on (`character`). Changing
 * the physics inputs and replaying is a re-simulation: same primary motion, new secondary motion.
 */
import type { CharacterDocument, EmitterDef, ForcesDef, HandleGroupDef, PhysicsBackendName, RigDef } from '../format/types';

export const TAKE_FORMAT_ID = 'secondary-motion/take';
export const TAKE_FORMAT_VERSION = 1;

/** Refusals: a take longer than this is not read (10 minutes at 60 FPS). */
export const MAX_TAKE_FRAMES = 36_000;
export const MAX_TAKE_CONTROLS = 64;
/** Refusal: at most this many passes in a layered take. */
export const MAX_TAKE_PASSES = 32;
/** Held positions are stored to 1/1000 px (the recorder rounds what it gives the simulation, too). */
export const POSITION_QUANTUM = 1e-3;

/** Most trigger edges in a take. */
export const MAX_TAKE_TRIGGER_EVENTS = 100_000;

/** A trigger pressed ("down") or let go ("up") at a frame. */
export type TriggerEvent = [number, string, 'down' | 'up'];

/** One held control in one frame: [index into `controls`, x, y] (character space). */
export type HeldInput = [number, number, number];

/** Which character a take was recorded on. */
export interface TakeCharacterRef {
  name: string;
  /** The character document's format version. */
  version: number;
  /** Content hash of the whole document (canonical JSON, FNV-1a 64). */
  hash: string;
  /** Content hash of what primary motion depends on: size, layers and handles. */
  shape: string;
}

export interface Take {
  format: typeof TAKE_FORMAT_ID;
  version: number;
  name: string;
  /** ISO 8601 time of recording. */
  created: string;
  /** Animation frames per second the take was recorded (and is replayed) at. */
  fps: 24 | 30 | 60 | 120;
  seed: number;
  backend: PhysicsBackendName;
  substeps: number;
  character: TakeCharacterRef;
  /** Rig parameters at record time (the document's rigs, groups, forces and emitters). */
  rigs: RigDef[];
  groups: HandleGroupDef[];
  forces: ForcesDef;
  emitters: EmitterDef[];
  /** The control handles the take moves; frames refer to them by index. */
  controls: string[];
  /** Per frame (frame 0 first), the controls held and where; a control not listed is not held. */
  frames: HeldInput[][];
  /**
   * Where a control was let go just before frame f (when that differs from its last held
   * position, or it was grabbed and let go between two frames): [f, control index, x, y].
   */
  releases: [number, number, number, number][];
  /** Frames shown and exported: [start, end) (the simulation still runs from frame 0). */
  trim: [number, number];
  /**
   * Triggers pressed and let go, in frame order: [frame, trigger id, "down" | "up"]. An edge at
   * frame f takes effect from frame f on (docs/takes.md). Optional; absent = none.
   */
  triggers?: TriggerEvent[];
  /** The character itself, with its images as data: URLs, when the take carries it. */
  document?: CharacterDocument;
  /**
   * Layered take: the passes it was built from, first recorded first (src/core/take/passes.ts).
   * `controls`/`frames`/`releases` are then their combination. Absent: the take is one pass.
   */
  passes?: TakePass[];
}

/** What the performer did: the part of a take replay reads. */
export interface TakeTrack {
  controls: string[];
  frames: HeldInput[][];
  releases: [number, number, number, number][];
}

/** One pass of a layered take: its own track, recorded while the earlier passes played back. */
export interface TakePass extends TakeTrack {
  name: string;
  /** Left out of the combination. */
  muted?: boolean;
  /** When any pass is soloed, only soloed passes are combined. */
  solo?: boolean;
}

/** Shown frames of a take (after trimming). */
export function takeLength(take: Take): number {
  return take.trim[1] - take.trim[0];
}

/** Seconds shown (after trimming). */
export function takeDuration(take: Take): number {
  return takeLength(take) / take.fps;
}
