/**
 * Collision rig (paper, METHOD, "Collision Rig"; Figure 6d). An ordered chain of handles, open or
 * closed, forming a boundary that collides with other rigs' boundaries and with particles.
 *
 * Between each adjacent pair of handles: two thin rectangles as long as the pair's rest distance,
 * one pivoted to each handle's mass, joined to each other by a sprung slider (prismatic joint)
 * that lets them pull apart while keeping their relative orientation (Stretchiness). So the
 * masses can rotate and stretch without opening gaps (until a pair is stretched past twice its
 * rest length, as the paper notes).
 *
 * Every collision rig is also a rest pose rig on the same handles ("all collision rigs are
 * combined with rest pose rigs"): zero-length springs to the primary-motion references, with
 * Rest strength setting how rigid the boundary stays after contact.
 */
import type { CollisionRigDef } from '../format/types';
import type { BodyId, JointId } from '../physics/types';
import type { PrimaryFrame } from '../sim/simulation';
import { CATEGORY_COLLISION, CATEGORY_PARTICLE, readPositionsLenient, type RigContext, type RigRuntime } from './context';
import { COLLISION_DENSITY, COLLISION_THICKNESS, stretchSpring } from './params';
import { RestReferences } from './restReferences';
import { hypot } from '../math/hypot';

interface Segment {
  a: number;
  b: number;
  rectA: BodyId;
  rectB: BodyId;
  slider: JointId;
  length: number;
  dir: number;
}

export class CollisionRig implements RigRuntime {
  readonly responses: number[];
  private readonly refs: RestReferences;
  private readonly segments: Segment[] = [];
  /** The segments' end masses (a, b per segment) and their positions, read by intact(). */
  private readonly ends: BodyId[] = [];
  private readonly endPos: Float64Array;
  /** Letting other rigs' boundaries through (tangle recovery, tangle.ts)? */
  private passThrough = false;
  /** Each segment's rectangles (A, B), their transforms and their end masses' velocities (afterStep). */
  private readonly rects: BodyId[] = [];
  private readonly rectT: Float64Array;
  private readonly endVel: Float64Array;
  private readonly at: [number, number] = [0, 0];
  private readonly vel: [number, number] = [0, 0];
  /** How many times a flipped segment was put back (tests, HUD). */
  unflips = 0;

  constructor(
    public def: CollisionRigDef,
    private readonly ctx: RigContext,
    frame: PrimaryFrame,
    /** Distinct per rig: a rig's own rectangles never collide with each other. */
    private readonly group: number,
  ) {
    this.responses = def.handles.map((id) => ctx.index(id));
    const w = ctx.world;
    this.refs = new RestReferences(ctx, this.responses, frame);
    const n = this.responses.length;
    const pairs = def.closed ? n : n - 1;
    const filter = { category: CATEGORY_COLLISION, mask: CATEGORY_COLLISION | CATEGORY_PARTICLE, group };
    for (let i = 0; i < pairs; i++) {
      const a = this.responses[i], b = this.responses[(i + 1) % n];
      const [ax, ay] = ctx.rest(a);
      const [bx, by] = ctx.rest(b);
      const length = Math.hypot(bx - ax, by - ay);
      if (length < 1e-3) continue;
      const dir = Math.atan2(by - ay, bx - ax);
      const mid: [number, number] = [(ax + bx) / 2, (ay + by) / 2];
      const shape = { type: 'box' as const, halfWidth: length / 2, halfHeight: COLLISION_THICKNESS / 2, density: COLLISION_DENSITY, friction: 0.4, restitution: 0.1, filter };
      const rect = () => w.createBody({ kind: 'dynamic', position: mid, angle: dir, gravityScale: 0, angularDamping: 0.5, shapes: [shape] });
      const rectA = rect(), rectB = rect();
      w.createPivot({ bodyA: ctx.response(a, frame), bodyB: rectA, anchor: [ax, ay] });
      w.createPivot({ bodyA: ctx.response(b, frame), bodyB: rectB, anchor: [bx, by] });
      const slider = w.createPrismatic({ bodyA: rectA, bodyB: rectB, anchor: mid, axis: [bx - ax, by - ay], ...stretchSpring(50) });
      this.segments.push({ a, b, rectA, rectB, slider, length, dir });
      ctx.link(a, b);
      ctx.join(a, b);
    }
    for (const s of this.segments) {
      this.ends.push(ctx.responseBodies.get(s.a)!, ctx.responseBodies.get(s.b)!);
      this.rects.push(s.rectA, s.rectB);
    }
    this.endPos = new Float64Array(2 * this.ends.length);
    this.endVel = new Float64Array(2 * this.ends.length);
    this.rectT = new Float64Array(3 * this.rects.length);
    this.updateParams(def);
    this.reset(frame);
  }

  updateParams(def: CollisionRigDef): void {
    this.def = def;
    this.refs.setParams(def);
    for (const s of this.segments) {
      const sp = stretchSpring(this.ctx.params(def, [s.a, s.b]).stretchiness);
      this.ctx.world.setSpringParams(s.slider, { frequencyHz: this.ctx.capHz(sp.frequencyHz), dampingRatio: sp.dampingRatio });
    }
  }

