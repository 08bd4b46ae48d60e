/**
 * Every built-in example (public/examples/index.json), played headless from its own
 * performance.json: it loads, secondary motion appears (responses leave their references by
 * more than a few pixels at some point) and dies down again, nothing is ever NaN, collision
 * boundaries of different rigs never cut into each other and no particle crosses a collision
 * boundary.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { EXAMPLES_DIR, loadCharacter, loadPerformance } from '../../src/node/load';
import { Simulation } from '../../src/core/sim/simulation';
import { applyScript } from '../../src/core/sim/trace';
import { scriptDuration } from '../../src/core/sim/performance';
import { createSecondaryMotion } from '../../src/core/rigs/index';
import type { RigSystem } from '../../src/core/rigs/system';
import { CollisionRig } from '../../src/core/rigs/collision';

const examples = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'index.json'), 'utf8')) as { name: string; figure?: string; rigs?: string[] }[];

type P = [number, number];

function segmentsCross(a: P, b: P, c: P, d: P): boolean {
  const o = (p: P, q: P, r: P) => (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
  const d1 = o(c, d, a), d2 = o(c, d, b), d3 = o(a, b, c), d4 = o(a, b, d);
  return d1 * d2 < 0 && d3 * d4 < 0;
}

describe.each(examples.map((e) => [e.name, e]))('example %s', (name) => {
  it('plays its performance with secondary motion that appears and dies down, finite, without interpenetration', async () => {
    const loaded = loadCharacter(name);
    const perf = loadPerformance(join(EXAMPLES_DIR, name, 'performance.json'), loaded.doc);
    const secondary = (await createSecondaryMotion(loaded.prepared)) as RigSystem | null;
    expect(secondary, 'an example without rigs shows no secondary motion').not.toBeNull();
    const sim = new Simulation(loaded.prepared, { secondary });
    const doc = loaded.doc;
    const fps = sim.fps;
    const frames = Math.round((scriptDuration(perf) + 4) * fps);
    const collisionRigs = secondary!.rigs.filter((r): r is CollisionRig => r instanceof CollisionRig);
    // Boundary polylines of each collision rig, from its response handles in order.
    const boundaries = collisionRigs.map((r) => ({ closed: (r.def as { closed: boolean }).closed, ids: r.responses }));
    const responses = doc.handles.map((h, i) => (h.kind === 'response' ? i : -1)).filter((i) => i >= 0);
    let maxOffset = 0, crossings = 0, particleCrossings = 0, maxParticles = 0;
    const offsets: number[] = [];
    let lastParticles = new Map<number, P>();
    sim.reset();
    for (let f = 0; f < frames; f++) {
      applyScript(sim, perf, f);
      if (f === 0) sim.reset(true);
      else sim.step();
      for (let i = 0; i < sim.final.length; i++) if (!Number.isFinite(sim.final[i])) throw new Error(`${name}: final[${i}] not finite at frame ${f}`);
      for (const l of doc.layers) for (const v of sim.layerVertices(l.id)) if (!Number.isFinite(v)) throw new Error(`${name}: layer ${l.id} not finite at frame ${f}`);
      // How far responses are from their references (drawn poses vs the rigs' reference points).
      const refs = sim.references();
      let frameMax = 0;
      for (const hi of responses) {
        const ref = refs[doc.handles[hi].id];
        if (!ref) continue;
        frameMax = Math.max(frameMax, Math.hypot(sim.final[3 * hi] - ref[0], sim.final[3 * hi + 1] - ref[1]));
      }
      offsets.push(frameMax);
      maxOffset = Math.max(maxOffset, frameMax);
      // Boundaries of different collision rigs never cross each other.
      const at = (hi: number): P => [sim.final[3 * hi], sim.final[3 * hi + 1]];
      const segs = boundaries.map((b) => {
        const out: [P, P][] = [];
        const n = b.ids.length;
        for (let k = 0; k < (b.closed ? n : n - 1); k++) out.push([at(b.ids[k]), at(b.ids[(k + 1) % n])]);
        return out;
      });
      for (let i = 0; i < segs.length; i++)
        for (let j = i + 1; j < segs.length; j++)
          for (const [a, b] of segs[i]) for (const [c, d] of segs[j]) if (segmentsCross(a, b, c, d)) crossings++;
      // No particle crosses a collision boundary between two frames.
      const now = new Map<number, P>();
      const world = secondary!.world;
      const alive = (secondary as unknown as { emitted: { alive: { body: number }[] } }).emitted.alive;
      maxParticles = Math.max(maxParticles, alive.length);
      for (const p of alive) {
        const pos = world.getPosition(p.body);
        now.set(p.body, pos);
        const before = lastParticles.get(p.body);
        if (!before) continue;
        for (const list of segs) for (const [a, b] of list) if (segmentsCross(before, pos, a, b)) particleCrossings++;
      }
      lastParticles = now;
    }
    const tail = offsets.slice(-Math.round(fps / 2));
    const settled = Math.max(...tail);
    console.log(`[${name}] ${frames} frames: responses up to ${maxOffset.toFixed(1)} px from their references, ${settled.toFixed(1)} px at the end; boundary crossings ${crossings}; particles up to ${maxParticles}, crossings ${particleCrossings}; guard recoveries ${secondary!.recoveries} ${JSON.stringify(secondary!.lastRecovery)}`);
    expect(maxOffset, 'secondary motion appears').toBeGreaterThan(4);
    // It dies down once the performer stops, unless something keeps forcing it (falling
    // particles, gusty wind).
    const forced = doc.emitters.some((e) => e.enabled !== false) || (doc.forces.wind?.randomness ?? 0) > 0;
    if (!forced) expect(settled, 'and dies down').toBeLessThan(0.5 * maxOffset);
    expect(crossings, 'collision boundaries cut into each other').toBe(0);
    expect(particleCrossings, 'particles through a collision boundary').toBe(0);
    expect(secondary!.recoveries, 'the guard had to reset the rigs').toBe(0);
    sim.destroy();
  });
});
