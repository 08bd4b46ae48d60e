// Measures a trace written by `npm run simulate` against its review scene:
//   npx tsx tests/unseen/probes/measure-cli.ts SCENE trace.json [in-process BACKEND to compare bytes]
import { readFileSync } from 'node:fs';
import { SCENES } from '../scenes';
import { runScene, type Backend, type Fps } from '../run';
import { jumpRule, nonFinite, particlesThrough, resetFrames, sagDrop, settling, teleportFrames } from '../measure';
import type { Trace } from '../../../src/core/sim/trace';
const [name, file, backend] = process.argv.slice(2);
const scene = SCENES.map((s) => s()).find((s) => s.name === name)!;
const text = readFileSync(file, 'utf8');
const trace = JSON.parse(text) as Trace;
const { trace: mine, doc } = await runScene(scene, (backend ?? 'planck') as Backend, trace.fps as Fps);
console.log(JSON.stringify({
  frames: trace.frames.length,
  sameBytesAsInProcess: backend ? JSON.stringify(mine) + '\n' === text : 'not compared',
  resets: resetFrames(trace), nonFinite: nonFinite(trace), teleports: teleportFrames(trace, doc),
  jump: jumpRule(trace, doc),
  through: (scene.checks.barriers ?? []).map((r) => [r, particlesThrough(trace, doc, r).through]),
  settle: scene.checks.settle ? settling(trace, doc, scene.checks.settle).seconds : null,
  sag: (scene.checks.sag ?? []).map(([o, t]) => [t, sagDrop(trace, o, t)]),
}));
