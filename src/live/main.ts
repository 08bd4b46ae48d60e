/**
 * live.html: the stage alone, driven from the editor window over a BroadcastChannel
 * (docs/live-output.md). Query: ?size=WxH (a canvas of exactly that size; default: the window)
 * &bg=transparent|green|blue|magenta|#rrggbb (default transparent) &hud (latency on screen).
 * `window.__live` tells tests how many frames arrived and the latency: from the editor drawing a
 * frame to this page having drawn it, in milliseconds.
 */
import { Texture } from 'pixi.js';
import { Stage } from '../render/stage';
import type { StageSource } from '../render/stage';
import { textureFromBytes } from '../host/loadCharacter';
import { LIVE_CHANNEL, layerOffsets, parseLiveOptions, wallNow, type LiveCharacter, type LiveFrame, type LiveMessage } from './protocol';
import { LatencyStats } from './latency';

export interface LiveHook {
  ready(): boolean;
  frames(): number;
  latency(): { median: number; p95: number; max: number; n: number };
  /** Starts the latency window afresh. */
  resetLatency(): void;
  /** Canvas pixel (RGBA) at page coordinates, read back after drawing. */
  pixelAt(x: number, y: number): [number, number, number, number] | null;
  /** Page coordinates of a character-space point. */
  characterToClient(x: number, y: number): [number, number] | null;
  error(): string | null;
}

declare global {
  interface Window {
    __live?: LiveHook;
  }
}

const host = document.getElementById('stage')!;
const status = document.getElementById('status')!;
const stats = new LatencyStats(600);
let stage: Stage | null = null;
let character: { version: number; mirror: Mirror } | null = null;
let frames = 0;
let error: string | null = null;
let hud = false;

/**
 * What the stage reads from a Simulation (StageSource), filled from the editor's messages instead
 * of physics: the layers' meshes, their vertices and the particles. No handles or rigs (overlays
 * are off), so no secondary motion and no final poses.
 */
class Mirror implements StageSource {
  readonly vertices: Float64Array;
  private readonly offsets: number[];
  private readonly index = new Map<string, number>();
  particleList: [number, number][] = [];
  frame = 0;
  readonly character: StageSource['character'];

  constructor(msg: LiveCharacter) {
    const { offsets, total } = layerOffsets(msg.layers);
    this.offsets = offsets;
    this.vertices = new Float64Array(total);
    msg.layers.forEach((l, i) => {
      this.vertices.set(l.rest, offsets[i]);
      this.index.set(l.id, i);
    });
    const defs = new Map(msg.doc.layers.map((d) => [d.id, d]));
    // The output shows the character alone: the document's backdrop colour is left out.
    const doc = { ...msg.doc, background: undefined };
    this.character = {
      doc,
      layers: msg.layers.map((l) => ({ def: defs.get(l.id)!, geometry: { mesh: { vertices: Float64Array.from(l.rest), triangles: l.triangles }, uv: l.uv } })),
      handleIndex: new Map(),
    };
  }

  layerVertices(id: string): Float64Array {
    const i = this.index.get(id)!;
    return this.vertices.subarray(this.offsets[i], this.offsets[i + 1] ?? this.vertices.length);
  }

  particles(): [number, number][] {
    return this.particleList;
  }

  /** Ids parallel to particles(): the editor sends positions only, so each frame's are new. */
  particleIds(): number[] {
    return this.particleList.map((_, i) => i);
  }

  references(): Record<string, [number, number]> {
    return {};
  }

  get revision(): number {
    return this.frame;
  }

  readonly final = new Float64Array(0);
  readonly secondaryMotion = null;

  apply(f: LiveFrame): boolean {
    if (f.vertices.length !== this.vertices.length) return false;
    this.vertices.set(f.vertices);
    const ps: [number, number][] = [];
    for (let i = 0; i + 1 < f.particles.length; i += 2) if (Number.isFinite(f.particles[i]) && Number.isFinite(f.particles[i + 1])) ps.push([f.particles[i], f.particles[i + 1]]);
    this.particleList = ps;
    this.frame = f.frame;
    return true;
  }
}

const channel = new BroadcastChannel(LIVE_CHANNEL);
const hello = () => channel.postMessage({ type: 'hello', needCharacter: !character } satisfies LiveMessage);

async function onCharacter(msg: LiveCharacter): Promise<void> {
  if (!stage) return;
  const textures = new Map<string, Texture>();
  for (const l of msg.layers) textures.set(l.id, l.image ? await textureFromBytes(l.image, `layer "${l.id}"`) : Texture.WHITE);
  const mirror = new Mirror(msg);
  stage.setCharacter(mirror, textures);
  stage.fit();
  character = { version: msg.version, mirror };
  stage.render();
  status.textContent = hud ? `live: ${msg.doc.name}` : '';
}

function onFrame(f: LiveFrame): void {
  if (!stage || !character) return;
  if (f.version !== character.version) {
    character = null;
    hello();
    return;
  }
  if (!character.mirror.apply(f)) return;
  stage.render();
  frames++;
  stats.add(wallNow() - f.sent);
  if (hud && frames % 30 === 0) {
    const s = stats.summary();
    status.textContent = `frame ${f.frame} · latency median ${s.median.toFixed(2)} ms · p95 ${s.p95.toFixed(2)} ms`;
  }
}

async function main(): Promise<void> {
  const opts = parseLiveOptions(location.search);
  hud = opts.hud;
  document.body.style.background = opts.background ?? 'transparent';
  if (opts.size) {
    host.classList.add('sized');
    host.style.width = `${opts.size[0]}px`;
    host.style.height = `${opts.size[1]}px`;
  }
  stage = await Stage.create(host, { preserveDrawingBuffer: true });
  stage.overlays = { handles: false, springs: false, references: false, collision: false, particles: true, mesh: false };
  stage.app.canvas.setAttribute('aria-label', 'Live output');
  new ResizeObserver(() => {
    stage?.app.resize();
    stage?.fit();
    stage?.render();
  }).observe(host);
  status.textContent = 'Waiting for the editor… (open this page from the editor’s Live output button)';
  channel.onmessage = (e: MessageEvent<LiveMessage>) => {
    const m = e.data;
    if (m.type === 'character') void onCharacter(m).catch((err: Error) => fail(err.message));
    else if (m.type === 'frame') onFrame(m);
    else if (m.type === 'bye') status.textContent = 'The editor closed; showing its last frame.';
  };
  hello();
  setInterval(hello, 1000);
}

function fail(message: string): void {
  error = message;
  status.textContent = `Live output: ${message}`;
}

window.__live = {
  ready: () => !!character,
  frames: () => frames,
  latency: () => stats.summary(),
  resetLatency: () => stats.clear(),
  error: () => error,
  characterToClient: (x, y) => {
    if (!stage) return null;
    const r = stage.app.canvas.getBoundingClientRect();
    const [cx, cy] = stage.toCanvas(x, y);
    return [r.left + cx, r.top + cy];
  },
  pixelAt: (x, y) => {
    if (!stage) return null;
    stage.render();
    const gl = (stage.renderer as unknown as { gl?: WebGL2RenderingContext }).gl;
    if (!gl) return null;
    const r = stage.app.canvas.getBoundingClientRect();
    const res = stage.renderer.resolution;
    const out = new Uint8Array(4);
    gl.readPixels(Math.round((x - r.left) * res), Math.round(stage.app.canvas.height - (y - r.top) * res - 1), 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, out);
    return [out[0], out[1], out[2], out[3]];
  },
};

main().catch((e: Error) => fail(e.message));
