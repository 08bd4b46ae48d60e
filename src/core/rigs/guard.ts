/**
 * The rig system's guard (docs/rigs.md, "Recovery"): no NaN or Infinity leaves the rig step. After
 * each physics step it reports why the rigs must be put back at rest, or null:
 *   runaway – a response mass is not finite, has run far beyond the stage or moves absurdly fast;
 *   torn    – some rig has reported its structure torn or folded inside out (RigRuntime.intact)
 *             for a quarter of a second;
 *   jammed  – the primary motion has been still for a while, the rest-held handles have stopped,
 *             yet some stay farther from their references than gravity and wind could hold them.
 * The RigSystem does the reset; this module only decides. Nothing is allocated per frame.
 */
import type { CharacterDocument } from '../format/types';
import type { PrimaryFrame } from '../sim/simulation';
import type { RigContext, RigRuntime } from './context';
import { FollowRig } from './follow';
import { CollisionRig } from './collision';
import { restSpring, WIND_DRAG } from './params';
import { hypot } from '../math/hypot';
import { Recent } from '../util/recent';

/** A rig torn or folded for this long (in 24-FPS frames) is put back at rest. */
const BROKEN_FRAMES_24 = 6;
/** Jam detection: primary still this long (s), rest-held handles slower than this (px/s). */
const JAM_STILL_SECONDS = 1.5;
const JAM_SPEED = 3;

export type RecoveryReason = 'runaway' | 'torn' | 'jammed';

export class RigGuard {
  /** Consecutive frames some rig has reported its structure torn or folded (RigRuntime.intact). */
  private brokenFrames = 0;
  /** Seconds the primary motion has been still, and the last primary pose (jam detection). */
  private stillSeconds = 0;
  private readonly lastPrimary: Float64Array;
  /** Per response slot: whether it is rest-held, and held by a collision rig's boundary. */
  private readonly restHeld: Uint8Array;
  private readonly collisionHeld: Uint8Array;
  /** Per response slot: how far steady forces may hold it off its reference (px). */
  private readonly allowance: Float64Array;
  /** Per response slot, the follow rigs pulling it (flattened: followOf[followStart[i]..followStart[i+1])). */
  private readonly followStart: Int32Array;
  private readonly followOf: FollowRig[];
  private readonly anyRestHeld: boolean;
  /** Recent largest relative deviation of rest-held handles from their references, per frame. */
  private readonly jamHistory = new Recent();
  /** The rest-held handle farthest (relative to its allowance) from its reference, last check. */
  jamWorst = -1;

  /**
   * @param responseList document handle index of each response slot
   * @param limit        how far (px) a response may be from its primary pose before it counts as run away
   */
  constructor(
    doc: CharacterDocument,
    private readonly rigs: readonly RigRuntime[],
    ctx: RigContext,
    private readonly responseList: readonly number[],
    private readonly limit: number,
    frame: PrimaryFrame,
  ) {
    this.lastPrimary = Float64Array.from(frame.primary);
    const n = responseList.length;
    const collisionHeld = new Set(rigs.filter((r) => r instanceof CollisionRig).flatMap((r) => r.responses));
    // How far gravity (at most 2g, when turned over) and wind could hold a rest-held handle from
    // its reference, with a wide margin: a static deflection a / omega^2 on the softest rig the
    // handle belongs to (a rope's slowest sway, which makes its tip the most yielding), times 3.
    const wind = doc.forces.wind ? WIND_DRAG * doc.forces.wind.speed * (1 + doc.forces.wind.randomness) : 0;
    const g = doc.forces.gravity ? 2 * doc.forces.gravity.magnitude : 0;
    const allowance = (hz: number) => Math.max(8, (3 * (g + wind)) / (2 * Math.PI * Math.max(hz, 0.01)) ** 2);
    const jamDistance = allowance(restSpring(1).frequencyHz);
    const perHandle = new Map<number, number>();
    for (const r of rigs) {
      if (!r.softestHz) continue;
      const a = allowance(r.softestHz());
      for (const h of r.responses) perHandle.set(h, Math.max(a, perHandle.get(h) ?? 0));
    }
    const follows = rigs.filter((r): r is FollowRig => r instanceof FollowRig);
    this.restHeld = new Uint8Array(n);
    this.collisionHeld = new Uint8Array(n);
    this.allowance = new Float64Array(n);
    this.followStart = new Int32Array(n + 1);
    this.followOf = [];
    for (let i = 0; i < n; i++) {
      const hi = responseList[i];
      this.restHeld[i] = ctx.restHeld.has(hi) ? 1 : 0;
      this.collisionHeld[i] = collisionHeld.has(hi) ? 1 : 0;
      this.allowance[i] = perHandle.get(hi) ?? jamDistance;
      this.followStart[i] = this.followOf.length;
      for (const f of follows) if (f.responses.includes(hi)) this.followOf.push(f);
    }
    this.followStart[n] = this.followOf.length;
    this.anyRestHeld = ctx.restHeld.size > 0;
  }

