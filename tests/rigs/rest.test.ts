/**
 * Rest pose rig behaviour (paper, Rest Pose Rig), forces, groups and frame-rate independence,
 * on both physics backends.
 */
import { describe, expect, it } from 'vitest';
import { BACKENDS, dist, drive, hold, pos, primaryPos, squareScene, start, stripScene, STRIP_X, STRIP_Y, type Run } from './helpers';

const lattice = ['q01', 'q11', 'q21', 'q02', 'q12', 'q22', 'q03', 'q13', 'q23'];

/** Moves the square's control 120 px right in 0.25 s and holds it; returns the bottom row's x offset from its reference per frame after the stop. */
function stepRight(run: Run, seconds: number): number[] {
  const [x0, y0] = primaryPos(run, 'c');
  drive(run, 'c', (t) => [x0 + 120 * Math.min(1, t / 0.25), y0], 0.25);
  const out: number[] = [];
  hold(run, 'c', seconds, () => out.push(pos(run, 'q13')[0] - primaryPos(run, 'q13')[0]));
  return out;
}

function settleTime(offsets: number[], tol: number, fps = 24): number {
  let last = -1;
  offsets.forEach((o, i) => {
    if (Math.abs(o) > tol) last = i;
  });
  return (last + 1) / fps;
}

