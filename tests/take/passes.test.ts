/**
 * Layered takes in Node: passes recorded live while the earlier ones play back combine into one
 * take that replays to what was seen live; mute/solo; determinism; validation with JSON paths.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCharacter, type LoadedCharacter } from '../../src/node/load';
import { problems } from '../helpers/problems';
import { Simulation } from '../../src/core/sim/simulation';
import { createSecondaryMotion } from '../../src/core/rigs/index';
import {
  TakeRecorder,
  addPass,
  combinePasses,
  frameHash,
  parseTake,
  parseTakeJson,
  passesOf,
  removePass,
  replayHashes,
  setPassFlag,
  takeDocument,
  withPasses,
  type Take,
  type TakePass,
} from '../../src/core/take/index';

let bunny: LoadedCharacter;
let first: Take;
let pass2: TakePass;
let layered: Take;
let live: string[];

async function liveSim(): Promise<Simulation> {
  return new Simulation(bunny.prepared, { secondary: await createSecondaryMotion(bunny.prepared) });
}


beforeAll(async () => {
  bunny = loadCharacter('bunny');
  // Pass 1: the body, dragged and let go mid-frame at frame 30.
  let sim = await liveSim();
  let rec = new TakeRecorder(sim, 'Layered');
  sim.setControl('body-control', 480, 575);
  rec.start();
  for (let f = 1; f < 40; f++) {
    if (f === 30) {
      sim.setControl('body-control', 500.1234, 560.5);
      sim.releaseControl('body-control');
    } else if (f < 30) sim.setControl('body-control', 480 + f * 2.5, 575 - Math.sin(f / 5) * 30);
    sim.step();
    rec.onStep();
  }
  first = rec.stop();
  sim.destroy();
  // Pass 2, recorded while pass 1 plays back: the head from frame 5, and the body taken over at 45 (after pass 1 ends) .. and at 20.
  sim = await liveSim();
  rec = new TakeRecorder(sim, 'Layered', first);
  rec.start();
  live = [frameHash(sim)];
  for (let f = 1; f < 50; f++) {
    if (f >= 5) sim.setControl('head', 480 + Math.sin(f / 3) * 25, 330 - f);
    if (f >= 20 && f < 26) sim.setControl('body-control', 520, 540 + f);
    if (f === 26) sim.releaseControl('body-control');
    sim.step();
    rec.onStep();
    live.push(frameHash(sim));
  }
  pass2 = rec.stopPass('Pass 2');
  expect(rec.broken).toBeNull();
  sim.destroy();
  layered = addPass(first, pass2);
}, 120_000);

describe('combining passes', () => {
  it('a pass holds only what the performer touched; the combination takes each handle from its latest pass', () => {
    expect([...pass2.controls].sort()).toEqual(['body-control', 'head']);
    expect(pass2.frames[4]).toEqual([]);
    expect(layered.passes).toHaveLength(2);
    expect(layered.frames).toHaveLength(50);
    const body = layered.controls.indexOf('body-control');
    const head = layered.controls.indexOf('head');
    // Before pass 2 touches the body (frame 20) it comes from pass 1; from then on from pass 2.
    expect(layered.frames[10].find((h) => h[0] === body)![1]).toBeCloseTo(480 + 25, 3);
    expect(layered.frames[22].find((h) => h[0] === body)!.slice(1)).toEqual([520, 562]);
    expect(layered.frames[28].find((h) => h[0] === body)).toBeUndefined();
    // Pass 1's mid-frame release at 30 is gone: pass 2 owns the body by then.
    expect(layered.releases.filter((r) => r[1] === body && r[0] === 30)).toEqual([]);
    expect(layered.frames[3].find((h) => h[0] === head)).toBeUndefined();
    expect(layered.frames[30].find((h) => h[0] === head)![2]).toBeCloseTo(300, 3);
  });

  it('the combined take replays to the frames seen live while recording pass 2', async () => {
    const replay = await replayHashes(bunny.prepared, parseTakeJson(JSON.stringify(layered)));
    expect(replay.frames).toEqual(live);
  }, 60_000);

  it('muting pass 2 gives pass 1 alone; soloing it gives pass 2 alone', async () => {
    const muted = setPassFlag(layered, 1, 'muted', true);
    expect(muted.controls).toEqual(['body-control']);
    expect(muted.frames).toHaveLength(40);
    expect(muted.frames).toEqual(first.frames);
    expect(muted.releases).toEqual(first.releases);
    expect(await replayHashes(bunny.prepared, muted)).toEqual(await replayHashes(bunny.prepared, first));
    const solo = setPassFlag(setPassFlag(layered, 1, 'solo', true), 0, 'muted', false);
    expect([...solo.controls].sort()).toEqual(['body-control', 'head']);
    expect(solo.frames[10].map((h) => solo.controls[h[0]])).toEqual(['head']);
    expect(setPassFlag(solo, 1, 'solo', false).frames).toEqual(layered.frames);
    const none = setPassFlag(setPassFlag(layered, 0, 'muted', true), 1, 'muted', true);
    expect(none.controls).toEqual([]);
    expect(none.frames.every((f) => f.length === 0)).toBe(true);
    expect(none.frames).toHaveLength(50);
  }, 60_000);

  it('deleting and re-recording a pass recombine; the last pass cannot go', () => {
    expect(removePass(layered, 1).frames).toEqual(first.frames);
    expect(removePass(layered, 0).frames[10].map((h) => removePass(layered, 0).controls[h[0]])).toEqual(['head']);
    const rerecorded = addPass(layered, { ...pass2, name: 'x', frames: pass2.frames.map(() => []), releases: [] }, 1);
    expect(rerecorded.passes!.map((p) => p.name)).toEqual(['Pass 1', 'Pass 2']);
    expect(rerecorded.frames).toEqual(first.frames.concat(new Array(10).fill([])).slice(0, 50));
    expect(() => removePass(first, 0)).toThrow(/at least one pass/);
  });

  it('the same passes give byte-identical takes and traces', async () => {
    const again = addPass(JSON.parse(JSON.stringify(first)) as Take, JSON.parse(JSON.stringify(pass2)) as TakePass);
    expect(JSON.stringify(again)).toBe(JSON.stringify(layered));
    expect(JSON.stringify(combinePasses(layered.passes!))).toBe(JSON.stringify(combinePasses(JSON.parse(JSON.stringify(layered.passes)))));
    const a = await replayHashes(bunny.prepared, layered);
    const b = await replayHashes(bunny.prepared, again);
    expect(b).toEqual(a);
    expect(new Set(a.frames).size).toBeGreaterThan(40);
  }, 60_000);

  it('a take without passes is one pass and combines to itself', () => {
    expect(first.passes).toBeUndefined();
    const one = passesOf(first);
    expect(one).toHaveLength(1);
    const t = withPasses(first, one);
    expect([t.controls, t.frames, t.releases]).toEqual([first.controls, first.frames, first.releases]);
    expect(parseTakeJson(JSON.stringify(first))).toEqual(first);
  });
});

describe('validating passes', () => {
  it('a layered take round-trips through JSON and checks against the character', () => {
    expect(parseTakeJson(JSON.stringify(layered))).toEqual(layered);
    expect(() => takeDocument(layered, bunny.doc)).not.toThrow();
  });

  it('reports problems inside passes with their JSON paths', () => {
    const bad = JSON.parse(JSON.stringify(layered));
    bad.passes[1].frames[7][0][0] = 9;
    bad.passes[1].releases = [[99, 0, 1, 2]];
    bad.passes[0].muted = 'yes';
    bad.passes[0].extra = 1;
    bad.passes[1].controls[1] = '';
    const paths = problems(() => parseTake(bad)).map((p) => p.path);
    expect(paths).toEqual(expect.arrayContaining(['passes[1].frames[7][0][0]', 'passes[1].releases[0][0]', 'passes[0].muted', 'passes[0].extra', 'passes[1].controls[1]']));
  });

  it('refuses a combined track out of step with the passes, too many passes, and no passes', () => {
    const edited = JSON.parse(JSON.stringify(layered));
    edited.frames[12] = [];
    expect(problems(() => parseTake(edited)).map((p) => p.path)).toEqual(['passes']);
    const many = { ...layered, passes: new Array(33).fill(layered.passes![0]) };
    expect(problems(() => parseTake(many)).find((p) => p.path === 'passes')!.message).toMatch(/at most 32 passes/);
    expect(problems(() => parseTake({ ...layered, passes: [] })).map((p) => p.path)).toContain('passes');
  });

  it('a pass naming a handle the character lacks is refused with its path', () => {
    const bad = JSON.parse(JSON.stringify(layered)) as Take;
    bad.passes![1] = { ...bad.passes![1], muted: true, controls: bad.passes![1].controls.map((c) => (c === 'head' ? 'nose' : c)) };
    const t = withPasses(bad, bad.passes!);
    expect(problems(() => takeDocument(t, bunny.doc)).map((p) => p.path)).toContain(`passes[1].controls[${bad.passes![1].controls.indexOf('nose')}]`);
  });
});
