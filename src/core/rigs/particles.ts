/**
 * Particle emitters (paper, METHOD, "Environmental physical forces"): a segment that spawns
 * particles along its length in a direction at a rate. Each particle is a point mass (a small
 * circle, so it collides with collision rigs) carrying a piece of artwork; bounce and friction
 * are settable (the study's participants asked for them); it dies after its lifetime or once it
 * is far off stage. Spawn places come from the seeded generator.
 */
import type { EmitterDef } from '../format/types';
import type { BodyId, PhysicsWorld } from '../physics/types';
import { Random } from '../util/random';
import { CATEGORY_COLLISION, CATEGORY_PARTICLE } from './context';

/** At most this many particles alive at once (the oldest go first). */
export const MAX_PARTICLES = 1500;
const PARTICLE_DENSITY = 0.004;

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

export class Particles {
  readonly alive: Particle[] = [];
  private readonly carry: number[];
  private rng: Random;
  /** Positions and velocities of the alive particles, read once per frame (x, y interleaved). */
  readonly positions = new Float64Array(2 * MAX_PARTICLES);
  readonly velocities = new Float64Array(2 * MAX_PARTICLES);
  private readonly ids: BodyId[] = [];
  private nextId = 0;

  constructor(
    private readonly world: PhysicsWorld,
    private emitters: EmitterDef[],
    private readonly seed: number,
    private readonly stage: [number, number],
  ) {
    this.carry = emitters.map(() => 0);
    this.rng = new Random(seed ^ 0x9a271c1e);
  }

  setEmitters(emitters: EmitterDef[]): void {
    this.emitters = emitters;
    while (this.carry.length < emitters.length) this.carry.push(0);
  }

  reset(): void {
    for (const p of this.alive) this.world.destroyBody(p.body);
    this.alive.length = 0;
    this.carry.fill(0);
    this.nextId = 0;
    this.rng = new Random(this.seed ^ 0x9a271c1e);
  }

  /** Ages and removes particles, then spawns this frame's new ones. */
  beforeStep(dt: number): void {
    const [W, H] = this.stage;
    const margin = Math.max(W, H);
    let keep = 0;
    for (let i = 0; i < this.alive.length; i++) {
      const p = this.alive[i];
      p.age += dt;
      const e = this.emitters[p.emitter];
      const x = p.px, y = p.py;
      const gone = !e || p.age > e.lifetime || x < -margin || x > W + margin || y < -margin || y > H + margin;
      if (gone) this.world.destroyBody(p.body);
      else this.alive[keep++] = p;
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
        }
        const u = this.rng.next();
        const x = e.a[0] + (e.b[0] - e.a[0]) * u;
        const y = e.a[1] + (e.b[1] - e.a[1]) * u;
        const body = this.world.createBody({
          kind: 'dynamic',
          position: [x, y],
          velocity: [e.speed * Math.cos(e.direction), e.speed * Math.sin(e.direction)],
          bullet: true,
          fixedRotation: true,
          shapes: [{ type: 'circle', radius: e.radius, density: PARTICLE_DENSITY, friction: e.friction ?? 0.2, restitution: e.bounce ?? 0.2, filter: { category: CATEGORY_PARTICLE, mask: CATEGORY_COLLISION } }],
        });
        this.alive.push({ body, emitter: i, age: 0, id: this.nextId++, px: x, py: y, radius: e.radius, bounce: e.bounce ?? 0.2, mass: this.world.getMass(body) });
      }
    }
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
