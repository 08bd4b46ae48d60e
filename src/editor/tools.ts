/**
 * Rigging with clicks (paper, SYSTEM UI): in a rig tool's mode a click on the artwork adds a
 * response handle to the current rig (tagged for that rig), a shift-click an origin handle;
 * chains take their order from the clicks. Handles can be dragged, selected (click, shift-click,
 * drag a box) and deleted. Other tools: control handles, hinge and weld attachments (one click
 * sets a child layer's attachment point), wind and gravity (drag the direction, its length is
 * the strength), emitters (drag the segment particles spawn along).
 *
 * Headless: the tools are a small state machine fed by plain pointer events (src/editor/input.ts)
 * and reading the stage through `ToolView`; no DOM. Active only in rig mode; in perform mode the
 * Player owns the pointer. States (`Tools.state`), by tool group:
 *   <group>.idle       nothing pressed
 *   <group>.pointing   pressed on a handle, not moved past the click slop yet
 *   <group>.dragging   dragging a handle
 *   select.brushing    dragging a selection box
 *   rig|control|attach.placing   pressed on the artwork: the release places a handle
 *   force|emitter.aiming         dragging a direction (wind, gravity) or a segment (emitter)
 * where the groups are select, rig (the five rig tools), control, attach (hinge, weld), force
 * (wind, gravity) and emitter; `disabled` outside rig mode.
 */
import type { CharacterDocument, LayerDef } from '../core/format/types';
import * as C from './commands';
import { EDIT } from './changes';
import { DEFAULT_GRAVITY, DEFAULT_WIND, NEW_EMITTER } from '../core/format/defaults';
import type { EditorState, Tool } from './store';
import type { PointerInput } from './input';
import { commandKey } from './input';

/** Screen distance (CSS px) within which a click picks a handle. */
export const PICK_RADIUS_PX = 12;
/** A press that moves less than this (CSS px) is a click. */
export const CLICK_SLOP_PX = 4;

export const RIG_TOOLS: readonly Tool[] = ['follow', 'rest-lattice', 'rest-rope', 'collision-open', 'collision-closed'];

export function isRigTool(t: Tool): t is C.RigKind {
  return (RIG_TOOLS as readonly string[]).includes(t);
}

export type ToolGroup = 'select' | 'rig' | 'control' | 'attach' | 'force' | 'emitter';

export function toolGroup(t: Tool): ToolGroup {
  if (isRigTool(t)) return 'rig';
  if (t === 'hinge' || t === 'weld') return 'attach';
  if (t === 'wind' || t === 'gravity') return 'force';
  return t as 'select' | 'control' | 'emitter';
}

/** What the tools draw while a gesture runs (the stage shows it; character space). */
export interface ToolPreview {
  dragging: { id: string; x: number; y: number } | null;
  marquee: [number, number, number, number] | null;
  arrow: { from: [number, number]; to: [number, number]; kind: 'wind' | 'gravity' | 'emitter' } | null;
}

/** What the tools need from the stage and the running character, in plain terms. */
export interface ToolView {
  /** Canvas CSS px -> character space, and back. */
  toCharacter(x: number, y: number): [number, number];
  toCanvas(x: number, y: number): [number, number];
  /** Where a handle is drawn now (character space), including the dragged preview. */
  handlePosition(id: string): [number, number] | null;
  /** The layer's rest mesh (character space) if one is prepared for the layer where it is now. */
  layerMesh(layer: LayerDef): { vertices: ArrayLike<number>; triangles: ArrayLike<number> } | null;
  /** The size of the layer's image, if loaded (the fallback hit area before meshes exist). */
  imageSize(layer: LayerDef): { width: number; height: number } | null;
  setPreview(preview: ToolPreview): void;
}

type Store = { getState(): EditorState };

type Gesture =
  | { kind: 'handle'; id: string; start: [number, number]; startClient: [number, number]; moved: boolean; offset: [number, number] }
  | { kind: 'marquee'; start: [number, number]; startClient: [number, number]; additive: boolean }
  | { kind: 'arrow'; tool: 'wind' | 'gravity' | 'emitter'; start: [number, number]; startClient: [number, number] }
  | { kind: 'click'; start: [number, number]; startClient: [number, number]; shift: boolean };

function inTriangle(px: number, py: number, ax: number, ay: number, bx: number, by: number, cx: number, cy: number): boolean {
  const d1 = (px - bx) * (ay - by) - (ax - bx) * (py - by);
  const d2 = (px - cx) * (by - cy) - (bx - cx) * (py - cy);
  const d3 = (px - ax) * (cy - ay) - (cx - ax) * (py - ay);
  const neg = d1 < 0 || d2 < 0 || d3 < 0, pos = d1 > 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);
}

