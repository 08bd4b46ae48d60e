/**
 * The character document: the data a user saves. Version 1.
 *
 * Everything here is plain JSON (no classes, no typed arrays) so it round-trips through files,
 * IndexedDB, share links and undo history unchanged. Running state (meshes, weights, physics
 * bodies) lives elsewhere and is derived from this.
 *
 * Coordinates are character space: pixels, x to the right, y down, the same space for every
 * layer (a layer's image is placed at `x, y`). Angles are radians, counter-clockwise on screen
 * is negative because y points down; we simply use atan2(dy, dx) in this space throughout.
 *
 * See docs/character-format.md for the prose version of this file.
 */

export const FORMAT_ID = 'secondary-motion/character';
export const FORMAT_VERSION = 1;

export type Vec2 = [number, number];

export interface CharacterDocument {
  format: typeof FORMAT_ID;
  version: number;
  name: string;
  /** Stage size in character-space pixels: [width, height]. */
  size: Vec2;
  /** CSS colour for the stage background, or omitted for transparent. */
  background?: string;
  layers: LayerDef[];
  handles: HandleDef[];
  rigs: RigDef[];
  groups: HandleGroupDef[];
  forces: ForcesDef;
  emitters: EmitterDef[];
  simulation: SimulationDef;
  /** Keys and buttons that swap a layer's artwork or toggle a layer (docs/character-format.md, "Swap sets and triggers"). */
  triggers?: TriggerDef[];
}

export interface MeshOptions {
  /** Target edge length of interior triangles in pixels (smaller = denser mesh). */
  spacing?: number;
  /** Dilation radius in pixels applied to the opaque region before tracing. */
  dilate?: number;
  /** Alpha threshold (0-255) above which a pixel counts as opaque. */
  alphaThreshold?: number;
}

export interface LayerDef {
  id: string;
  name?: string;
  /** Image path relative to the document (or a data: URL). One raster image per layer. */
  image: string;
  /** Top-left corner of the image in character space. */
  x: number;
  y: number;
  /**
   * Parent layer id, or null for a top-level layer. The stage is the root of the layer tree:
   * top-level layers hang from it (they never move unless their own control handles move them),
   * every other layer from exactly one layer.
   */
  parent: string | null;
  /** Draw order: larger draws on top. Ties break by array order. */
  order: number;
  visible?: boolean;
  opacity?: number;
  blend?: 'normal' | 'add' | 'multiply' | 'screen';
  mesh?: MeshOptions;
  /**
   * A swap set: other images of the same pixel size drawn on this layer's mesh (eyes closed,
   * mouth shapes). They share the layer's mesh, handles and weights; a trigger picks one.
   */
  alternatives?: AlternativeDef[];
}

export interface AlternativeDef {
  id: string;
  name?: string;
  /** PNG path relative to the document (or a data: URL), the same size as the layer's image. */
  image: string;
}

/**
 * A trigger: a key (or an on-screen button) that, while active, shows one alternative of a
 * layer (`swap`) or inverts a layer's visibility (`toggle`). `momentary`: active while held;
 * `latched`: each press switches it on or off.
 */
export interface TriggerDef {
  id: string;
  name?: string;
  /** A KeyboardEvent.key value ("e", "1", "ArrowUp"); omitted = on-screen button only. */
  key?: string;
  mode: 'momentary' | 'latched';
  action: 'swap' | 'toggle';
  layer: string;
  /** For `swap`: the alternative's id. */
  alternative?: string;
}

export type HandleKind = 'control' | 'attachment' | 'origin' | 'response';
export type AttachmentType = 'hinge' | 'weld';
export type ResponseTag = 'trailing' | 'rest' | 'collision';

export interface HandleDef {
  id: string;
  kind: HandleKind;
  /** The layer this handle lives on (and, for deforming kinds, deforms). */
  layer: string;
  /** Rest position in character space. */
  x: number;
  y: number;
  /** For attachments: hinge (child swivels) or weld (child also takes the parent's orientation). */
  attach?: AttachmentType;
  /** For responses: which rigs may use it. */
  tags?: ResponseTag[];
  name?: string;
}

/** Paper parameter names and ranges; see docs/rigs.md for the mapping to simulator constants. */
export interface RigParams {
  /** 0 (tight) - 100 (loose). */
  stretchiness?: number;
  /** 1 (loose) - 100 (tight). Follow rig. */
  followStrength?: number;
  /** Frames, 0 - Infinity (use null in JSON for infinity). Follow rig. */
  followReturnDuration?: number | null;
  /** 1 (loose) - 100 (tight). Rest pose and collision rigs. */
  restStrength?: number;
}

export type RigDef = FollowRigDef | RestRigDef | CollisionRigDef;

interface RigBase {
  id: string;
  name?: string;
  enabled?: boolean;
  params: RigParams;
  /** "drawn" (default): the drawn pose is the pose under gravity; "sag": drawn weightless, gravity pulls it down. */
  gravity?: 'drawn' | 'sag';
}

export interface FollowRigDef extends RigBase {
  type: 'follow';
  /** Origin handle id (an origin, control or attachment handle). */
  origin: string | null;
  /** Ordered response handles (tagged trailing), nearest the origin first. */
  handles: string[];
}

export interface RestRigDef extends RigBase {
  type: 'rest';
  structure: 'lattice' | 'rope';
  /** Origin handles (origin, control or attachment). */
  origins: string[];
  /** Response handles (tagged rest); ordered for a rope. */
  handles: string[];
}

export interface CollisionRigDef extends RigBase {
  type: 'collision';
  closed: boolean;
  /** Origin handles for the rest pose rig that every collision rig carries. */
  origins: string[];
  /** Ordered boundary handles (tagged collision). */
  handles: string[];
}

export interface HandleGroupDef {
  id: string;
  name?: string;
  handles: string[];
  /** Parameter overrides for springs touching these handles, per rig (or '*' for all rigs). */
  overrides: Record<string, RigParams>;
}

export interface ForcesDef {
  /** Gravity acceleration in px/s^2 along `direction` (radians, 0 = +x, PI/2 = down). */
  gravity?: { magnitude: number; direction: number };
  /** Wind: air velocity px/s along `direction`, `randomness` 0-1 (gusts). */
  wind?: { speed: number; direction: number; randomness: number };
}

export interface EmitterDef {
  id: string;
  name?: string;
  /** Particles spawn uniformly along the segment from a to b. */
  a: Vec2;
  b: Vec2;
  /** Initial direction (radians) and speed px/s. */
  direction: number;
  speed: number;
  /** Particles per second. */
  rate: number;
  /** Seconds a particle lives. */
  lifetime: number;
  /** Particle radius in px. */
  radius: number;
  bounce?: number;
  friction?: number;
  /** Image drawn for each particle (relative path or data URL). */
  image?: string;
  enabled?: boolean;
}

export type PhysicsBackendName = 'planck' | 'box2d3';

export interface SimulationDef {
  /** Animation frame rate: 24 (paper default), 30, 60 or 120. */
  fps: 24 | 30 | 60 | 120;
  /** Physics substeps per animation frame. */
  substeps: number;
  seed: number;
  backend: PhysicsBackendName;
}
