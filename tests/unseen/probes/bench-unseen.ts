// The scene bench's rig-step timing (bench/sceneRun.ts) on the review scenes at 24 FPS:
//   npx tsx tests/unseen/probes/bench-unseen.ts      (wall and CPU medians / p95 per frame, ms; goal median <= 1, p95 <= 3)
import { cpus, loadavg } from 'node:os';
import { timeScene } from '../../../bench/sceneRun';
import { summarize, table } from '../../../bench/stats';
import { parseCharacterJson } from '../../../src/core/format/validate';
import { prepareFromDisk } from '../../../src/node/load';
import { parsePerformance } from '../../../src/core/sim/performance';
import { SCENES } from '../scenes';
const cpu = () => { const u = process.cpuUsage(); return (u.user + u.system) / 1000; };
console.log(`load average ${loadavg().map((v) => v.toFixed(1)).join(' ')} on ${cpus().length} CPUs`);
const rows: (string | number)[][] = [['scene', 'backend', 'sim median ms', 'sim p95 ms', 'cpu median ms', 'cpu p95 ms', 'goal (cpu)']];
for (const make of SCENES) {
  const s = make();
  if (s.name.endsWith('-dry')) continue;
  const prepared = prepareFromDisk(parseCharacterJson(JSON.stringify(s.doc)), process.cwd()).prepared;
  prepared.doc.simulation.fps = 24;
  const script = parsePerformance(s.script, prepared.doc);
  for (const backend of ['planck', 'box2d3'] as const) {
    const r = await timeScene(prepared, script, backend, undefined, Math.round(s.seconds * 24) + 1, cpu);
    const w = summarize(r.sim), c = summarize(r.simCpu);
    rows.push([s.name, backend, w.median, w.p95, c.median, c.p95, c.median <= 1 && c.p95 <= 3 ? 'met' : 'MISSED']);
  }
}
console.log(table(rows));
console.log(`load average ${loadavg().map((v) => v.toFixed(1)).join(' ')}`);
