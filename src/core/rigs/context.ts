/**
 * What the rigs share: one physics world, one point mass per response handle (so rigs that
 * share handles compose: each adds its own springs to the same mass), one kinematic body per
 * origin handle following the primary motion, and the neighbour graph used to give each
 * response handle an orientation.
 */
import type { CharacterDocument, HandleGroupDef, RigDef } from '../format/types';
import type { BodyId, PhysicsWorld } from '../physics/types';
import type { PreparedCharacter } from '../sim/prepare';
import type { PrimaryFrame } from '../sim/simulation';
import { HANDLE_DAMPING, HANDLE_MASS, ParamResolver, type ResolvedParams } from './params';

/** Collision categories (Box2D filter bits). */
export const CATEGORY_COLLISION = 0x0002;
export const CATEGORY_PARTICLE = 0x0004;

export class RigContext {
  readonly doc: CharacterDocument;
  resolver: ParamResolver;
  /** Dynamic point mass of each response handle (by document handle index). */
  readonly responseBodies = new Map<number, BodyId>();
  /** Kinematic body of each origin (origin, control or attachment handle) in use. */
  readonly originBodies = new Map<number, BodyId>();
  /** Handles each response handle is joined to by some rig (for its orientation). */
  readonly neighbours = new Map<number, Set<number>>();
  /** Response handles in rest-like rigs: their rest springs hold the drawn pose against gravity. */
  readonly restHeld = new Set<number>();
  /**
   * Physics substeps per second (fps x substeps), set by the system. Springs stiffer than half
   * of it are already rigid to the solver; asking for more only makes Box2D v3's soft step (and
   * planck's iterations) converge worse, so `capHz` clamps them there.
   */
  substepRate = 96;

  constructor(
    readonly world: PhysicsWorld,
    readonly character: PreparedCharacter,
  ) {
    this.doc = character.doc;
    this.resolver = new ParamResolver(character.doc);
  }

  index(id: string): number {
    const i = this.character.handleIndex.get(id);
    if (i === undefined) throw new Error(`rig: no handle "${id}"`);
    return i;
  }

  rest(hi: number): [number, number] {
    const h = this.doc.handles[hi];
    return [h.x, h.y];
  }

  /** The primary pose of a handle this frame. */
  pose(frame: PrimaryFrame, hi: number): [number, number, number] {
    const p = frame.primary;
    return [p[3 * hi], p[3 * hi + 1], p[3 * hi + 2]];
  }

  response(hi: number, frame: PrimaryFrame): BodyId {
    let b = this.responseBodies.get(hi);
    if (b === undefined) {
      const [x, y] = this.pose(frame, hi);
      b = this.world.createBody({ kind: 'dynamic', position: [x, y], mass: HANDLE_MASS, inertia: 40, linearDamping: HANDLE_DAMPING, angularDamping: 1 });
      this.responseBodies.set(hi, b);
    }
    return b;
  }

  origin(hi: number, frame: PrimaryFrame): BodyId {
    let b = this.originBodies.get(hi);
    if (b === undefined) {
      const [x, y, a] = this.pose(frame, hi);
      b = this.world.createBody({ kind: 'kinematic', position: [x, y], angle: a });
      this.originBodies.set(hi, b);
    }
    return b;
  }

  /** A kinematic reference point (moved by its rig every frame). */
  reference(x: number, y: number, angle = 0): BodyId {
    return this.world.createBody({ kind: 'kinematic', position: [x, y], angle });
  }

  /** Pairs of handles already joined by some rig's stretch spring or slider. */
  private readonly joinedPairs = new Set<string>();

  /** Records that a rig joins handles a and b with a stretch constraint of its own. */
  join(a: number, b: number): void {
    this.joinedPairs.add(a < b ? `${a}:${b}` : `${b}:${a}`);
  }

  /**
   * Whether a and b are already joined. A rig sharing handles with another (the octopus's follow
   * and rope rigs) then leaves out a second, redundant stretch spring: two stiff constraints on
   * one pair fight in iterative solvers (Box2D v3's especially) and feed energy into the chain.
   */
  joined(a: number, b: number): boolean {
    return this.joinedPairs.has(a < b ? `${a}:${b}` : `${b}:${a}`);
  }

  link(a: number, b: number): void {
    if (a === b) return;
    if (this.doc.handles[a].kind === 'response') this.addNeighbour(a, b);
    if (this.doc.handles[b].kind === 'response') this.addNeighbour(b, a);
  }

  private addNeighbour(a: number, b: number): void {
    let s = this.neighbours.get(a);
    if (!s) this.neighbours.set(a, (s = new Set()));
    s.add(b);
  }

  capHz(hz: number): number {
    return Math.min(hz, this.substepRate / 2);
  }

  /** New handle groups (per-group overrides), e.g. edited live; rigs re-read on updateParams. */
  setGroups(groups: HandleGroupDef[]): void {
    this.resolver = new ParamResolver({ ...this.doc, groups });
  }

  params(rig: RigDef, handles: readonly number[]): ResolvedParams {
    return this.resolver.forHandles(rig, handles.map((h) => this.doc.handles[h].id));
  }
}

/** One rig's running state (its definition stays in the document). */
export interface RigRuntime {
  readonly def: RigDef;
  /** Response handles this rig moves. */
  readonly responses: readonly number[];
  /** Set kinematic targets, spring parameters and forces for the coming step. */
  beforeStep(frame: PrimaryFrame): void;
  /** Optional: corrections after the physics step (tight chains). */
  afterStep?(frame: PrimaryFrame): void;
  /**
   * Optional: whether the rig's structure is intact after the step. Violent input (a control
   * thrown across the stage, shaken thousands of px/s) can tear joints apart or fold a lattice
   * inside out, states a soft-constrained rig may never leave by itself; the system's guard
   * resets the rigs when this stays false.
   */
  intact?(): boolean;
  /** Optional: the rig's slowest natural frequency (Hz), for how far steady forces may hold it. */
  softestHz?(): number;
  /** Rest state at this primary frame (bodies already teleported by the system). */
  reset(frame: PrimaryFrame): void;
  /** Reference point of each response, for traces and overlays. */
  references(out: Record<string, [number, number]>): void;
  /** Re-read parameters from the (edited) definition; takes effect on the next step. */
  updateParams(def: RigDef): void;
}

/** What a rig needs that it may lack; the editor shows these. */
export interface RigWarning {
  rig: string;
  message: string;
}

/**
 * Positions of `ids` into `out` in one call; when some mass is non-finite (readPositions throws:
 * the guard's runaway check deals with that) it reads them one by one instead, so a rig can still
 * measure what can be measured.
 */
export function readPositionsLenient(world: PhysicsWorld, ids: readonly BodyId[], out: Float64Array): void {
  try {
    world.readPositions(ids, out);
  } catch {
    for (let i = 0; i < ids.length; i++) {
      const p = world.getPosition(ids[i]);
      out[2 * i] = p[0];
      out[2 * i + 1] = p[1];
    }
  }
}
