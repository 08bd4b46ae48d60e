/**
 * The stage's overlays read the engine's description (SecondaryMotion.describe()) every drawn
 * frame, but it only changes when the simulation does: this keeps one per simulation revision
 * (a step, a reset or a new secondary motion makes a new one), per simulation (a new character)
 * and per edited document (a parameter change reaches the running rigs, synchronously, without
 * a step, e.g. a collision thickness changed while rigging at rest). Pure, so tested in Node.
 */
import type { SecondaryMotion } from '../core/sim/simulation';

/** What the cache reads of a simulation. */
export interface DescribedSource {
  readonly secondaryMotion: SecondaryMotion | null;
  readonly revision: number;
}
import type { MotionDescription } from '../core/sim/description';

export class DescriptionCache {
  private sim: DescribedSource | null = null;
  private secondary: SecondaryMotion | null = null;
  private revision = -1;
  private doc: unknown = null;
  private value: MotionDescription | null = null;

  /** What `sim` simulates now; describe() runs at most once per simulation revision and `doc` (the editor's document, by identity). */
  get(sim: DescribedSource, doc: unknown = null): MotionDescription | null {
    const secondary = sim.secondaryMotion;
    if (sim !== this.sim || secondary !== this.secondary || sim.revision !== this.revision || doc !== this.doc) {
      this.sim = sim;
      this.secondary = secondary;
      this.revision = sim.revision;
      this.doc = doc;
      this.value = secondary?.describe?.() ?? null;
    }
    return this.value;
  }

  /** Forget the cached description (and the simulation it came from). */
  clear(): void {
    this.sim = null;
    this.secondary = null;
    this.revision = -1;
    this.doc = null;
    this.value = null;
  }
}
