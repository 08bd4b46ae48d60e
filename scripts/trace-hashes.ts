/**
 * A hash per example and backend of everything a performance produces, frame by frame: the final
 * handle poses, every layer's deformed vertices, the particles with their ids and the guard's
 * resets (exact bits). For engine changes meant to leave the motion alone (speed, allocation):
 * run it before and after and compare the output.
 *   npx tsx scripts/trace-hashes.ts > before.txt   …change…   npx tsx scripts/trace-hashes.ts | diff before.txt -
 * (BENCH_SCENES=rain,octopus for some examples only.)
 */
import { createHash } from 'node:crypto';
import { BACKEND_NAMES, loadScenes } from '../bench/scenes';
import { timeScene } from '../bench/sceneRun';

const only = process.env.BENCH_SCENES?.split(',').filter(Boolean);
for (const scene of loadScenes().filter((s) => !only || only.includes(s.name))) {
  for (const backend of BACKEND_NAMES) {
    const h = createHash('sha256');
    await timeScene(scene.prepared, scene.script, backend, (sim) => {
      h.update(new Uint8Array(sim.final.buffer, sim.final.byteOffset, sim.final.byteLength));
      for (const layer of sim.character.layers) {
        const v = sim.layerVertices(layer.def.id);
        h.update(new Uint8Array(v.buffer, v.byteOffset, v.byteLength));
      }
      h.update(JSON.stringify([sim.particles(), sim.particleIds(), sim.resets()]));
    });
    console.log(`${scene.name} ${backend} ${h.digest('hex').slice(0, 16)}`);
  }
}
