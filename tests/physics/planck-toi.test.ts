/**
 * planck-toi.ts settles, before planck's continuous-collision loop, the contacts for which
 * TimeOfImpact is certain to report no impact. Checked two ways: (1) on random shape pairs and
 * sweeps, whenever surelyClear says "clear", planck's own TimeOfImpact must not report touching
 * (and the pass must settle a good share of the pairs, or it saves nothing); (2) a busy world
 * (bullet circles raining onto a spinning kinematic paddle, static ground, tumbling boxes) run
 * with and without the pass ends bit for bit the same, with real impacts along the way and no
 * call of planck's own TimeOfImpact (all queries go to planck-distance.ts's); with an edge ground
 * (left to planck) too.
 */
import { describe, expect, it } from 'vitest';
import { Box, Circle, DistanceProxy, Edge, Settings, Sweep, TimeOfImpact, TOIInput, TOIOutput, TOIOutputState, Vec2, World, stats, type Shape } from 'planck';
import { Random } from '../../src/core/util/random';
import { installToiFirstPass, surelyClear, type ContactState } from '../../src/core/physics/planck-toi';

function rng(seed: number): () => number {
  const g = new Random(seed);
  return () => g.next();
}

const slop = Settings.linearSlop * Settings.lengthUnitsPerMeter;

function randomShape(r: () => number): Shape {
  if (r() < 0.5) return new Circle(Vec2((r() - 0.5) * 0.2, (r() - 0.5) * 0.2), 0.02 + r() * 0.2);
  return new Box(0.05 + r() * 1.5, 0.02 + r() * 0.3, Vec2((r() - 0.5) * 0.3, (r() - 0.5) * 0.3), (r() - 0.5) * 3);
}

function randomSweep(r: () => number, spread: number): Sweep {
  const s = new Sweep();
  s.localCenter.set((r() - 0.5) * 0.2, (r() - 0.5) * 0.2);
  s.c0.set((r() - 0.5) * spread, (r() - 0.5) * spread);
  const move = r() < 0.3 ? 0 : r() * 0.6;
  s.c.set(s.c0.x + (r() - 0.5) * move, s.c0.y + (r() - 0.5) * move);
  s.a0 = (r() - 0.5) * 8;
  s.a = s.a0 + (r() < 0.4 ? 0 : (r() - 0.5) * 0.8);
  s.alpha0 = 0;
  return s;
}

