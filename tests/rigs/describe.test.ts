/**
 * The engine's description through the SecondaryMotion port (describe()): the springs it lists
 * are the connections the physics world has, the spring overlay draws exactly those, and the
 * rest of the description (references, collision geometry, particles, guard) matches what the
 * simulation reports.
 */
import { describe, expect, it } from 'vitest';
import type { MotionDescription } from '../../src/core/sim/description';
import { overlaySprings } from '../../src/render/springOverlay';
import { buildScene, drive, ring, squareScene, start, stripScene, type Run } from './helpers';

function described(run: Run): MotionDescription {
  const d = run.sim.secondaryMotion?.describe?.();
  if (!d) throw new Error('no description');
  return d;
}

const pairKey = (a: string, b: string) => (a < b ? `${a}|${b}` : `${b}|${a}`);
const stretchPairs = (d: MotionDescription, rig: string) => d.springs.filter((s) => s.rig === rig && s.kind === 'stretch').map((s) => pairKey(s.a!, s.b!)).sort();

/** The paper's lattice rule, independently: each response to its k nearest handles (origins and responses) at rest. */
function nearestPairs(run: Run, responses: string[], origins: string[], k: number): string[] {
  const hs = run.prepared.doc.handles;
  const at = (id: string) => hs.find((h) => h.id === id)!;
  const nodes = [...origins, ...responses];
  const index = (id: string) => run.prepared.handleIndex.get(id)!;
  const out = new Set<string>();
  for (const r of responses) {
    const near = nodes
      .filter((n) => n !== r)
      .map((n) => ({ n, d: Math.hypot(at(n).x - at(r).x, at(n).y - at(r).y) }))
      .sort((p, q) => p.d - q.d || index(p.n) - index(q.n))
      .slice(0, k);
    for (const { n } of near) out.add(pairKey(r, n));
  }
  return [...out].sort();
}

const lattice = ['q01', 'q11', 'q21', 'q02', 'q12', 'q22', 'q03', 'q13', 'q23'];

describe('describe(): springs', () => {
  it('a lattice rest rig: each response joined to its five nearest handles, as the overlay draws it', async () => {
    const run = await start(squareScene({ restStrength: 30, stretchiness: 50 }), 'planck');
    const d = described(run);
    const engine = stretchPairs(d, 'lattice');
    expect(engine).toEqual(nearestPairs(run, lattice, ['o1', 'o2'], 5));
    // What the overlay used to draw (three nearest responses) is not what the rig has.
    expect(engine).not.toEqual(nearestPairs(run, lattice, [], 3));
    // The overlay draws exactly the engine's stretch springs.
    expect(overlaySprings(d).map((s) => pairKey(s.a, s.b)).sort()).toEqual(engine);
    // One reference spring per response, pulling it to its reference point.
    const refs = d.springs.filter((s) => s.kind === 'reference');
    expect(refs.map((s) => s.a).sort()).toEqual([...lattice].sort());
    for (const s of refs) expect(d.references.find((r) => r.handle === s.a)!.at).toEqual(s.from);
  });

  it('rope, follow and collision rigs: their chains, with the bodies between handles collapsed', async () => {
    const ids = Array.from({ length: 10 }, (_, k) => `r${k + 1}`);
    const chain = (first: string) => [first, ...ids].slice(1).map((id, i) => pairKey([first, ...ids][i], id)).sort();
    const rope = described(await start(stripScene({ rest: { structure: 'rope', restStrength: 30 } }), 'planck'));
    expect(stretchPairs(rope, 'rest')).toEqual(chain('c'));
    expect(rope.springs.filter((s) => s.kind === 'bend').length).toBeGreaterThan(0);
    const follow = described(await start(stripScene({ follow: { followStrength: 50 } }), 'box2d3'));
    expect(stretchPairs(follow, 'follow')).toEqual(chain('c'));

    const pts = ring(300, 300, 80, 8);
    const boundary = pts.map((_, k) => `b${k}`);
    const run = await start(
      buildScene({
        layers: [{ id: 'blob', x: 200, y: 200, w: 200, h: 200, cols: 10, rows: 10 }],
        handles: [{ id: 'c', kind: 'control', layer: 'blob', x: 300, y: 300 }, ...pts.map(([x, y], k) => ({ id: boundary[k], kind: 'response', layer: 'blob', x, y, tags: ['collision'] }))],
        rigs: [{ id: 'wall', type: 'collision', closed: true, origins: ['c'], handles: boundary, params: {} }],
        emitters: [{ id: 'rain', a: [200, 0], b: [400, 0], direction: Math.PI / 2, speed: 400, rate: 120, lifetime: 3, radius: 3, bounce: 0.3, friction: 0.2 }],
      }),
      'planck',
    );
    drive(run, 'c', () => [300, 300], 0.5);
    const d = described(run);
    expect(d.particles.map((p) => p.at)).toEqual(run.sim.particles());
    expect(d.particles.length).toBeGreaterThan(10);
    expect(new Set(d.particles.map((p) => p.emitter))).toEqual(new Set([0]));
    expect(d.emitters).toEqual([{ index: 0, a: [200, 0], b: [400, 0], enabled: true }]);
    expect(stretchPairs(d, 'wall')).toEqual(boundary.map((id, k) => pairKey(id, boundary[(k + 1) % boundary.length])).sort());
    expect(d.collision.length).toBe(2 * boundary.length);
    expect(overlaySprings(d).map((s) => pairKey(s.a, s.b)).sort()).toEqual(stretchPairs(d, 'wall'));
  });

  it('endpoints are where the simulation has the handles, frame after frame', async () => {
    const run = await start(squareScene({ restStrength: 20, stretchiness: 40 }), 'planck');
    drive(run, 'c', (t) => [160 + 200 * t, 100 + 40 * Math.sin(6 * t)], 0.5);
    const d = described(run);
    const final = (id: string) => {
      const i = run.prepared.handleIndex.get(id)!;
      return [run.sim.final[3 * i], run.sim.final[3 * i + 1]];
    };
    let moved = 0;
    for (const s of d.springs.filter((x) => x.kind === 'stretch')) {
      for (const [id, p] of [[s.a!, s.from], [s.b!, s.to]] as const) {
        const f = final(id);
        expect(Math.hypot(p[0] - f[0], p[1] - f[1])).toBeLessThan(1e-6);
        const h = run.prepared.doc.handles.find((x) => x.id === id)!;
        moved = Math.max(moved, Math.hypot(p[0] - h.x, p[1] - h.y));
      }
    }
    expect(moved).toBeGreaterThan(50);
    expect(d.guard.recoveries).toBe(0);
    expect(d.rigs).toEqual([{ id: 'lattice', type: 'rest', params: { restStrength: 20, stretchiness: 40 } }]);
  });
});
