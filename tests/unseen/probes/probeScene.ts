// Shared by the probes: argv = SCENE BACKEND FPS ...rest; runs the scene through the simulate path.
import { SCENES } from '../scenes';
import { runScene, type Backend, type Fps } from '../run';

export async function probeRun() {
  const [name, backend, fps, ...rest] = process.argv.slice(2);
  const scene = SCENES.map((s) => s()).find((s) => s.name === name);
  if (!scene) throw new Error(`no scene ${name}; scenes: ${SCENES.map((s) => s().name).join(', ')}`);
  const { trace, doc } = await runScene(scene, backend as Backend, Number(fps) as Fps);
  return { scene, trace, doc, fps: Number(fps), rest };
}
