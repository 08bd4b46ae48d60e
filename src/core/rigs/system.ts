/**
 * The rig system: the document's rigs, forces and emitters running in one physics world, as the
 * Simulation's SecondaryMotion. Per frame:
 *   origins follow the primary pose -> each rig places its references and sets its springs ->
 *   wind and gravity forces -> physics step (fixed dt = 1/fps, substeps) -> response positions,
 *   orientations from their rig neighbours (best-fit rotation) -> guard.
 *
 * Guard (guard.ts): no NaN or Infinity leaves here. If a response mass runs away, a rig stays torn
 * or folded, or the rigs jam, the whole system is put back at rest at the current primary pose,
 * and `recoveries` counts it. The step allocates nothing in the common case (pooled arrays, the
 * neighbour graph flattened at construction).
 */
import type { CharacterDocument, HandleGroupDef, RigDef } from '../format/types';
import { createPhysicsWorld } from '../physics/index';
import type { BackendName, BodyId, PhysicsWorld, WorldOptions } from '../physics/types';
import { recommendedSubsteps } from '../physics/soft';
import type { PreparedCharacter } from '../sim/prepare';
import type { ParameterChange, PrimaryFrame, SecondaryMotion } from '../sim/simulation';
import { CollisionRig } from './collision';
import { TangleWatch } from './tangle';
import { RigContext, type RigRuntime, type RigWarning } from './context';
import { FollowRig } from './follow';
import { gravityVector, Wind } from './forces';
import { RigGuard, type RecoveryReason } from './guard';
import { followSpring, HANDLE_MASS, restSpring, stretchSpring, WIND_DRAG } from './params';
import { Particles } from './particles';
import { LatticeRestRig, RopeRestRig } from './rest';
import { JointLog, describeRigSystem } from './describe';
import type { MotionDescription } from '../sim/description';
import { ParticleSweep, type SweepHit, type SweepSegment } from './sweep';
import { COLLISION_THICKNESS } from './params';
import { hypot } from '../math/hypot';

/**
 * The jump limit (limitJumps): a response handle moves at most JUMP_FACTOR x the largest primary
 * motion of the frame + JUMP_PX - JUMP_MARGIN in a frame at 24 FPS (the same speed at other
 * rates: the constant part scales with the frame's length), except in the second after a
 * teleport (a primary handle moving more than TELEPORT_PX in one frame).
 */
const JUMP_FACTOR = 2;
const JUMP_PX = 60;
const JUMP_MARGIN = 2;
const TELEPORT_PX = 200;

export interface RigSystemOptions {
  backend?: BackendName;
  world?: WorldOptions;
}

/**
 * Warnings for rigs that cannot do anything yet (every study participant forgot an origin at
 * least once). A rig with a warning is left out of the simulation, never silently half-run.
 */
export function rigWarnings(source: PreparedCharacter | CharacterDocument): RigWarning[] {
  const doc = 'doc' in source ? source.doc : source;
  const out: RigWarning[] = [];
  for (const r of doc.rigs) {
    if (r.enabled === false) continue;
    if (r.handles.length === 0) out.push({ rig: r.id, message: 'has no response handles: click on the artwork to add some' });
    if (r.type === 'follow' && !r.origin) out.push({ rig: r.id, message: 'has no origin handle, so nothing drives it: shift-click where the part is held to add one' });
    if (r.type === 'rest' && r.origins.length === 0) out.push({ rig: r.id, message: 'has no origin handle: shift-click where the part is held to add one' });
    if (r.type === 'collision') {
      const need = r.closed ? 3 : 2;
      if (r.handles.length > 0 && r.handles.length < need) out.push({ rig: r.id, message: `needs at least ${need} boundary handles (has ${r.handles.length}): click along the edge to add more` });
    }
  }
  return out;
}

function maxSpringHz(rigs: RigDef[]): number {
  let hz = 1;
  for (const r of rigs) {
    const p = r.params;
    hz = Math.max(hz, stretchSpring(p.stretchiness ?? 50).frequencyHz * 0.5, followSpring(p.followStrength ?? 50).frequencyHz, restSpring(p.restStrength ?? 30).frequencyHz);
  }
  return hz;
}

