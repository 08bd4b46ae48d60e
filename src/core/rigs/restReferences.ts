/**
 * The rest-pose half shared by the lattice rest rig and the collision rig: for each response
 * handle, a kinematic reference at its primary pose (where the primary motion alone would put
 * it) and a zero-length spring pulling the handle there, with Rest strength.
 */
import type { RigDef } from '../format/types';
import type { BodyId, JointId } from '../physics/types';
import type { PrimaryFrame } from '../sim/simulation';
import type { RigContext } from './context';
import { restSpring } from './params';

/** Spring parameters for a handle of this Rest strength. */
export type ReferenceSpring = (restStrength: number) => { frequencyHz: number; dampingRatio: number };

export class RestReferences {
  private readonly bodies: BodyId[] = [];
  private readonly springs: JointId[] = [];
  private readonly pos: Float64Array;

  constructor(
    private readonly ctx: RigContext,
    private readonly responses: readonly number[],
    frame: PrimaryFrame,
    /** The springs' parameters per Rest strength (default: the rest spring itself). */
    private readonly spring: ReferenceSpring = restSpring,
  ) {
    this.pos = new Float64Array(2 * responses.length);
    for (const r of responses) {
      const body = ctx.response(r, frame);
      const [x, y, a] = ctx.pose(frame, r);
      const ref = ctx.reference(x, y, a);
      this.bodies.push(ref);
      this.springs.push(ctx.world.createSpring({ bodyA: ref, bodyB: body, restLength: 0, ...restSpring(30) }));
      ctx.restHeld.add(r);
    }
  }

  /** Rest strength per handle (group overrides included). */
  setParams(def: RigDef): void {
    this.responses.forEach((r, i) => this.ctx.world.setSpringParams(this.springs[i], this.spring(this.ctx.params(def, [r]).restStrength)));
  }

  /** Moves the references by (dx, dy) now (a rope carried along a teleport), keeping their targets. */
  shift(dx: number, dy: number): void {
    const at = this.at;
    for (const b of this.bodies) {
      const q = this.ctx.world.getPosition(b);
      at[0] = q[0] + dx;
      at[1] = q[1] + dy;
      this.ctx.world.setTransform(b, at);
    }
  }

  /** The references to this frame's primary pose (teleported at a reset). */
  place(frame: PrimaryFrame, teleport: boolean): void {
    const p = frame.primary, at = this.at;
    for (let i = 0; i < this.responses.length; i++) {
      const r = this.responses[i];
      at[0] = this.pos[2 * i] = p[3 * r];
      at[1] = this.pos[2 * i + 1] = p[3 * r + 1];
      this.ctx.world.setKinematicTarget(this.bodies[i], at, p[3 * r + 2], teleport);
    }
  }

  private readonly at: [number, number] = [0, 0];

  /** Adds each handle's reference unless another rig already gave one. */
  write(out: Record<string, [number, number]>): void {
    this.responses.forEach((r, i) => {
      out[this.ctx.doc.handles[r].id] ??= [this.pos[2 * i], this.pos[2 * i + 1]];
    });
  }
}
