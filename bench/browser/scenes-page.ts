/**
 * The browser half of `npm run bench -- scenes-browser`: receives prepared scenes from Node
 * (bench/scenes-browser.ts), runs each performance on both backends in this page, times the rig
 * step, the deformation and the stage's render (Pixi WebGL, layers drawn with a white texture),
 * and returns the samples.
 */
import { assembleCharacter, type LayerGeometry } from '../../src/core/sim/prepare';
import type { CharacterDocument } from '../../src/core/format/types';
import type { PerformanceScript } from '../../src/core/sim/performance';
import type { BackendName } from '../../src/core/physics/types';
import type { Simulation } from '../../src/core/sim/simulation';
import { Stage } from '../../src/render/stage';
import { timeScene, type SceneSamples } from '../sceneRun';
import { decode } from './transfer';

interface Job {
  name: string;
  doc: CharacterDocument;
  geometries: Map<string, LayerGeometry>;
  script: PerformanceScript;
}

declare global {
  interface Window {
    sceneBench: (payload: unknown, backends: BackendName[]) => Promise<{ name: string; backend: BackendName; samples: SceneSamples }[]>;
    sceneBenchReady: boolean;
  }
}

const stage = await Stage.create(document.getElementById('stage')!);

window.sceneBench = async (payload, backends) => {
  const jobs = decode(payload) as Job[];
  const out = [];
  for (const job of jobs) {
    for (const backend of backends) {
      const prepared = assembleCharacter(structuredClone(job.doc), job.geometries);
      const draw = (sim: Simulation) => {
        if (stage.simulation !== sim) stage.setCharacter(sim, new Map());
        stage.render();
      };
      out.push({ name: job.name, backend, samples: await timeScene(prepared, job.script, backend, draw) });
      document.getElementById('out')!.textContent = `${job.name} ${backend} done`;
      console.log(`${job.name} ${backend} done`);
    }
  }
  return out;
};
window.sceneBenchReady = true;
console.log('scene bench page ready');
document.getElementById('out')!.textContent = 'ready';
