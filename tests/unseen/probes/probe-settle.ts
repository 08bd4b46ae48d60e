// Probe: per-frame worst distance from reference and speed of a rig's responses after a teleport
//   npx tsx tests/unseen/probes/probe-settle.ts SCENE BACKEND FPS RIG[,RIG] [every]
import { probeRun } from './probeScene';
import { teleportFrames } from '../measure';
const { scene, trace, doc, fps, rest } = await probeRun();
const [rigs, every] = rest;
const ids = doc.rigs.filter((r) => rigs.split(',').includes(r.id)).flatMap((r) => r.handles);
const tele = teleportFrames(trace, doc);
console.log('teleports', tele);
for (let f = tele[0] - 2; f < trace.frames.length; f += Number(every ?? 1)) {
  const F = trace.frames[f], G = trace.frames[f - 1];
  let off = 0, sp = 0, who = '';
  for (const id of ids) {
    const o = Math.hypot(F.handles[id][0] - F.references[id][0], F.handles[id][1] - F.references[id][1]);
    if (o > off) { off = o; who = id; }
    sp = Math.max(sp, Math.hypot(F.handles[id][0] - G.handles[id][0], F.handles[id][1] - G.handles[id][1]) * fps);
  }
  console.log(`f${f} t+${((f - tele[0]) / fps).toFixed(2)}s offset ${off.toFixed(1)} (${who}) speed ${sp.toFixed(0)} px/s particles ${F.particles.length}`);
}