const NO_PREVIEW: ToolPreview = { dragging: null, marquee: null, arrow: null };

export class Tools {
  private gesture: Gesture | null = null;
  private pointer: number | null = null;
  private preview: ToolPreview = NO_PREVIEW;
  enabled = true;

  constructor(private readonly view: ToolView, private readonly store: Store) {}

  private get s(): EditorState {
    return this.store.getState();
  }

  /** The state machine's state, e.g. 'select.idle', 'rig.placing', 'select.dragging' (see the header). */
  get state(): string {
    const s = this.s;
    if (!this.enabled || s.mode !== 'rig') return 'disabled';
    const group = toolGroup(s.tool);
    const g = this.gesture;
    if (!g) return `${group}.idle`;
    if (g.kind === 'handle') return `${group}.${g.moved ? 'dragging' : 'pointing'}`;
    if (g.kind === 'marquee') return 'select.brushing';
    if (g.kind === 'arrow') return `${group}.aiming`;
    return `${group}.placing`;
  }

  private show(patch: Partial<ToolPreview>): void {
    this.preview = { ...this.preview, ...patch };
    this.view.setPreview(this.preview);
  }

  /** The handle drawn nearest a canvas point, within the pick radius. */
  pickHandle(cx: number, cy: number, filter?: (h: CharacterDocument['handles'][number]) => boolean): string | null {
    const doc = this.s.doc;
    if (!doc) return null;
    let best: string | null = null;
    let bd = PICK_RADIUS_PX;
    for (const h of doc.handles) {
      if (filter && !filter(h)) continue;
      const p = this.view.handlePosition(h.id);
      if (!p) continue;
      const [x, y] = this.view.toCanvas(p[0], p[1]);
      const d = Math.hypot(x - cx, y - cy);
      if (d < bd) {
        bd = d;
        best = h.id;
      }
    }
    return best;
  }

  /** Visible layers under a character-space point, topmost first (rest meshes, else image bounds). */
  layersAt(x: number, y: number): LayerDef[] {
    const doc = this.s.doc;
    if (!doc) return [];
    const hits: LayerDef[] = [];
    for (const l of C.drawOrder(doc).reverse()) {
      if (l.visible === false) continue;
      const mesh = this.view.layerMesh(l);
      if (mesh) {
        const V = mesh.vertices, T = mesh.triangles;
        for (let t = 0; t < T.length; t += 3) {
          if (inTriangle(x, y, V[2 * T[t]], V[2 * T[t] + 1], V[2 * T[t + 1]], V[2 * T[t + 1] + 1], V[2 * T[t + 2]], V[2 * T[t + 2] + 1])) {
            hits.push(l);
            break;
          }
        }
      } else {
        const size = this.view.imageSize(l);
        if (size && x >= l.x && y >= l.y && x <= l.x + size.width && y <= l.y + size.height) hits.push(l);
      }
    }
    return hits;
  }

  /** The layer a click puts a handle on: the selected layer if the click is on it, else the topmost. */
  layerFor(x: number, y: number, want?: (l: LayerDef) => boolean): LayerDef | null {
    const hits = this.layersAt(x, y).filter((l) => !want || want(l));
    const sel = this.s.selection.layer;
    return hits.find((l) => l.id === sel) ?? hits[0] ?? null;
  }

  /** A press at a canvas point. Returns whether the tools took the pointer (the app then captures it). */
  pointerDown(e: PointerInput): boolean {
    if (!this.enabled || this.s.mode !== 'rig' || !this.s.doc) return false;
    const pid = e.id ?? 1;
    // The same pointer pressing again means its release never reached us (the page was busy or
    // the capture was lost): the old gesture is over, and this press starts a new one.
    if (this.pointer !== null && this.pointer === pid) this.cancelGesture();
    if (this.pointer !== null) return false;
    if ((e.button ?? 0) !== 0 && e.mouse) return false;
    const client: [number, number] = [e.x, e.y];
    const at = this.view.toCharacter(e.x, e.y);
    const tool = this.s.tool;
    const shift = !!e.shift;
    this.pointer = pid;
    if (tool === 'wind' || tool === 'gravity' || tool === 'emitter') {
      this.gesture = { kind: 'arrow', tool, start: at, startClient: client };
      return true;
    }
    const hit = this.pickHandle(client[0], client[1]);
    if (hit && !(shift && isRigTool(tool))) {
      const h = this.s.doc.handles.find((x) => x.id === hit)!;
      const additive = shift || commandKey(e);
      const sel = this.s.selection.handles;
      if (additive && tool === 'select') this.s.select({ handles: sel.includes(hit) ? sel.filter((x) => x !== hit) : [...sel, hit] });
      else if (!sel.includes(hit)) this.s.select({ handles: [hit], layer: h.layer });
      this.gesture = { kind: 'handle', id: hit, start: at, startClient: client, moved: false, offset: [h.x - at[0], h.y - at[1]] };
      return true;
    }
    if (tool === 'select') {
      this.gesture = { kind: 'marquee', start: at, startClient: client, additive: shift || commandKey(e) };
      return true;
    }
    this.gesture = { kind: 'click', start: at, startClient: client, shift };
    return true;
  }

