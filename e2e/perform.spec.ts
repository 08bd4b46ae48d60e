/**
 * npm run perform end to end: real pointer events in headless Chromium, a frame-exact export and
 * a trace; several scripts in one run, one of them with two simultaneous tracks (touch points).
 */
import { execFileSync } from 'node:child_process';
import { cpSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { expect, test } from '@playwright/test';
import { probeMedia } from './helpers/media';

const ROOT = new URL('..', import.meta.url).pathname;

test('npm run perform writes playable videos with the expected frame counts, and a trace', async () => {
  test.setTimeout(600_000);
  const dir = mkdtempSync(join(tmpdir(), 'perform-'));
  // One track, 1.5 s of the airplane's own script.
  const perf = JSON.parse(readFileSync(join(ROOT, 'public/examples/airplane/performance.json'), 'utf8'));
  const one = { fps: 24, tracks: perf.tracks.map((t: { handle: string; keys: number[][] }) => ({ handle: t.handle, keys: t.keys.filter((k) => k[0] <= 1.5) })) };
  writeFileSync(join(dir, 'one.json'), JSON.stringify(one));
  // Two hands at once: a copy of the airplane with a second control handle on the pilot.
  const character = join(dir, 'two-hands');
  cpSync(join(ROOT, 'public/examples/airplane'), character, { recursive: true });
  const doc = JSON.parse(readFileSync(join(character, 'character.json'), 'utf8'));
  doc.handles.push({ id: 'pilot-control', kind: 'control', layer: 'pilot', x: 512, y: 240 });
  writeFileSync(join(character, 'character.json'), JSON.stringify(doc));
  const two = {
    fps: 24,
    tracks: [
      { handle: 'plane-control', keys: [[0, 500, 291], [1, 560, 300]] },
      { handle: 'pilot-control', keys: [[0, 512, 240], [1, 575, 226]] },
    ],
  };
  writeFileSync(join(dir, 'two.json'), JSON.stringify(two));

  const tsx = join(ROOT, 'node_modules/.bin/tsx');
  const out1 = execFileSync(tsx, [join(ROOT, 'src/cli/perform.ts'), '--character', 'airplane', '--script', join(dir, 'one.json'), '--out', join(dir, 'one.webm'), '--script', join(dir, 'one.json'), '--out', join(dir, 'one.mp4'), '--trace', join(dir, 'traces')], { encoding: 'utf8', cwd: ROOT, timeout: 400_000 });
  // Two --script/--out pairs in one run; the format follows each output's extension.
  expect(out1).toContain('one.webm: 36 frames, 640x480 @ 24 FPS');
  expect(out1).toContain('one.mp4: 36 frames, 640x480 @ 24 FPS');
  expect(await probeMedia(join(dir, 'one.webm'))).toEqual({ codec: 'vp9', width: 640, height: 480, frames: 36 });
  expect(await probeMedia(join(dir, 'one.mp4'))).toEqual({ codec: 'h264', width: 640, height: 480, frames: 36 });
  const trace = JSON.parse(readFileSync(join(dir, 'traces', 'one.trace.json'), 'utf8'));
  expect(trace.frames).toHaveLength(36);
  // The control followed the script through real pointer events (within a pixel).
  const end = trace.frames[35].handles['plane-control'];
  const k = one.tracks[0].keys;
  const t = 35 / 24;
  const i = k.findIndex((key: number[]) => key[0] >= t);
  const u = (t - k[i - 1][0]) / (k[i][0] - k[i - 1][0]);
  expect(Math.hypot(end[0] - (k[i - 1][1] + u * (k[i][1] - k[i - 1][1])), end[1] - (k[i - 1][2] + u * (k[i][2] - k[i - 1][2])))).toBeLessThan(1.5);

  const out2 = execFileSync(tsx, [join(ROOT, 'src/cli/perform.ts'), '--character', character, '--script', join(dir, 'two.json'), '--out', join(dir, 'two.gif'), '--size', '320x240', '--fps', '12', '--trace', join(dir, 'two.trace.json')], { encoding: 'utf8', cwd: ROOT, timeout: 400_000 });
  expect(out2).toContain('two.gif: 12 frames, 320x240 @ 12 FPS');
  expect(await probeMedia(join(dir, 'two.gif'))).toEqual({ codec: 'gif', width: 320, height: 240, frames: 12 });
  const t2 = JSON.parse(readFileSync(join(dir, 'two.trace.json'), 'utf8'));
  const last = t2.frames.at(-1).handles;
  expect(Math.hypot(last['plane-control'][0] - 557.5, last['plane-control'][1] - 299.625)).toBeLessThan(1.5);
  expect(Math.hypot(last['pilot-control'][0] - 572.375, last['pilot-control'][1] - 226.583)).toBeLessThan(1.5);
});
