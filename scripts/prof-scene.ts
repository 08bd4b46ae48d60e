/**
 * A CPU profile of one example's warm plays (after one untimed play), summed per function:
 * self time and inclusive time, for finding where a scene's step goes.
 *   npx tsx scripts/prof-scene.ts rain planck        (PROF_PLAYS=5 plays, PROF_TOP=40 rows;
 *   PROF_OUT=file.cpuprofile also writes the profile for Chrome's DevTools)
 */
import { writeFileSync } from 'node:fs';
import { Session } from 'node:inspector/promises';
import { BACKEND_NAMES, loadScenes } from '../bench/scenes';
import { SCENE_FRAMES, timeScene } from '../bench/sceneRun';
import type { BackendName } from '../src/core/physics/types';

interface ProfileNode {
  id: number;
  callFrame: { functionName: string; url: string };
  children?: number[];
}
interface Profile {
  nodes: ProfileNode[];
  samples: number[];
  timeDeltas: number[];
}

const [name = 'rain', backendArg = 'planck'] = process.argv.slice(2);
if (!BACKEND_NAMES.includes(backendArg as BackendName)) throw new Error(`prof-scene: backend must be one of ${BACKEND_NAMES.join(', ')}, got ${backendArg}`);
const backend = backendArg as BackendName;
const scene = loadScenes().find((s) => s.name === name);
if (!scene) throw new Error(`prof-scene: no example named ${name}`);
const plays = Number(process.env.PROF_PLAYS ?? 5);
const top = Number(process.env.PROF_TOP ?? 40);

await timeScene(scene.prepared, scene.script, backend);
const session = new Session();
session.connect();
await session.post('Profiler.enable');
await session.post('Profiler.setSamplingInterval', { interval: 100 });
await session.post('Profiler.start');
for (let i = 0; i < plays; i++) await timeScene(scene.prepared, scene.script, backend);
const { profile } = (await session.post('Profiler.stop')) as unknown as { profile: Profile };
if (process.env.PROF_OUT) writeFileSync(process.env.PROF_OUT, JSON.stringify(profile));

const byId = new Map(profile.nodes.map((n) => [n.id, n]));
const parent = new Map<number, number>();
for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
const label = (n: ProfileNode) => `${n.callFrame.functionName || '(anonymous)'} ${n.callFrame.url.split('/').pop() ?? ''}`;
const self = new Map<string, number>();
const incl = new Map<string, number>();
let total = 0;
profile.samples.forEach((id, i) => {
  const t = (profile.timeDeltas[i] ?? 0) / 1000;
  total += t;
  const leaf = byId.get(id);
  if (!leaf) return;
  self.set(label(leaf), (self.get(label(leaf)) ?? 0) + t);
  const seen = new Set<string>();
  for (let cur: number | undefined = id; cur !== undefined; cur = parent.get(cur)) {
    const node = byId.get(cur);
    if (!node) break;
    const k = label(node);
    if (seen.has(k)) continue;
    seen.add(k);
    incl.set(k, (incl.get(k) ?? 0) + t);
  }
});
console.log(`${name} on ${backend}: ${plays} warm plays of ${SCENE_FRAMES} frames, ${total.toFixed(0)} ms sampled, ${(total / (plays * SCENE_FRAMES)).toFixed(3)} ms a frame`);
for (const [title, m] of [['self', self], ['inclusive', incl]] as const) {
  console.log(`\n${title} ms    %   function`);
  for (const [k, t] of [...m].sort((a, b) => b[1] - a[1]).slice(0, top)) console.log(`${t.toFixed(1).padStart(8)} ${((100 * t) / total).toFixed(1).padStart(5)}  ${k}`);
}