describe('planck TOI first pass', () => {
  it('never settles a pair for which planck TimeOfImpact reports an impact', () => {
    const r = rng(7);
    const input = new TOIInput();
    const output = new TOIOutput();
    let settled = 0, touching = 0, wrong = 0;
    const N = 20000;
    for (let i = 0; i < N; i++) {
      const sa = randomShape(r), sb = randomShape(r);
      const spread = r() < 0.5 ? 1.5 : 3;
      const swA = randomSweep(r, spread), swB = randomSweep(r, spread);
      if (r() < 0.4) {
        // B rides on A: A's translation plus a little of its own (the relative bound's case).
        const k = r() * 0.1;
        swB.c.set(swB.c0.x + (swA.c.x - swA.c0.x) + (r() - 0.5) * k, swB.c0.y + (swA.c.y - swA.c0.y) + (r() - 0.5) * k);
      }
      const contact = {
        m_fixtureA: { m_shape: sa, m_body: { m_sweep: swA } },
        m_fixtureB: { m_shape: sb, m_body: { m_sweep: swB } },
      } as unknown as ContactState;
      const clear = surelyClear(contact, slop);
      input.proxyA = new DistanceProxy();
      input.proxyB = new DistanceProxy();
      input.proxyA.set(sa, 0);
      input.proxyB.set(sb, 0);
      input.sweepA.set(swA);
      input.sweepB.set(swB);
      input.tMax = 1;
      TimeOfImpact(output, input);
      const hit = output.state === TOIOutputState.e_touching;
      if (hit) touching++;
      if (clear) settled++;
      if (clear && hit) wrong++;
    }
    console.log(`TOI first pass: ${N} pairs, ${touching} impacts, ${settled} settled`);
    expect(wrong).toBe(0);
    // The sample has both kinds, and the bound is tight enough to settle most clear pairs.
    expect(touching).toBeGreaterThan(N * 0.04);
    expect(settled).toBeGreaterThan((N - touching) * 0.4);
  });

  function run(firstPass: boolean, edgeGround = false): { hash: number[]; toiCalls: number; impacts: number } {
    const world = new World({ gravity: Vec2(0, 9.8), allowSleep: false, warmStarting: true, continuousPhysics: true, subStepping: false, blockSolve: true });
    let impacts = 0;
    const solver = (world as unknown as { m_solver: { solveIslandTOI: (...a: unknown[]) => void } }).m_solver;
    const island = solver.solveIslandTOI;
    solver.solveIslandTOI = function (...a: unknown[]) {
      impacts++;
      return island.apply(this, a);
    };
    if (firstPass) installToiFirstPass(world);
    const ground = world.createBody({ type: 'static', position: Vec2(0, 8) });
    ground.createFixture({ shape: edgeGround ? new Edge(Vec2(-12, 0), Vec2(12, 0)) : new Box(12, 0.05), friction: 0.4 });
    const paddle = world.createBody({ type: 'kinematic', position: Vec2(0, 4), angularVelocity: 3 });
    paddle.createFixture({ shape: new Box(2, 0.04) });
    const r = rng(3);
    for (let i = 0; i < 12; i++) {
      const b = world.createBody({ type: 'dynamic', position: Vec2((r() - 0.5) * 8, 2 + r() * 4), angle: r() * 3, angularVelocity: (r() - 0.5) * 6 });
      b.createFixture({ shape: new Box(0.3, 0.1), density: 1, friction: 0.3 });
    }
    const h = 1 / 120;
    const before = stats.toiCalls;
    for (let step = 0; step < 480; step++) {
      if (step % 4 === 0) {
        const b = world.createBody({ type: 'dynamic', position: Vec2((r() - 0.5) * 6, -1), linearVelocity: Vec2((r() - 0.5) * 4, 25 + r() * 20), bullet: true, fixedRotation: true });
        b.createFixture({ shape: new Circle(0.03), density: 1, restitution: 0.3 });
      }
      world.step(h, 8, 3);
    }
    const hash: number[] = [];
    for (let b = world.getBodyList(); b; b = b.getNext()) hash.push(b.getPosition().x, b.getPosition().y, b.getAngle(), b.getLinearVelocity().x, b.getLinearVelocity().y);
    return { hash, toiCalls: stats.toiCalls - before, impacts };
  }

  it('leaves a busy world bit for bit as planck alone leaves it, with no call of planck TimeOfImpact', () => {
    const plain = run(false), fast = run(true);
    expect(plain.impacts).toBeGreaterThan(20);
    expect(fast.impacts).toBe(plain.impacts);
    expect(fast.hash.length).toBe(plain.hash.length);
    for (let i = 0; i < plain.hash.length; i++) expect(Object.is(fast.hash[i], plain.hash[i]), `value ${i}`).toBe(true);
    // Circles and boxes only: every query (first pass and re-queries after each TOI sub-step)
    // went to planck-distance.ts's TimeOfImpact.
    expect(fast.toiCalls).toBe(0);
    expect(plain.toiCalls).toBeGreaterThan(1000);
  });

  it('stays bit for bit with an edge ground, whose contacts are left to planck', () => {
    const plain = run(false, true), fast = run(true, true);
    expect(plain.impacts).toBeGreaterThan(20);
    expect(fast.impacts).toBe(plain.impacts);
    expect(fast.hash.length).toBe(plain.hash.length);
    for (let i = 0; i < plain.hash.length; i++) expect(Object.is(fast.hash[i], plain.hash[i]), `value ${i}`).toBe(true);
    expect(fast.toiCalls).toBeGreaterThan(0);
    expect(fast.toiCalls).toBeLessThan(plain.toiCalls * 0.5);
  });
});
