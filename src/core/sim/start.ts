/**
 * The last step from document to running character (load.ts has the others): the prepared
 * character's rigs (none when nothing moves by itself) and its Simulation. Apart from load.ts so
 * that the prepare worker, which meshes and weighs, does not bundle the physics.
 */
import type { PreparedCharacter } from './prepare';
import { Simulation } from './simulation';
import { createSecondaryMotion } from '../rigs/index';
import type { RigSystemOptions } from '../rigs/system';

export async function startCharacter(prepared: PreparedCharacter, options: RigSystemOptions = {}): Promise<Simulation> {
  return new Simulation(prepared, { secondary: await createSecondaryMotion(prepared, options) });
}
