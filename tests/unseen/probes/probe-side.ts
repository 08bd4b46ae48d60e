// Probe: a particle's signed distance to each segment of a rig over frames (y down; + is one side)
//   npx tsx tests/unseen/probes/probe-side.ts SCENE BACKEND FPS RIG PARTICLE F0 F1
import { probeRun } from './probeScene';
const { scene, trace, doc, fps, rest } = await probeRun();
const [rig, pid, f0, f1] = rest;
const h = doc.rigs.find((r) => r.id === rig)!.handles;
for (let f = Number(f0); f <= Number(f1); f++) {
  const F = trace.frames[f];
  const i = F.particleIds?.indexOf(Number(pid)) ?? -1;
  if (i < 0) { console.log(`f${f} -`); continue; }
  const p = F.particles[i];
  const near: string[] = [];
  for (let k = 0; k + 1 < h.length; k++) {
    const a = F.handles[h[k]], b = F.handles[h[k + 1]];
    const ex = b[0] - a[0], ey = b[1] - a[1], L = Math.hypot(ex, ey);
    const u = ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / (L * L);
    const sd = (ex * (p[1] - a[1]) - ey * (p[0] - a[0])) / L;
    if (u > -0.3 && u < 1.3 && Math.abs(sd) < 30) near.push(`${h[k]}-${h[k + 1]} u=${u.toFixed(2)} d=${sd.toFixed(1)}`);
  }
  console.log(`f${f} p=(${p[0].toFixed(1)},${p[1].toFixed(1)}) ${near.join(' | ')}`);
}
