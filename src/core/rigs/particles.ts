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
}

export class Particles {
  readonly alive: Particle[] = [];
  private readonly carry: number[];
  private rng: Random;
  private readonly positions = new Float64Array(2 * MAX_PARTICLES);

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
    this.rng = new Random(this.seed ^ 0x9a271c1e);
  }

  /** Ages and removes particles, then spawns this frame's new ones. */
  beforeStep(dt: number): void {
    const [W, H] = this.stage;
    const margin = Math.max(W, H);
    let keep = 0;
    for (const p of this.alive) {
      p.age += dt;
      const e = this.emitters[p.emitter];
      const [x, y] = this.world.getPosition(p.body);
      const gone = !e || p.age > e.lifetime || x < -margin || x > W + margin || y < -margin || y > H + margin;
      if (gone) this.world.destroyBody(p.body);
      else this.alive[keep++] = p;
    }
    this.alive.length = keep;
    this.emitters.forEach((e, i) => {
      if (e.enabled === false) return;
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
        this.alive.push({ body, emitter: i, age: 0 });
      }
    });
  }

  bodies(): BodyId[] {
    return this.alive.map((p) => p.body);
  }

  read(): [number, number][] {
    const ids = this.bodies();
    this.world.readPositions(ids, this.positions);
    return ids.map((_, i) => [this.positions[2 * i], this.positions[2 * i + 1]]);
  }
}