describe.each(BACKENDS)('rest pose rig on %s', (backend) => {
  it('overshoots at low Rest strength, settles within 1 % of the part, faster when tight', async () => {
    const loose = stepRight(await start(squareScene({ restStrength: 10, stretchiness: 60 }), backend), 12);
    const tight = stepRight(await start(squareScene({ restStrength: 80, stretchiness: 60 }), backend), 12);
    // The square lags left while moving right, then swings past its reference (overshoot, +x).
    const overshootLoose = Math.max(...loose);
    const size = 120;
    const tLoose = settleTime(loose, 0.01 * size), tTight = settleTime(tight, 0.01 * size);
    console.log(`[${backend}] rest: overshoot R10 ${overshootLoose.toFixed(1)} px; settle within 1.2 px: R10 ${tLoose.toFixed(2)} s, R80 ${tTight.toFixed(2)} s`);
    expect(overshootLoose).toBeGreaterThan(5);
    expect(Math.abs(loose[loose.length - 1])).toBeLessThan(0.01 * size);
    expect(Math.abs(tight[tight.length - 1])).toBeLessThan(0.01 * size);
    expect(tTight).toBeLessThan(tLoose / 2);
  });

  it('swings with the same period and settles to the same pose at 24, 30, 60 and 120 FPS', async () => {
    const results: { fps: number; period: number; windOffset: number }[] = [];
    for (const fps of [24, 30, 60, 120]) {
      const run = await start(squareScene({ restStrength: 20, stretchiness: 50 }, { forces: { wind: { speed: 200, direction: 0, randomness: 0 } }, simulation: { fps } }), backend);
      const [x0, y0] = primaryPos(run, 'c');
      drive(run, 'c', (t) => [x0 + 120 * Math.min(1, t / 0.25), y0], 0.25);
      // Period from upward zero crossings of the offset (wind moves the centre: use the mean).
      const xs: number[] = [];
      hold(run, 'c', 3, () => xs.push(pos(run, 'q13')[0] - primaryPos(run, 'q13')[0]));
      const mean = xs.slice(-Math.round(fps)).reduce((a, b) => a + b, 0) / Math.round(fps);
      const ups: number[] = [];
      for (let i = 1; i < xs.length; i++) if (xs[i - 1] < mean && xs[i] >= mean) ups.push((i - 1 + (mean - xs[i - 1]) / (xs[i] - xs[i - 1])) / fps);
      hold(run, 'c', 8);
      const windOffset = pos(run, 'q13')[0] - primaryPos(run, 'q13')[0];
      results.push({ fps, period: (ups[ups.length - 1] - ups[0]) / (ups.length - 1), windOffset });
    }
    console.log(`[${backend}] frame rates: ${results.map((r) => `${r.fps} FPS period ${r.period.toFixed(3)} s, settled wind offset ${r.windOffset.toFixed(2)} px`).join('; ')}`);
    for (const r of results) {
      expect(Math.abs(r.period / results[0].period - 1), `period at ${r.fps}`).toBeLessThan(0.05);
      expect(Math.abs(r.windOffset / results[0].windOffset - 1), `settled pose at ${r.fps}`).toBeLessThan(0.05);
    }
    expect(results[0].windOffset).toBeGreaterThan(1);
  });

  it('steady wind (randomness 0) pushes every response downwind and holds it there', async () => {
    const run = await start(squareScene({ restStrength: 15, stretchiness: 50 }, { forces: { wind: { speed: 300, direction: Math.PI / 2, randomness: 0 } } }), backend);
    hold(run, 'c', 6);
    const samples: number[] = [];
    hold(run, 'c', 2, () => samples.push(pos(run, 'q13')[1] - primaryPos(run, 'q13')[1]));
    const mean = samples.reduce((a, b) => a + b, 0) / samples.length;
    const spread = Math.max(...samples) - Math.min(...samples);
    for (const id of lattice) expect(pos(run, id)[1] - primaryPos(run, id)[1], id).toBeGreaterThan(0.5);
    console.log(`[${backend}] steady wind down: bottom handle ${mean.toFixed(2)} px downwind, varying by ${spread.toFixed(3)} px`);
    expect(mean).toBeGreaterThan(2);
    expect(spread).toBeLessThan(0.02 * mean);
  });

  it('gravity pulls a rope down when its layer is turned over; without gravity it keeps the turned rest shape', async () => {
    const tip: Record<string, number> = {};
    for (const g of [0, 980]) {
      const forces = g ? { gravity: { magnitude: g, direction: Math.PI / 2 } } : {};
      const run = await start(stripScene({ rest: { structure: 'rope', restStrength: 30, stretchiness: 30 }, twoControls: true, forces }), backend);
      // Turn the strip over: swap its ends (a half turn about its middle).
      const a = primaryPos(run, 'c'), b = primaryPos(run, 'c2');
      drive(run, ['c', 'c2'], (t, k) => {
        const u = Math.min(1, t / 1.5), ang = Math.PI * u;
        const cx = (a[0] + b[0]) / 2, cy = (a[1] + b[1]) / 2;
        const [px, py] = k === 0 ? a : b;
        return [cx + Math.cos(ang) * (px - cx) - Math.sin(ang) * (py - cy), cy + Math.sin(ang) * (px - cx) + Math.cos(ang) * (py - cy)];
      }, 1.5);
      hold(run, ['c', 'c2'], 20);
      tip[g] = pos(run, 'r10')[1] - primaryPos(run, 'r10')[1];
    }
    console.log(`[${backend}] rope turned over: tip below its reference by ${tip[0].toFixed(2)} px without gravity, ${tip[980].toFixed(2)} px with`);
    expect(Math.abs(tip[0])).toBeLessThan(1);
    expect(tip[980]).toBeGreaterThan(10);
  });

  it('a follow-only chain droops under gravity once its springs have decayed', async () => {
    const run = await start(stripScene({ follow: { followStrength: 60, stretchiness: 40, followReturnDuration: 12 }, forces: { gravity: { magnitude: 980, direction: Math.PI / 2 } } }), backend);
    hold(run, 'c', 0.2);
    const before = pos(run, 'r10')[1];
    hold(run, 'c', 3);
    const after = pos(run, 'r10')[1];
    console.log(`[${backend}] follow chain under gravity: tip y ${before.toFixed(1)} -> ${after.toFixed(1)}`);
    expect(after - before).toBeGreaterThan(100);
  });

  it('a group override changes its own handles much more than the others', async () => {
    const deviation = async (groups: Record<string, unknown>[]) => {
      const run = await start(squareScene({ restStrength: 8, stretchiness: 95 }, { groups }), backend);
      const worst: Record<string, number> = {};
      const [x0, y0] = primaryPos(run, 'c');
      drive(run, 'c', (t) => [x0 + 150 * Math.sin(4 * t), y0], 2, () => {
        for (const id of lattice) worst[id] = Math.max(worst[id] ?? 0, dist(pos(run, id), primaryPos(run, id)));
      });
      return worst;
    };
    const plain = await deviation([]);
    const grouped = await deviation([{ id: 'hem', handles: ['q03', 'q13', 'q23'], overrides: { lattice: { restStrength: 100 } } }]);
    const ratio = (id: string) => grouped[id] / plain[id];
    console.log(`[${backend}] group override (bottom row R100): bottom row ${['q03', 'q13', 'q23'].map((id) => ratio(id).toFixed(2)).join('/')} of before, top row ${['q01', 'q11', 'q21'].map((id) => ratio(id).toFixed(2)).join('/')}`);
    // The stiffened row barely moves now; rows above it, coupled only through loose springs,
    // keep most of their motion (at least ten times the group's share).
    for (const id of ['q03', 'q13', 'q23']) expect(ratio(id), id).toBeLessThan(0.1);
    for (const id of ['q01', 'q11', 'q21']) expect(ratio(id), id).toBeGreaterThan(10 * Math.max(ratio('q03'), ratio('q13'), ratio('q23')));
  });
});

