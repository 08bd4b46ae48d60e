/**
 * Physics backend benchmark: a rig-like scene (~344 bodies, ~480 springs/joints) stepped at
 * 24 FPS with substeps 1 and 4, planck vs box2d3. Per frame: move 150 kinematic reference
 * points, step, read every body position (what the deformer needs). Reports median / p95 ms
 * per frame, and separately the median cost of one more read of all positions.
 * Run: npx tsx bench/physics.ts   (or npm run bench -- physics)
 */
import { createPhysicsWorld, type BackendName, type BodyId, type PhysicsWorld } from '../src/core/physics/index';
import { summarize, table } from './stats';

const CHAINS = 10;
const HANDLES = 15;
const SPACING = 24;
const COLLISION_CHAINS = 2; // chains that also get collision-rig rectangles (2 per segment)
const COLLISION_SEGMENTS = 10; // segments per collision chain
const PARTICLES = 4;

interface Scene {
  w: PhysicsWorld;
  refs: BodyId[];
  rest: Float64Array;
  all: BodyId[];
  joints: number;
}

async function build(backend: BackendName): Promise<Scene> {
  const w = await createPhysicsWorld(backend, { gravity: [0, 980] });
  const refs: BodyId[] = [];
  const all: BodyId[] = [];
  const rest: number[] = [];
  let joints = 0;
  for (let c = 0; c < CHAINS; c++) {
    const x0 = c * 90;
    const handles: BodyId[] = [];
    for (let i = 0; i < HANDLES; i++) {
      const p: [number, number] = [x0, i * SPACING];
      const ref = w.createBody({ kind: 'kinematic', position: p });
      const h = w.createBody({ kind: 'dynamic', position: p, mass: 1, fixedRotation: true, linearDamping: 0.5 });
      refs.push(ref);
      rest.push(p[0], p[1]);
      all.push(ref, h);
      w.createSpring({ bodyA: ref, bodyB: h, restLength: 0, frequencyHz: 2.5, dampingRatio: 0.3 });
      joints++;
      if (i > 0) {
        w.createSpring({ bodyA: handles[i - 1], bodyB: h, restLength: SPACING, frequencyHz: 6, dampingRatio: 0.5 });
        joints++;
      }
      if (i > 1) {
        w.createSpring({ bodyA: handles[i - 2], bodyB: h, restLength: 2 * SPACING, frequencyHz: 3, dampingRatio: 0.5 });
        joints++;
      }
      handles.push(h);
    }
    if (c < COLLISION_CHAINS) {
      const group = -(c + 1);
      for (let i = 0; i < COLLISION_SEGMENTS; i++) {
        const ya = i * SPACING;
        const yb = (i + 1) * SPACING;
        const mid: [number, number] = [x0, (ya + yb) / 2];
        const rect = () =>
          w.createBody({
            kind: 'dynamic',
            position: mid,
            angle: Math.PI / 2,
            shapes: [{ type: 'box', halfWidth: SPACING / 2, halfHeight: 1.5, density: 0.005, filter: { group } }],
          });
        const ra = rect();
        const rb = rect();
        all.push(ra, rb);
        w.createPivot({ bodyA: handles[i], bodyB: ra, anchor: [x0, ya] });
        w.createPivot({ bodyA: handles[i + 1], bodyB: rb, anchor: [x0, yb] });
        w.createPrismatic({ bodyA: ra, bodyB: rb, anchor: mid, axis: [0, 1], frequencyHz: 4, dampingRatio: 0.7 });
        joints += 3;
      }
    }
  }
  for (let k = 0; k < PARTICLES; k++) {
    all.push(w.createBody({ kind: 'dynamic', position: [20 + 40 * k, -200], bullet: true, shapes: [{ type: 'circle', radius: 4, density: 0.01 }] }));
  }
  return { w, refs, rest: Float64Array.from(rest), all, joints };
}

function frame(s: Scene, f: number, substeps: number, out: Float64Array): void {
  const dx = 120 * Math.sin(f / 12);
  const dy = 30 * Math.sin(f / 7);
  for (let i = 0; i < s.refs.length; i++) s.w.setKinematicTarget(s.refs[i], [s.rest[2 * i] + dx, s.rest[2 * i + 1] + dy]);
  s.w.step(1 / 24, substeps);
  s.w.readPositions(s.all, out);
}

export async function run(): Promise<void> {
  const rows: (string | number)[][] = [['backend', 'bodies', 'joints', 'substeps', 'frame median ms', 'frame p95 ms', 'read-all ms']];
  for (const substeps of [1, 4]) {
    for (const backend of ['planck', 'box2d3'] as const) {
      const s = await build(backend);
      const out = new Float64Array(2 * s.all.length);
      for (let f = 0; f < 48; f++) frame(s, f, substeps, out); // warm-up (JIT, contacts)
      const times: number[] = [];
      const reads: number[] = [];
      for (let f = 48; f < 48 + 240; f++) {
        const t0 = performance.now();
        frame(s, f, substeps, out);
        const t1 = performance.now();
        s.w.readPositions(s.all, out);
        reads.push(performance.now() - t1);
        times.push(t1 - t0);
      }
      const a = summarize(times);
      const r = summarize(reads);
      rows.push([backend, s.all.length, s.joints, substeps, a.median, a.p95, r.median]);
      s.w.destroy();
    }
  }
  console.log('\n## physics: rig-like scene, one 24-FPS frame = targets + step + read all positions');
  console.log(table(rows));
}

const invoked = typeof process !== 'undefined' && process.argv[1] !== undefined && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (invoked) await run();
