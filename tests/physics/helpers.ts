/** Test helpers for the physics backend suite: scene builders and signal measurements. */
import { createPhysicsWorld, type BackendName, type BodyId, type PhysicsWorld } from '../../src/core/physics/index';

export const BACKENDS: BackendName[] = ['planck', 'box2d3'];

export async function world(backend: BackendName, gravity: [number, number] = [0, 0]): Promise<PhysicsWorld> {
  return createPhysicsWorld(backend, { gravity });
}

/** Times (s) at which the signal crosses `level` upwards or downwards, linearly interpolated. */
export function crossings(times: number[], values: number[], level = 0): number[] {
  const out: number[] = [];
  for (let i = 1; i < values.length; i++) {
    const a = values[i - 1] - level;
    const b = values[i] - level;
    if ((a < 0 && b >= 0) || (a > 0 && b <= 0)) out.push(times[i - 1] + ((times[i] - times[i - 1]) * a) / (a - b));
  }
  return out;
}

/** Mean period from the first `n` half-period crossings. */
export function period(times: number[], values: number[], level = 0, maxCrossings = 7): number {
  const c = crossings(times, values, level).slice(0, maxCrossings);
  if (c.length < 3) return NaN;
  return (2 * (c[c.length - 1] - c[0])) / (c.length - 1);
}

/** A unit mass on a zero-length spring to a kinematic anchor at the origin, released from x0. */
export function massOnSpring(w: PhysicsWorld, hz: number, zeta: number, x0 = 100): { anchor: BodyId; mass: BodyId; spring: number } {
  const anchor = w.createBody({ kind: 'kinematic', position: [0, 0] });
  const mass = w.createBody({ kind: 'dynamic', position: [x0, 0], mass: 1, fixedRotation: true });
  const spring = w.createSpring({ bodyA: anchor, bodyB: mass, restLength: 0, frequencyHz: hz, dampingRatio: zeta });
  return { anchor, mass, spring };
}

/** Simulate `seconds` at fps/substeps, sampling body x after each frame. */
export function run(w: PhysicsWorld, body: BodyId, seconds: number, fps: number, substeps: number, axis: 0 | 1 = 0): { t: number[]; x: number[] } {
  const t: number[] = [];
  const x: number[] = [];
  const frames = Math.round(seconds * fps);
  for (let i = 1; i <= frames; i++) {
    w.step(1 / fps, substeps);
    t.push(i / fps);
    x.push(w.getPosition(body)[axis]);
  }
  return { t, x };
}

/** A pendulum: static pivot at the origin, bob of mass 1 (default disc inertia, +0.2 % period) at distance L. */
export function pendulum(w: PhysicsWorld, L: number, angle0: number): BodyId {
  const pivot = w.createBody({ kind: 'static', position: [0, 0] });
  const bob = w.createBody({ kind: 'dynamic', position: [L * Math.sin(angle0), L * Math.cos(angle0)], mass: 1 });
  w.createPivot({ bodyA: pivot, bodyB: bob, anchor: [0, 0] });
  return bob;
}

/** FNV-1a over the bits of every double given (and a count of the non-finite ones). */
export class BitHash {
  private readonly f = new Float64Array(1);
  private readonly u = new Uint32Array(this.f.buffer);
  h = 0x811c9dc5;
  nonFinite = 0;
  add(x: number): void {
    if (!Number.isFinite(x)) this.nonFinite++;
    this.f[0] = x;
    this.h = Math.imul(this.h ^ this.u[0], 16777619) >>> 0;
    this.h = Math.imul(this.h ^ this.u[1], 16777619) >>> 0;
  }
}

interface BodyListInternals {
  m_next: BodyListInternals | null;
  m_sweep: { c: { x: number; y: number }; a: number };
  m_linearVelocity: { x: number; y: number };
  m_angularVelocity: number;
  m_awakeFlag: boolean;
}

/** Every body of a planck world: position, angle, velocities and (with `awake`) its awake flag. */
export function hashBodies(world: object, h: BitHash, awake = false): void {
  for (let b = (world as { m_bodyList: BodyListInternals | null }).m_bodyList; b; b = b.m_next) {
    h.add(b.m_sweep.c.x);
    h.add(b.m_sweep.c.y);
    h.add(b.m_sweep.a);
    h.add(b.m_linearVelocity.x);
    h.add(b.m_linearVelocity.y);
    h.add(b.m_angularVelocity);
    if (awake) h.add(b.m_awakeFlag ? 1 : 0);
  }
}
