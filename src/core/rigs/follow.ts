/**
 * Follow rig (paper, METHOD, "Follow Rig"; Figure 6a). Trailing motion: an origin and an ordered
 * chain of response handles (tagged trailing) down the midline of an appendage.
 *
 * - Reference points lie on the origin's trajectory. Their arc lengths come from a 1D spring
 *   chain (ArcChain) that keeps the rest spacing between handles; Stretchiness sets its springs.
 * - Each response is pulled to its reference by a zero-length spring: Follow strength.
 * - Adjacent handles (origin to first response, and so on) are joined by springs at their rest
 *   spacing for stability; Stretchiness sets them too.
 * - Follow return duration: once the origin stops, the reference springs decay to zero over that
 *   many frames (at the paper's 24 FPS, so D frames = D/24 s at any frame rate), letting other
 *   rigs and forces take over; when it moves again they return.
 *
 * At rest the trajectory is the appendage itself (tail to origin), so references start exactly
 * at the handles.
 */
import type { FollowRigDef } from '../format/types';
import type { BodyId, JointId } from '../physics/types';
import type { PrimaryFrame } from '../sim/simulation';
import { ArcChain } from './arcChain';
import type { RigContext, RigRuntime } from './context';
import { chainDrag, chainSegmentHz, followSpring, HANDLE_DAMPING, handlePairHz, stretchModeHz, stretchSpring, STRETCH_DAMPING } from './params';
import { projectChain, tightness, type ChainNode } from './inextensible';
import { Trajectory } from './trajectory';
import { hypot } from '../math/hypot';

/** Origin speed (px/s) below which the primary motion counts as stopped. */
const STILL_SPEED = 12;
/** Air damping (1/s) of a chain whose reference springs have fully decayed (see beforeStep). */
const FREE_DAMPING = 2;
/** Frames over which reference springs come back when the origin moves again. */
const RETURN_RAMP_FRAMES_24 = 3;

export class FollowRig implements RigRuntime {
  readonly responses: number[];
  private readonly origin: number;
  private readonly nodes: number[];
  private readonly spacing: number[];
  private readonly trajectory = new Trajectory();
  private readonly chain: ArcChain;
  private readonly refBodies: BodyId[] = [];
  private readonly refSprings: JointId[] = [];
  /** Spring from each response to the node before it, or null where another rig joins them. */
  private readonly neighbourSprings: (JointId | null)[] = [];
  private readonly refPos: Float64Array;
  private readonly lastOrigin: [number, number] = [0, 0];
  /** Scratch point for placeReferences. */
  private readonly at: [number, number] = [0, 0];
  /** Per link, how inextensible it is (inextensible.ts). */
  private readonly tight: number[] = [];
  private chainNodes: ChainNode[] = [];
  /** 1 = reference springs at full strength, 0 = decayed. */
  private strength = 1;
  private stillSeconds = 0;

  constructor(
    public def: FollowRigDef,
    private readonly ctx: RigContext,
    frame: PrimaryFrame,
  ) {
    if (!def.origin) throw new Error(`follow rig "${def.id}" has no origin`);
    this.origin = ctx.index(def.origin);
    this.responses = def.handles.map((id) => ctx.index(id));
    this.nodes = [this.origin, ...this.responses];
    this.spacing = this.responses.map((r, i) => {
      const [ax, ay] = ctx.rest(this.nodes[i]);
      const [bx, by] = ctx.rest(r);
      return Math.max(1e-3, Math.hypot(bx - ax, by - ay));
    });
    this.chain = new ArcChain(this.spacing);
    this.refPos = new Float64Array(2 * this.responses.length);
    const originBody = ctx.origin(this.origin, frame);
    this.responses.forEach((r, i) => {
      const body = ctx.response(r, frame);
      const [x, y] = ctx.pose(frame, r);
      const ref = ctx.reference(x, y);
      this.refBodies.push(ref);
      this.refSprings.push(ctx.world.createSpring({ bodyA: ref, bodyB: body, restLength: 0, ...followSpring(50) }));
      const prev = i === 0 ? originBody : ctx.response(this.responses[i - 1], frame);
      this.neighbourSprings.push(ctx.joined(this.nodes[i], r) ? null : ctx.world.createSpring({ bodyA: prev, bodyB: body, restLength: this.spacing[i], ...stretchSpring(50) }));
      ctx.link(this.nodes[i], r);
      ctx.join(this.nodes[i], r);
    });
    this.chainNodes = [{ body: originBody, fixed: true }, ...this.responses.map((r) => ({ body: ctx.response(r, frame), fixed: false }))];
    this.updateParams(def);
    this.reset(frame);
  }

