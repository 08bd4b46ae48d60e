// Probe: fastest particle (px/s, from consecutive frames by id) and fastest primary handle of a run
//   npx tsx tests/unseen/probes/probe-speeds.ts SCENE BACKEND FPS
import { probeRun } from './probeScene';
const { trace, doc, fps } = await probeRun();
let pmax = 0, hmax = 0;
const prim = doc.handles.filter((h) => h.kind !== 'response').map((h) => h.id);
for (let f = 1; f < trace.frames.length; f++) {
  const A = trace.frames[f - 1], B = trace.frames[f];
  const prev = new Map((A.particleIds ?? []).map((id, i) => [id, A.particles[i]]));
  (B.particleIds ?? []).forEach((id, i) => { const p = prev.get(id); if (p) pmax = Math.max(pmax, Math.hypot(B.particles[i][0] - p[0], B.particles[i][1] - p[1]) * fps); });
  for (const id of prim) { const d = Math.hypot(B.handles[id][0] - A.handles[id][0], B.handles[id][1] - A.handles[id][1]) * fps; if (d < 200 * fps) hmax = Math.max(hmax, d); }
}
console.log(`fastest particle ${pmax.toFixed(0)} px/s, fastest primary (teleports excluded) ${hmax.toFixed(0)} px/s`);
