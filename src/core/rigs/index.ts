/**
 * The secondary-motion rigs (paper, METHOD): follow.ts, rest.ts (lattice and rope),
 * collision.ts, forces.ts, particles.ts, composed in system.ts. A character without rigs, forces
 * or emitters needs no physics world at all.
 */
import type { PreparedCharacter } from '../sim/prepare';
import type { PrimaryFrame, SecondaryMotion } from '../sim/simulation';
import { RigSystem, type RigSystemOptions } from './system';

export { RigSystem, rigWarnings } from './system';

/** The rest pose of every handle: the frame rigs are built in (joints record their rest geometry). */
export function restFrame(character: PreparedCharacter): PrimaryFrame {
  const primary = new Float64Array(3 * character.doc.handles.length);
  character.doc.handles.forEach((h, i) => {
    primary[3 * i] = h.x;
    primary[3 * i + 1] = h.y;
  });
  return { character, frame: 0, dt: 1 / character.doc.simulation.fps, primary };
}

export async function createSecondaryMotion(character: PreparedCharacter, options: RigSystemOptions = {}): Promise<SecondaryMotion | null> {
  const doc = character.doc;
  const active = doc.rigs.some((r) => r.enabled !== false) || doc.emitters.some((e) => e.enabled !== false);
  if (!active) return null;
  return RigSystem.create(character, restFrame(character), options);
}
