/**
 * Particle emitters (paper, METHOD, "Environmental physical forces"): a segment that spawns
 * particles along its length in a direction at a rate. Each particle is a point mass (a small
 * circle, so it collides with collision rigs) carrying a piece of artwork; bounce and friction
 * are settable (the study's participants asked for them); it dies after its lifetime, once it is
 * far off stage, or once it can never be seen again (`retire`: off the stage and the collision
 * rigs by more than its radius plus RETIRE_MARGIN and unable to come back before its lifetime
 * ends under gravity and wind). Spawn places come from the seeded generator.
 */
import type { EmitterDef, ForcesDef } from '../format/types';
import { EMITTER_OMITTED } from '../format/defaults';
import type { BodyDef, BodyId, PhysicsWorld } from '../physics/types';
import { Random } from '../util/random';
import { CATEGORY_COLLISION, CATEGORY_PARTICLE } from './context';
import { gravityVector } from './forces';
import { COLLISION_THICKNESS, WIND_DRAG } from './params';
import type { SweepSegment } from './sweep';

/** At most this many particles alive at once (the oldest go first). */
export const MAX_PARTICLES = 1500;
const PARTICLE_DENSITY = 0.004;
/** Px beyond its radius a particle must be off the visible box before it can be retired. */
export const RETIRE_MARGIN = 16;

/**
 * Bounds of one component of the wind's air velocity over all gusts (forces.ts: the speed is
 * scaled by 1 ± 0.9 randomness, floored at 0; the direction turns by up to ± 0.5 randomness).
 * `c` is cos (x) or sin (y) of the direction.
 */
