/**
 * Swap sets and triggers (docs/character-format.md, "Swap sets and triggers"): which image each
 * layer shows and whether it is shown, from the triggers pressed so far. Pure state, no
 * drawing: the live player, take replay and export all drive one of these with the same
 * down/up edges, so the same take shows the same artwork at the same frame.
 *
 * Swaps never touch the simulation: every alternative of a layer is drawn on the layer's own
 * mesh (same handles, same weights), so a swap is a texture change and the rigs keep their
 * motion across it.
 */
import type { TriggerDef } from '../format/types';

export type TriggerEdge = 'down' | 'up';

/** What a layer with triggers shows: an alternative (null = its own image), and whether its visibility is inverted. */
export interface LayerSwap {
  alternative: string | null;
  toggled: boolean;
}

/** The texture key of a layer's alternative (layer images are keyed by the layer id alone). */
export function alternativeKey(layer: string, alternative: string): string {
  return `\u0000${layer}\u0000${alternative}`;
}

export class SwapState {
  private readonly byId: Map<string, TriggerDef>;
  /** Active triggers, with the order they became active in (the latest swap on a layer wins). */
  private readonly active = new Map<string, number>();
  private readonly held = new Set<string>();
  private counter = 0;
  /** Bumped on every change (renderers redraw only when it moves). */
  version = 0;
  /** Every accepted edge (recorders). A down on a held trigger (key repeat) or an up on a free one is not an edge. */
  readonly listeners = new Set<(id: string, edge: TriggerEdge) => void>();
  /** Layers some trigger acts on. */
  readonly layers: ReadonlySet<string>;

  constructor(readonly triggers: readonly TriggerDef[]) {
    this.byId = new Map(triggers.map((t) => [t.id, t]));
    this.layers = new Set(triggers.map((t) => t.layer));
  }

  /** The trigger a key fires (case-insensitive), if any. */
  forKey(key: string): TriggerDef | undefined {
    const k = key.toLowerCase();
    return this.triggers.find((t) => t.key !== undefined && t.key.toLowerCase() === k);
  }

  /** Applies one edge; returns whether it was accepted (changed the held set). Unknown ids are ignored. */
  edge(id: string, edge: TriggerEdge): boolean {
    const t = this.byId.get(id);
    if (!t) return false;
    if (edge === 'down') {
      if (this.held.has(id)) return false;
      this.held.add(id);
      if (t.mode === 'latched' && this.active.has(id)) this.active.delete(id);
      else this.active.set(id, ++this.counter);
    } else {
      if (!this.held.delete(id)) return false;
      if (t.mode === 'momentary') this.active.delete(id);
    }
    this.version++;
    for (const l of this.listeners) l(id, edge);
    return true;
  }

  isActive(id: string): boolean {
    return this.active.has(id);
  }

  isHeld(id: string): boolean {
    return this.held.has(id);
  }

  /** Everything off and let go (a replay's frame 0, the start of a recording). */
  reset(): void {
    if (this.active.size === 0 && this.held.size === 0) return;
    this.active.clear();
    this.held.clear();
    this.version++;
  }

  /** What `layer` shows now. */
  layer(layer: string): LayerSwap {
    let alternative: string | null = null;
    let latest = -1;
    let toggled = false;
    for (const [id, order] of this.active) {
      const t = this.byId.get(id)!;
      if (t.layer !== layer) continue;
      if (t.action === 'toggle') toggled = !toggled;
      else if (order > latest) {
        latest = order;
        alternative = t.alternative ?? null;
      }
    }
    return { alternative, toggled };
  }
}
