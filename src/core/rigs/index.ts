/**
 * The secondary-motion rigs (paper, METHOD). Until the rigs land, characters animate with
 * primary motion only and response handles follow their rest-pose references exactly.
 */
import type { PreparedCharacter } from '../sim/prepare';
import type { SecondaryMotion } from '../sim/simulation';

export async function createSecondaryMotion(character: PreparedCharacter): Promise<SecondaryMotion | null> {
  void character;
  return null;
}