  afterStep(frame: PrimaryFrame): void {
    projectChain(this.ctx.world, this.chainNodes, this.spacing, this.tight, frame.dt);
  }

  updateParams(def: FollowRigDef): void {
    this.def = def;
    // Stretchiness sets the chain's slowest stretch mode; each segment gets the stiffness that
    // gives the whole chain that mode (params.ts). The 1D arc-length chain and the springs
    // between adjacent handles share those stiffnesses (Figure 6a: "the spring constants match").
    const n = this.responses.length;
    const mean = this.spacing.reduce((a, b) => a + b, 0) / n;
    let modeSum = 0;
    const unit = this.responses.map((r, i) => {
      const s = this.ctx.params(def, [this.nodes[i], r]).stretchiness;
      this.tight[i] = tightness(s);
      const mode = stretchModeHz(s);
      modeSum += mode;
      return chainSegmentHz(mode, n, this.spacing[i], mean);
    });
    this.chain.setSprings(unit.map((hz) => ({ frequencyHz: hz, dampingRatio: STRETCH_DAMPING })), chainDrag(modeSum / n));
    this.responses.forEach((r, i) => {
      const spring = this.neighbourSprings[i];
      // Faded out as the projection (inextensible.ts) takes the spacing over: two stiff
      // constraints on one pair fight (a loose S0 chain on box2d3 never stopped moving at 10
      // substeps per 1/24 s), and at Stretchiness 0 the projection alone keeps it exact.
      if (spring !== null) this.ctx.world.setSpringParams(spring, { frequencyHz: this.ctx.capHz(handlePairHz(unit[i], i > 0)) * (1 - this.tight[i]), dampingRatio: STRETCH_DAMPING });
    });
    this.applyStrength();
  }

  private applyStrength(): void {
    this.responses.forEach((r, i) => {
      const p = this.ctx.params(this.def, [r]);
      const sp = followSpring(p.followStrength);
      // Stiffness scales with strength, so frequency with its square root.
      this.ctx.world.setSpringParams(this.refSprings[i], { frequencyHz: this.strength > 0 ? sp.frequencyHz * Math.sqrt(this.strength) : 0, dampingRatio: sp.dampingRatio });
    });
  }

  /** The appendage as it is now becomes the path behind the origin. */
  private restartPath(frame: PrimaryFrame, fromBodies: boolean): void {
    const pts: number[] = [];
    for (let i = this.responses.length - 1; i >= 0; i--) {
      const r = this.responses[i];
      const [x, y] = fromBodies ? this.ctx.world.getPosition(this.ctx.responseBodies.get(r)!) : this.ctx.pose(frame, r);
      pts.push(x, y);
    }
    const [ox, oy] = this.ctx.pose(frame, this.origin);
    pts.push(ox, oy);
    this.trajectory.resetFromPolyline(pts);
    // Arc length of each node along that polyline, head first.
    const L = this.trajectory.length;
    const along: number[] = [];
    let s = L;
    for (let i = 0; i < this.responses.length; i++) {
      const [ax, ay] = i === 0 ? [ox, oy] : fromBodies ? this.ctx.world.getPosition(this.ctx.responseBodies.get(this.responses[i - 1])!) : this.ctx.pose(frame, this.responses[i - 1]);
      const [bx, by] = fromBodies ? this.ctx.world.getPosition(this.ctx.responseBodies.get(this.responses[i])!) : this.ctx.pose(frame, this.responses[i]);
      s -= Math.hypot(bx - ax, by - ay);
      along.push(s);
    }
    this.chain.reset(L, along);
    this.lastOrigin[0] = ox;
    this.lastOrigin[1] = oy;
  }