export class RigSystem implements SecondaryMotion {
  readonly ctx: RigContext;
  readonly rigs: RigRuntime[] = [];
  readonly warnings: RigWarning[];
  recoveries = 0;
  /** Particles the swept boundary test put back on their side of a collision rig, so far. */
  sweepCorrections = 0;
  /** What the guard last reset the rigs for (for the HUD, tests and bug reports). */
  lastRecovery: { frame: number; why: RecoveryReason; rigs: string[]; handle: string | null } | null = null;
  private readonly emitted: Particles;
  private readonly wind: Wind | null;
  private readonly gravity: [number, number];
  private readonly responseList: number[];
  private readonly responseIds: BodyId[];
  private readonly positions: Float64Array;
  private readonly velocities: Float64Array;
  private readonly limit: number;
  /** Handles that are not responses (origins, controls, the rest): the primary motion the jump limit is measured against. */
  private readonly primaryList: number[];
  /** The primary pose of the previous frame, and seconds since the last teleport (jump limit). */
  private readonly lastPrimary: Float64Array;
  private sinceTeleport = Infinity;
  /** Handle-frames the jump limit slowed, so far, and the smallest factor it scaled a relative motion by (1: none). */
  jumpLimited = 0;
  jumpLeast = 1;
  private time = 0;
  private readonly lastParticles: [number, number][] = [];
  private readonly lastEmitters: number[] = [];
  private readonly lastParticleIds: number[] = [];
  /** Pooled [x, y] pairs handed out by particles(). */
  private readonly particlePool: [number, number][] = [];
  /** Rig ids the guard reset this frame (empty on most frames). */
  private readonly resetRigs: string[] = [];
  /** Rest-held handles whose drawn pose is their pose under gravity (gravity "drawn"). */
  private readonly pretensioned = new Set<number>();
  /** Collision segments as pairs of indices into responseList, for the particle sweep. */
  private readonly sweepSegments: SweepSegment[] = [];
  /** Collision rigs locked into each other pass through until apart (tangle.ts). */
  private readonly tangles: TangleWatch;
  private readonly sweep = new ParticleSweep();
  private readonly force: [number, number] = [0, 0];
  /** The wind at each response handle (x, y per slot) and at each particle, refilled per frame. */
  private readonly windAtResponses: Float64Array;
  private windAtParticles = new Float64Array(0);
  private readonly onSweepHit = (i: number, c: SweepHit): void => {
    const body = this.emitted.alive[i].body, at = this.force;
    at[0] = c.x;
    at[1] = c.y;
    this.world.setTransform(body, at);
    at[0] = c.vx;
    at[1] = c.vy;
    this.world.setVelocity(body, at);
  };
  private substeps: number;
  private readonly guard: RigGuard;
  /** Origin handles and their kinematic bodies, as arrays (no Map iterator per frame). */
  private readonly originHandles: number[];
  private readonly originIds: BodyId[];
  /**
   * The neighbour graph flattened (writeOut): for response slot i, entries nbStart[i]..nbStart[i+1]
   * give the neighbour's handle index, its response slot (-1: not a response) and its rest
   * offset from the handle (x, y).
   */
  private readonly nbStart: Int32Array;
  private readonly nbHandle: Int32Array;
  private readonly nbSlot: Int32Array;
  private readonly nbRest: Float64Array;
  /** Every joint the rigs made (describe()). */
  private readonly joints: JointLog;

