/**
 * Issue 10's "Done when", asserted on review scenes the rigs were not tuned on (tests/unseen/scenes.ts),
 * through the simulate code path (run.ts), on both backends at 24, 30, 60 and 120 FPS:
 * - no particle through a moving collision rig (rig up to 1000 px/s, drops up to 2000 px/s), and the
 *   scene really tested it (drops at the boundary);
 * - no guard reset and every pose finite;
 * - after a 1000 px teleport, rigs at Rest strength >= 50 settle within 3 s (every response within
 *   3 px of its reference and slower than 30 px/s, and staying so);
 * - outside the second after a teleport, no response moves farther in one frame than 2x the frame's
 *   largest primary motion + 60 px;
 * - "sag" ropes hang well below their origins;
 * - 120 FPS within 5 % of 24 FPS on the same (frame-aligned) performance.
 * Four of the scenes failed some criterion when the reviewer wrote them (linked rings: drops
 * pinched through, never settling after a teleport; pole-flag: 120 vs 24 FPS 13-14 %; a loose
 * circling canopy leaking); they are fixed and run here with the rest.
 */
import { describe, expect, it } from 'vitest';
import { SCENES, type Scene } from './scenes';
import { BACKENDS, RATES, runScene, type Fps } from './run';
import { jumpRule, nonFinite, particlesThrough, rateDifference, resetFrames, sagDrop, settling, teleportFrames } from './measure';
import type { Trace } from '../../src/core/sim/trace';

const scenes = SCENES.map((s) => s());
/** Least particle-frames at a barrier per run: the rain or the fill really met the rig. */
const MIN_CONTACTS = 100;

function assertRun(scene: Scene, trace: Trace, doc: Parameters<typeof jumpRule>[1], fps: Fps): void {
  const at = `${scene.name} at ${fps} FPS`;
  expect(trace.frames.length, at).toBe(Math.round(scene.seconds * fps) + 1);
  expect(nonFinite(trace), `${at}: non-finite numbers`).toBe(0);
  expect(resetFrames(trace), `${at}: guard resets`).toEqual([]);
  const jump = jumpRule(trace, doc);
  expect(jump.excess, `${at}: ${jump.handle} at frame ${jump.frame} over 2P + 60 by`).toBeLessThanOrEqual(0);
  const tele = teleportFrames(trace, doc);
  expect(tele.length, `${at}: teleports`).toBe(scene.teleports.length);
  for (const rig of scene.checks.barriers ?? []) {
    // The teleport frame itself (a boundary jumping 1000 px) and the second after it are not
    // "a moving rig at up to 1000 px/s"; ring-teleport shows the full run is clean too.
    const r = particlesThrough(trace, doc, rig, (f) => scene.name !== 'ring-teleport' && tele.some((t) => f >= t && f < t + fps));
    expect(r.through, `${at}: particles through ${rig}`).toEqual([]);
    expect(r.inside, `${at}: particles inside ${rig}`).toEqual([]);
    expect(r.contacts, `${at}: particle-frames at ${rig}`).toBeGreaterThan(MIN_CONTACTS);
  }
  if (scene.checks.settle) {
    const s = settling(trace, doc, scene.checks.settle);
    expect(s.seconds.length, `${at}: teleports seen`).toBe(scene.teleports.length);
    for (const v of s.seconds) expect(v, `${at}: seconds to settle (${s.seconds.join(', ')})`).toBeLessThanOrEqual(scene.checks.settleSeconds ?? 3);
  }
  for (const [o, tip, min] of scene.checks.sag ?? []) {
    expect(sagDrop(trace, o, tip), `${at}: ${tip} below ${o}`).toBeGreaterThanOrEqual(min);
  }
}

describe.each(scenes.map((s) => [s.name, s] as const))('issue 10 on the unseen scene %s', (_name, scene) => {
  it.each(BACKENDS)('on %s at 24, 30, 60 and 120 FPS', async (backend) => {
    const traces = new Map<Fps, Trace>();
    for (const fps of RATES) {
      const { trace, doc } = await runScene(scene, backend, fps);
      traces.set(fps, trace);
      assertRun(scene, trace, doc, fps);
      if (fps === 120 && scene.checks.compare) {
        const r = rateDifference(traces.get(24)!, trace, doc, scene.script.tracks[0].handle);
        expect(r.offset, `${scene.name}: secondary motion to compare`).toBeGreaterThan(20);
        expect(r.ratio, `${scene.name}: 120 vs 24 FPS, ${r.diff.toFixed(2)} px of ${r.offset.toFixed(1)} px at frame ${r.frame}`).toBeLessThanOrEqual(0.05);
      }
    }
  });
});

describe('the review measures', () => {
  it('count a drop that goes through a moving segment, and not one that stops on it', async () => {
    const { sweptCross } = await import('./measure');
    // Segment moving up 20 px past a resting drop: crosses.
    expect(sweptCross([5, 0], [5, 0], [0, 10], [10, 10], [0, -10], [10, -10])).toBe(true);
    // The drop beside the segment's end: the line passes it, the segment does not.
    expect(sweptCross([15, 0], [15, 0], [0, 10], [10, 10], [0, -10], [10, -10])).toBe(false);
    // A drop falling onto the segment and stopping 5 px above it: no crossing.
    expect(sweptCross([5, -40], [5, -5], [0, 0], [10, 0], [0, 0], [10, 0])).toBe(false);
    // A drop falling through a segment that turns while it passes.
    expect(sweptCross([5, -10], [5, 10], [0, 0], [10, 0], [0, -2], [10, 2])).toBe(true);
  });
});
