/**
 * Every scene of the gallery in the browser: it loads (meshes and weights in the worker), plays its
 * own performance.json (as a take, replayed in the page), and from the frames it produced: the
 * responses leave their references by more than a few pixels at some point and come back, no
 * value is NaN, collision boundaries of different rigs never cut into each other, and no particle
 * crosses a collision boundary.
 */
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import { sweptThrough } from '../tests/rigs/acceptanceMeasure';

const EXAMPLES = join(dirname(fileURLToPath(import.meta.url)), '..', 'public', 'examples');
const index = JSON.parse(readFileSync(join(EXAMPLES, 'index.json'), 'utf8')) as { name: string; figure: string }[];

type P = [number, number];
interface Frame {
  handles: Record<string, [number, number, number]>;
  references: Record<string, P>;
  particles: P[];
  /** Parallel to particles, stable for a particle's life (omitted on frames without particles). */
  particleIds?: number[];
  layers: Record<string, [number, number, number, number]>;
}

function cross(a: P, b: P, c: P, d: P): boolean {
  const o = (p: P, q: P, r: P) => (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
  return o(c, d, a) * o(c, d, b) < 0 && o(a, b, c) * o(a, b, d) < 0;
}

for (const { name, figure } of index) {
  test(`scene ${name} (${figure ? `Fig. ${figure}` : "made for this app"}) plays with secondary motion, finite, without interpenetration`, async ({ page }) => {
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const t0 = Date.now();
    await page.goto(`./render.html?example=${name}`);
    await page.waitForFunction(() => window.__takes?.ready() === true || !!window.__takes?.error(), undefined, { timeout: 90_000 });
    expect(await page.evaluate(() => window.__takes!.error())).toBeNull();
    const tLoaded = Date.now();
    const script = JSON.parse(readFileSync(join(EXAMPLES, name, 'performance.json'), 'utf8')) as { fps?: number; tracks: { keys: number[][] }[] };
    const duration = Math.max(...script.tracks.map((t) => t.keys[t.keys.length - 1][0]));
    const doc = (await page.evaluate(() => window.__takes!.doc()))!;
    const frames = Math.round((duration + 3) * doc.simulation.fps);
    const trace = (await page.evaluate(
      async ([s, n]) => {
        const take = window.__takes!.takeFromScript(s, n);
        return window.__takes!.trace(take);
      },
      [script, frames] as const,
    )) as { frames: Frame[] };
    expect(trace.frames).toHaveLength(frames);
    console.log(`[${name}] loaded in ${((tLoaded - t0) / 1000).toFixed(1)} s, traced in ${((Date.now() - tLoaded) / 1000).toFixed(1)} s`);
    const boundaries = doc.rigs.filter((r) => r.type === 'collision' && r.enabled !== false).map((r) => ({ ids: r.handles, closed: (r as { closed: boolean }).closed }));
    const segments = (f: Frame) =>
      boundaries.map((b) => {
        const out: [P, P][] = [];
        const n = b.ids.length;
        for (let k = 0; k < (b.closed ? n : n - 1); k++) {
          const a = f.handles[b.ids[k]], c = f.handles[b.ids[(k + 1) % n]];
          out.push([[a[0], a[1]], [c[0], c[1]]]);
        }
        return out;
      });
    let maxOffset = 0, boundaryCrossings = 0, particleCrossings = 0, particlesSeen = 0, nonFinite = 0;
    const offsets: number[] = [];
    trace.frames.forEach((f, i) => {
      for (const v of [...Object.values(f.handles).flat(), ...Object.values(f.layers).flat(), ...f.particles.flat()]) if (!Number.isFinite(v)) nonFinite++;
      let m = 0;
      for (const [id, r] of Object.entries(f.references)) m = Math.max(m, Math.hypot(f.handles[id][0] - r[0], f.handles[id][1] - r[1]));
      offsets.push(m);
      maxOffset = Math.max(maxOffset, m);
      const segs = segments(f);
      for (let a = 0; a < segs.length; a++) for (let b = a + 1; b < segs.length; b++) for (const [p, q] of segs[a]) for (const [r, s] of segs[b]) if (cross(p, q, r, s)) boundaryCrossings++;
      // A particle (followed by its id) must not pass through a boundary over a frame: its
      // straight step must not meet a segment moving from its place in the frame before to its
      // place in this one and end on the other side of it.
      particlesSeen = Math.max(particlesSeen, f.particles.length);
      if (i === 0) return;
      const g = trace.frames[i - 1];
      const before = new Map((g.particleIds ?? []).map((id, k) => [id, g.particles[k]] as const));
      const segsBefore = segments(g);
      (f.particleIds ?? []).forEach((id, k) => {
        const p = before.get(id);
        if (!p) return; // born this frame
        const q = f.particles[k];
        segs.forEach((list, b) => list.forEach(([r1, s1], n) => {
          const [r0, s0] = segsBefore[b][n];
          if (sweptThrough(p, q, r0, s0, r1, s1)) particleCrossings++;
        }));
      });
    });
    const end = Math.max(...offsets.slice(-Math.round(doc.simulation.fps / 2)));
    const forced = doc.emitters.some((e) => e.enabled !== false) || (doc.forces.wind?.randomness ?? 0) > 0;
    console.log(`[${name}] ${frames} frames in the browser: responses up to ${maxOffset.toFixed(1)} px from their references, ${end.toFixed(1)} px at the end; boundary crossings ${boundaryCrossings}; particles up to ${particlesSeen}, crossings ${particleCrossings}`);
    expect(nonFinite, 'values that are NaN or infinite').toBe(0);
    expect(maxOffset, 'secondary motion appears').toBeGreaterThan(4);
    if (!forced) expect(end, 'and comes back').toBeLessThan(0.5 * maxOffset);
    expect(boundaryCrossings).toBe(0);
    expect(particleCrossings).toBe(0);
    expect(errors).toEqual([]);
  });
}