  pointerMove(e: PointerInput): void {
    if ((e.id ?? 1) !== this.pointer || !this.gesture) return;
    const client: [number, number] = [e.x, e.y];
    const at = this.view.toCharacter(e.x, e.y);
    const g = this.gesture;
    const far = Math.hypot(client[0] - g.startClient[0], client[1] - g.startClient[1]) > CLICK_SLOP_PX;
    if (g.kind === 'handle') {
      if (!far && !g.moved) return;
      g.moved = true;
      this.show({ dragging: { id: g.id, x: at[0] + g.offset[0], y: at[1] + g.offset[1] } });
    } else if (g.kind === 'marquee') {
      this.show({ marquee: [g.start[0], g.start[1], at[0], at[1]] });
    } else if (g.kind === 'arrow') {
      this.show({ arrow: far ? { from: g.start, to: at, kind: g.tool } : null });
    }
  }

  /** The pointer was lost (pointercancel): the gesture ends with no edit. */
  pointerCancel(id = 1): void {
    if (id !== this.pointer) return;
    this.cancelGesture();
  }

  private cancelGesture(): void {
    this.pointer = null;
    this.gesture = null;
    this.clearPreview();
  }

  private clearPreview(): void {
    this.show(NO_PREVIEW);
  }

  pointerUp(e: PointerInput): void {
    if ((e.id ?? 1) !== this.pointer || !this.gesture) return;
    this.pointer = null;
    const g = this.gesture;
    this.gesture = null;
    const client: [number, number] = [e.x, e.y];
    const at = this.view.toCharacter(e.x, e.y);
    const far = Math.hypot(client[0] - g.startClient[0], client[1] - g.startClient[1]) > CLICK_SLOP_PX;
    const s = this.s;
    if (g.kind === 'handle') {
      const drag = this.preview.dragging;
      this.clearPreview();
      if (g.moved && drag) {
        const x = Math.round(drag.x * 10) / 10, y = Math.round(drag.y * 10) / 10;
        s.apply('move handle', (d) => C.moveHandle(d, g.id, x, y), { change: EDIT.handles(s.doc!, [g.id]) });
      }
      return;
    }
    if (g.kind === 'marquee') {
      this.clearPreview();
      if (!far) {
        if (!g.additive) s.select({ handles: [] });
        const l = this.layerFor(at[0], at[1]);
        if (l) s.select({ layer: l.id });
        return;
      }
      const [x0, x1] = [Math.min(g.start[0], at[0]), Math.max(g.start[0], at[0])];
      const [y0, y1] = [Math.min(g.start[1], at[1]), Math.max(g.start[1], at[1])];
      const inside = (s.doc?.handles ?? []).filter((h) => {
        const p = this.view.handlePosition(h.id);
        return p && p[0] >= x0 && p[0] <= x1 && p[1] >= y0 && p[1] <= y1;
      }).map((h) => h.id);
      s.select({ handles: g.additive ? [...new Set([...s.selection.handles, ...inside])] : inside });
      return;
    }
    if (g.kind === 'arrow') {
      this.clearPreview();
      this.arrowTool(g.tool, g.start, at, far);
      return;
    }
    this.clickTool(s.tool, g.start, g.shift, client);
  }