  /**
   * Lets other rigs' boundaries through (on) or collides with them again (off); particles collide
   * either way. The tangle watch (tangle.ts) uses it to bring rigs locked into each other home.
   */
  setPassThrough(on: boolean): void {
    if (on === this.passThrough) return;
    this.passThrough = on;
    const filter = { category: CATEGORY_COLLISION, mask: on ? CATEGORY_PARTICLE : CATEGORY_COLLISION | CATEGORY_PARTICLE, group: this.group };
    for (const s of this.segments) {
      this.ctx.world.setFilter(s.rectA, filter);
      this.ctx.world.setFilter(s.rectB, filter);
    }
  }

  reset(frame: PrimaryFrame): void {
    this.setPassThrough(false);
    this.refs.place(frame, true);
    // Rectangles onto their segments of the reference boundary, both overlapping fully, at rest.
    const p = frame.primary;
    this.segments.forEach((s, k) => this.placeSegment(k, p[3 * s.a], p[3 * s.a + 1], p[3 * s.b], p[3 * s.b + 1], null));
  }

  beforeStep(frame: PrimaryFrame): void {
    this.refs.place(frame, false);
  }

  /**
   * Un-flipping (docs/rigs.md, "Recovery"). Violent input can throw a segment's two rectangles
   * round their pivots so that both point backwards; the slider then holds the pair flipped, and
   * with it the two handles far too close, for good (measured: 11 px apart instead of 28, still
   * so 5 s after a teleport at 120 FPS, on both engines). The rectangles are invisible collision
   * proxies, so a flipped pair is put back onto its segment, moving with its handles; the
   * handles themselves are not moved and spread back continuously.
   */
  afterStep(): void {
    const w = this.ctx.world, t = this.rectT, q = this.endPos;
    w.readTransforms(this.rects, t);
    readPositionsLenient(w, this.ends, q);
    let read = false;
    for (let k = 0; k < this.segments.length; k++) {
      const ux = q[4 * k + 2] - q[4 * k], uy = q[4 * k + 3] - q[4 * k + 1];
      if (!(ux * ux + uy * uy > 1e-6)) continue;
      const ta = t[6 * k + 2], tb = t[6 * k + 5];
      if (Math.cos(ta) * ux + Math.sin(ta) * uy >= 0 && Math.cos(tb) * ux + Math.sin(tb) * uy >= 0) continue;
      if (!read) {
        w.readVelocities(this.ends, this.endVel);
        read = true;
      }
      this.unflips++;
      this.placeSegment(k, q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3], this.endVel);
    }
  }

  /** Segment k's rectangles onto the line from (ax, ay) to (bx, by), each at its own handle. */
  private placeSegment(k: number, ax: number, ay: number, bx: number, by: number, endVel: Float64Array | null): void {
    const s = this.segments[k], w = this.ctx.world, at = this.at, v = this.vel;
    const angle = Math.atan2(by - ay, bx - ax);
    const ux = Math.cos(angle), uy = Math.sin(angle), half = s.length / 2;
    for (let side = 0; side < 2; side++) {
      const x = side === 0 ? ax : bx, y = side === 0 ? ay : by, sign = side === 0 ? 1 : -1;
      at[0] = x + sign * ux * half;
      at[1] = y + sign * uy * half;
      const body = side === 0 ? s.rectA : s.rectB;
      w.setTransform(body, at, angle);
      v[0] = endVel ? endVel[4 * k + 2 * side] : 0;
      v[1] = endVel ? endVel[4 * k + 2 * side + 1] : 0;
      w.setVelocity(body, v);
      w.setAngularVelocity(body, 0);
    }
  }

  /**
   * Torn apart? Only absurd stretches count (a boundary can legitimately bunch up or stretch
   * past the twice-rest-length point where the paper notes gaps appear).
   */
  intact(): boolean {
    const w = this.ctx.world, q = this.endPos;
    readPositionsLenient(w, this.ends, q);
    for (let k = 0; k < this.segments.length; k++) {
      if (hypot(q[4 * k + 2] - q[4 * k], q[4 * k + 3] - q[4 * k + 1]) > 4 * this.segments[k].length) return false;
    }
    return true;
  }

  references(out: Record<string, [number, number]>): void {
    this.refs.write(out);
  }

  /**
   * Adjacent handle pairs (document indices) joined by a segment, each with the sign of the
   * signed distance (cross(b - a, p - a)) of points outside a closed boundary (its rest
   * orientation), 0 for an open one.
   */
  pairs(): [number, number, number][] {
    let area = 0;
    if (this.def.closed)
      for (let i = 0; i < this.responses.length; i++) {
        const [ax, ay] = this.ctx.rest(this.responses[i]), [bx, by] = this.ctx.rest(this.responses[(i + 1) % this.responses.length]);
        area += ax * by - bx * ay;
      }
    const outside = area > 0 ? -1 : area < 0 ? 1 : 0;
    return this.segments.map((s) => [s.a, s.b, outside]);
  }

  /** The collision geometry now: each rectangle as four corners (x, y interleaved), for overlays and tests. */
  rectangles(): Float64Array[] {
    const out: Float64Array[] = [];
    const T = new Float64Array(3);
    for (const s of this.segments) {
      for (const b of [s.rectA, s.rectB]) {
        this.ctx.world.readTransforms([b], T);
        const c = Math.cos(T[2]), sn = Math.sin(T[2]);
        const hw = s.length / 2, hh = COLLISION_THICKNESS / 2;
        const q = new Float64Array(8);
        [[-hw, -hh], [hw, -hh], [hw, hh], [-hw, hh]].forEach(([x, y], k) => {
          q[2 * k] = T[0] + c * x - sn * y;
          q[2 * k + 1] = T[1] + sn * x + c * y;
        });
        out.push(q);
      }
    }
    return out;
  }
}
