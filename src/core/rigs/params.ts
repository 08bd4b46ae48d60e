/**
 * From the paper's parameters (names and ranges of Figure 6) to simulator constants.
 *
 * Every spring is given as a natural frequency (Hz) and a damping ratio, which the physics
 * backends turn into soft constraints (docs/physics-backends.md). Frequency and damping ratio
 * describe motion in seconds, not in steps, so the same parameters give the same motion at 24,
 * 30 or 60 FPS and at any substep count. The 1–100 and 0–100 ranges map exponentially, because
 * what a performer perceives as "twice as tight" is a ratio of frequencies, not a difference.
 * docs/rigs.md explains each choice.
 */
import type { CharacterDocument, RigDef, RigParams } from '../format/types';

export interface Spring {
  frequencyHz: number;
  dampingRatio: number;
}

/** x in [0, 1] -> lo..hi exponentially. */
function expMap(x: number, lo: number, hi: number): number {
  const t = Math.min(1, Math.max(0, x));
  return lo * Math.pow(hi / lo, t);
}

export const DEFAULTS = {
  stretchiness: 50,
  followStrength: 50,
  followReturnDuration: null as number | null,
  restStrength: 30,
};

/** Follow strength 1 (loose) – 100 (tight): springs from responses to follow-path references. */
export function followSpring(followStrength: number): Spring {
  return { frequencyHz: expMap((followStrength - 1) / 99, 0.35, 7), dampingRatio: 0.55 };
}

/**
 * Rest strength 1 (loose) – 100 (tight): springs from responses to rest-pose references (and the
 * angular springs of a rope). Lightly damped, so loose parts sway and tight parts jiggle.
 */
export function restSpring(restStrength: number): Spring {
  return { frequencyHz: expMap((restStrength - 1) / 99, 0.4, 9), dampingRatio: 0.2 };
}

/**
 * Stretchiness 0 (tight) – 100 (loose) sets how fast the part itself squashes and stretches: the
 * frequency of its slowest stretch mode, from 25 Hz (effectively rigid: spacing holds within a
 * couple of percent however hard the origin is thrown) down to 0.5 Hz (a slow, rubbery stretch).
 * For lattices, sliders and collision rigs this is the frequency of each neighbour spring;
 * chains (follow, rope) convert it per segment with `chainSegmentHz`, so that the whole chain,
 * not each link, has it, whatever the number of handles.
 */
export function stretchModeHz(stretchiness: number): number {
  return expMap(stretchiness / 100, 25, 0.5);
}

/** Damping ratio of every stretch spring: high, so squash and stretch never rings on its own. */
export const STRETCH_DAMPING = 0.7;
/** Damping ratio of a chain's slowest stretch mode (set by a drag towards the head's velocity). */
export const CHAIN_MODE_DAMPING = 0.6;

export function stretchSpring(stretchiness: number): Spring {
  return { frequencyHz: stretchModeHz(stretchiness), dampingRatio: STRETCH_DAMPING };
}

/**
 * Per-segment spring frequency (for unit masses) of a chain of n equal masses driven at its head
 * and free at its tail whose slowest mode is `modeHz`: omega_1 = 2 omega_s sin(pi / (4n + 2)).
 * A segment shorter than the mean is stiffer (a uniform rod cut at the handles), by
 * sqrt(mean / spacing).
 */
export function chainSegmentHz(modeHz: number, n: number, spacing: number, meanSpacing: number): number {
  const uniform = modeHz / (2 * Math.sin(Math.PI / (4 * n + 2)));
  return uniform * Math.sqrt(meanSpacing / Math.max(1e-3, spacing));
}

/**
 * Damping ratio for a chain segment spring of frequency `segmentHz` so that the chain's slowest
 * stretch mode (`modeHz`) is damped with CHAIN_MODE_DAMPING: stiffness-proportional damping,
 * C = (2 zeta / omega_mode) K, whose ratio on a spring of frequency f is zeta * f / f_mode. Faster
 * modes are damped more, so squash and stretch settles without ringing along the chain.
 */