  /** Positions and velocities of the response masses (read after the step) within bounds? */
  inBounds(frame: PrimaryFrame, positions: Float64Array, velocities: Float64Array): boolean {
    const maxSpeed = this.limit * 20;
    for (let i = 0; i < this.responseList.length; i++) {
      const hi = this.responseList[i];
      const x = positions[2 * i], y = positions[2 * i + 1];
      const vx = velocities[2 * i], vy = velocities[2 * i + 1];
      if (!Number.isFinite(x + y + vx + vy)) return false;
      const dx = x - frame.primary[3 * hi], dy = y - frame.primary[3 * hi + 1];
      if (dx * dx + dy * dy > this.limit * this.limit) return false;
      if (vx * vx + vy * vy > maxSpeed * maxSpeed) return false;
    }
    return true;
  }

  /**
   * After a step: why the rigs must be reset, or null. `readOk` is whether the response masses
   * could be read and were within bounds (inBounds); `positions` are them now, `lastPositions`
   * at the end of the previous frame.
   */
  check(frame: PrimaryFrame, readOk: boolean, positions: Float64Array, lastPositions: Float64Array): RecoveryReason | null {
    this.brokenFrames = this.anyBroken() ? this.brokenFrames + 1 : 0;
    if (!readOk) return 'runaway';
    if (this.brokenFrames > BROKEN_FRAMES_24 * (1 / 24 / frame.dt)) return 'torn';
    return this.jammed(frame, positions, lastPositions) ? 'jammed' : null;
  }

  private anyBroken(): boolean {
    for (let i = 0; i < this.rigs.length; i++) {
      const r = this.rigs[i];
      if (r.intact && !r.intact()) return true;
    }
    return false;
  }

  /** Ids of the rigs torn or folded now (for the recovery report). */
  brokenRigs(): string[] {
    return this.rigs.filter((r) => r.intact && !r.intact()).map((r) => r.def.id);
  }

  /** A mass-spring rig stuck after violent input (a lattice folded across its origins)? */
  private jammed(frame: PrimaryFrame, positions: Float64Array, lastPositions: Float64Array): boolean {
    const p = frame.primary;
    let moved = 0;
    for (let i = 0; i < p.length; i += 3) moved = Math.max(moved, Math.abs(p[i] - this.lastPrimary[i]), Math.abs(p[i + 1] - this.lastPrimary[i + 1]));
    this.lastPrimary.set(p);
    this.stillSeconds = moved < 0.05 ? this.stillSeconds + frame.dt : 0;
    if (this.stillSeconds === 0) this.jamHistory.clear();
    if (this.stillSeconds < JAM_STILL_SECONDS || !this.anyRestHeld) return false;
    let speed = 0, dev = 0;
    this.jamWorst = -1;
    for (let i = 0; i < this.responseList.length; i++) {
      const hi = this.responseList[i];
      if (!this.restHeld[i]) continue;
      // A follow rig still pulling this handle along the path holds it away from rest on purpose,
      // and so does a collision pressing on a collision rig's boundary.
      if (this.collisionHeld[i] || this.followPulls(i)) continue;
      // Speed from the positions (Box2D v3 reports velocities for the soft constraints' bias even
      // when nothing moves).
      speed = Math.max(speed, hypot(positions[2 * i] - lastPositions[2 * i], positions[2 * i + 1] - lastPositions[2 * i + 1]) / frame.dt);
      // Measured against how far steady forces may hold this handle off (per its softest rig).
      const d = hypot(positions[2 * i] - p[3 * hi], positions[2 * i + 1] - p[3 * hi + 1]) / this.allowance[i];
      if (d > dev) {
        dev = d;
        this.jamWorst = hi;
      }
    }
    // Stuck, not merely slow: no closer than a moment ago (a creeping, overdamped return is fine).
    const history = this.jamHistory;
    history.push(dev, Math.max(1, Math.round(JAM_STILL_SECONDS / frame.dt)));
    const progressing = !history.full() || dev < 0.9 * history.oldest();
    return speed < JAM_SPEED && dev > 1 && !progressing;
  }

  private followPulls(slot: number): boolean {
    for (let k = this.followStart[slot]; k < this.followStart[slot + 1]; k++) if (this.followOf[k].followFactor > 0) return true;
    return false;
  }

  /** Back at rest at this primary frame. */
  reset(frame: PrimaryFrame): void {
    this.brokenFrames = 0;
    this.stillSeconds = 0;
    this.jamHistory.clear();
    this.lastPrimary.set(frame.primary);
  }
}
