/**
 * Shared behaviour suite for the physics backends (planck and box2d3 run the same checks):
 * springs, pivots, prismatic springs, collisions, filtering, frame-rate independence,
 * determinism, in-place parameter changes and input validation.
 */
import { afterEach, describe, expect, it } from 'vitest';
import type { BodyId, PhysicsWorld } from '../../src/core/physics/index';
import { BACKENDS, massOnSpring, pendulum, period, run, world } from './helpers';

const G = 980; // px/s²

describe.each(BACKENDS)('physics backend %s', (backend) => {
  let w: PhysicsWorld | null = null;
  const make = async (g: [number, number] = [0, 0]) => (w = await world(backend, g));
  afterEach(() => {
    w?.destroy();
    w = null;
  });

  it('zero-length spring oscillates at its frequency and settles on the kinematic target', async () => {
    const pw = await make();
    const { mass } = massOnSpring(pw, 1.5, 0);
    const { t, x } = run(pw, mass, 4, 60, 8);
    expect(Math.abs(period(t, x) - 1 / 1.5) / (1 / 1.5)).toBeLessThan(0.03);

    const pw2 = await world(backend);
    const s = massOnSpring(pw2, 2, 0.5);
    pw2.setKinematicTarget(s.anchor, [50, -30]);
    for (let i = 0; i < 24 * 5; i++) {
      if (i < 24) pw2.setKinematicTarget(s.anchor, [(50 * (i + 1)) / 24, (-30 * (i + 1)) / 24]);
      pw2.step(1 / 24, 4);
    }
    const [px, py] = pw2.getPosition(s.mass);
    expect(Math.abs(px - 50)).toBeLessThan(0.05);
    expect(Math.abs(py + 30)).toBeLessThan(0.05);
    pw2.destroy();
  });

  it('damping ratio 1 does not overshoot', async () => {
    const pw = await make();
    for (const hz of [0.5, 2, 6]) {
      const { mass } = massOnSpring(pw, hz, 1, 100);
      const { x } = run(pw, mass, 3, 30, 1);
      expect(Math.min(...x)).toBeGreaterThan(-0.01 * 100);
      expect(x[x.length - 1]).toBeLessThan(2);
      pw.destroyBody(mass);
    }
  });

  it('pendulum period ≈ 2π√(L/g)', async () => {
    const pw = await make([0, G]);
    const L = 100;
    const bob = pendulum(pw, L, 0.1);
    const { t, x } = run(pw, bob, 6, 60, 4);
    const T = period(t, x);
    const expected = 2 * Math.PI * Math.sqrt(L / G);
    expect(Math.abs(T - expected) / expected).toBeLessThan(0.02);
    // The rod length is kept.
    const [bx, by] = pw.getPosition(bob);
    expect(Math.abs(Math.hypot(bx, by) - L)).toBeLessThan(0.5);
  });

  it('angular spring restores the relative angle', async () => {
    const pw = await make();
    const a = pw.createBody({ kind: 'kinematic', position: [0, 0], angle: 0.3 });
    const b = pw.createBody({ kind: 'dynamic', position: [0, 0], angle: 0.3, mass: 1, inertia: 100 });
    pw.createPivot({ bodyA: a, bodyB: b, anchor: [0, 0] });
    const j = pw.createAngularSpring({ bodyA: a, bodyB: b, frequencyHz: 1, dampingRatio: 0 });
    pw.setTransform(b, [0, 0], 0.3 + 0.5);
    const t: number[] = [];
    const ang: number[] = [];
    for (let i = 1; i <= 240; i++) {
      pw.step(1 / 60, 8);
      t.push(i / 60);
      ang.push(pw.getAngle(b) - 0.3);
    }
    expect(Math.abs(period(t, ang) - 1)).toBeLessThan(0.04);
    pw.setSpringParams(j, { dampingRatio: 1, frequencyHz: 2 });
    for (let i = 0; i < 180; i++) pw.step(1 / 60, 8);
    expect(Math.abs(pw.getAngle(b) - 0.3)).toBeLessThan(0.005);
    // New rest angle in place.
    pw.setSpringParams(j, { referenceAngle: -0.4 });
    for (let i = 0; i < 180; i++) pw.step(1 / 60, 8);
    expect(Math.abs(pw.getAngle(b) - (0.3 - 0.4))).toBeLessThan(0.005);
  });

  it('prismatic spring keeps orientation while stretching', async () => {
    const pw = await make();
    const box = (x: number): BodyId =>
      pw.createBody({ kind: 'dynamic', position: [x, 0], shapes: [{ type: 'box', halfWidth: 20, halfHeight: 1.5, density: 0.01 }] });
    const a = pw.createBody({ kind: 'kinematic', position: [-20, 0], shapes: [{ type: 'box', halfWidth: 20, halfHeight: 1.5 }] });
    const b = box(20);
    const j = pw.createPrismatic({ bodyA: a, bodyB: b, anchor: [0, 0], axis: [1, 0], frequencyHz: 2, dampingRatio: 1 });
    const m = pw.getMass(b);
    const F = 300;
    for (let i = 0; i < 24 * 4; i++) {
      pw.applyForce(b, [F, 40], [35, 0]); // along the axis, plus a sideways push off-centre
      pw.step(1 / 24, 4);
    }
    const omega = 2 * Math.PI * 2;
    const expected = F / (m * omega * omega);
    const [bx, by] = pw.getPosition(b);
    expect(Math.abs(bx - 20 - expected) / expected).toBeLessThan(0.03);
    expect(Math.abs(by)).toBeLessThan(0.2);
    expect(Math.abs(pw.getAngle(b))).toBeLessThan(0.003);
    // Softer spring in place stretches further.
    pw.setSpringParams(j, { frequencyHz: 1 });
    for (let i = 0; i < 24 * 6; i++) {
      pw.applyForce(b, [F, 0]);
      pw.step(1 / 24, 4);
    }
    expect(Math.abs(pw.getPosition(b)[0] - 20 - 4 * expected) / (4 * expected)).toBeLessThan(0.03);
  });

  for (const kind of ['static', 'kinematic'] as const) {
    for (const speed of [0, 2000, 6000]) {
      it(`circle dropped at ${speed} px/s rests on a thin ${kind} rectangle`, async () => {
        const pw = await make([0, G]);
        pw.createBody({ kind, position: [0, 300], shapes: [{ type: 'box', halfWidth: 200, halfHeight: 1 }] });
        const ball = pw.createBody({
          kind: 'dynamic',
          position: [0, 0],
          velocity: [0, speed],
          // box2d3 sweeps non-bullets only against static shapes; kinematic ones need bullets.
          bullet: kind === 'kinematic',
          shapes: [{ type: 'circle', radius: 5, density: 0.01, restitution: 0 }],
        });
        let minY = Infinity;
        let maxY = -Infinity;
        for (let i = 0; i < 24 * 3; i++) {
          pw.step(1 / 24, 4);
          const y = pw.getPosition(ball)[1];
          maxY = Math.max(maxY, y);
          minY = Math.min(minY, y);
        }
        const y = pw.getPosition(ball)[1];
        expect(maxY).toBeLessThan(300); // never passed through
        expect(Math.abs(y - (300 - 1 - 5))).toBeLessThan(1); // resting on top
        expect(Math.abs(pw.getVelocity(ball)[1])).toBeLessThan(5);
      });
    }
  }

  it('bodies in the same negative group do not collide; others do', async () => {
    const pw = await make();
    const pairCross = (groupA: number, groupB: number, y: number): boolean => {
      const c = (x: number, vx: number, group: number) =>
        pw.createBody({ kind: 'dynamic', position: [x, y], velocity: [vx, 0], shapes: [{ type: 'circle', radius: 10, density: 0.01, filter: { group } }] });
      const a = c(-50, 200, groupA);
      const b = c(50, -200, groupB);
      for (let i = 0; i < 24; i++) pw.step(1 / 24, 4);
      return pw.getPosition(a)[0] > pw.getPosition(b)[0];
    };
    expect(pairCross(-1, -1, 0)).toBe(true);
    expect(pairCross(-1, -2, 100)).toBe(false);
    expect(pairCross(0, 0, 200)).toBe(false);
    // Category/mask: a particle that does not list category 2 passes through it.
    const wall = pw.createBody({ kind: 'static', position: [0, 400], shapes: [{ type: 'box', halfWidth: 5, halfHeight: 50, filter: { category: 2 } }] });
    const p = pw.createBody({ kind: 'dynamic', position: [-50, 400], velocity: [300, 0], shapes: [{ type: 'circle', radius: 3, density: 0.01, filter: { mask: 0xffff & ~2 } }] });
    for (let i = 0; i < 24; i++) pw.step(1 / 24, 4);
    expect(pw.getPosition(p)[0]).toBeGreaterThan(100);
    pw.setFilter(wall, { category: 1 });
    pw.setTransform(p, [-50, 400]);
    pw.setVelocity(p, [300, 0]);
    for (let i = 0; i < 24; i++) pw.step(1 / 24, 4);
    expect(pw.getPosition(p)[0]).toBeLessThan(0);
  });

  it('frame-rate independence: settled pose and swing periods agree within 5 % at 24/30/60 FPS, substeps 1/4/8', async () => {
    const configs: [number, number][] = [];
    for (const fps of [24, 30, 60]) for (const sub of [1, 4, 8]) configs.push([fps, sub]);
    const settled: number[][] = [];
    const swings: number[] = [];
    const springPeriods: number[] = [];
    for (const [fps, sub] of configs) {
      // Hanging chain: kinematic top, 4 masses on zero-length springs to rest points + neighbour springs.
      const pw = await world(backend, [0, G]);
      const top = pw.createBody({ kind: 'kinematic', position: [0, 0] });
      let prev = top;
      const ms: BodyId[] = [];
      for (let i = 1; i <= 4; i++) {
        const ref = pw.createBody({ kind: 'kinematic', position: [0, 40 * i] });
        const m = pw.createBody({ kind: 'dynamic', position: [30, 40 * i], mass: 1, fixedRotation: true });
        pw.createSpring({ bodyA: ref, bodyB: m, restLength: 0, frequencyHz: 3, dampingRatio: 0.7 });
        pw.createSpring({ bodyA: prev, bodyB: m, restLength: 40, frequencyHz: 4, dampingRatio: 0.7 });
        ms.push(m);
        prev = m;
      }
      for (let i = 0; i < fps * 6; i++) pw.step(1 / fps, sub);
      settled.push(Array.from(pw.readPositions(ms, new Float64Array(8))));
      pw.destroy();

      const pp = await world(backend, [0, G]);
      const bob = pendulum(pp, 150, 0.3);
      const r = run(pp, bob, 6, fps, sub);
      swings.push(period(r.t, r.x));
      pp.destroy();

      const ps = await world(backend);
      const s = massOnSpring(ps, 0.8, 0.05);
      const q = run(ps, s.mass, 5, fps, sub);
      springPeriods.push(period(q.t, q.x, 0, 5));
      ps.destroy();
    }
    const ref = settled[settled.length - 1];
    for (const pose of settled) for (let k = 0; k < ref.length; k++) expect(Math.abs(pose[k] - ref[k])).toBeLessThan(0.05 * 40);
    for (const T of swings) expect(Math.abs(T - swings[swings.length - 1]) / swings[swings.length - 1]).toBeLessThan(0.05);
    for (const T of springPeriods) expect(Math.abs(T - springPeriods[springPeriods.length - 1]) / springPeriods[springPeriods.length - 1]).toBeLessThan(0.05);
  });

  it('is deterministic: two runs give bit-identical Float64 traces', async () => {
    const trace = async (): Promise<Float64Array> => {
      const pw = await world(backend, [0, G]);
      const ids: BodyId[] = [];
      const ground = pw.createBody({ kind: 'static', position: [0, 200], shapes: [{ type: 'box', halfWidth: 300, halfHeight: 2 }] });
      const ref = pw.createBody({ kind: 'kinematic', position: [0, 0] });
      let prev = ref;
      for (let i = 0; i < 6; i++) {
        const m = pw.createBody({ kind: 'dynamic', position: [20 * i, 10 * i], shapes: [{ type: 'circle', radius: 6, density: 0.02, restitution: 0.3 }] });
        pw.createSpring({ bodyA: prev, bodyB: m, restLength: 20, frequencyHz: 3, dampingRatio: 0.2 });
        ids.push(m);
        prev = m;
      }
      const out = new Float64Array(300 * ids.length * 3);
      const buf = new Float64Array(ids.length * 3);
      for (let f = 0; f < 300; f++) {
        pw.setKinematicTarget(ref, [100 * Math.sin(f / 10), 0]);
        pw.applyForce(ids[3], [50, 0]);
        pw.step(1 / 30, 3);
        out.set(pw.readTransforms(ids, buf), f * buf.length);
      }
      pw.destroyBody(ground);
      pw.destroy();
      return out;
    };
    const a = await trace();
    const b = await trace();
    expect(a.length).toBe(b.length);
    let same = true;
    for (let i = 0; i < a.length; i++) if (!Object.is(a[i], b[i])) same = false;
    expect(same).toBe(true);
  });

  it('changes spring parameters in place', async () => {
    const pw = await make();
    const { mass, spring } = massOnSpring(pw, 1, 0);
    const slow = run(pw, mass, 3, 60, 8);
    expect(Math.abs(period(slow.t, slow.x) - 1)).toBeLessThan(0.03);
    pw.setSpringParams(spring, { frequencyHz: 3 });
    const fast = run(pw, mass, 2, 60, 8);
    expect(Math.abs(period(fast.t, fast.x) - 1 / 3)).toBeLessThan(0.02);
    pw.setSpringParams(spring, { frequencyHz: 0 }); // off: coasts freely
    const v = pw.getVelocity(mass);
    pw.step(1 / 60, 8);
    expect(Math.abs(pw.getVelocity(mass)[0] - v[0])).toBeLessThan(1e-3 * Math.max(1, Math.abs(v[0])));

    // Rest length change on a rest-length spring moves the equilibrium.
    const a = pw.createBody({ kind: 'static', position: [0, 500] });
    const b = pw.createBody({ kind: 'dynamic', position: [50, 500], mass: 2, fixedRotation: true });
    const j = pw.createSpring({ bodyA: a, bodyB: b, restLength: 50, frequencyHz: 2, dampingRatio: 1 });
    pw.setSpringParams(j, { restLength: 120 });
    for (let i = 0; i < 240; i++) pw.step(1 / 60, 4);
    expect(Math.abs(pw.getPosition(b)[0] - 120)).toBeLessThan(0.05);
    expect(() => pw.setSpringParams(spring, { restLength: 10 })).toThrow(/restLength/);
  });

  it('setSpringRestLengths does what setSpringParams({ restLength }) does, spring by spring, and checks the same', async () => {
    // Two identical worlds with three rest-length springs each, driven with changing lengths:
    // one spring by spring, the other batched. Same state bit for bit.
    const build = async () => {
      const pw = await world(backend);
      const a = pw.createBody({ kind: 'static', position: [0, 0] });
      const springs = [40, 60, 80].map((x, i) => {
        const b = pw.createBody({ kind: 'dynamic', position: [x, 30 * i], mass: 1 + i, fixedRotation: true });
        return { b, j: pw.createSpring({ bodyA: a, bodyB: b, restLength: Math.hypot(x, 30 * i), frequencyHz: 2 + i, dampingRatio: 0.3 }) };
      });
      return { pw, springs };
    };
    const one = await build(), many = await build();
    const lengths = new Float64Array(3);
    const out1 = new Float64Array(6), out2 = new Float64Array(6);
    for (let f = 0; f < 60; f++) {
      for (let i = 0; i < 3; i++) lengths[i] = 50 + 20 * i + 15 * Math.sin(0.2 * f + i);
      one.springs.forEach((s, i) => one.pw.setSpringParams(s.j, { restLength: lengths[i] }));
      many.pw.setSpringRestLengths(many.springs.map((s) => s.j), lengths);
      one.pw.step(1 / 24, 4);
      many.pw.step(1 / 24, 4);
    }
    one.pw.readPositions(one.springs.map((s) => s.b), out1);
    many.pw.readPositions(many.springs.map((s) => s.b), out2);
    expect(Array.from(out2)).toEqual(Array.from(out1));
    // The springs did follow the lengths (the masses are not where they started).
    expect(Math.abs(out1[0] - 40)).toBeGreaterThan(1);
    const ids = many.springs.map((s) => s.j);
    expect(() => many.pw.setSpringRestLengths(ids, [10, NaN, 10])).toThrow(/restLength/);
    expect(() => many.pw.setSpringRestLengths(ids, [10, 0, 10])).toThrow(/restLength/);
    expect(() => many.pw.setSpringRestLengths(ids, [10, 10])).toThrow(/3 springs but 2 lengths/);
    const p = many.pw.createBody({ kind: 'dynamic', position: [5, 5] });
    const zero = many.pw.createSpring({ bodyA: many.springs[0].b, bodyB: p, restLength: 0, frequencyHz: 1, dampingRatio: 0 });
    expect(() => many.pw.setSpringRestLengths([zero], [10])).toThrow(/restLength can only change/);
    one.pw.destroy();
    many.pw.destroy();
  });

  it('setSpringReferenceAngles does what setSpringParams({ referenceAngle }) does, spring by spring, and checks the same', async () => {
    const build = async () => {
      const pw = await world(backend);
      const base = pw.createBody({ kind: 'kinematic', position: [0, 0] });
      const arms = [0, 1].map((i) => {
        const b = pw.createBody({ kind: 'dynamic', position: [60 * (i + 1), 0], mass: 1, inertia: 50 });
        pw.createPivot({ bodyA: base, bodyB: b, anchor: [60 * (i + 1), 0] });
        return { b, j: pw.createAngularSpring({ bodyA: base, bodyB: b, frequencyHz: 2, dampingRatio: 0.2 }) };
      });
      return { pw, arms };
    };
    const one = await build(), many = await build();
    const angles = new Float64Array(2);
    for (let f = 0; f < 48; f++) {
      angles[0] = 0.8 * Math.sin(0.3 * f);
      angles[1] = -0.5 + 0.01 * f;
      one.arms.forEach((a, i) => one.pw.setSpringParams(a.j, { referenceAngle: angles[i] }));
      many.pw.setSpringReferenceAngles(many.arms.map((a) => a.j), angles);
      one.pw.step(1 / 24, 4);
      many.pw.step(1 / 24, 4);
    }
    const a1 = one.arms.map((a) => one.pw.getAngle(a.b)), a2 = many.arms.map((a) => many.pw.getAngle(a.b));
    expect(a2).toEqual(a1);
    expect(a1[1]).toBeLessThan(-0.01); // the spring turned the arm (from 0 towards its reference, -0.5 .. -0.03)
    const ids = many.arms.map((a) => a.j);
    expect(() => many.pw.setSpringReferenceAngles(ids, [0, Infinity])).toThrow(/referenceAngle/);
    expect(() => many.pw.setSpringReferenceAngles(ids, [0])).toThrow(/2 springs but 1 angles/);
    one.pw.destroy();
    many.pw.destroy();
  });

  it('moves kinematic bodies exactly onto their targets and holds them without a new target', async () => {
    const pw = await make();
    const k = pw.createBody({ kind: 'kinematic', position: [10, 10] });
    pw.setKinematicTarget(k, [110, -40], 0.5);
    pw.step(1 / 24, 3);
    const [x, y] = pw.getPosition(k);
    expect(Math.abs(x - 110)).toBeLessThan(1e-3);
    expect(Math.abs(y + 40)).toBeLessThan(1e-3);
    expect(Math.abs(pw.getAngle(k) - 0.5)).toBeLessThan(1e-4);
    expect(pw.getVelocity(k)[0]).toBeCloseTo(100 * 24, 0);
    pw.step(1 / 24, 3);
    expect(Math.abs(pw.getPosition(k)[0] - 110)).toBeLessThan(1e-3);
    pw.setKinematicTarget(k, [-500, 0], 0, true);
    expect(pw.getPosition(k)[0]).toBeCloseTo(-500, 3);
    expect(pw.getVelocity(k)).toEqual([0, 0]);
  });

  it('kinetic energy, destroy and bookkeeping', async () => {
    const pw = await make();
    const a = pw.createBody({ kind: 'dynamic', position: [0, 0], velocity: [30, 40], mass: 2, fixedRotation: true });
    expect(pw.kineticEnergy()).toBeCloseTo(0.5 * 2 * 2500, 1);
    const ids: BodyId[] = [];
    for (let i = 0; i < 50; i++) ids.push(pw.createBody({ kind: 'dynamic', position: [i, 0], shapes: [{ type: 'circle', radius: 2, density: 0.1 }] }));
    const js = ids.slice(1).map((id, i) => pw.createSpring({ bodyA: ids[i], bodyB: id, restLength: 0, frequencyHz: 2, dampingRatio: 0.5 }));
    pw.step(1 / 24, 2);
    for (const id of ids.slice(0, 25)) pw.destroyBody(id);
    expect(pw.stats().bodies).toBe(26);
    expect(pw.stats().joints).toBe(24);
    expect(pw.hasJoint(js[0])).toBe(false);
    expect(pw.hasJoint(js[30])).toBe(true);
    pw.destroyJoint(js[30]);
    expect(() => pw.destroyJoint(js[30])).toThrow(/does not exist/);
    pw.step(1 / 24, 2);
    expect(pw.hasBody(a)).toBe(true);
    expect(() => pw.getPosition(ids[0])).toThrow(/does not exist/);
  });

  it('rejects NaN / Infinity inputs with the parameter name', async () => {
    const pw = await make();
    expect(() => pw.createBody({ kind: 'dynamic', position: [NaN, 0] })).toThrow(/body\.position\[0\]/);
    const a = pw.createBody({ kind: 'dynamic', position: [0, 0] });
    const k = pw.createBody({ kind: 'kinematic', position: [0, 0] });
    expect(() => pw.createSpring({ bodyA: k, bodyB: a, restLength: 0, frequencyHz: Infinity, dampingRatio: 0 })).toThrow(/frequencyHz/);
    expect(() => pw.createSpring({ bodyA: k, bodyB: a, restLength: -1, frequencyHz: 1, dampingRatio: 0 })).toThrow(/restLength/);
    expect(() => pw.applyForce(a, [0, NaN])).toThrow(/force\[1\]/);
    expect(() => pw.setKinematicTarget(k, [Infinity, 0])).toThrow(/target position/);
    expect(() => pw.setKinematicTarget(a, [0, 0])).toThrow(/kinematic/);
    expect(() => pw.step(NaN, 1)).toThrow(/dt/);
    expect(() => pw.step(1 / 24, 0)).toThrow(/substeps/);
    expect(() => pw.createBody({ kind: 'dynamic', position: [0, 0], shapes: [{ type: 'box', halfWidth: 0, halfHeight: 1 }] })).toThrow(/halfWidth/);
    expect(() => pw.setGravity([0, Infinity])).toThrow(/gravity/);
  });
});

describe('planck and box2d3 agree', () => {
  it('on a damped zero-length spring following a moving kinematic target', async () => {
    const traces: number[][] = [];
    for (const backend of BACKENDS) {
      const pw = await world(backend, [0, 300]);
      const s = massOnSpring(pw, 1.5, 0.4, 0);
      const xs: number[] = [];
      for (let f = 0; f < 120; f++) {
        pw.setKinematicTarget(s.anchor, [200 * Math.sin(f / 15), 50 * Math.cos(f / 20)]);
        pw.step(1 / 30, 8);
        const [x, y] = pw.getPosition(s.mass);
        xs.push(x, y);
      }
      traces.push(xs);
      pw.destroy();
    }
    let maxDiff = 0;
    for (let i = 0; i < traces[0].length; i++) maxDiff = Math.max(maxDiff, Math.abs(traces[0][i] - traces[1][i]));
    // Motion amplitude is ~200 px; the solvers differ (relax pass, float32) by a few px.
    expect(maxDiff).toBeLessThan(8);
  });
});
