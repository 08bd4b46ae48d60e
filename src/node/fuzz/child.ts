/**
 * A fuzz worker process (runner.ts forks it): reads the examples once, then runs the cases it is
 * sent, one at a time, and answers each with its outcome. Geometry is cached across cases.
 */
import { loadExamples } from './examples';
import { makeCase } from './mutate';
import { runCase } from './run';
import type { LayerGeometry } from '../../core/sim/prepare';
import type { AlphaMask } from '../../core/geometry/types';

const examples = loadExamples();
const cache = new Map<string, LayerGeometry>();
const masks = new Map<string, AlphaMask>();
const MAX_CACHED = 400;

process.on('message', (msg: { seed: number; index: number; frames: number; prepareSeconds: number }) => {
  void (async () => {
    const c = makeCase(examples, msg.seed, msg.index);
    const result = await runCase(c, { frames: msg.frames, cache, masks, prepareSeconds: msg.prepareSeconds });
    if (cache.size > MAX_CACHED) cache.clear();
    if (masks.size > MAX_CACHED) masks.clear();
    process.send!({ index: msg.index, ...result });
  })();
});
process.send!({ ready: true });
