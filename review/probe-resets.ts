// Probe: frames with guard resets (npx tsx review/probe-resets.ts SCENE BACKEND FPS)
import { probeRun } from './probeScene';
import { teleportFrames } from '../tests/unseen/measure';
const { scene, trace, doc, fps, rest } = await probeRun();
console.log('teleports', teleportFrames(trace, doc), 'resets', trace.frames.filter((f) => f.resets).map((f) => [f.frame, f.resets]));
