/**
 * A small hook on `window.__sm` for automated tests and performances (Playwright): where things
 * are on screen, what the simulation is doing, and what the editor holds, without reaching into
 * React. Read-only except for pause/step (transport) — edits go through the real UI.
 */
import type { LoadedCharacter } from '../host/loadCharacter';
import type { Stage } from '../render/stage';
import type { Player } from './player';
import type { CharacterDocument } from '../core/format/types';
import { createRuntime, type AppRuntime } from './runtime';
import { useEditor } from '../editor/store';
import { editorWarnings, type EditorWarning } from '../editor/warnings';
import { flushSaves } from '../host/projects';

export interface DebugHook {
  /** A character is running and reflects the newest document. */
  ready(): boolean;
  rendererName(): string | null;
  frame(): number;
  /** Final pose of a handle in character space. */
  handle(id: string): [number, number, number] | null;
  /** A handle's position in page (client) coordinates, for real pointer events (where it is drawn). */
  handleClient(id: string): [number, number] | null;
  characterToClient(x: number, y: number): [number, number] | null;
  layerBounds(id: string): [number, number, number, number] | null;
  layerIds(): string[];
  timings(): LoadedCharacter['timings'] | null;
  pause(paused: boolean): void;
  step(n: number): void;
  /** Renders now and reads back the canvas pixel at client coordinates (RGBA). */
  pixelAt(clientX: number, clientY: number): [number, number, number, number] | null;
  // Editor
  doc(): CharacterDocument | null;
  /** The document the running character reflects (rigs that cannot run left out). */
  runningDoc(): CharacterDocument | null;
  projectId(): string | null;
  mode(): 'rig' | 'perform';
  selection(): { handles: string[]; layer: string | null; rig: string | null; group: string | null };
  warnings(): EditorWarning[];
  /** Rig-warning markers the stage draws (character space). */
  warningMarkers(): ([number, number] | null)[];
  /** Resolves when every autosave in flight is written. */
  saved(): Promise<void>;
  /** Resolves when the running character reflects the newest document. */
  settled(): Promise<void>;
  /** Rebuilds of the running character so far (params, rigs, character). */
  version(): number;
  /** Control handles the performer holds now and where (character space). */
  held(): { id: string; x: number; y: number }[];
  /** A response handle's reference point (where its rigs pull it), character space. */
  reference(id: string): [number, number] | null;
  /** Follow/rest parameters the running rig system uses for a rig (to check live updates). */
  runningRigParams(id: string): Record<string, unknown> | null;
}

declare global {
  interface Window {
    __sm?: DebugHook;
  }
}

/** What a page without the editor (the render page) hands the hook. */
export interface DebugRefs {
  stage: Stage | null;
  player: Player | null;
  loaded: LoadedCharacter | null;
}

/** The render page passes `get`; the editor passes its runtime. */
export function installDebugHook(get?: () => DebugRefs, runtime: AppRuntime = createRuntime()): void {
  const stageOf = () => (get ? get().stage : runtime.stage);
  const playerOf = () => (get ? get().player : (runtime.session?.player ?? null));
  const sim = () => playerOf()?.sim ?? null;
  const hook: DebugHook = {
    ready: () => (get ? !!get().player : !!runtime.session?.player && runtime.session.idle && !!useEditor.getState().doc),
    rendererName: () => stageOf()?.renderer.name ?? null,
    frame: () => sim()?.frame ?? -1,
    handle: (id) => {
      const s = sim();
      if (!s || !s.character.handleIndex.has(id)) return null;
      return s.handlePose(id);
    },
    handleClient: (id) => {
      const st = stageOf();
      const p = get ? hook.handle(id) : st?.handlePosition(id);
      return p ? hook.characterToClient(p[0], p[1]) : null;
    },
    characterToClient: (x, y) => {
      const s = stageOf();
      if (!s) return null;
      const r = s.app.canvas.getBoundingClientRect();
      const [cx, cy] = s.toCanvas(x, y);
      return [r.left + cx, r.top + cy];
    },
    layerBounds: (id) => {
      const s = sim();
      if (!s || !s.character.layerIndex.has(id)) return null;
      const v = s.layerVertices(id);
      let a = Infinity, b = Infinity, c = -Infinity, d = -Infinity;
      for (let i = 0; i < v.length; i += 2) {
        a = Math.min(a, v[i]); c = Math.max(c, v[i]);
        b = Math.min(b, v[i + 1]); d = Math.max(d, v[i + 1]);
      }
      return [a, b, c, d];
    },
    layerIds: () => sim()?.character.doc.layers.map((l) => l.id) ?? [],
    timings: () => (get ? (get().loaded?.timings ?? null) : runtime.session ? { ...runtime.session.timings } : null),
    pause: (paused) => {
      const p = playerOf();
      if (p) p.paused = paused;
    },
    step: (n) => {
      const p = playerOf();
      for (let i = 0; i < n && p; i++) p.stepFrame();
    },
    pixelAt: (clientX, clientY) => {
      const s = stageOf();
      if (!s) return null;
      s.render();
      const canvas = s.app.canvas;
      const r = canvas.getBoundingClientRect();
      const res = s.renderer.resolution;
      const gl = 'gl' in s.renderer ? s.renderer.gl : null;
      if (!gl) return null;
      const px = Math.round((clientX - r.left) * res);
      const py = Math.round(canvas.height - (clientY - r.top) * res - 1);
      const out = new Uint8Array(4);
      gl.readPixels(px, py, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, out);
      return [out[0], out[1], out[2], out[3]];
    },
    doc: () => useEditor.getState().doc,
    runningDoc: () => runtime.session?.current ?? null,
    projectId: () => useEditor.getState().projectId,
    mode: () => useEditor.getState().mode,
    selection: () => {
      const s = useEditor.getState().selection;
      return { handles: [...s.handles], layer: s.layer, rig: s.rig, group: s.group };
    },
    warnings: () => {
      const d = useEditor.getState().doc;
      return d ? editorWarnings(d) : [];
    },
    warningMarkers: () => runtime.stage?.editor.warnings.map((w) => w.at) ?? [],
    saved: () => flushSaves(),
    settled: async () => {
      await runtime.session?.settle();
    },
    version: () => runtime.session?.status.version ?? 0,
    held: () => sim()?.heldControls() ?? [],
    reference: (id) => sim()?.references()[id] ?? null,
    runningRigParams: (id) => {
      const params = sim()?.secondaryMotion?.describe?.().rigs.find((r) => r.id === id)?.params;
      return params ? { ...params } : null;
    },
  };
  window.__sm = hook;
}