  private constructor(
    readonly world: PhysicsWorld,
    readonly character: PreparedCharacter,
    frame: PrimaryFrame,
  ) {
    const doc = character.doc;
    this.joints = new JointLog(world);
    this.ctx = new RigContext(world, character);
    this.warnings = rigWarnings(character);
    this.substeps = this.substepsFor(frame.dt);
    this.ctx.substepRate = this.substeps / frame.dt;
    const blocked = new Set(this.warnings.map((w) => w.rig));
    let group = -1;
    // Structural rigs first (collision, rest), so a follow rig on the same handles can see which
    // pairs they already join (RigContext.joined).
    const order = [...doc.rigs].sort((a, b) => (a.type === 'follow' ? 1 : 0) - (b.type === 'follow' ? 1 : 0));
    for (const def of order) {
      if (def.enabled === false || blocked.has(def.id)) continue;
      this.joints.rig = def.id;
      if (def.type === 'follow') this.rigs.push(new FollowRig(def, this.ctx, frame));
      else if (def.type === 'rest') this.rigs.push(def.structure === 'rope' ? new RopeRestRig(def, this.ctx, frame) : new LatticeRestRig(def, this.ctx, frame));
      else this.rigs.push(new CollisionRig(def, this.ctx, frame, group--));
    }
    this.gravity = gravityVector(doc.forces);
    world.setGravity(this.gravity);
    this.wind = doc.forces.wind && doc.forces.wind.speed > 0 ? new Wind(doc.forces.wind, doc.simulation.seed) : null;
    this.emitted = new Particles(world, doc.emitters, doc.simulation.seed, doc.size, doc.forces);
    this.responseList = [...this.ctx.responseBodies.keys()].sort((a, b) => a - b);
    this.responseIds = this.responseList.map((h) => this.ctx.responseBodies.get(h)!);
    this.positions = new Float64Array(2 * this.responseList.length);
    this.lastPositions = new Float64Array(2 * this.responseList.length);
    const slot = new Map(this.responseList.map((h, i) => [h, i] as const));
    for (const r of this.rigs) if (r instanceof CollisionRig) for (const [a, b, outside] of r.pairs()) this.sweepSegments.push({ a: slot.get(a)!, b: slot.get(b)!, outside });
    const drawn = new Float64Array(2 * this.responseList.length);
    this.responseList.forEach((h, i) => ([drawn[2 * i], drawn[2 * i + 1]] = this.ctx.rest(h)));
    const boundaries = this.rigs.filter((r): r is CollisionRig => r instanceof CollisionRig);
    this.tangles = new TangleWatch(boundaries.map((r) => ({ slots: r.responses.map((h) => slot.get(h)!), closed: r.def.closed === true, setPassThrough: (on: boolean) => r.setPassThrough(on) })), drawn);
    this.updatePretension();
    this.velocities = new Float64Array(2 * this.responseList.length);
    this.windAtResponses = new Float64Array(2 * this.responseList.length);
    this.limit = 3 * Math.hypot(doc.size[0], doc.size[1]);
    const isResponse = new Set(this.responseList);
    this.primaryList = doc.handles.map((_, i) => i).filter((i) => !isResponse.has(i));
    this.lastPrimary = Float64Array.from(frame.primary);
    this.guard = new RigGuard(doc, this.rigs, this.ctx, this.responseList, this.limit, frame);
    this.originHandles = [...this.ctx.originBodies.keys()];
    this.originIds = [...this.ctx.originBodies.values()];
    const hs = doc.handles, n = this.responseList.length;
    const nbs = this.responseList.map((hi) => [...(this.ctx.neighbours.get(hi) ?? [])]);
    const total = nbs.reduce((a, l) => a + l.length, 0);
    this.nbStart = new Int32Array(n + 1);
    this.nbHandle = new Int32Array(total);
    this.nbSlot = new Int32Array(total);
    this.nbRest = new Float64Array(2 * total);
    for (let i = 0, k = 0; i < n; i++) {
      const hi = this.responseList[i];
      this.nbStart[i] = k;
      for (const nb of nbs[i]) {
        this.nbHandle[k] = nb;
        this.nbSlot[k] = slot.get(nb) ?? -1;
        this.nbRest[2 * k] = hs[nb].x - hs[hi].x;
        this.nbRest[2 * k + 1] = hs[nb].y - hs[hi].y;
        k++;
      }
      this.nbStart[i + 1] = k;
    }
  }

