// Probe: the particles counted through / inside a barrier, with where and when
//   npx tsx tests/unseen/probes/probe-through.ts SCENE BACKEND FPS
import { probeRun } from './probeScene';
import { particlesThrough, teleportFrames } from '../measure';
const { scene, trace, doc, fps, rest } = await probeRun();
console.log('teleport frames', teleportFrames(trace, doc));
for (const rig of scene.checks.barriers ?? []) {
  const r = particlesThrough(trace, doc, rig);
  console.log(rig, 'through', r.through, 'inside', r.inside, 'events [id, frame]', JSON.stringify(r.events));
  if (process.argv[5] !== 'detail') continue;
  const handles = doc.rigs.find((x) => x.id === rig)!.handles;
  for (const id of new Set([...r.through, ...r.inside])) {
    const frames = trace.frames.filter((f) => f.particleIds?.includes(id));
    console.log(` particle ${id}: frames ${frames[0].frame}-${frames[frames.length - 1].frame}`);
    for (const f of frames.slice(0, 400)) {
      const p = f.particles[f.particleIds!.indexOf(id)];
      const c = handles.map((h) => f.handles[h]);
      const cx = c.reduce((s, q) => s + q[0], 0) / c.length, cy = c.reduce((s, q) => s + q[1], 0) / c.length;
      const near = handles.map((h) => [h, Math.hypot(f.handles[h][0] - p[0], f.handles[h][1] - p[1])] as const).sort((a, b) => a[1] - b[1])[0];
      if (Math.hypot(p[0] - cx, p[1] - cy) < 120) console.log(`  f${f.frame} p=(${p[0].toFixed(1)},${p[1].toFixed(1)}) rig centre (${cx.toFixed(1)},${cy.toFixed(1)}) dist to centre ${Math.hypot(p[0] - cx, p[1] - cy).toFixed(1)} nearest ${near[0]} ${near[1].toFixed(1)}`);
    }
  }
}
