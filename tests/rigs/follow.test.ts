/**
 * Follow rig behaviour (paper, Follow Rig): trailing along the origin's path, stretchiness,
 * return duration, composition with a rest rig, and handle orientation. Every test runs on both
 * physics backends.
 */
import { describe, expect, it } from 'vitest';
import { BACKENDS, dist, drive, hold, pos, primaryPos, start, stripScene, STRIP_X, STRIP_Y, type Run } from './helpers';
import type { FollowRig } from '../../src/core/rigs/follow';

const C: [number, number] = [STRIP_X, STRIP_Y + 150];
const R = 150;
/** The origin sweeps a circle of radius 150 px clockwise from the top, w rad/s. */
const circle = (w: number) => (t: number): [number, number] => [C[0] + R * Math.sin(w * t), C[1] - R * Math.cos(w * t)];
const N = 10;
const ids = Array.from({ length: N }, (_, k) => `r${k + 1}`);

/** Mean and max distance of the responses from the origin's circular path, after the first 1.5 s. */
async function trailing(backend: (typeof BACKENDS)[number], followStrength: number) {
  const run = await start(stripScene({ follow: { followStrength, stretchiness: 30 } }), backend);
  let sum = 0, n = 0, max = 0;
  drive(run, 'c', circle(Math.PI), 5, (t) => {
    if (t < 1.5) return;
    for (const id of ids) {
      const d = Math.abs(dist(pos(run, id), C) - R);
      sum += d; n++; max = Math.max(max, d);
    }
  });
  return { mean: sum / n, max };
}

/** Largest relative change of adjacent spacing (origin-r1, r1-r2, ...) over a run. */
function spacingError(run: Run, spacing = 30): number {
  let worst = 0;
  for (let k = 0; k < N; k++) {
    const a = k === 0 ? pos(run, 'c') : pos(run, ids[k - 1]);
    worst = Math.max(worst, Math.abs(dist(a, pos(run, ids[k])) / spacing - 1));
  }
  return worst;
}

/** A vigorous performance: a fast circle (1 rev/s, 940 px/s, 5,900 px/s²), a shake (360 px/s, 2,200 px/s²), a dead stop. */
function vigorous(run: Run, each: () => void): void {
  drive(run, 'c', circle(2 * Math.PI), 2, each);
  const [x0, y0] = primaryPos(run, 'c');
  drive(run, 'c', (t) => [x0 + 60 * Math.sin(6 * t), y0 + 30 * Math.sin(4 * t)], 2, each);
  hold(run, 'c', 1, each);
}