  static async create(character: PreparedCharacter, frame: PrimaryFrame, options: RigSystemOptions = {}): Promise<RigSystem> {
    const world = await createPhysicsWorld(options.backend ?? character.doc.simulation.backend, options.world ?? {});
    return new RigSystem(world, character, frame);
  }

  /**
   * Substeps per animation frame: the document's count is per 24-FPS frame, so the substep
   * length (and so the integrator's behaviour) is about the same at 24, 30 and 60 FPS; never
   * fewer than the stiffest spring needs.
   */
  private substepsFor(dt: number): number {
    const wanted = Math.max(1, Math.round((this.character.doc.simulation.substeps * dt) / (1 / 24)));
    // Box2D v3's joints are soft springs (about 60 Hz) and drift under load at few substeps; its
    // steps are cheap, so it gets twice as many.
    const backendFactor = this.world.backend === 'box2d3' ? 2 : 1;
    const n = Math.max(wanted * backendFactor, recommendedSubsteps(dt, maxSpringHz(this.character.doc.rigs)));
    // Substeps per second rounded up to a multiple of 120, so 24, 30, 60 and 120 FPS all step
    // with the same substep length (box2d3 took 8 per 1/24 s at 24 FPS but 10 at 120 FPS, and
    // a rope's motion differed by 13 %).
    return Math.min(64, Math.max(1, Math.round(Math.ceil(n / dt / 120 - 1e-9) * 120 * dt)));
  }

  /** Which rest-held handles get the gravity pre-tension: those of a rig with gravity "drawn". */
  private updatePretension(): void {
    this.pretensioned.clear();
    for (const r of this.rigs) {
      if (r.def.type === 'follow' || r.def.gravity === 'sag') continue;
      for (const h of r.responses) if (this.ctx.restHeld.has(h)) this.pretensioned.add(h);
    }
  }

  step(frame: PrimaryFrame, out: Float64Array): void {
    const w = this.world;
    this.resetRigs.length = 0;
    const p = frame.primary, at = this.force;
    for (let i = 0; i < this.originIds.length; i++) {
      const hi = this.originHandles[i];
      at[0] = p[3 * hi];
      at[1] = p[3 * hi + 1];
      w.setKinematicTarget(this.originIds[i], at, p[3 * hi + 2]);
    }
    for (const r of this.rigs) r.beforeStep(frame);
    this.emitted.beforeStep(frame.dt, this.sweepSegments, this.lastPositions);
    this.applyForces(frame);
    w.step(frame.dt, this.substeps);
    for (const r of this.rigs) r.afterStep?.(frame);
    this.time += frame.dt;
    const why = this.guard.check(frame, this.readResponses(frame), this.positions, this.lastPositions);
    if (why) {
      this.recoveries++;
      const worst = this.guard.jamWorst;
      this.lastRecovery = {
        frame: frame.frame,
        why,
        rigs: this.guard.brokenRigs(),
        handle: why === 'jammed' && worst >= 0 ? this.character.doc.handles[worst].id : null,
      };
      this.reset(frame);
      this.readResponses(frame);
      for (const r of this.rigs) this.resetRigs.push(r.def.id);
    } else {
      this.limitJumps(frame);
      // Rigs flung across the stage by a cut are let through each other at once.
      this.tangles.check(this.positions, frame.dt, this.sinceTeleport < 1);
    }
    this.lastPrimary.set(frame.primary);
    this.writeOut(frame, out);
    const sweeping = this.sweepSegments.length > 0 && !why;
    const n = this.emitted.read(sweeping);
    if (sweeping && n > 0) this.sweepCorrections += this.sweep.run(this.sweepSegments, this.lastPositions, this.positions, this.emitted.alive, this.emitted.positions, this.emitted.velocities, n, frame.dt, COLLISION_THICKNESS / 2, this.onSweepHit);
    this.emitted.remember();
    this.lastPositions.set(this.positions);
    this.collectParticles(n);
  }

