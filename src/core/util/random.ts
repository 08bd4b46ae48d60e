/**
 * Tiny seeded pseudo-random number generator (mulberry32) for deterministic
 * algorithms: Poisson-disk handle placement, jitter, tests. Same seed → same
 * sequence on every platform (32-bit integer arithmetic only).
 *
 * Usage:
 *   const rng = new Random(42);
 *   rng.next();          // float in [0, 1)
 *   rng.range(-1, 1);    // float in [min, max)
 *   rng.int(10);         // integer in [0, 10)
 *   rng.normal(0, 1);    // Gaussian (Box–Muller), mean 0, standard deviation 1
 */

/** Hash any finite number into a 32-bit unsigned seed (so seeds like 0.5 or -3 are fine). */
export function seedFrom(value: number): number {
  if (!Number.isFinite(value)) throw new RangeError(`random seed must be a finite number (got ${value})`);
  let h = Math.floor(value) >>> 0;
  const frac = value - Math.floor(value);
  if (frac !== 0) h = (h ^ Math.imul(Math.floor(frac * 0x100000000) >>> 0, 0x9e3779b1)) >>> 0;
  // one round of a murmur-style finalizer so nearby seeds give unrelated streams
  h = Math.imul(h ^ (h >>> 16), 0x85ebca6b);
  h = Math.imul(h ^ (h >>> 13), 0xc2b2ae35);
  return (h ^ (h >>> 16)) >>> 0;
}

export class Random {
  private state: number;
  private spare: number | null = null;

  constructor(seed = 1) {
    this.state = seedFrom(seed);
  }

  /** Uniform float in [0, 1). */
  next(): number {
    let t = (this.state = (this.state + 0x6d2b79f5) >>> 0);
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  }

  /** Uniform float in [min, max). */
  range(min: number, max: number): number {
    return min + (max - min) * this.next();
  }

  /** Uniform integer in [0, n) for n ≥ 1. */
  int(n: number): number {
    return Math.floor(this.next() * n);
  }

  /** Gaussian sample (Box–Muller; caches the second value of each pair). */
  normal(mean = 0, sd = 1): number {
    if (this.spare !== null) {
      const s = this.spare;
      this.spare = null;
      return mean + sd * s;
    }
    let u = this.next();
    while (u <= 0) u = this.next();
    const v = this.next();
    const m = Math.sqrt(-2 * Math.log(u));
    this.spare = m * Math.sin(2 * Math.PI * v);
    return mean + sd * m * Math.cos(2 * Math.PI * v);
  }
}

/** Convenience factory: `createRandom(seed).next()`. */
export function createRandom(seed = 1): Random {
  return new Random(seed);
}
