/**
 * The keymap, written once, as data: which key runs which action, and the help text the
 * shortcuts dialog shows. The app binds it (one keydown listener translating KeyboardEvents
 * into `KeyInput`) and supplies the actions that belong to the app (pause, overlays, dialogs);
 * the editor's own actions (undo, tools, selection, delete) run here, headless.
 *
 * Bindings are tried in order; an action that returns `false` did not apply (Escape with no
 * dialog open, Delete with nothing selected) and the search goes on. A binding runs while the
 * focus is in a text field only if it says `typing: true`; plain keys never fire with Ctrl, ⌘
 * or Alt held.
 */
import * as C from './commands';
import { EDIT } from './changes';
import type { EditorState, Tool } from './store';
import { commandKey, type KeyInput } from './input';

/** Actions the editor runs itself. */
export type EditorAction = 'undo' | 'redo' | 'select-all' | 'group' | 'delete' | 'cancel' | 'toggle-mode' | `tool:${Tool}`;
/** Actions the app supplies: the player, the view and dialogs. */
export type AppAction = 'dismiss-question' | 'close-dialogs' | 'help' | 'pause' | 'step' | 'rest' | 'hud' | `overlay:${number}`;
export type Action = EditorAction | AppAction;

export interface KeyBinding {
  /** KeyboardEvent.key values (letters lower-case; compared case-insensitively). */
  keys: string[];
  /** Ctrl or ⌘ held (default: neither). */
  command?: boolean;
  /** Shift must be held (true) or not (false); unset: either. */
  shift?: boolean;
  /** Also while typing in a text field. */
  typing?: boolean;
  action: Action;
  /** Stop the browser's default for this key when the action runs (Space scrolls, Ctrl Z undoes in fields…). */
  preventDefault?: boolean;
}

const tool = (key: string, t: Tool, shift?: boolean): KeyBinding => ({ keys: [key], action: `tool:${t}`, shift });

export const KEYMAP: readonly KeyBinding[] = [
  { keys: ['z'], command: true, shift: false, action: 'undo', preventDefault: true },
  { keys: ['z'], command: true, shift: true, action: 'redo', preventDefault: true },
  { keys: ['y'], command: true, action: 'redo', preventDefault: true },
  { keys: ['Escape'], typing: true, action: 'dismiss-question' },
  { keys: ['Escape'], typing: true, action: 'close-dialogs' },
  { keys: ['a'], command: true, action: 'select-all', preventDefault: true },
  { keys: ['g'], command: true, action: 'group', preventDefault: true },
  { keys: ['?'], action: 'help' },
  { keys: ['Escape'], action: 'cancel' },
  { keys: [' '], action: 'pause', preventDefault: true },
  { keys: ['.'], action: 'step' },
  { keys: ['0'], action: 'rest' },
  { keys: ['m'], action: 'toggle-mode' },
  { keys: ['u'], action: 'hud' },
  { keys: ['Delete', 'Backspace'], action: 'delete', preventDefault: true },
  ...[1, 2, 3, 4, 5, 6].map((n): KeyBinding => ({ keys: [String(n)], action: `overlay:${n - 1}` })),
  tool('v', 'select'),
  tool('c', 'control'),
  tool('h', 'hinge'),
  tool('j', 'weld'),
  tool('f', 'follow'),
  tool('l', 'rest-lattice'),
  tool('o', 'rest-rope'),
  tool('k', 'collision-open', false),
  tool('k', 'collision-closed', true),
  tool('w', 'wind'),
  tool('g', 'gravity'),
  tool('e', 'emitter'),
];

/** The shortcuts dialog's rows: the bindings of some actions (shown as their keys) and what they do. */
const HELP: readonly { actions: Action[]; text: string; shown?: string }[] = [
  { actions: ['undo'], text: 'Undo' },
  { actions: ['redo'], text: 'Redo' },
  { actions: ['toggle-mode'], text: 'Switch between Rig and Perform mode' },
  { actions: ['pause'], text: 'Pause / play (perform)' },
  { actions: ['step'], text: 'Step one frame (while paused)' },
  { actions: ['rest'], text: 'Reset to rest' },
  { actions: ['tool:select'], text: 'Select tool: click a handle, shift-click to add, drag a box' },
  { actions: ['tool:control'], text: 'Control handle tool' },
  { actions: ['tool:hinge', 'tool:weld'], text: 'Hinge / Weld attachment tool (click the point on a child layer)' },
  { actions: ['tool:follow'], text: 'Follow rig tool' },
  { actions: ['tool:rest-lattice', 'tool:rest-rope'], text: 'Rest pose rig: lattice / rope' },
  { actions: ['tool:collision-open', 'tool:collision-closed'], text: 'Collision rig: open / closed' },
  { actions: ['tool:wind', 'tool:gravity', 'tool:emitter'], text: 'Wind / Gravity / Emitter tool' },
  { actions: [], shown: 'Click', text: 'In a rig tool: add a response handle to the rig (chains follow click order)' },
  { actions: [], shown: 'Shift-click', text: 'In a rig tool: add the origin (or shift-click a control/attachment to use it)' },
  { actions: ['delete'], text: 'Delete the selected handles' },
  { actions: ['select-all'], text: 'Select every handle' },
  { actions: ['group'], text: 'Group the selected handles' },
  { actions: ['cancel'], text: 'Clear the selection, back to the Select tool' },
  { actions: [0, 1, 2, 3, 4, 5].map((n): Action => `overlay:${n}`), shown: '1 – 6', text: 'Overlays: handles, springs, references, collision, particles, mesh' },
  { actions: ['hud'], text: 'Timing HUD' },
  { actions: ['help'], text: 'This list' },
];