  /**
   * The jump limit (docs/rigs.md, "Jump limit"): outside the second after a teleport, no response
   * handle moves farther in a frame than JUMP_FACTOR x the largest primary motion of the frame +
   * JUMP_PX. A handle that would (an underdamped boundary or a loose rope whipping at a
   * reversal) is slowed relative to its own primary-carried motion: its motion relative to that
   * this frame, and its relative velocity, are scaled by the same factor, so it ends the frame
   * just inside the bound on the path it was taking and keeps its direction. Acts on nothing
   * else (most frames: no handle is near the bound).
   */
  private limitJumps(frame: PrimaryFrame): void {
    const p = frame.primary, q = this.lastPrimary;
    let primary = 0;
    for (let i = 0; i < this.primaryList.length; i++) {
      const h = this.primaryList[i];
      primary = Math.max(primary, hypot(p[3 * h] - q[3 * h], p[3 * h + 1] - q[3 * h + 1]));
    }
    if (primary > TELEPORT_PX) this.sinceTeleport = 0;
    else this.sinceTeleport += frame.dt;
    if (this.sinceTeleport < 1) return;
    // The constant part is a speed (JUMP_PX per 24-FPS frame), so that the limit, and what it does
    // to the motion, is the same at every display rate; at 24 FPS it is the bound itself.
    const bound = JUMP_FACTOR * primary + (JUMP_PX - JUMP_MARGIN) * frame.dt * 24;
    const pos = this.positions, last = this.lastPositions, vel = this.velocities, at = this.force;
    for (let i = 0; i < this.responseList.length; i++) {
      const dx = pos[2 * i] - last[2 * i], dy = pos[2 * i + 1] - last[2 * i + 1];
      const d = hypot(dx, dy);
      if (d <= bound) continue;
      // The handle's primary-carried motion this frame (its reference's, rigidly with the layer).
      const hi = this.responseList[i];
      const cx = p[3 * hi] - q[3 * hi], cy = p[3 * hi + 1] - q[3 * hi + 1];
      // The largest s in [0, 1] with |c + s (d - c)| <= bound. (If |c| > bound, a handle far out on
      // a turning layer carried faster than any primary handle, none reaches it: then s is the
      // one nearest to it, so the handle keeps close to its reference's own motion.)
      const rx = dx - cx, ry = dy - cy;
      const a = rx * rx + ry * ry, b = cx * rx + cy * ry, c = cx * cx + cy * cy - bound * bound;
      const s = a > 0 ? Math.max(0, Math.min(1, (-b + Math.sqrt(Math.max(0, b * b - a * c))) / a)) : 1;
      pos[2 * i] = last[2 * i] + cx + s * rx;
      pos[2 * i + 1] = last[2 * i + 1] + cy + s * ry;
      at[0] = pos[2 * i];
      at[1] = pos[2 * i + 1];
      this.world.setTransform(this.responseIds[i], at);
      const vx = cx / frame.dt, vy = cy / frame.dt;
      at[0] = vel[2 * i] = vx + s * (vel[2 * i] - vx);
      at[1] = vel[2 * i + 1] = vy + s * (vel[2 * i + 1] - vy);
      this.world.setVelocity(this.responseIds[i], at);
      this.jumpLimited++;
      this.jumpLeast = Math.min(this.jumpLeast, s);
    }
  }

  /** Fills the pooled particle list (finite positions only), with emitters and ids alongside. */
  private collectParticles(n: number): void {
    const pos = this.emitted.positions, alive = this.emitted.alive;
    let k = 0;
    for (let i = 0; i < n; i++) {
      const x = pos[2 * i], y = pos[2 * i + 1];
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      let p = this.particlePool[k];
      if (!p) this.particlePool.push((p = [0, 0]));
      p[0] = x;
      p[1] = y;
      this.lastParticles[k] = p;
      this.lastEmitters[k] = alive[i].emitter;
      this.lastParticleIds[k] = alive[i].id;
      k++;
    }
    this.lastParticles.length = k;
    this.lastEmitters.length = k;
    this.lastParticleIds.length = k;
  }

