/**
 * Review table: every scene x backend x FPS through the simulate code path, measured.
 *   npx tsx tests/unseen/probes/table.ts [scene ...]     (prints a Markdown table; writes unseen-out/out/results.json)
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { SCENES } from '../scenes';
import { BACKENDS, RATES, runScene } from '../run';
import { jumpRule, nonFinite, particlesThrough, rateDifference, resetFrames, sagDrop, settling, teleportFrames } from '../measure';
import type { Trace } from '../../../src/core/sim/trace';

const wanted = process.argv.slice(2);
const rows: Record<string, unknown>[] = [];
const f1 = (v: number) => (Number.isFinite(v) ? v.toFixed(1) : String(v));
console.log('| scene | backend | fps | resets | NaN | through (tele frames) | inside | contacts | settle s | jump excess px (max step) | sag drop px | 120v24 |');
console.log('|---|---|---|---|---|---|---|---|---|---|---|---|');
for (const make of SCENES) {
  const scene = make();
  if (wanted.length && !wanted.includes(scene.name)) continue;
  for (const backend of BACKENDS) {
    const traces = new Map<number, Trace>();
    for (const fps of RATES) {
      const t0 = Date.now();
      const { trace, doc } = await runScene(scene, backend, fps);
      traces.set(fps, trace);
      const tele = teleportFrames(trace, doc);
      const through: string[] = [], inside: string[] = [];
      let contacts = 0;
      for (const rig of scene.checks.barriers ?? []) {
        const a = particlesThrough(trace, doc, rig, (f) => tele.includes(f));
        const all = particlesThrough(trace, doc, rig);
        through.push(`${a.through.length} (${all.through.length - a.through.length})`);
        inside.push(String(a.inside.length));
        contacts += a.contacts;
      }
      const settle = scene.checks.settle ? settling(trace, doc, scene.checks.settle).seconds.map(f1).join('/') : '';
      const jump = jumpRule(trace, doc);
      const sag = (scene.checks.sag ?? []).map(([o, t]) => f1(sagDrop(trace, o, t))).join('/');
      let cmp = '';
      if (fps === 120 && scene.checks.compare) {
        const r = rateDifference(traces.get(24)!, trace, doc, scene.script.tracks[0].handle);
        cmp = `${(100 * r.ratio).toFixed(1)}% (${r.diff.toFixed(1)}/${r.offset.toFixed(1)} px, t=${(r.frame / 24).toFixed(2)} s)`;
      }
      const row = { scene: scene.name, backend, fps, resets: resetFrames(trace), nan: nonFinite(trace), through, inside, contacts, settle, jump, sag, cmp, ms: Date.now() - t0 };
      rows.push(row);
      console.log(`| ${scene.name} | ${backend} | ${fps} | ${row.resets.length} | ${row.nan} | ${through.join(', ')} | ${inside.join(', ')} | ${contacts} | ${settle} | ${f1(jump.excess)} (${f1(jump.maxStep)}) | ${sag} | ${cmp} |`);
    }
  }
}
mkdirSync('unseen-out/out', { recursive: true });
writeFileSync('unseen-out/out/results.json', JSON.stringify(rows, null, 1));