const KEY_NAMES: Record<string, string> = { ' ': 'Space', Escape: 'Esc' };

/** A binding as the user reads it: 'Ctrl/⌘ Z', 'Shift K', 'Delete, Backspace'. */
export function bindingLabel(b: KeyBinding): string {
  const keys = b.keys.map((k) => KEY_NAMES[k] ?? (k.length === 1 ? k.toUpperCase() : k)).join(', ');
  return `${b.shift ? 'Shift ' : ''}${b.command ? 'Ctrl/⌘ ' : ''}${keys}`;
}

/** The shortcuts dialog's rows, from the keymap: keys as shown, what they do. */
export function shortcutRows(keymap: readonly KeyBinding[] = KEYMAP): [string, string][] {
  return HELP.map((row) => {
    const sep = row.actions.length > 1 && row.actions.every((a) => a.startsWith('tool:')) ? ' / ' : ', ';
    const shown = row.shown ?? row.actions.flatMap((a) => keymap.filter((b) => b.action === a).map(bindingLabel)).join(sep);
    return [shown, row.text];
  });
}

/** The key shown on a tool's button: 'V', '⇧K'. */
export function toolKey(t: Tool): string {
  const b = KEYMAP.find((k) => k.action === `tool:${t}`);
  if (!b) return '';
  return `${b.shift ? '⇧' : ''}${b.keys[0].toUpperCase()}`;
}

export function matches(b: KeyBinding, e: KeyInput): boolean {
  const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
  if (!b.keys.includes(key)) return false;
  if (b.command ? !commandKey(e) : commandKey(e) || e.alt) return false;
  if (b.shift !== undefined && b.shift !== !!e.shift) return false;
  if (e.typing && !b.typing) return false;
  return true;
}

type Store = { getState(): EditorState };
/** An action's outcome: `false` means it did not apply (the next matching binding is tried). */
export type ActionHandler = () => boolean | void;

/** The editor's own actions on a store. */
export function editorActions(store: Store): Record<string, ActionHandler> {
  const s = () => store.getState();
  const actions: Record<string, ActionHandler> = {
    undo: () => void s().undo(),
    redo: () => void s().redo(),
    'select-all': () => s().select({ handles: s().doc?.handles.map((h) => h.id) ?? [] }),
    group: () => {
      const st = s();
      if (!st.doc || !st.selection.handles.length) return;
      const id = C.freshId(st.doc, 'group');
      st.apply('group handles', (d) => C.addGroup(d, st.selection.handles, `Group ${d.groups.length + 1}`, id).doc, { select: { group: id }, change: EDIT.rigs() });
    },
    delete: () => {
      const ids = s().selection.handles;
      if (!ids.length) return false;
      s().apply(ids.length > 1 ? `delete ${ids.length} handles` : 'delete handle', (d) => C.deleteHandles(d, ids), { select: { handles: [] }, change: EDIT.handles(s().doc!, ids) });
    },
    cancel: () => {
      s().select({ handles: [] });
      s().setTool('select');
    },
    'toggle-mode': () => s().setMode(s().mode === 'rig' ? 'perform' : 'rig'),
  };
  for (const b of KEYMAP) {
    if (!b.action.startsWith('tool:')) continue;
    const t = b.action.slice(5) as Tool;
    actions[b.action] = () => {
      if (s().mode !== 'rig') s().setMode('rig');
      s().setTool(t);
    };
  }
  return actions;
}

/**
 * Runs the first binding for a key whose action applies. Returns the binding that ran (the app
 * then honours its `preventDefault`), or null. An action with no handler is skipped.
 */
export function dispatchKey(e: KeyInput, handlers: Record<string, ActionHandler | undefined>, keymap: readonly KeyBinding[] = KEYMAP): KeyBinding | null {
  for (const b of keymap) {
    if (!matches(b, e)) continue;
    const run = handlers[b.action];
    if (!run) continue;
    if (run() === false) continue;
    return b;
  }
  return null;
}
