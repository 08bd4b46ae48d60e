// Probe: frames where a response handle has no entry in the trace's "references"
//   npx tsx tests/unseen/probes/probe-refs.ts SCENE BACKEND FPS
import { probeRun } from './probeScene';
const { trace, doc } = await probeRun();
const resp = doc.handles.filter((h) => h.kind === 'response').map((h) => h.id);
const missing = trace.frames.filter((f) => resp.some((id) => !f.references[id])).map((f) => f.frame);
console.log(`${missing.length} of ${trace.frames.length} frames miss a response's reference; first ${missing.slice(0, 8).join(', ')}; last ${missing.slice(-3).join(', ')}`);
const f = trace.frames[missing[0]];
if (f) console.log('frame', f.frame, 'references present for', Object.keys(f.references).join(' '));
