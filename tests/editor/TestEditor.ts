/**
 * A headless editor for tests, in the spirit of tldraw's TestEditor: the real store, tools and
 * keymap, fed plain input events, on a stage that maps character space to canvas pixels by a
 * scale and an offset (like the Pixi stage's fit). Layers hit-test by their image rectangles
 * (the stage's fallback before meshes exist) or by a mesh given with `mesh`.
 *
 *   editor.setTool('follow').pointerDown(50, 40, { shift: true }).pointerUp().expectToBeIn('rig.idle')
 *   editor.keyDown('z', { ctrl: true })
 *
 * App actions (pause, overlays, dialogs) are recorded in `appActions`; `dialogOpen` makes
 * close-dialogs apply, as the app's does when one is open.
 */
import { afterEach, expect } from 'vitest';
import { changes, covers } from '../../src/editor/changes';
import type { CharacterDocument, LayerDef } from '../../src/core/format/types';
import * as C from '../../src/editor/commands';
import { createEditorStore, type Tool } from '../../src/editor/store';
import { Tools, type ToolPreview, type ToolView } from '../../src/editor/tools';
import { KEYMAP, dispatchKey, editorActions, type KeyBinding } from '../../src/editor/keymap';
import type { KeyInput, Modifiers, PointerInput } from '../../src/editor/input';

type Mesh = { vertices: ArrayLike<number>; triangles: ArrayLike<number> };

export interface TestEditorOptions {
  /** Canvas px per character px (default 2) and the character origin on the canvas (default [10, 20]). */
  scale?: number;
  offset?: [number, number];
  /** Image sizes by layer id (default: each layer's image is 100 × 100). */
  sizes?: Record<string, [number, number]>;
}

/** Two layers: a 200×100 body at (0,0) and a 60×60 tail at (150,20) parented to it. */
export function twoLayerDoc(): CharacterDocument {
  const layers: LayerDef[] = [
    { id: 'body', image: 'body.png', x: 0, y: 0, parent: null, order: 0 },
    { id: 'tail', image: 'tail.png', x: 150, y: 20, parent: 'body', order: 1 },
  ];
  return C.emptyDocument('Test', [300, 200], layers);
}

export const TWO_LAYER_SIZES: Record<string, [number, number]> = { body: [200, 100], tail: [60, 60] };

/** Every TestEditor of the running test; after each test, their edits' declared kinds are checked. */
const live: TestEditor[] = [];
afterEach(() => {
  const editors = live.splice(0);
  for (const e of editors) e.expectKindsDeclaredRight();
});

export class TestEditor {
  readonly store = createEditorStore();
  readonly tools: Tools;
  readonly keymap: readonly KeyBinding[] = KEYMAP;
  preview: ToolPreview = { dragging: null, marquee: null, arrow: null };
  /** App actions the keymap ran, in order ('pause', 'overlay:2', …). */
  readonly appActions: string[] = [];
  /** Whether the last keyDown's binding asked to stop the browser's default. */
  lastPrevented = false;
  dialogOpen = false;
  questionOpen = false;
  private readonly meshes = new Map<string, Mesh>();
  private readonly scale: number;
  private readonly offset: [number, number];
  private readonly sizes: Record<string, [number, number]>;
  private last: [number, number] = [0, 0];

  constructor(doc: CharacterDocument = twoLayerDoc(), options: TestEditorOptions = {}) {
    this.scale = options.scale ?? 2;
    this.offset = options.offset ?? [10, 20];
    this.sizes = options.sizes ?? TWO_LAYER_SIZES;
    const view: ToolView = {
      toCanvas: (x, y) => [this.offset[0] + x * this.scale, this.offset[1] + y * this.scale],
      toCharacter: (x, y) => [(x - this.offset[0]) / this.scale, (y - this.offset[1]) / this.scale],
      handlePosition: (id) => {
        if (this.preview.dragging?.id === id) return [this.preview.dragging.x, this.preview.dragging.y];
        const h = this.doc.handles.find((x) => x.id === id);
        return h ? [h.x, h.y] : null;
      },
      layerMesh: (l) => this.meshes.get(l.id) ?? null,
      imageSize: (l) => {
        const s = this.sizes[l.id] ?? [100, 100];
        return { width: s[0], height: s[1] };
      },
      setPreview: (p) => {
        this.preview = p;
      },
    };
    this.tools = new Tools(view, this.store);
    this.store.getState().open('test', doc);
    live.push(this);
    // Every edit that says what it changes must cover what really changed (changes.ts compares
    // the documents): a tool or shortcut that under-declares fails the test that drives it.
    this.store.subscribe((st, prev) => {
      const e = st.lastEdit;
      if (!e || e === prev.lastEdit || !e.from || !e.change) return;
      const found = changes(e.from, e.to);
      if (!covers(e.change, found)) {
        this.kindErrors.push(`"${st.past[st.past.length - 1]?.label ?? '?'}" declared ${JSON.stringify(e.change)} but changed ${JSON.stringify(found)}`);
      }
    });
  }

