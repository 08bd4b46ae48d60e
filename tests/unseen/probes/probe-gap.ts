// Probe: a particle's distance to each ring's polygon around a frame (is it pinched between the rings?)
//   npx tsx tests/unseen/probes/probe-gap.ts SCENE BACKEND FPS PARTICLE F0 F1
import { probeRun } from './probeScene';
const { scene, trace, doc, fps, rest } = await probeRun();
const [pid, f0, f1] = rest;
const rings = doc.rigs.filter((r) => r.type === 'collision');
const segDist = (p: number[], a: number[], b: number[]) => {
  const ex = b[0] - a[0], ey = b[1] - a[1], u = Math.max(0, Math.min(1, ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / (ex * ex + ey * ey)));
  return Math.hypot(p[0] - a[0] - u * ex, p[1] - a[1] - u * ey);
};
for (let f = Number(f0); f <= Number(f1); f++) {
  const F = trace.frames[f];
  const i = F.particleIds?.indexOf(Number(pid)) ?? -1;
  if (i < 0) { console.log(`f${f} -`); continue; }
  const p = F.particles[i];
  const parts = rings.map((r) => {
    const h = r.handles.map((id) => F.handles[id]);
    let best = Infinity;
    for (let k = 0; k < h.length; k++) best = Math.min(best, segDist(p, h[k], h[(k + 1) % h.length]));
    // ring-to-ring closest distance
    return `${r.id}: ${best.toFixed(1)} px`;
  });
  let gap = Infinity;
  if (rings.length === 2) for (const x of rings[0].handles) for (const y of rings[1].handles) gap = Math.min(gap, Math.hypot(F.handles[x][0] - F.handles[y][0], F.handles[x][1] - F.handles[y][1]));
  console.log(`f${f} p=(${p[0].toFixed(1)},${p[1].toFixed(1)}) ${parts.join(' ')} closest handles of the two rings ${gap.toFixed(1)} px`);
}
