/**
 * Tight chains (Stretchiness near 0). Soft springs stretch under load however stiff they are
 * (the load adds up along a chain of handles pulled towards their references), and iterative
 * solvers converge slowly along long chains. So after each physics step a chain whose
 * stretchiness is below TIGHT_BELOW is projected towards its rest spacing "follow the leader"
 * style (as for inextensible hair, Müller et al. 2012, the paper's reference 41): from the origin
 * outward, each node is moved along the line to its predecessor to the rest distance, and the
 * correction is given to its velocity so the motion stays consistent. At Stretchiness 0 the
 * projection is complete (spacing exact); it fades out linearly to none at TIGHT_BELOW.
 */
import type { BodyId, PhysicsWorld } from '../physics/types';
import { hypot } from '../math/hypot';

export const TIGHT_BELOW = 25;

/** How much of the spacing error to remove, 0..1, for a stretchiness 0..100. */
export function tightness(stretchiness: number): number {
  return Math.max(0, Math.min(1, 1 - stretchiness / TIGHT_BELOW));
}

export interface ChainNode {
  body: BodyId;
  /** True for a kinematic node (the origin): it is never moved. */
  fixed: boolean;
}

/**
 * @param nodes    the chain in order
 * @param rest     rest length of each link (nodes[i] - nodes[i+1]), px
 * @param amount   per link, 0..1 (tightness of that link)
 * @param dt       the frame just stepped, s (velocity correction)
 */
export function projectChain(world: PhysicsWorld, nodes: ChainNode[], rest: ArrayLike<number>, amount: ArrayLike<number>, dt: number): void {
  const n = nodes.length;
  let any = false;
  for (let i = 0; i < n - 1; i++) if (amount[i] > 0) any = true;
  if (!any) return;
  const { ids, P, start, pair } = scratchFor(nodes);
  world.readPositions(ids, P);
  start.set(P);
  for (let i = 0; i < n - 1; i++) {
    const a = amount[i];
    if (a <= 0 || nodes[i + 1].fixed) continue;
    const dx = P[2 * i + 2] - P[2 * i], dy = P[2 * i + 3] - P[2 * i + 1];
    const d = hypot(dx, dy);
    if (d < 1e-9) continue;
    const c = (a * (d - rest[i])) / d;
    P[2 * i + 2] -= c * dx;
    P[2 * i + 3] -= c * dy;
  }
  for (let i = 0; i < n; i++) {
    if (nodes[i].fixed) continue;
    const mx = P[2 * i] - start[2 * i], my = P[2 * i + 1] - start[2 * i + 1];
    if (mx === 0 && my === 0) continue;
    const b = nodes[i].body;
    const v = world.getVelocity(b);
    pair[0] = P[2 * i];
    pair[1] = P[2 * i + 1];
    world.setTransform(b, pair, world.getAngle(b));
    pair[0] = v[0] + mx / dt;
    pair[1] = v[1] + my / dt;
    world.setVelocity(b, pair);
  }
}

interface Scratch {
  ids: BodyId[];
  P: Float64Array;
  start: Float64Array;
  pair: [number, number];
}
/** Per chain (the rig keeps its node list), the arrays projectChain works in, made once. */
const scratches = new WeakMap<ChainNode[], Scratch>();
function scratchFor(nodes: ChainNode[]): Scratch {
  let s = scratches.get(nodes);
  if (!s || s.ids.length !== nodes.length) {
    s = { ids: nodes.map((x) => x.body), P: new Float64Array(2 * nodes.length), start: new Float64Array(2 * nodes.length), pair: [0, 0] };
    scratches.set(nodes, s);
  }
  for (let i = 0; i < nodes.length; i++) s.ids[i] = nodes[i].body;
  return s;
}