function windRange(wind: NonNullable<ForcesDef['wind']>, axis: 0 | 1): [number, number] {
  const r = Math.abs(wind.randomness);
  const s0 = wind.speed * Math.max(0, 1 - 0.9 * r), s1 = wind.speed * (1 + 0.9 * r);
  const a0 = wind.direction - 0.5 * r, a1 = wind.direction + 0.5 * r;
  const f = axis === 0 ? Math.cos : Math.sin;
  let lo = Math.min(f(a0), f(a1)), hi = Math.max(f(a0), f(a1));
  // Extremes of cos/sin inside the interval: at multiples of pi/2 (cos: k pi, sin: pi/2 + k pi).
  const phase = axis === 0 ? 0 : Math.PI / 2;
  for (let k = Math.ceil((a0 - phase) / Math.PI); phase + k * Math.PI <= a1; k++) {
    const v = k % 2 === 0 ? 1 : -1;
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  return [Math.min(s0 * lo, s1 * lo), Math.max(s0 * hi, s1 * hi)];
}

/**
 * How far (px) a particle can come back towards the box along one axis within `t` seconds, at
 * most: `v` its velocity towards the box now (<= 0: moving away or still), `g` gravity's
 * component towards it, `w` the largest wind component towards it (null: no wind, so no drag).
 * With wind, dv/dt = g + drag (wind - v) <= drag (c - v) for c = w + g / drag, so v is at most
 * c + (v0 - c) e^(-drag t); the bound on the distance is convex in t, so its maximum over [0, t]
 * is at an end.
 */
export function comeBack(v: number, g: number, w: number | null, t: number): number {
  if (w === null) {
    if (g <= 0) return 0;
    return Math.max(0, v * t + 0.5 * g * t * t);
  }
  const c = w + g / WIND_DRAG;
  if (c <= 0) return 0;
  return Math.max(0, c * t + ((v - c) * (1 - Math.exp(-WIND_DRAG * t))) / WIND_DRAG);
}

export interface Particle {
  body: BodyId;
  emitter: number;
  age: number;
  /** Stable for the particle's life: the count of particles emitted before it since the reset. */
  id: number;
  /** Position at the end of the previous frame (where it spawned, in its first frame). */
  px: number;
  py: number;
  radius: number;
  bounce: number;
  mass: number;
}

/** Grows box [x0, y0, x1, y1] to take in the point (x, y) widened by h; skips non-finite points. */
function grow(b: Float64Array, x: number, y: number, h: number): void {
  if (!Number.isFinite(x) || !Number.isFinite(y)) return;
  if (x - h < b[0]) b[0] = x - h;
  if (y - h < b[1]) b[1] = y - h;
  if (x + h > b[2]) b[2] = x + h;
  if (y + h > b[3]) b[3] = y + h;
}

/** A particle's body definition, with its one circle at hand. */
type SpawnDef = BodyDef & { position: [number, number]; velocity: [number, number]; shape: { type: 'circle'; radius: number; density: number; friction: number; restitution: number; filter: { category: number; mask: number } } };

export class Particles {
  readonly alive: Particle[] = [];
  private readonly carry: number[];
  private rng: Random;
  /** Positions and velocities of the alive particles, read once per frame (x, y interleaved). */
  readonly positions = new Float64Array(2 * MAX_PARTICLES);
  readonly velocities = new Float64Array(2 * MAX_PARTICLES);
  private readonly ids: BodyId[] = [];
  /** Records of destroyed particles, taken again by the next spawns. */
  private readonly spare: Particle[] = [];
  /** Per emitter, the body definition its particles are made from (refilled per spawn). */
  private readonly spawnDefs: SpawnDef[] = [];
  private nextId = 0;
  /** Particles retired so far because they could never be seen again (`retire`). */
  retired = 0;
  /** Retire particles that can never be seen again (off only to compare against, in tests). */
  retireUnseen = true;
  private readonly gravity: [number, number];
  /** Wind component bounds per axis (x lo, x hi, y lo, y hi); null without wind. */
  private readonly wind: [number, number, number, number] | null;
  /** The box particles may be seen in or bounced back from: [x0, y0, x1, y1], refilled per frame. */
  private readonly box = new Float64Array(4);

  constructor(
    private readonly world: PhysicsWorld,
    private emitters: EmitterDef[],
    private readonly seed: number,
    private readonly stage: [number, number],
    forces: ForcesDef = {},
  ) {
    this.carry = emitters.map(() => 0);
    this.rng = new Random(seed ^ 0x9a271c1e);
    this.gravity = gravityVector(forces);
    const w = forces.wind && forces.wind.speed > 0 ? forces.wind : null;
    this.wind = w ? [...windRange(w, 0), ...windRange(w, 1)] : null;
  }

  setEmitters(emitters: EmitterDef[]): void {
    this.emitters = emitters;
    while (this.carry.length < emitters.length) this.carry.push(0);
  }

  reset(): void {
    for (const p of this.alive) {
      this.world.destroyBody(p.body);
      this.spare.push(p);
    }
    this.alive.length = 0;
    this.carry.fill(0);
    this.nextId = 0;
    this.rng = new Random(this.seed ^ 0x9a271c1e);
  }

  /**
   * The box a particle may still be seen in or bounced back from: the stage, grown to take in the
   * collision segments (handle positions `pos`, x/y interleaved, at the end of the last frame).
   */
  private fillBox(segments: readonly SweepSegment[] | undefined, pos: Float64Array | undefined): Float64Array {
    const b = this.box, h = COLLISION_THICKNESS / 2;
    b[0] = 0;
    b[1] = 0;
    b[2] = this.stage[0];
    b[3] = this.stage[1];
    if (!segments || !pos) return b;
    for (const s of segments) {
      grow(b, pos[2 * s.a], pos[2 * s.a + 1], h);
      grow(b, pos[2 * s.b], pos[2 * s.b + 1], h);
    }
    return b;
  }

  /** Whether any particle is off the box by more than its radius + RETIRE_MARGIN. */
  private anyOutside(box: Float64Array): boolean {
    for (const p of this.alive) {
      const m = p.radius + RETIRE_MARGIN;
      if (p.px < box[0] - m || p.px > box[2] + m || p.py < box[1] - m || p.py > box[3] + m) return true;
    }
    return false;
  }

  /**
   * Whether particle i (at px, py; velocity in `velocities`) can never be seen again: beyond the
   * box by more than its radius + RETIRE_MARGIN on an axis, not moving back towards it on that
   * axis, and unable to come back within its remaining lifetime under gravity and the strongest
   * wind towards the box (comeBack). Particles hit nothing out there (they collide with the
   * collision rigs only, which are inside the box), so nothing else can turn them round.
   */
  private retire(i: number, p: Particle, left: number, box: Float64Array): boolean {
    const m = p.radius + RETIRE_MARGIN, v = this.velocities, w = this.wind, g = this.gravity;
    for (let axis = 0; axis < 2; axis++) {
      const q = axis === 0 ? p.px : p.py, vq = v[2 * i + axis];
      const lo = box[axis] - m, hi = box[2 + axis] + m;
      // Towards the box is +1 below lo, -1 above hi.
      const toward = q < lo ? 1 : q > hi ? -1 : 0;
      if (toward === 0) continue;
      const vin = toward * vq;
      if (!(vin <= 0)) continue;
      const win = w === null ? null : toward > 0 ? w[2 * axis + 1] : -w[2 * axis];
      const gap = toward > 0 ? lo - q : q - hi;
      if (comeBack(vin, toward * g[axis], win, left) < gap) return true;
    }
    return false;
  }

  /**
   * Ages and removes particles, then spawns this frame's new ones. `segments` and `pos` (the
   * collision segments and handle positions at the end of the last frame) widen the box outside
   * which particles that can never come back are retired.
   */
  beforeStep(dt: number, segments?: readonly SweepSegment[], pos?: Float64Array): void {
    const W = this.stage[0], H = this.stage[1];
    const margin = Math.max(W, H);
    const box = this.fillBox(segments, pos);
    // Velocities only when some particle may be retired (index i of alive matches).
    const outside = this.retireUnseen && this.anyOutside(box);
    if (outside) this.world.readVelocities(this.bodies(), this.velocities);
    let keep = 0;
    for (let i = 0; i < this.alive.length; i++) {
      const p = this.alive[i];
      p.age += dt;
      const e = this.emitters[p.emitter];
      const x = p.px, y = p.py;
      let gone = !e || p.age > e.lifetime || x < -margin || x > W + margin || y < -margin || y > H + margin;
      if (!gone && outside && this.retire(i, p, e.lifetime - p.age, box)) {
        gone = true;
        this.retired++;
      }
      if (gone) {
        this.world.destroyBody(p.body);
        this.spare.push(p);
      } else this.alive[keep++] = p;
    }
    this.alive.length = keep;
    for (let i = 0; i < this.emitters.length; i++) {
      const e = this.emitters[i];
      if (e.enabled === false) continue;
      this.carry[i] += e.rate * dt;
      while (this.carry[i] >= 1) {
        this.carry[i] -= 1;
        if (this.alive.length >= MAX_PARTICLES) {
          const old = this.alive.shift()!;
          this.world.destroyBody(old.body);
          this.spare.push(old);
        }
        const u = this.rng.next();
        const x = e.a[0] + (e.b[0] - e.a[0]) * u;
        const y = e.a[1] + (e.b[1] - e.a[1]) * u;
        const body = this.world.createBody(this.spawnDef(i, e, x, y));
        const p = this.spare.pop() ?? { body, emitter: i, age: 0, id: 0, px: x, py: y, radius: e.radius, bounce: 0, mass: 0 };
        p.body = body;
        p.emitter = i;
        p.age = 0;
        p.id = this.nextId++;
        p.px = x;
        p.py = y;
        p.radius = e.radius;
        p.bounce = e.bounce ?? EMITTER_OMITTED.bounce;
        p.mass = this.world.getMass(body);
        this.alive.push(p);
      }
    }
  }

  /** Emitter i's particle body at (x, y): its definition, made once and refilled. */
  private spawnDef(i: number, e: EmitterDef, x: number, y: number): SpawnDef {
    let d = this.spawnDefs[i];
    if (!d) {
      const filter = { category: CATEGORY_PARTICLE, mask: CATEGORY_COLLISION };
      const shape = { type: 'circle' as const, radius: 1, density: PARTICLE_DENSITY, friction: 0, restitution: 0, filter };
      d = this.spawnDefs[i] = { kind: 'dynamic', position: [0, 0], velocity: [0, 0], bullet: true, fixedRotation: true, shapes: [shape], shape };
    }
    d.position[0] = x;
    d.position[1] = y;
    d.velocity[0] = e.speed * Math.cos(e.direction);
    d.velocity[1] = e.speed * Math.sin(e.direction);
    d.shape.radius = e.radius;
    d.shape.friction = e.friction ?? EMITTER_OMITTED.friction;
    d.shape.restitution = e.bounce ?? EMITTER_OMITTED.bounce;
    return d;
  }

  /** Body ids of the alive particles (one array, refilled). */
  bodies(): BodyId[] {
    const ids = this.ids;
    ids.length = this.alive.length;
    for (let i = 0; i < ids.length; i++) ids[i] = this.alive[i].body;
    return ids;
  }

  /** Reads positions (and with `velocities`, velocities) of the alive particles into the pools. */
  read(velocities = false): number {
    const ids = this.bodies();
    this.world.readPositions(ids, this.positions);
    if (velocities) this.world.readVelocities(ids, this.velocities);
    return ids.length;
  }

  /** The end of a frame: remembers where each particle is (positions as last read). */
  remember(): void {
    for (let i = 0; i < this.alive.length; i++) {
      this.alive[i].px = this.positions[2 * i];
      this.alive[i].py = this.positions[2 * i + 1];
    }
  }
}