  private arrowTool(tool: 'wind' | 'gravity' | 'emitter', from: [number, number], to: [number, number], dragged: boolean): void {
    const s = this.s;
    const dx = to[0] - from[0], dy = to[1] - from[1];
    const len = Math.hypot(dx, dy);
    const dir = Math.round(Math.atan2(dy, dx) * 1000) / 1000;
    if (tool === 'wind') {
      const wind = dragged ? { speed: Math.round(len * 2), direction: dir, randomness: this.s.doc!.forces.wind?.randomness ?? DEFAULT_WIND.randomness } : (this.s.doc!.forces.wind ?? { ...DEFAULT_WIND });
      s.apply('set wind', (d) => C.setWind(d, wind), { change: EDIT.rigs() });
      s.say(`Wind ${wind.speed} px/s towards ${Math.round((wind.direction * 180) / Math.PI)}°; fine-tune it under Forces`);
    } else if (tool === 'gravity') {
      const gravity = dragged ? { magnitude: Math.round(len * 4), direction: dir } : { ...DEFAULT_GRAVITY };
      s.apply('set gravity', (d) => C.setGravity(d, gravity), { change: EDIT.rigs() });
      s.say(`Gravity ${gravity.magnitude} px/s² towards ${Math.round((gravity.direction * 180) / Math.PI)}°`);
    } else {
      const a: [number, number] = [Math.round(from[0]), Math.round(from[1])];
      const b: [number, number] = dragged ? [Math.round(to[0]), Math.round(to[1])] : [a[0] + 80, a[1]];
      const direction = Math.round((Math.atan2(b[1] - a[1], b[0] - a[0]) + Math.PI / 2) * 1000) / 1000;
      const id = C.freshId(this.s.doc!, 'emitter');
      s.apply('add emitter', (d) => C.addEmitter(d, { id, a, b, direction, ...NEW_EMITTER }).doc, { select: { emitter: id }, change: EDIT.rigs() });
      s.say('Emitter added: particles spawn along the segment; set rate, speed, bounce and friction under Emitters');
    }
  }

  /** The rig a rig-tool click goes to: the selected rig if it is of this kind, else a new one. */
  private rigFor(kind: C.RigKind): string {
    const s = this.s;
    const cur = s.doc!.rigs.find((r) => r.id === s.selection.rig);
    if (cur && C.rigKindOf(cur) === kind) return cur.id;
    const rig = C.newRig(s.doc!, kind);
    s.apply(`new ${kind} rig`, (d) => C.addRig(d, rig), { select: { rig: rig.id }, change: EDIT.rigs() });
    return rig.id;
  }

  private clickTool(tool: Tool, at: [number, number], shift: boolean, client: [number, number]): void {
    const s = this.s;
    const doc = this.s.doc!;
    const [x, y] = [Math.round(at[0] * 10) / 10, Math.round(at[1] * 10) / 10];
    if (isRigTool(tool)) {
      if (shift) {
        // Shift-click an existing control, attachment or origin handle: it becomes the origin.
        const existing = this.pickHandle(client[0], client[1], (h) => h.kind !== 'response');
        const layer = existing ? null : this.layerFor(x, y);
        if (!existing && !layer) return s.say('Shift-click on the artwork (or on a control or attachment handle) to place the origin', 'error');
        const rigId = this.rigFor(tool);
        if (existing) s.apply('set origin', (d) => C.addToRig(d, rigId, existing, true), { select: { handles: [existing] }, change: EDIT.rigs() });
        else {
          const id = C.freshId(this.s.doc!, `${rigId}-origin`);
          s.apply('add origin', (d) => C.addRigHandle(d, rigId, layer!.id, x, y, true, id).doc, { select: { handles: [id], layer: layer!.id }, change: EDIT.layers([layer!.id]) });
        }
        return;
      }
      const layer = this.layerFor(x, y);
      if (!layer) return s.say('Click on the artwork to add a response handle', 'error');
      const rigId = this.rigFor(tool);
      const rig = this.s.doc!.rigs.find((r) => r.id === rigId)!;
      const id = C.freshId(this.s.doc!, `${rigId}-${C.RIG_TAG[rig.type]}`);
      s.apply('add response handle', (d) => C.addRigHandle(d, rigId, layer.id, x, y, false, id).doc, { select: { handles: [id], layer: layer.id }, change: EDIT.layers([layer.id]) });
      return;
    }
    if (tool === 'control') {
      const layer = this.layerFor(x, y);
      if (!layer) return s.say('Click on the artwork to add a control handle', 'error');
      const id = C.freshId(doc, `${layer.id}-control`);
      s.apply('add control handle', (d) => C.addHandle(d, { id, kind: 'control', layer: layer.id, x, y }), { select: { handles: [id], layer: layer.id }, change: EDIT.layers([layer.id]) });
      return;
    }
    if (tool === 'hinge' || tool === 'weld') {
      const selected = doc.layers.find((l) => l.id === s.selection.layer && l.parent !== null);
      const layer = selected ?? this.layerFor(x, y, (l) => l.parent !== null);
      if (!layer) return s.say(`Select a child layer (one with a parent) in the layer panel, then click where it ${tool === 'hinge' ? 'pivots on' : 'is fixed to'} its parent`, 'error');
      s.apply(`set ${tool}`, (d) => C.setAttachment(d, layer.id, x, y, tool), { change: EDIT.handles(doc, [], [layer.id]) });
      const att = this.s.doc!.handles.find((h) => h.layer === layer.id && h.kind === 'attachment');
      if (att) s.select({ handles: [att.id], layer: layer.id });
      return;
    }
  }
}
