// Probe: frames with guard resets (npx tsx tests/unseen/probes/probe-resets.ts SCENE BACKEND FPS)
import { probeRun } from './probeScene';
import { teleportFrames } from '../measure';
const { scene, trace, doc, fps, rest } = await probeRun();
console.log('teleports', teleportFrames(trace, doc), 'resets', trace.frames.filter((f) => f.resets).map((f) => [f.frame, f.resets]));