  private applyForces(frame: PrimaryFrame): void {
    const w = this.world;
    const gx = this.gravity[0], gy = this.gravity[1];
    const hasGravity = gx !== 0 || gy !== 0;
    const wind = this.wind;
    const p = frame.primary;
    const n = this.responseList.length;
    // The air's velocity at every response handle's primary position, in one call.
    const air = this.windAtResponses;
    if (wind) {
      w.readVelocities(this.responseIds, this.velocities);
      for (let i = 0; i < n; i++) {
        const hi = this.responseList[i];
        air[2 * i] = p[3 * hi];
        air[2 * i + 1] = p[3 * hi + 1];
      }
      wind.velocities(this.time, air, n, air);
    }
    for (let i = 0; i < n; i++) {
      const hi = this.responseList[i];
      const body = this.responseIds[i];
      let fx = 0, fy = 0;
      if (hasGravity && this.pretensioned.has(hi)) {
        // The artwork is drawn as it hangs: in the layer's rest orientation the rest springs are
        // pre-tensioned against gravity, so the drawn pose is the equilibrium; as the layer turns
        // the compensation turns with it and the part sags towards the real down.
        const a = p[3 * hi + 2];
        const c = Math.cos(a), s = Math.sin(a);
        fx -= HANDLE_MASS * (c * gx - s * gy);
        fy -= HANDLE_MASS * (s * gx + c * gy);
      }
      if (wind) {
        fx += WIND_DRAG * HANDLE_MASS * (air[2 * i] - this.velocities[2 * i]);
        fy += WIND_DRAG * HANDLE_MASS * (air[2 * i + 1] - this.velocities[2 * i + 1]);
      }
      if (fx !== 0 || fy !== 0) {
        this.force[0] = fx;
        this.force[1] = fy;
        w.applyForce(body, this.force);
      }
    }
    if (wind && this.emitted.alive.length > 0) {
      const m = this.emitted.read(true);
      const pos = this.emitted.positions, vel = this.emitted.velocities, alive = this.emitted.alive;
      if (this.windAtParticles.length < 2 * m) this.windAtParticles = new Float64Array(Math.max(2 * m, 2 * this.windAtParticles.length));
      const v = this.windAtParticles;
      wind.velocities(this.time, pos, m, v);
      const f = this.force;
      for (let i = 0; i < m; i++) {
        const mass = alive[i].mass;
        f[0] = WIND_DRAG * mass * (v[2 * i] - vel[2 * i]);
        f[1] = WIND_DRAG * mass * (v[2 * i + 1] - vel[2 * i + 1]);
        w.applyForce(alive[i].body, f);
      }
    }
  }

  /** Positions of the response masses at the end of the previous frame (jam detection). */
  private readonly lastPositions: Float64Array;

  /** Reads response positions; false when the guard trips. */
  private readResponses(frame: PrimaryFrame): boolean {
    try {
      this.world.readPositions(this.responseIds, this.positions);
      this.world.readVelocities(this.responseIds, this.velocities);
    } catch {
      return false;
    }
    return this.guard.inBounds(frame, this.positions, this.velocities);
  }

  /** Positions from the masses, orientations by best-fit rotation of each handle's rig neighbours. */
  private writeOut(frame: PrimaryFrame, out: Float64Array): void {
    for (let i = 0; i < this.responseList.length; i++) {
      const hi = this.responseList[i];
      const x = this.positions[2 * i], y = this.positions[2 * i + 1];
      out[3 * hi] = x;
      out[3 * hi + 1] = y;
      let dot = 0, cross = 0;
      for (let e = this.nbStart[i]; e < this.nbStart[i + 1]; e++) {
        const n = this.nbHandle[e], k = this.nbSlot[e];
        const ax = this.nbRest[2 * e], ay = this.nbRest[2 * e + 1];
        const nx = k < 0 ? frame.primary[3 * n] : this.positions[2 * k];
        const ny = k < 0 ? frame.primary[3 * n + 1] : this.positions[2 * k + 1];
        const bx = nx - x, by = ny - y;
        dot += ax * bx + ay * by;
        cross += ax * by - ay * bx;
      }
      out[3 * hi + 2] = Math.abs(dot) + Math.abs(cross) > 1e-9 ? Math.atan2(cross, dot) : frame.primary[3 * hi + 2];
    }
  }

