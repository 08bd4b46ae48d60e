/**
 * The one source of the values a document or a new element gets when the artist does not say:
 * what the engine assumes for an omitted field, and what the editor's tools and panels start a new
 * force or emitter with. (Simulation settings: DEFAULT_SIMULATION in validate.ts; rig parameters:
 * src/core/rigs/params.ts; mesh spacing: meshSpacing in src/core/sim/prepare.ts.)
 */
import type { EmitterDef, ForcesDef } from './types';

type GravityDef = NonNullable<ForcesDef['gravity']>;
type WindDef = NonNullable<ForcesDef['wind']>;

/** Earth's gravity at 100 px per metre, straight down the screen. */
export const DEFAULT_GRAVITY: Readonly<GravityDef> = Object.freeze({ magnitude: 980, direction: Math.PI / 2 });

/** A light breeze to the right with some gusts. */
export const DEFAULT_WIND: Readonly<WindDef> = Object.freeze({ speed: 120, direction: 0, randomness: 0.3 });

/** What the particle system assumes for an emitter's omitted `bounce` and `friction`. */
export const EMITTER_OMITTED = Object.freeze({ bounce: 0.2, friction: 0.2 });

/** The settings of an emitter the editor's emitter tool adds (its segment and direction come from the drag). */
export const NEW_EMITTER: Readonly<Pick<EmitterDef, 'speed' | 'rate' | 'lifetime' | 'radius' | 'bounce' | 'friction'>> = Object.freeze({
  speed: 60,
  rate: 12,
  lifetime: 4,
  radius: 4,
  bounce: 0.3,
  friction: 0.2,
});
