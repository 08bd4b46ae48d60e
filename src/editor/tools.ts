/**
 * Rigging with clicks (paper, SYSTEM UI): in a rig tool's mode a click on the artwork adds a
 * response handle to the current rig (tagged for that rig), a shift-click an origin handle;
 * chains take their order from the clicks. Handles can be dragged, selected (click, shift-click,
 * drag a box) and deleted. Other tools: control handles, hinge and weld attachments (one click
 * sets a child layer's attachment point), wind and gravity (drag the direction, its length is
 * the strength), emitters (drag the segment particles spawn along).
 *
 * Active only in rig mode; in perform mode the Player owns the pointer.
 */
import type { CharacterDocument, LayerDef } from '../core/format/types';
import type { Stage } from '../render/stage';
import * as C from './commands';
import type { EditorState, Tool } from './store';
import type { Session } from './session';

/** Screen distance (CSS px) within which a click picks a handle. */
export const PICK_RADIUS_PX = 12;
/** A press that moves less than this (CSS px) is a click. */
const CLICK_SLOP_PX = 4;

export const RIG_TOOLS: readonly Tool[] = ['follow', 'rest-lattice', 'rest-rope', 'collision-open', 'collision-closed'];

export function isRigTool(t: Tool): t is C.RigKind {
  return (RIG_TOOLS as readonly string[]).includes(t);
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

export class StageTools {
  private gesture: Gesture | null = null;
  private pointer: number | null = null;
  enabled = true;

  constructor(private readonly stage: Stage, private readonly session: Session, private readonly store: Store) {
    const c = stage.app.canvas;
    c.addEventListener('pointerdown', this.down);
    c.addEventListener('pointermove', this.move);
    c.addEventListener('pointerup', this.up);
    c.addEventListener('pointercancel', this.cancel);
  }

  destroy(): void {
    const c = this.stage.app.canvas;
    c.removeEventListener('pointerdown', this.down);
    c.removeEventListener('pointermove', this.move);
    c.removeEventListener('pointerup', this.up);
    c.removeEventListener('pointercancel', this.cancel);
  }

  private get s(): EditorState {
    return this.store.getState();
  }

  private local(e: PointerEvent): [number, number] {
    const r = this.stage.app.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  /** The handle drawn nearest a canvas point, within the pick radius. */
  pickHandle(cx: number, cy: number, filter?: (h: CharacterDocument['handles'][number]) => boolean): string | null {
    const doc = this.s.doc;
    if (!doc) return null;
    let best: string | null = null;
    let bd = PICK_RADIUS_PX;
    for (const h of doc.handles) {
      if (filter && !filter(h)) continue;
      const p = this.stage.handlePosition(h.id);
      if (!p) continue;
      const [x, y] = this.stage.toCanvas(p[0], p[1]);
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
    const prepared = this.session.prepared;
    const hits: LayerDef[] = [];
    for (const l of C.drawOrder(doc).reverse()) {
      if (l.visible === false) continue;
      const li = prepared?.layerIndex.get(l.id);
      const g = li !== undefined ? prepared!.layers[li].geometry : null;
      if (g && prepared!.layers[li!].def.x === l.x && prepared!.layers[li!].def.y === l.y) {
        const V = g.mesh.vertices, T = g.mesh.triangles;
        for (let t = 0; t < T.length; t += 3) {
          if (inTriangle(x, y, V[2 * T[t]], V[2 * T[t] + 1], V[2 * T[t + 1]], V[2 * T[t + 1] + 1], V[2 * T[t + 2]], V[2 * T[t + 2] + 1])) {
            hits.push(l);
            break;
          }
        }
      } else {
        const tex = this.session.textures.get(l.id);
        if (tex && x >= l.x && y >= l.y && x <= l.x + tex.width && y <= l.y + tex.height) hits.push(l);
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

  private down = (e: PointerEvent) => {
    if (!this.enabled || this.s.mode !== 'rig' || !this.s.doc) return;
    // The same pointer pressing again means its release never reached us (the page was busy or
    // the capture was lost): the old gesture is over, and this press starts a new one.
    if (this.pointer !== null && this.pointer === e.pointerId) this.cancelGesture();
    if (this.pointer !== null) return;
    if (e.button !== 0 && e.pointerType === 'mouse') return;
    const client = this.local(e);
    const at = this.stage.toCharacter(client[0], client[1]);
    const tool = this.s.tool;
    this.pointer = e.pointerId;
    this.stage.app.canvas.setPointerCapture?.(e.pointerId);
    e.preventDefault();
    if (tool === 'wind' || tool === 'gravity' || tool === 'emitter') {
      this.gesture = { kind: 'arrow', tool, start: at, startClient: client };
      return;
    }
    const hit = this.pickHandle(client[0], client[1]);
    if (hit && !(e.shiftKey && isRigTool(tool))) {
      const h = this.s.doc.handles.find((x) => x.id === hit)!;
      const additive = e.shiftKey || e.metaKey || e.ctrlKey;
      const sel = this.s.selection.handles;
      if (additive && tool === 'select') this.s.select({ handles: sel.includes(hit) ? sel.filter((x) => x !== hit) : [...sel, hit] });
      else if (!sel.includes(hit)) this.s.select({ handles: [hit], layer: h.layer });
      this.gesture = { kind: 'handle', id: hit, start: at, startClient: client, moved: false, offset: [h.x - at[0], h.y - at[1]] };
      return;
    }
    if (tool === 'select') {
      this.gesture = { kind: 'marquee', start: at, startClient: client, additive: e.shiftKey || e.metaKey || e.ctrlKey };
      return;
    }
    this.gesture = { kind: 'click', start: at, startClient: client, shift: e.shiftKey };
  };

  private move = (e: PointerEvent) => {
    if (e.pointerId !== this.pointer || !this.gesture) return;
    const client = this.local(e);
    const at = this.stage.toCharacter(client[0], client[1]);
    const g = this.gesture;
    const far = Math.hypot(client[0] - g.startClient[0], client[1] - g.startClient[1]) > CLICK_SLOP_PX;
    if (g.kind === 'handle') {
      if (!far && !g.moved) return;
      g.moved = true;
      this.stage.editor.dragging = { id: g.id, x: at[0] + g.offset[0], y: at[1] + g.offset[1] };
    } else if (g.kind === 'marquee') {
      this.stage.editor.marquee = [g.start[0], g.start[1], at[0], at[1]];
    } else if (g.kind === 'arrow') {
      this.stage.editor.arrow = far ? { from: g.start, to: at, kind: g.tool } : null;
    }
  };

  private cancel = (e: PointerEvent) => {
    if (e.pointerId !== this.pointer) return;
    this.cancelGesture();
  };

  private cancelGesture(): void {
    this.pointer = null;
    this.gesture = null;
    this.clearPreview();
  }

  private clearPreview(): void {
    this.stage.editor.dragging = null;
    this.stage.editor.marquee = null;
    this.stage.editor.arrow = null;
  }

  private up = (e: PointerEvent) => {
    if (e.pointerId !== this.pointer || !this.gesture) return;
    this.pointer = null;
    const g = this.gesture;
    this.gesture = null;
    const client = this.local(e);
    const at = this.stage.toCharacter(client[0], client[1]);
    const far = Math.hypot(client[0] - g.startClient[0], client[1] - g.startClient[1]) > CLICK_SLOP_PX;
    const s = this.s;
    if (g.kind === 'handle') {
      const drag = this.stage.editor.dragging;
      this.clearPreview();
      if (g.moved && drag) {
        const x = Math.round(drag.x * 10) / 10, y = Math.round(drag.y * 10) / 10;
        s.apply('move handle', (d) => C.moveHandle(d, g.id, x, y));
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
        const p = this.stage.handlePosition(h.id)!;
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
  };

  private arrowTool(tool: 'wind' | 'gravity' | 'emitter', from: [number, number], to: [number, number], dragged: boolean): void {
    const s = this.s;
    const dx = to[0] - from[0], dy = to[1] - from[1];
    const len = Math.hypot(dx, dy);
    const dir = Math.round(Math.atan2(dy, dx) * 1000) / 1000;
    if (tool === 'wind') {
      const wind = dragged ? { speed: Math.round(len * 2), direction: dir, randomness: this.s.doc!.forces.wind?.randomness ?? 0.3 } : (this.s.doc!.forces.wind ?? { speed: 120, direction: 0, randomness: 0.3 });
      s.apply('set wind', (d) => C.setWind(d, wind));
      s.say(`Wind ${wind.speed} px/s towards ${Math.round((wind.direction * 180) / Math.PI)}°; fine-tune it under Forces`);
    } else if (tool === 'gravity') {
      const gravity = dragged ? { magnitude: Math.round(len * 4), direction: dir } : { magnitude: 980, direction: Math.PI / 2 };
      s.apply('set gravity', (d) => C.setGravity(d, gravity));
      s.say(`Gravity ${gravity.magnitude} px/s² towards ${Math.round((gravity.direction * 180) / Math.PI)}°`);
    } else {
      const a: [number, number] = [Math.round(from[0]), Math.round(from[1])];
      const b: [number, number] = dragged ? [Math.round(to[0]), Math.round(to[1])] : [a[0] + 80, a[1]];
      const direction = Math.round((Math.atan2(b[1] - a[1], b[0] - a[0]) + Math.PI / 2) * 1000) / 1000;
      const id = C.freshId(this.s.doc!, 'emitter');
      s.apply('add emitter', (d) => C.addEmitter(d, { id, a, b, direction, speed: 60, rate: 12, lifetime: 4, radius: 4, bounce: 0.3, friction: 0.2 }).doc, { select: { emitter: id } });
      s.say('Emitter added: particles spawn along the segment; set rate, speed, bounce and friction under Emitters');
    }
  }

  /** The rig a rig-tool click goes to: the selected rig if it is of this kind, else a new one. */
  private rigFor(kind: C.RigKind): string {
    const s = this.s;
    const cur = s.doc!.rigs.find((r) => r.id === s.selection.rig);
    if (cur && C.rigKindOf(cur) === kind) return cur.id;
    const rig = C.newRig(s.doc!, kind);
    s.apply(`new ${kind} rig`, (d) => C.addRig(d, rig), { select: { rig: rig.id } });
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
        if (existing) s.apply('set origin', (d) => C.addToRig(d, rigId, existing, true), { select: { handles: [existing] } });
        else {
          const id = C.freshId(this.s.doc!, `${rigId}-origin`);
          s.apply('add origin', (d) => C.addRigHandle(d, rigId, layer!.id, x, y, true, id).doc, { select: { handles: [id], layer: layer!.id } });
        }
        return;
      }
      const layer = this.layerFor(x, y);
      if (!layer) return s.say('Click on the artwork to add a response handle', 'error');
      const rigId = this.rigFor(tool);
      const rig = this.s.doc!.rigs.find((r) => r.id === rigId)!;
      const id = C.freshId(this.s.doc!, `${rigId}-${C.RIG_TAG[rig.type]}`);
      s.apply('add response handle', (d) => C.addRigHandle(d, rigId, layer.id, x, y, false, id).doc, { select: { handles: [id], layer: layer.id } });
      return;
    }
    if (tool === 'control') {
      const layer = this.layerFor(x, y);
      if (!layer) return s.say('Click on the artwork to add a control handle', 'error');
      const id = C.freshId(doc, `${layer.id}-control`);
      s.apply('add control handle', (d) => C.addHandle(d, { id, kind: 'control', layer: layer.id, x, y }), { select: { handles: [id], layer: layer.id } });
      return;
    }
    if (tool === 'hinge' || tool === 'weld') {
      const selected = doc.layers.find((l) => l.id === s.selection.layer && l.parent !== null);
      const layer = selected ?? this.layerFor(x, y, (l) => l.parent !== null);
      if (!layer) return s.say(`Select a child layer (one with a parent) in the layer panel, then click where it ${tool === 'hinge' ? 'pivots on' : 'is fixed to'} its parent`, 'error');
      s.apply(`set ${tool}`, (d) => C.setAttachment(d, layer.id, x, y, tool));
      const att = this.s.doc!.handles.find((h) => h.layer === layer.id && h.kind === 'attachment');
      if (att) s.select({ handles: [att.id], layer: layer.id });
      return;
    }
  }
}