describe.each(BACKENDS)('follow rig on %s', (backend) => {
  it('trails along the origin path, nearer at Follow strength 100 than at 10', async () => {
    const tight = await trailing(backend, 100);
    const loose = await trailing(backend, 10);
    console.log(`[${backend}] trailing distance from path: F100 mean ${tight.mean.toFixed(2)} max ${tight.max.toFixed(2)} px; F10 mean ${loose.mean.toFixed(2)} max ${loose.max.toFixed(2)} px`);
    expect(tight.mean).toBeLessThan(1.5);
    expect(tight.max).toBeLessThan(3);
    expect(loose.mean).toBeGreaterThan(5 * tight.mean);
  });

  // Known problem (docs/rigs.md, "Known limitations"): on the shake phase S0 spacing changes by
  // 4 % (planck) / 13 % (box2d3); the 2 % target is kept here so a fix shows up.
  it('keeps spacing within 2 % at Stretchiness 0 and lets it vary at 100', async () => {
    const worst: Record<number, number> = {};
    for (const s of [0, 100]) {
      const run = await start(stripScene({ follow: { followStrength: 50, stretchiness: s } }), backend);
      let w = 0;
      vigorous(run, () => (w = Math.max(w, spacingError(run))));
      worst[s] = w;
      expect(run.rigs.recoveries).toBe(0);
    }
    console.log(`[${backend}] worst spacing change: S0 ${(100 * worst[0]).toFixed(2)} %, S100 ${(100 * worst[100]).toFixed(1)} %`);
    expect(worst[0]).toBeLessThan(0.02);
    expect(worst[100]).toBeGreaterThan(0.15);
  });

  // Known problem: the follow springs switch off exactly at D/24 s and the chain leaves
  // the path for the rest pose, but the rope rest rig then takes > 10 s to settle within 3 px.
  it('leaves the path for the rest pose within the return duration', async () => {
    // Origin at the right end of a horizontal strip; it rises 240 px and stops, so the path hangs
    // below it while the rest pose points left.
    const D = 24;
    const run = await start(stripScene({ follow: { followStrength: 80, stretchiness: 30, followReturnDuration: D }, rest: { structure: 'rope', restStrength: 40, stretchiness: 30 } }), backend);
    const follow = run.rigs.rigs.find((r) => r.def.id === 'follow') as FollowRig;
    drive(run, 'c', (t) => [STRIP_X, STRIP_Y - Math.min(240, 480 * t)], 0.5);
    // Just stopped: the chain hangs along the path (below the origin).
    const [ox, oy] = primaryPos(run, 'c');
    const fromPath = () => ids.reduce((s, id) => s + Math.abs(pos(run, id)[0] - ox), 0) / N;
    const fromRest = () => ids.reduce((s, id, k) => s + dist(pos(run, id), [ox - 30 * (k + 1), oy]), 0) / N;
    const atStop = { path: fromPath(), rest: fromRest() };
    let decayedAt = -1;
    hold(run, 'c', 10, (t) => {
      if (decayedAt < 0 && follow.followFactor === 0) decayedAt = t;
    });
    const after = { path: fromPath(), rest: fromRest() };
    console.log(`[${backend}] return: at stop path ${atStop.path.toFixed(1)} rest ${atStop.rest.toFixed(1)} px; follow springs off after ${decayedAt.toFixed(3)} s (D/24 = ${D / 24} s); 10 s later path ${after.path.toFixed(1)} rest ${after.rest.toFixed(1)} px`);
    expect(atStop.path).toBeLessThan(atStop.rest / 3);
    expect(decayedAt).toBeGreaterThan(0);
    expect(Math.abs(decayedAt - D / 24)).toBeLessThanOrEqual(1 / 24 + 1e-9);
    expect(after.rest).toBeLessThan(3);
  });

  it('never returns with an infinite return duration while follow is stronger than rest', async () => {
    const run = await start(stripScene({ follow: { followStrength: 80, stretchiness: 30, followReturnDuration: null }, rest: { structure: 'rope', restStrength: 5, stretchiness: 30 } }), backend);
    drive(run, 'c', (t) => [STRIP_X, STRIP_Y - Math.min(240, 480 * t)], 1);
    hold(run, 'c', 3);
    const [ox] = primaryPos(run, 'c');
    const offPath = ids.reduce((s, id) => s + Math.abs(pos(run, id)[0] - ox), 0) / N;
    console.log(`[${backend}] infinite return duration: mean distance from the path after 3 s still ${offPath.toFixed(1)} px`);
    expect(offPath).toBeLessThan(40);
  });

  // Known problem: trails as it should (path error 1/7 of rest error), but the rope rest rig
  // (R25) is still ~50 px from rest 15 s after stopping: rope damping is too weak.
  it('composes with a rest rig (octopus S90 F46 return 30 R25): trails, then glides back', async () => {
    const run = await start(stripScene({ follow: { followStrength: 46, stretchiness: 90, followReturnDuration: 30 }, rest: { structure: 'rope', restStrength: 25, stretchiness: 90 } }), backend);
    // Swim in a loop: the tentacle trails along the path more than it keeps its rest shape.
    let pathErr = 0, restErr = 0, n = 0;
    drive(run, 'c', circle(Math.PI), 3, (t) => {
      if (t < 1.5) return;
      for (let k = 0; k < N; k++) {
        pathErr += Math.abs(dist(pos(run, ids[k]), C) - R);
        restErr += dist(pos(run, ids[k]), primaryPos(run, ids[k]));
        n++;
      }
    });
    pathErr /= n; restErr /= n;
    hold(run, 'c', 15);
    const settled = ids.reduce((s, id) => Math.max(s, dist(pos(run, id), primaryPos(run, id))), 0);
    console.log(`[${backend}] octopus: while swimming, mean distance from path ${pathErr.toFixed(1)} px vs from rest pose ${restErr.toFixed(1)} px; 15 s after stopping ${settled.toFixed(2)} px from rest`);
    expect(pathErr).toBeLessThan(restErr / 3);
    expect(settled).toBeLessThan(3);
  });

  it('rotates handles with a bent chain rather than shearing the artwork', async () => {
    const run = await start(stripScene({ follow: { followStrength: 100, stretchiness: 20 } }), backend);
    drive(run, 'c', (t) => [STRIP_X, STRIP_Y - Math.min(240, 480 * t)], 0.9);
    // The chain now runs straight down from the origin along its path.
    const strip = run.sim.layerVertices('strip');
    let worstAngle = 0, worstWidth = 0;
    for (let k = 2; k <= 8; k++) {
      const i = run.prepared.handleIndex.get(`r${k}`)!;
      const angle = run.sim.final[3 * i + 2];
      const [px, py] = pos(run, `r${k - 1}`), [nx, ny] = pos(run, `r${k + 1}`);
      // Rest direction of the chain towards the tail is -x; now it is along (n - p).
      const expected = Math.atan2(ny - py, nx - px) - Math.PI;
      const diff = Math.atan2(Math.sin(angle - expected), Math.cos(angle - expected));
      worstAngle = Math.max(worstAngle, Math.abs(diff));
      // The strip's width across the chain at this handle (grid column at x = 300 - 30k).
      const col = 30 - 3 * k; // 10 px grid, 31 columns
      const top = [strip[2 * col], strip[2 * col + 1]], bottom = [strip[2 * (2 * 31 + col)], strip[2 * (2 * 31 + col) + 1]];
      worstWidth = Math.max(worstWidth, Math.abs(dist(top, bottom) / 20 - 1));
    }
    console.log(`[${backend}] bent chain: handle angles within ${worstAngle.toFixed(3)} rad of the chain direction; strip width within ${(100 * worstWidth).toFixed(1)} % of 20 px`);
    expect(worstAngle).toBeLessThan(0.12);
    expect(worstWidth).toBeLessThan(0.15);
  });
});
