/**
 * Headless simulation end to end on a real example: load (mesh + weights), play its performance,
 * trace. The same input must give the same trace byte for byte, and the CLI must say what is
 * wrong with bad input.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCharacter, loadPerformance, REPO_ROOT } from '../../src/node/load';
import { Simulation } from '../../src/core/sim/simulation';
import { runTrace } from '../../src/core/sim/trace';
import { createSecondaryMotion } from '../../src/core/rigs/index';

const TSX = join(REPO_ROOT, 'node_modules', '.bin', 'tsx');
const EXAMPLE = join(REPO_ROOT, 'public', 'examples', 'airplane');

async function trace(frames: number) {
  const loaded = loadCharacter('airplane');
  const perf = loadPerformance(join(EXAMPLE, 'performance.json'), loaded.doc);
  const sim = new Simulation(loaded.prepared, { secondary: await createSecondaryMotion(loaded.prepared) });
  const t = runTrace(sim, perf, frames);
  sim.destroy();
  return t;
}

describe('headless simulation', () => {
  it('traces the airplane: format, the control follows the script, children follow the plane', async () => {
    const t = await trace(48);
    expect(t.fps).toBe(24);
    expect(t.frames).toHaveLength(48);
    expect(t.frames[0].frame).toBe(0);
    const perf = loadPerformance(join(EXAMPLE, 'performance.json'));
    const track = perf.tracks[0];
    // Frame 0 is at t = 0: the control sits on the first key.
    expect(t.frames[0].handles[track.handle].slice(0, 2)).toEqual([track.keys[0][1], track.keys[0][2]]);
    for (const f of t.frames) {
      const [x, y] = f.handles[track.handle];
      const [px, py] = f.handles['propeller-weld'];
      // The welded propeller keeps its rest offset from the control (the plane moves rigidly).
      expect(Math.hypot(px - x - 87, py - y + 1)).toBeLessThan(0.01);
      for (const b of Object.values(f.layers)) for (const v of b) expect(Number.isFinite(v)).toBe(true);
      expect(Object.keys(f.references).length).toBeGreaterThan(0);
    }
  });

  it('gives the same trace, byte for byte, every time', async () => {
    const a = JSON.stringify(await trace(60));
    const b = JSON.stringify(await trace(60));
    expect(a.length).toBeGreaterThan(1000);
    expect(a).toBe(b);
  });

  it('the CLI prints only the trace on stdout', () => {
    const out = execFileSync(TSX, [join(REPO_ROOT, 'src/cli/simulate.ts'), 'airplane', '--script', join(EXAMPLE, 'performance.json'), '--frames', '5'], { encoding: 'utf8' });
    const t = JSON.parse(out);
    expect(t.frames).toHaveLength(5);
  });

  it('the CLI explains bad input on stderr with a non-zero exit', () => {
    const dir = mkdtempSync(join(tmpdir(), 'sm-'));
    const bad = join(dir, 'perf.json');
    writeFileSync(bad, JSON.stringify({ fps: 24, tracks: [{ handle: 'banner-origin', keys: [[0, 1, 2]] }] }));
    const r = spawnSync(TSX, [join(REPO_ROOT, 'src/cli/simulate.ts'), 'airplane', '--script', bad, '--frames', '5'], { encoding: 'utf8' });
    expect(r.status).not.toBe(0);
    expect(r.stdout).toBe('');
    expect(r.stderr).toContain('tracks[0].handle: handle "banner-origin" is an origin handle; a track drives a control handle');
    const r2 = spawnSync(TSX, [join(REPO_ROOT, 'src/cli/simulate.ts'), 'no-such-example', '--script', bad, '--frames', '5'], { encoding: 'utf8' });
    expect(r2.status).not.toBe(0);
    expect(r2.stderr).toContain('no character at "no-such-example"');
    const r3 = spawnSync(TSX, [join(REPO_ROOT, 'src/cli/simulate.ts'), 'airplane', '--script', bad, '--frames', 'ten'], { encoding: 'utf8' });
    expect(r3.status).toBe(2);
    expect(r3.stderr).toContain('--frames must be a whole number');
  });

  it('the CLI takes its rate and length from the script unless told, and has --help', () => {
    const dir = mkdtempSync(join(tmpdir(), 'sm-'));
    const cli = (script: object, ...extra: string[]) => {
      const f = join(dir, `p${Math.random().toString(36).slice(2)}.json`);
      writeFileSync(f, JSON.stringify(script));
      return spawnSync(TSX, [join(REPO_ROOT, 'src/cli/simulate.ts'), 'airplane', '--script', f, ...extra], { encoding: 'utf8' });
    };
    const keys = [[0, 500, 290], [0.5, 400, 250]];
    const track = { handle: 'plane-control', keys };
    // The script's fps and duration: 60 FPS for 0.75 s = 45 frames.
    const a = cli({ name: 'test', description: 'a short glide', fps: 60, duration: 0.75, tracks: [track] });
    expect(a.status, a.stderr).toBe(0);
    const ta = JSON.parse(a.stdout);
    expect([ta.fps, ta.frames.length]).toEqual([60, 45]);
    // --fps wins over the script; no duration: the last key (0.5 s at 30 FPS = 15 frames).
    const b = cli({ fps: 60, tracks: [track] }, '--fps', '30');
    expect([JSON.parse(b.stdout).fps, JSON.parse(b.stdout).frames.length]).toEqual([30, 15]);
    // --seconds at the character's rate when the script names none (airplane: 24 FPS).
    const c = cli({ tracks: [track] }, '--seconds', '2');
    expect([JSON.parse(c.stdout).fps, JSON.parse(c.stdout).frames.length]).toEqual([24, 48]);
    // A script rate the simulation cannot run is refused, saying where.
    const d = cli({ fps: 25, tracks: [track] });
    expect(d.status).toBe(1);
    expect(d.stderr).toContain('fps: the script is at 25 FPS');
    const e = cli({ tracks: [track] }, '--frames', '5', '--seconds', '1');
    expect(e.status).toBe(2);
    const h = spawnSync(TSX, [join(REPO_ROOT, 'src/cli/simulate.ts'), '--help'], { encoding: 'utf8' });
    expect(h.status).toBe(0);
    expect(h.stdout).toContain('--seconds S');
  });
});
