/**
 * Environmental forces (paper, METHOD, "Environmental physical forces"): gravity and wind.
 *
 * Wind is an air velocity (speed, direction) that drags response masses and particles towards
 * it (force = drag * mass * (wind - velocity)). Randomness adds gusts: smooth seeded noise on
 * the speed and the direction that travels downwind, so neighbouring parts are gusted a moment
 * apart rather than in lockstep. Seeded, so the same seed gives the same gusts.
 */
import type { ForcesDef } from '../format/types';
import { Random } from '../util/random';

/** Smooth 1D value noise in [-1, 1]: random values at whole seconds, cosine-interpolated. */
class Noise {
  private readonly values: number[] = [];
  constructor(private readonly rng: Random) {}
  private at(i: number): number {
    const k = i < 0 ? 0 : i;
    while (this.values.length <= k + 1) this.values.push(this.rng.range(-1, 1));
    return this.values[k];
  }
  sample(t: number): number {
    const tt = Math.max(0, t);
    const i = Math.floor(tt);
    const u = (1 - Math.cos(Math.PI * (tt - i))) / 2;
    return this.at(i) * (1 - u) + this.at(i + 1) * u;
  }
}

export class Wind {
  private readonly speedNoise: Noise;
  private readonly dirNoise: Noise;
  /** Gust time scale: noise knots per second. */
  private readonly rate = 0.8;

  constructor(private readonly def: NonNullable<ForcesDef['wind']>, seed: number) {
    const rng = new Random(seed ^ 0x5eed);
    this.speedNoise = new Noise(rng);
    this.dirNoise = new Noise(rng);
  }

  /** Air velocity at time t (s) and position (x, y), px/s. */
  velocity(t: number, x: number, y: number, out: [number, number] = [0, 0]): [number, number] {
    const xy = this.one;
    xy[0] = x;
    xy[1] = y;
    this.velocities(t, xy, 1, xy);
    out[0] = xy[0];
    out[1] = xy[1];
    return out;
  }

  private readonly one = new Float64Array(2);

  /**
   * Air velocity at time t (s) at n positions (xy = x0, y0, x1, y1, … px), written into out the
   * same way (px/s; out may be xy). One call for all the particles or handles of a frame: a call
   * per point costs an allocation per coordinate (V8 boxes a double passed to a call it does not
   * inline).
   */
  velocities(t: number, xy: Float64Array, n: number, out: Float64Array): void {
    const { speed, direction, randomness } = this.def;
    const dx = Math.cos(direction), dy = Math.sin(direction);
    const front = Math.max(speed, 30);
    for (let i = 0; i < n; i++) {
      const x = xy[2 * i], y = xy[2 * i + 1];
      // A gust front moves downwind at the wind speed.
      const local = t - (x * dx + y * dy) / front;
      const s = speed * Math.max(0, 1 + randomness * 0.9 * this.speedNoise.sample(local * this.rate));
      const a = direction + randomness * 0.5 * this.dirNoise.sample(local * this.rate + 17.3);
      out[2 * i] = s * Math.cos(a);
      out[2 * i + 1] = s * Math.sin(a);
    }
  }
}

export function gravityVector(forces: ForcesDef): [number, number] {
  const g = forces.gravity;
  if (!g) return [0, 0];
  return [g.magnitude * Math.cos(g.direction), g.magnitude * Math.sin(g.direction)];
}