  reset(frame: PrimaryFrame): void {
    if (this.strength === 0) for (const r of this.responses) if (!this.ctx.restHeld.has(r)) this.ctx.world.setLinearDamping(this.ctx.responseBodies.get(r)!, HANDLE_DAMPING);
    this.strength = 1;
    this.stillSeconds = 0;
    this.restartPath(frame, false);
    this.placeReferences(true);
    this.applyStrength();
  }

  private placeReferences(teleport: boolean): void {
    const p = this.at;
    for (let i = 0; i < this.responses.length; i++) {
      this.trajectory.at(this.chain.s[i + 1], p);
      this.refPos[2 * i] = p[0];
      this.refPos[2 * i + 1] = p[1];
      this.ctx.world.setKinematicTarget(this.refBodies[i], p, 0, teleport);
    }
  }

  beforeStep(frame: PrimaryFrame): void {
    const ox = frame.primary[3 * this.origin], oy = frame.primary[3 * this.origin + 1];
    const speed = hypot(ox - this.lastOrigin[0], oy - this.lastOrigin[1]) / frame.dt;
    this.lastOrigin[0] = ox;
    this.lastOrigin[1] = oy;
    const duration = this.def.params.followReturnDuration === undefined ? null : this.def.params.followReturnDuration;
    const before = this.strength;
    if (speed < STILL_SPEED) {
      this.stillSeconds += frame.dt;
      // The sum of dt misses D/24 by a rounding error as often as not, which put the switch-off a
      // frame late at some rates only: within 1e-9 of it counts as there.
      if (duration !== null) {
        const left = duration <= 0 ? 0 : 1 - this.stillSeconds / (duration / 24);
        this.strength = left > 1e-9 ? left : 0;
      }
    } else {
      if (this.stillSeconds > 0 && this.strength < 1e-3) this.restartPath(frame, true);
      this.stillSeconds = 0;
      this.strength = Math.min(1, this.strength + frame.dt * (24 / RETURN_RAMP_FRAMES_24));
    }
    if (this.strength !== before) {
      this.applyStrength();
      // Let go entirely and held by no other rig, the chain would drift on for ever in still
      // air; it gets more air damping then, and the light damping back when it follows again.
      if ((before === 0) !== (this.strength === 0)) {
        for (const r of this.responses) {
          if (!this.ctx.restHeld.has(r)) this.ctx.world.setLinearDamping(this.ctx.responseBodies.get(r)!, this.strength === 0 ? FREE_DAMPING : HANDLE_DAMPING);
        }
      }
    }
    this.trajectory.push(ox, oy);
    this.chain.step(this.trajectory.length, frame.dt, Math.max(1, frame.character.doc.simulation.substeps));
    this.trajectory.trimBefore(this.chain.s[this.responses.length] - 2 * this.spacing[this.spacing.length - 1]);
    this.placeReferences(false);
  }

  references(out: Record<string, [number, number]>): void {
    // Once its springs have let go, the follow reference no longer pulls: a rest rig's (if any)
    // is the one that counts.
    if (this.strength === 0) return;
    this.responses.forEach((r, i) => {
      out[this.ctx.doc.handles[r].id] = [this.refPos[2 * i], this.refPos[2 * i + 1]];
    });
  }

  /** The current reference-spring strength factor (1 full, 0 decayed), for tests and the HUD. */
  get followFactor(): number {
    return this.strength;
  }
}