export function chainSegmentDamping(segmentHz: number, modeHz: number): number {
  return Math.max(STRETCH_DAMPING, (CHAIN_MODE_DAMPING * segmentHz) / modeHz);
}

/** Drag (1/s) giving a chain's slowest mode its damping ratio. */
export function chainDrag(modeHz: number): number {
  return 2 * CHAIN_MODE_DAMPING * 2 * Math.PI * modeHz;
}

/**
 * The physics backends give spring frequencies for the two bodies on the spring alone (relative
 * to their reduced mass). A chain's stiffness is per unit handle mass; between two handle masses
 * the reduced mass is half, so the same stiffness is a frequency sqrt(2) higher.
 */
export function handlePairHz(unitHz: number, bothDynamic: boolean): number {
  return bothDynamic ? unitHz * Math.SQRT2 : unitHz;
}

/** Point mass of every origin and response handle (mass units; frequencies make it cancel out). */
export const HANDLE_MASS = 1;
/** Air drag of response masses and particles towards the wind velocity, 1/s. */
export const WIND_DRAG = 1.6;
/**
 * Light air damping of every response mass, 1/s, so motion settles even where springs let go (a
 * follow chain whose springs have decayed). Kept light: it is a drag against the world, so more
 * would make trailing parts lag behind the path.
 */
export const HANDLE_DAMPING = 0.25;
/** The collision rig's rectangles: thickness (px) and density (mass per px²). */
export const COLLISION_THICKNESS = 4;
export const COLLISION_DENSITY = 0.002;

/** Parameters of a rig with defaults filled in. */
export function rigParams(rig: RigDef): Required<Omit<RigParams, 'followReturnDuration'>> & { followReturnDuration: number | null } {
  const p = rig.params;
  return {
    stretchiness: p.stretchiness ?? DEFAULTS.stretchiness,
    followStrength: p.followStrength ?? DEFAULTS.followStrength,
    restStrength: p.restStrength ?? DEFAULTS.restStrength,
    followReturnDuration: p.followReturnDuration === undefined ? DEFAULTS.followReturnDuration : p.followReturnDuration,
  };
}

export type ResolvedParams = ReturnType<typeof rigParams>;

/**
 * Per-group overrides (the study's most requested feature): a spring touching handles of a group
 * takes that group's values for this rig (or "*"). A spring between two handles with different
 * values takes their mean, so the boundary between groups is a gradual change.
 */
export class ParamResolver {
  private readonly byHandle = new Map<string, RigParams[]>();

  constructor(private readonly doc: CharacterDocument) {
    for (const g of doc.groups) {
      for (const h of g.handles) {
        const list = this.byHandle.get(h) ?? [];
        list.push(...Object.entries(g.overrides).map(([rig, params]) => ({ ...params, __rig: rig } as RigParams & { __rig: string })));
        this.byHandle.set(h, list);
      }
    }
  }

  /** The parameters a spring touching these handles uses in this rig. */
  forHandles(rig: RigDef, handleIds: readonly string[]): ResolvedParams {
    const base = rigParams(rig);
    if (handleIds.length === 0 || this.byHandle.size === 0) return base;
    const each = handleIds.map((id) => {
      const out = { ...base };
      for (const o of (this.byHandle.get(id) ?? []) as (RigParams & { __rig: string })[]) {
        if (o.__rig !== '*' && o.__rig !== rig.id) continue;
        if (o.stretchiness !== undefined) out.stretchiness = o.stretchiness;
        if (o.followStrength !== undefined) out.followStrength = o.followStrength;
        if (o.restStrength !== undefined) out.restStrength = o.restStrength;
        if (o.followReturnDuration !== undefined) out.followReturnDuration = o.followReturnDuration;
      }
      return out;
    });
    const mean = (k: 'stretchiness' | 'followStrength' | 'restStrength') => each.reduce((s, e) => s + e[k], 0) / each.length;
    return { stretchiness: mean('stretchiness'), followStrength: mean('followStrength'), restStrength: mean('restStrength'), followReturnDuration: each[0].followReturnDuration };
  }
}
