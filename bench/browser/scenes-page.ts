/**
 * The browser half of `npm run bench -- scenes-browser`: receives one prepared scene at a time
 * from Node (bench/scenes-browser.ts), runs its performance on one backend in this page, times
 * the rig step, the deformation and the stage's render (Pixi WebGL, layers drawn with a white
 * texture), and returns the samples with the page's heap sizes (so a leak across scenes shows).
 */
import { assembleCharacter, type LayerGeometry } from '../../src/core/sim/prepare';
import type { CharacterDocument } from '../../src/core/format/types';
import type { PerformanceScript } from '../../src/core/sim/performance';
import type { BackendName } from '../../src/core/physics/types';
import type { Simulation } from '../../src/core/sim/simulation';
import { loadBox2D3 } from '../../src/core/physics/box2d3';
import { Stage } from '../../src/render/stage';
import { timeScene, type SceneSamples } from '../sceneRun';
import { decode } from './transfer';
import { summarize } from '../stats';

interface Job {
  name: string;
  doc: CharacterDocument;
  geometries: Map<string, LayerGeometry>;
  script: PerformanceScript;
}

export interface PageInfo {
  crossOriginIsolated: boolean;
  /** Smallest step of performance.now() seen, ms (5 µs cross-origin isolated in Chromium, else 100 µs). */
  timerResolutionMs: number;
  /** The Box2D v3 build the page loads: SIMD + threads needs cross-origin isolation. */
  box2d3Build: 'deluxe' | 'compat';
  userAgent: string;
}

export interface PageResult {
  name: string;
  backend: BackendName;
  samples: SceneSamples;
  /** Bytes malloc'd in the Box2D WASM heap after the run (the world is destroyed by then). */
  wasmAllocated: number;
  /** JS heap in use after the run (Chromium's performance.memory), or -1. */
  jsHeapUsed: number;
  /** Wall time of the whole run in the page (setup, frames, teardown), ms. */
  runMs: number;
  /**
   * Bytes of JS heap the rig step allocates per frame (median and mean over the frames without a
   * garbage collection), from a second, undrawn run with the page's heap size as the step's
   * "clock" (Chromium's performance.memory, precise with --enable-precise-memory-info); -1 when
   * the page has no performance.memory.
   */
  alloc: { median: number; mean: number };
}

declare global {
  interface Window {
    sceneBench: (payload: unknown, backend: BackendName) => Promise<PageResult>;
    sceneBenchInfo: () => PageInfo;
    sceneBenchReady: boolean;
    /** What the running scene is doing ("setup", "frame 12", ...), read by Node when it overruns. */
    sceneBenchProgress: string;
  }
}

const stage = await Stage.create(document.getElementById('stage')!);
// The character only, as the performer's stage shows it, unless the page is opened with
// ?overlays (BENCH_OVERLAYS=1): the editor's overlays (handles, springs, collision quads) are Pixi
// Graphics rebuilt every frame, and with them the run stalled inside Pixi's graphics batching
// (GraphicsContextSystem) on snowman/box2d3 after ghost.
if (!new URLSearchParams(location.search).has('overlays')) stage.overlays = { handles: false, springs: false, references: false, collision: false, particles: true, mesh: false };
const box2d = await loadBox2D3();
const out = document.getElementById('out')!;

function timerResolution(): number {
  let best = Infinity;
  for (let i = 0; i < 200; i++) {
    const t0 = performance.now();
    let t1 = t0;
    while (t1 === t0) t1 = performance.now();
    best = Math.min(best, t1 - t0);
  }
  return best;
}

window.sceneBenchInfo = () => {
  const simd = WebAssembly.validate(new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11]));
  return { crossOriginIsolated: globalThis.crossOriginIsolated === true, timerResolutionMs: timerResolution(), box2d3Build: simd && globalThis.crossOriginIsolated ? 'deluxe' : 'compat', userAgent: navigator.userAgent };
};

const memoryInfo = () => (performance as unknown as { memory?: { usedJSHeapSize: number } }).memory;

/**
 * What the rig step allocates per frame in this page, as the Node bench measures it: the heap's
 * size before and after each step (less what reading it costs, measured alongside); frames whose
 * heap shrank (a collection ran) are left out.
 */
async function allocations(job: Job, backend: BackendName): Promise<{ median: number; mean: number }> {
  if (!memoryInfo()) return { median: -1, mean: -1 };
  const heap = () => memoryInfo()!.usedJSHeapSize;
  const probe: number[] = [];
  for (let i = 0; i < 64; i++) {
    const a = heap();
    probe.push(heap() - a);
  }
  const overhead = summarize(probe.filter((x) => x >= 0)).median;
  const prepared = assembleCharacter(structuredClone(job.doc), job.geometries);
  const r = await timeScene(prepared, job.script, backend, undefined, undefined, heap);
  const bytes = r.simCpu.filter((x) => x >= 0).map((x) => Math.max(0, x - overhead));
  return { median: summarize(bytes).median, mean: bytes.reduce((a, b) => a + b, 0) / Math.max(1, bytes.length) };
}

window.sceneBench = async (payload, backend) => {
  const t0 = performance.now();
  const job = decode(payload) as Job;
  const prepared = assembleCharacter(structuredClone(job.doc), job.geometries);
  let frame = 0;
  const draw = (sim: Simulation) => {
    window.sceneBenchProgress = `${job.name} ${backend}: render after frame ${++frame}`;
    if (stage.simulation !== sim) stage.setCharacter(sim, new Map());
    stage.render();
    window.sceneBenchProgress = `${job.name} ${backend}: frame ${frame + 1}`;
  };
  window.sceneBenchProgress = `${job.name} ${backend}: setup (rigs and world)`;
  out.textContent = `${job.name} ${backend} running`;
  const samples = await timeScene(prepared, job.script, backend, draw);
  window.sceneBenchProgress = `${job.name} ${backend}: done`;
  out.textContent = `${job.name} ${backend} done`;
  const runMs = performance.now() - t0;
  window.sceneBenchProgress = `${job.name} ${backend}: allocation run`;
  const alloc = await allocations(job, backend);
  window.sceneBenchProgress = `${job.name} ${backend}: done`;
  return { name: job.name, backend, samples, wasmAllocated: box2d.GetMemoryStats().allocatedSpace, jsHeapUsed: memoryInfo()?.usedJSHeapSize ?? -1, runMs, alloc };
};
window.sceneBenchProgress = 'idle';
window.sceneBenchReady = true;
out.textContent = 'ready';