  /** Edits whose declared kind did not cover the real change (see the constructor); checked by `expectKindsDeclaredRight`. */
  readonly kindErrors: string[] = [];
  expectKindsDeclaredRight(): this {
    expect(this.kindErrors).toEqual([]);
    return this;
  }

  get state() {
    return this.store.getState();
  }
  get doc(): CharacterDocument {
    return this.state.doc!;
  }
  get selection() {
    return this.state.selection;
  }
  /** Undo stack labels, oldest first. */
  get undoLabels(): string[] {
    return this.state.past.map((e) => e.label);
  }
  handle(id: string) {
    return this.doc.handles.find((h) => h.id === id);
  }

  /** Character space -> the canvas point a pointer would be at. */
  canvasOf(x: number, y: number): [number, number] {
    return [this.offset[0] + x * this.scale, this.offset[1] + y * this.scale];
  }

  /** Gives a layer a rest mesh (character space) to hit-test against, as a prepared character would. */
  mesh(layer: string, mesh: Mesh): this {
    this.meshes.set(layer, mesh);
    return this;
  }

  setTool(tool: Tool): this {
    this.state.setTool(tool);
    return this;
  }
  setMode(mode: 'rig' | 'perform'): this {
    this.state.setMode(mode);
    return this;
  }

  private input(x: number | undefined, y: number | undefined, mods: Modifiers & { id?: number; button?: number; mouse?: boolean }, character: boolean): PointerInput {
    if (x !== undefined && y !== undefined) this.last = character ? this.canvasOf(x, y) : [x, y];
    return { x: this.last[0], y: this.last[1], ...mods };
  }

  /** Pointer events at character-space points (converted to canvas pixels, as the app's would be). */
  pointerDown(x?: number, y?: number, mods: Modifiers & { id?: number; button?: number; mouse?: boolean } = {}): this {
    this.tools.pointerDown(this.input(x, y, mods, true));
    return this;
  }
  pointerMove(x?: number, y?: number, mods: Modifiers & { id?: number } = {}): this {
    this.tools.pointerMove(this.input(x, y, mods, true));
    return this;
  }
  pointerUp(x?: number, y?: number, mods: Modifiers & { id?: number } = {}): this {
    this.tools.pointerUp(this.input(x, y, mods, true));
    return this;
  }
  pointerCancel(id = 1): this {
    this.tools.pointerCancel(id);
    return this;
  }
  click(x: number, y: number, mods: Modifiers = {}): this {
    return this.pointerDown(x, y, mods).pointerUp();
  }
  drag(from: [number, number], to: [number, number], mods: Modifiers = {}): this {
    return this.pointerDown(from[0], from[1], mods).pointerMove((from[0] + to[0]) / 2, (from[1] + to[1]) / 2).pointerMove(to[0], to[1]).pointerUp();
  }

  keyDown(key: string, mods: Modifiers & { typing?: boolean } = {}): this {
    const record = (name: string, applies: () => boolean = () => true) => () => {
      if (!applies()) return false;
      this.appActions.push(name);
    };
    const app: Record<string, () => boolean | void> = {
      'dismiss-question': () => {
        if (!this.questionOpen) return false;
        this.questionOpen = false;
        this.appActions.push('dismiss-question');
      },
      'close-dialogs': () => {
        if (!this.dialogOpen) return false;
        this.dialogOpen = false;
        this.appActions.push('close-dialogs');
      },
      help: record('help'),
      pause: record('pause'),
      step: record('step'),
      rest: record('rest'),
      hud: record('hud'),
    };
    for (let n = 0; n < 6; n++) app[`overlay:${n}`] = record(`overlay:${n}`);
    const e: KeyInput = { key, ...mods };
    const ran = dispatchKey(e, { ...editorActions(this.store), ...app }, this.keymap);
    this.lastPrevented = !!ran?.preventDefault;
    return this;
  }

  undo(): this {
    this.state.undo();
    return this;
  }

  expectToBeIn(state: string): this {
    expect(this.tools.state).toBe(state);
    return this;
  }
}
