/**
 * A small read-only hook on `window.__sm` for automated tests and performances (Playwright):
 * where things are on screen and what the simulation is doing, without reaching into React.
 */
import type { Stage } from '../render/stage';
import type { Player } from './player';
import type { LoadedCharacter } from '../io/loadCharacter';

interface Refs {
  stage: Stage | null;
  player: Player | null;
  loaded: LoadedCharacter | null;
}

export interface DebugHook {
  ready(): boolean;
  rendererName(): string | null;
  frame(): number;
  /** Final pose of a handle in character space. */
  handle(id: string): [number, number, number] | null;
  /** A handle's position in page (client) coordinates, for real pointer events. */
  handleClient(id: string): [number, number] | null;
  characterToClient(x: number, y: number): [number, number] | null;
  layerBounds(id: string): [number, number, number, number] | null;
  layerIds(): string[];
  timings(): LoadedCharacter['timings'] | null;
  pause(paused: boolean): void;
  step(n: number): void;
  /** Renders now and reads back the canvas pixel at client coordinates (RGBA). */
  pixelAt(clientX: number, clientY: number): [number, number, number, number] | null;
}

declare global {
  interface Window {
    __sm?: DebugHook;
  }
}

export function installDebugHook(get: () => Refs): void {
  const hook: DebugHook = {
    ready: () => !!get().player,
    rendererName: () => get().stage?.renderer.name ?? null,
    frame: () => get().player?.sim.frame ?? -1,
    handle: (id) => {
      const p = get().player;
      if (!p || !p.sim.character.handleIndex.has(id)) return null;
      return p.sim.handlePose(id);
    },
    handleClient: (id) => {
      const pose = hook.handle(id);
      return pose ? hook.characterToClient(pose[0], pose[1]) : null;
    },
    characterToClient: (x, y) => {
      const s = get().stage;
      if (!s) return null;
      const r = s.app.canvas.getBoundingClientRect();
      const [cx, cy] = s.toCanvas(x, y);
      return [r.left + cx, r.top + cy];
    },
    layerBounds: (id) => {
      const p = get().player;
      if (!p || !p.sim.character.layerIndex.has(id)) return null;
      const v = p.sim.layerVertices(id);
      let a = Infinity, b = Infinity, c = -Infinity, d = -Infinity;
      for (let i = 0; i < v.length; i += 2) {
        a = Math.min(a, v[i]); c = Math.max(c, v[i]);
        b = Math.min(b, v[i + 1]); d = Math.max(d, v[i + 1]);
      }
      return [a, b, c, d];
    },
    layerIds: () => get().player?.sim.character.doc.layers.map((l) => l.id) ?? [],
    timings: () => get().loaded?.timings ?? null,
    pause: (paused) => {
      const p = get().player;
      if (p) p.paused = paused;
    },
    step: (n) => {
      const p = get().player;
      for (let i = 0; i < n && p; i++) p.stepFrame();
    },
    pixelAt: (clientX, clientY) => {
      const s = get().stage;
      if (!s) return null;
      s.render();
      const canvas = s.app.canvas;
      const r = canvas.getBoundingClientRect();
      const res = s.renderer.resolution;
      const gl = (s.renderer as unknown as { gl?: WebGL2RenderingContext }).gl;
      if (!gl) return null;
      const px = Math.round((clientX - r.left) * res);
      const py = Math.round(canvas.height - (clientY - r.top) * res - 1);
      const out = new Uint8Array(4);
      gl.readPixels(px, py, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, out);
      return [out[0], out[1], out[2], out[3]];
    },
  };
  window.__sm = hook;
}
