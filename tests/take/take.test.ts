/**
 * Takes in Node: validation with JSON paths, deterministic replay (Simulation + RigSystem),
 * re-simulation (new secondary motion on identical primary motion), live recording = replay.
 */
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCharacter, loadPerformance, REPO_ROOT, type LoadedCharacter } from '../../src/node/load';
import { problems } from '../helpers/problems';
import { Simulation } from '../../src/core/sim/simulation';
import { createSecondaryMotion } from '../../src/core/rigs/index';
import {
  TakeRecorder,
  characterRef,
  frameHash,
  matchTake,
  parseTake,
  parseTakeJson,
  replayHashes,
  resimulate,
  takeDocument,
  takeFromScript,
  type Take,
} from '../../src/core/take/index';

let airplane: LoadedCharacter;
let take: Take;

beforeAll(() => {
  airplane = loadCharacter('airplane');
  const script = loadPerformance(join(REPO_ROOT, 'public/examples/airplane/performance.json'), airplane.doc);
  take = takeFromScript(airplane.doc, script, 72);
});


describe('take validation', () => {
  it('a take round-trips through JSON unchanged', () => {
    const again = parseTakeJson(JSON.stringify(take));
    expect(again).toEqual(take);
    expect(take.character).toEqual(characterRef(airplane.doc));
    expect(take.frames).toHaveLength(72);
  });

  it('reports every problem with its JSON path', () => {
    const bad = JSON.parse(JSON.stringify(take));
    bad.format = 'nope';
    bad.fps = 25;
    bad.frames[3][0][0] = 7;
    bad.frames[5][0][1] = 'x';
    bad.frames[6] = [[0, 1, 2], [0, 3, 4]];
    bad.trim = [10, 5];
    bad.character.hash = 'XYZ';
    bad.forces = { wind: { speed: -1, direction: 0, randomness: 2 } };
    bad.extra = 1;
    const ps = problems(() => parseTake(bad));
    const paths = ps.map((p) => p.path);
    expect(paths).toEqual(
      expect.arrayContaining(['format', 'fps', 'frames[3][0][0]', 'frames[5][0][1]', 'frames[6][1][0]', 'trim', 'character.hash', 'forces.wind.speed', 'forces.wind.randomness', 'extra']),
    );
    expect(ps.find((p) => p.path === 'frames[3][0][0]')!.message).toMatch(/no control 7/);
  });

  it('refuses non-JSON, a newer version and too many frames', () => {
    expect(problems(() => parseTakeJson('{"format": '))[0].path).toBe('(root)');
    expect(problems(() => parseTake({ ...take, version: 99 })).map((p) => p.path)).toContain('version');
    const long = { ...take, frames: new Array(36_001).fill([]) };
    expect(problems(() => parseTake(long)).find((p) => p.path === 'frames')!.message).toMatch(/at most 36000/);
  });

  it('checks rigs and controls against the character, with the take\'s paths', () => {
    const bad = JSON.parse(JSON.stringify(take)) as Take;
    bad.controls = ['banner-origin'];
    bad.rigs[0].params.stretchiness = 500;
    (bad.rigs[0] as { handles: string[] }).handles[2] = 'ghost-handle';
    const ps = problems(() => takeDocument(parseTake(bad), airplane.doc));
    expect(ps.map((p) => p.path)).toEqual(expect.arrayContaining(['controls[0]', 'rigs[0].params.stretchiness', 'rigs[0].handles[2]']));
  });

  it('an embedded character must be the one recorded on', () => {
    const withDoc = { ...take, document: airplane.doc };
    expect(parseTake(withDoc).document?.name).toBe(airplane.doc.name);
    const other = JSON.parse(JSON.stringify(airplane.doc));
    other.handles[0].x += 5;
    expect(problems(() => parseTake({ ...take, document: other })).map((p) => p.path)).toContain('document');
    expect(problems(() => parseTake({ ...take, document: { format: 'x' } })).some((p) => p.path.startsWith('document.'))).toBe(true);
    expect(matchTake(take, airplane.doc)).toEqual({ exact: true, shape: true });
    expect(matchTake(take, other)).toEqual({ exact: false, shape: false });
  });
});

describe('take replay', () => {
  it('the same take gives the same frames bit for bit', async () => {
    const a = await replayHashes(airplane.prepared, take);
    const b = await replayHashes(airplane.prepared, parseTakeJson(JSON.stringify(take)));
    expect(a.frames).toHaveLength(72);
    expect(new Set(a.frames).size).toBeGreaterThan(60);
    expect(b).toEqual(a);
  });

  it('re-simulating with other rig parameters changes secondary motion, not primary', async () => {
    const base = await replayHashes(airplane.prepared, take);
    const rigs = JSON.parse(JSON.stringify(take.rigs));
    rigs[0].params.stretchiness = 10;
    rigs[0].params.followStrength = 20;
    const changed = await replayHashes(airplane.prepared, resimulate(take, { rigs }));
    expect(changed.primary).toEqual(base.primary);
    const differing = changed.frames.filter((h, i) => h !== base.frames[i]).length;
    expect(differing).toBeGreaterThan(60);
  });

  it('re-simulating on the other physics backend keeps the primary motion', async () => {
    const base = await replayHashes(airplane.prepared, take);
    const other = await replayHashes(airplane.prepared, resimulate(take, { backend: 'box2d3' }));
    expect(other.primary).toEqual(base.primary);
    expect(other.frames).not.toEqual(base.frames);
  });

  it('a live recording replays to the frames that were seen live', async () => {
    const sim = new Simulation(airplane.prepared, { secondary: await createSecondaryMotion(airplane.prepared) });
    // Perform by hand: grab, drag, let go mid-frame at a point never seen by a step, grab again.
    sim.setControl('plane-control', 500, 291);
    for (let i = 0; i < 5; i++) sim.step();
    const rec = new TakeRecorder(sim, 'live');
    rec.start();
    const live = [frameHash(sim)];
    for (let f = 1; f < 60; f++) {
      if (f === 20) {
        sim.setControl('plane-control', 530.123456, 300.5);
        sim.releaseControl('plane-control');
      } else if (f < 20 || f > 30) sim.setControl('plane-control', 500 + f * 3.3333, 291 + Math.sin(f / 4) * 40);
      sim.step();
      rec.onStep();
      live.push(frameHash(sim));
    }
    const t = rec.stop();
    sim.destroy();
    expect(rec.broken).toBeNull();
    expect(t.frames).toHaveLength(60);
    expect(t.releases).toEqual([[20, 0, 530.123, 300.5]]);
    expect(t.frames[25]).toEqual([]);
    const replay = await replayHashes(airplane.prepared, parseTakeJson(JSON.stringify(t)));
    expect(replay.frames).toEqual(live);
  });
});