describe.each(BACKENDS)('stability on %s', (backend) => {
  const sweeps: { name: string; scene: () => ReturnType<typeof stripScene> }[] = [];
  for (const v of [0, 25, 50, 75, 100]) {
    const strength = Math.max(1, v);
    sweeps.push({ name: `follow S${v} F${strength}`, scene: () => stripScene({ follow: { stretchiness: v, followStrength: strength, followReturnDuration: v === 50 ? 0 : v === 75 ? 30 : null } }) });
    sweeps.push({ name: `rope S${v} R${strength}`, scene: () => stripScene({ rest: { structure: 'rope', stretchiness: v, restStrength: strength } }) });
    sweeps.push({ name: `lattice S${v} R${strength}`, scene: () => squareScene({ stretchiness: v, restStrength: strength }) });
    sweeps.push({ name: `follow+rope S${v} F${strength} R${101 - strength}`, scene: () => stripScene({ follow: { stretchiness: v, followStrength: strength, followReturnDuration: 30 }, rest: { structure: 'rope', stretchiness: v, restStrength: 101 - strength } }) });
  }
  it.each(sweeps.map((s) => [s.name, s.scene]))('%s: a 1,000 px jump and a wild shake stay finite, then it settles', async (name, scene) => {
    const run = await start(scene(), backend);
    const [x0, y0] = primaryPos(run, 'c');
    // drive() asserts every handle pose and layer vertex is finite on every frame.
    drive(run, 'c', (t) => (t < 1 / 24 + 1e-9 ? [x0 + 1000, y0] : [x0 + 1000 + 300 * Math.sin(25 * t), y0 + 200 * Math.cos(31 * t)]), 1.5);
    drive(run, 'c', () => [x0, y0], 1 / 24);
    const responses = run.prepared.doc.handles.filter((h) => h.kind === 'response').map((h) => h.id);
    const movement = () => {
      const before = responses.map((id) => pos(run, id));
      hold(run, 'c', 1);
      return responses.reduce((m, id, i) => Math.max(m, dist(pos(run, id), before[i])), 0);
    };
    const first = movement();
    hold(run, 'c', 19);
    const last = movement();
    const followOnly = String(name).startsWith('follow S');
    if (followOnly) {
      // A follow chain alone has nothing pulling it anywhere once its springs let go (return
      // duration 0), only air damping: its motion dies away.
      expect(last, 'movement in the last second').toBeLessThan(Math.max(0.5, first / 50));
    } else {
      expect(last, 'movement in the last second').toBeLessThan(0.5);
    }
    // A rig with a rest pose returns to it; a follow chain alone stays where the path left it.
    if (!followOnly) {
      const worst = responses.reduce((m, id) => Math.max(m, dist(pos(run, id), primaryPos(run, id))), 0);
      expect(worst, 'distance from rest').toBeLessThan(2);
    }
  });

  it('a layer squeezed to a tenth of its length and back stays finite and returns to rest', async () => {
    for (const structure of ['rope', 'lattice'] as const) {
      const run = await start(stripScene({ rest: { structure, restStrength: 30, stretchiness: 50 }, follow: { followStrength: 50, stretchiness: 50, followReturnDuration: 24 }, twoControls: true }), backend);
      const a = primaryPos(run, 'c'), b = primaryPos(run, 'c2');
      drive(run, ['c', 'c2'], (t, k) => {
        const u = Math.min(1, t / 0.5);
        return k === 0 ? a : [b[0] + (a[0] - b[0]) * 0.9 * u, b[1]];
      }, 2);
      drive(run, ['c', 'c2'], (_, k) => (k === 0 ? a : b), 1 / 24);
      hold(run, ['c', 'c2'], 20);
      const worst = Array.from({ length: 10 }, (_, k) => dist(pos(run, `r${k + 1}`), primaryPos(run, `r${k + 1}`))).reduce((m, d) => Math.max(m, d), 0);
      expect(worst, structure).toBeLessThan(2);
      expect(dist(pos(run, 'r10'), [STRIP_X - 300, STRIP_Y])).toBeLessThan(2);
    }
  });
});