  reset(frame: PrimaryFrame): void {
    const w = this.world;
    this.time = 0;
    for (const [hi, body] of this.ctx.originBodies) {
      const p = frame.primary;
      w.setKinematicTarget(body, [p[3 * hi], p[3 * hi + 1]], p[3 * hi + 2], true);
    }
    for (const [hi, body] of this.ctx.responseBodies) {
      const p = frame.primary;
      w.setTransform(body, [p[3 * hi], p[3 * hi + 1]], p[3 * hi + 2]);
      w.setVelocity(body, [0, 0]);
      w.setAngularVelocity(body, 0);
    }
    for (const r of this.rigs) r.reset(frame);
    this.tangles.reset();
    this.guard.reset(frame);
    this.lastPrimary.set(frame.primary);
    this.emitted.reset();
    this.lastParticles.length = 0;
    this.lastEmitters.length = 0;
    this.lastParticleIds.length = 0;
    for (let i = 0; i < this.responseList.length; i++) {
      const hi = this.responseList[i];
      this.lastPositions[2 * i] = frame.primary[3 * hi];
      this.lastPositions[2 * i + 1] = frame.primary[3 * hi + 1];
    }
  }

  references(): Record<string, [number, number]> {
    const out: Record<string, [number, number]> = {};
    for (const r of this.rigs) r.references(out);
    return out;
  }

  particles(): [number, number][] {
    return this.lastParticles;
  }

  /** The emitter (index into the document's emitters) of each particle, same order as particles(). */
  particleEmitters(): number[] {
    return this.lastEmitters;
  }

  /** Each particle's id (same order as particles()), stable for its life. */
  particleIds(): number[] {
    return this.lastParticleIds;
  }

  /** Ids of the rigs the guard reset this frame (empty on most frames). */
  resets(): string[] {
    return this.resetRigs;
  }

  /**
   * Live parameter change: the edited rig definitions (and, when given, handle groups with their
   * overrides) take effect on the next frame, without rebuilding anything.
   */
  updateRigs(defs: RigDef[], groups?: HandleGroupDef[]): void {
    if (groups) this.ctx.setGroups(groups);
    this.substeps = this.substepsFor(1 / this.character.doc.simulation.fps);
    this.ctx.substepRate = this.substeps * this.character.doc.simulation.fps;
    for (const r of this.rigs) {
      const d = defs.find((x) => x.id === r.def.id);
      if (d && d.type === r.def.type) r.updateParams(d as never);
    }
    this.updatePretension();
  }

  /** The port's parameter change (SecondaryMotion.setParameters): updateRigs, and which rigs it reached. */
  setParameters(defs: readonly RigDef[], groups?: readonly HandleGroupDef[]): ParameterChange {
    const running = new Map(this.rigs.map((r) => [r.def.id, r.def.type]));
    const left = new Set(this.warnings.map((w) => w.rig));
    const out: ParameterChange = { applied: [], rebuild: [] };
    for (const d of defs) {
      if (running.get(d.id) === d.type) out.applied.push(d.id);
      else if (d.enabled !== false && !left.has(d.id)) out.rebuild.push(d.id);
    }
    this.updateRigs([...defs], groups ? [...groups] : undefined);
    return out;
  }

  describe(): MotionDescription {
    const { world, ctx, rigs, warnings, recoveries, lastRecovery } = this;
    return describeRigSystem({ world, log: this.joints, ctx, doc: this.character.doc, rigs, warnings, references: this.references(), collision: this.collisionGeometry(), particles: this.lastParticles, particleEmitters: this.lastEmitters, recoveries, lastRecovery });
  }

  collisionGeometry(): Float64Array[] {
    return this.rigs.flatMap((r) => (r instanceof CollisionRig ? r.rectangles() : []));
  }

  destroy(): void {
    this.world.destroy();
  }
}
