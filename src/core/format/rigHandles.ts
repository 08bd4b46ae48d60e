/** Which handles a rig uses, read off its definition (the follow rig has one origin, the others a list). */
import type { RigDef } from './types';

/** A rig's origin handles: a follow rig's origin if it has one, a rest or collision rig's origins. */
export function rigOrigins(r: RigDef): string[] {
  return r.type === 'follow' ? (r.origin ? [r.origin] : []) : r.origins;
}

/** Every handle a rig uses: its response handles, then its origins. */
export function rigHandleIds(r: RigDef): string[] {
  return [...r.handles, ...rigOrigins(r)];
}
