/**
 * The DOM glue of the headless tools: canvas pointer events become plain `PointerInput`s for
 * `Tools` (src/editor/tools.ts), and the stage and the running character answer `ToolView`.
 */
import type { LayerDef } from '../core/format/types';
import type { Stage } from '../render/stage';
import type { Session } from './session';
import { Tools, type ToolView } from '../editor/tools';
import type { EditorState } from '../editor/store';
import type { PointerInput } from '../editor/input';

export function stageToolView(stage: Stage, session: Session): ToolView {
  return {
    toCharacter: (x, y) => stage.toCharacter(x, y),
    toCanvas: (x, y) => stage.toCanvas(x, y),
    handlePosition: (id) => stage.handlePosition(id),
    layerMesh(l: LayerDef) {
      const prepared = session.prepared;
      const li = prepared?.layerIndex.get(l.id);
      if (!prepared || li === undefined) return null;
      const p = prepared.layers[li];
      // A mesh made for the layer where it was: stale once the layer moved.
      return p.geometry && p.def.x === l.x && p.def.y === l.y ? p.geometry.mesh : null;
    },
    imageSize: (l) => session.textures.get(l.id) ?? null,
    setPreview(p) {
      stage.editor.dragging = p.dragging;
      stage.editor.marquee = p.marquee;
      stage.editor.arrow = p.arrow;
    },
  };
}

/** Tools on the stage's canvas: returns them and a function that unbinds the listeners. */
export function bindStageTools(stage: Stage, session: Session, store: { getState(): EditorState }): { tools: Tools; unbind: () => void } {
  const tools = new Tools(stageToolView(stage, session), store);
  const c = stage.app.canvas;
  const input = (e: PointerEvent): PointerInput => {
    const r = c.getBoundingClientRect();
    return { x: e.clientX - r.left, y: e.clientY - r.top, id: e.pointerId, button: e.button, mouse: e.pointerType === 'mouse', shift: e.shiftKey, ctrl: e.ctrlKey, meta: e.metaKey, alt: e.altKey };
  };
  const down = (e: PointerEvent) => {
    if (!tools.pointerDown(input(e))) return;
    c.setPointerCapture?.(e.pointerId);
    e.preventDefault();
  };
  const move = (e: PointerEvent) => tools.pointerMove(input(e));
  const up = (e: PointerEvent) => tools.pointerUp(input(e));
  const cancel = (e: PointerEvent) => tools.pointerCancel(e.pointerId);
  c.addEventListener('pointerdown', down);
  c.addEventListener('pointermove', move);
  c.addEventListener('pointerup', up);
  c.addEventListener('pointercancel', cancel);
  return {
    tools,
    unbind() {
      c.removeEventListener('pointerdown', down);
      c.removeEventListener('pointermove', move);
      c.removeEventListener('pointerup', up);
      c.removeEventListener('pointercancel', cancel);
    },
  };
}
