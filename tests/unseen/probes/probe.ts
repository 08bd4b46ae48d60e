// Probe: where 120 FPS and 24 FPS differ most on a scene (npx tsx tests/unseen/probes/probe.ts SCENE BACKEND)
import { SCENES } from '../scenes';
import { runScene, type Backend } from '../run';
const [name, backend] = [process.argv[2] ?? 'pole-flag', (process.argv[3] ?? 'planck') as Backend];
const scene = SCENES.map((s) => s()).find((s) => s.name === name)!;
const a = await runScene(scene, backend, 24);
const b = await runScene(scene, backend, 120);
const resp = a.doc.handles.filter((h) => h.kind === 'response').map((h) => h.id);
const prim = a.doc.handles.filter((h) => h.kind !== 'response').map((h) => h.id);
const d = (p: number[], q: number[]) => Math.hypot(p[0] - q[0], p[1] - q[1]);
for (let f = 1; f < a.trace.frames.length; f++) {
  const F = a.trace.frames[f], G = b.trace.frames[5 * f], E = a.trace.frames[f - 1];
  if (!G) break;
  let worst = 0, who = '', step = 0, P = 0;
  for (const id of prim) P = Math.max(P, d(F.handles[id], E.handles[id]));
  for (const id of resp) { const x = d(F.handles[id], G.handles[id]); if (x > worst) { worst = x; who = id; } step = Math.max(step, d(F.handles[id], E.handles[id])); }
  console.log(f, (f / 24).toFixed(3), 'diff', worst.toFixed(1), who, '24fps max resp step', step.toFixed(1), 'bound', (2 * P + 60 - 2).toFixed(1));
}
