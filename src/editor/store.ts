/**
 * The editor's state (zustand). The character document is the state: every edit is a command
 * (a pure function, commands.ts) applied through `apply`, which pushes the previous document on
 * the undo stack. Documents are immutable, so undo and redo restore the exact document.
 *
 * Continuous gestures (a slider drag, typing a number) pass a `coalesce` key: consecutive edits
 * with the same key merge into one undo step.
 */
import { create } from 'zustand';
import type { CharacterDocument } from '../core/format/types';
import type { RigKind } from './commands';

export type Tool =
  | 'select'
  | 'control'
  | 'hinge'
  | 'weld'
  | RigKind
  | 'wind'
  | 'gravity'
  | 'emitter';

export type Mode = 'rig' | 'perform';

export interface HistoryEntry {
  doc: CharacterDocument;
  label: string;
}

export interface Selection {
  handles: string[];
  layer: string | null;
  rig: string | null;
  group: string | null;
  emitter: string | null;
}

const EMPTY_SELECTION: Selection = { handles: [], layer: null, rig: null, group: null, emitter: null };
export const HISTORY_LIMIT = 300;

export interface EditorState {
  projectId: string | null;
  doc: CharacterDocument | null;
  past: HistoryEntry[];
  future: HistoryEntry[];
  /** Key of the last coalescing edit; any other edit, undo or redo ends the gesture. */
  coalesceKey: string | null;
  selection: Selection;
  tool: Tool;
  mode: Mode;
  /** Last command error, shown to the user (the document is unchanged). */
  message: { text: string; kind: 'error' | 'info' } | null;
  /** Bumped on every document change (edits, undo, redo, open). */
  revision: number;

  open(projectId: string, doc: CharacterDocument): void;
  close(): void;
  /** Applies a command. A command that throws changes nothing and reports its message. Returns whether the document changed. */
  apply(label: string, command: (doc: CharacterDocument) => CharacterDocument, options?: { coalesce?: string; select?: Partial<Selection> }): boolean;
  /** Ends a coalescing gesture (pointer up), so the next edit is a new undo step. */
  endGesture(): void;
  undo(): boolean;
  redo(): boolean;
  canUndo(): boolean;
  canRedo(): boolean;
  select(patch: Partial<Selection>): void;
  setTool(tool: Tool): void;
  setMode(mode: Mode): void;
  say(text: string, kind?: 'error' | 'info'): void;
}

/** Drops selected ids the document no longer has (after undo, delete...). */
export function sanitizeSelection(sel: Selection, doc: CharacterDocument | null): Selection {
  if (!doc) return EMPTY_SELECTION;
  const hs = new Set(doc.handles.map((h) => h.id));
  const handles = sel.handles.filter((h) => hs.has(h));
  const layer = sel.layer && doc.layers.some((l) => l.id === sel.layer) ? sel.layer : null;
  const rig = sel.rig && doc.rigs.some((r) => r.id === sel.rig) ? sel.rig : null;
  const group = sel.group && doc.groups.some((g) => g.id === sel.group) ? sel.group : null;
  const emitter = sel.emitter && doc.emitters.some((e) => e.id === sel.emitter) ? sel.emitter : null;
  if (handles.length === sel.handles.length && layer === sel.layer && rig === sel.rig && group === sel.group && emitter === sel.emitter) return sel;
  return { handles, layer, rig, group, emitter };
}

export const createEditorStore = () =>
  create<EditorState>((set, get) => ({
    projectId: null,
    doc: null,
    past: [],
    future: [],
    coalesceKey: null,
    selection: EMPTY_SELECTION,
    tool: 'select',
    mode: 'rig',
    message: null,
    revision: 0,

    open(projectId, doc) {
      // A character that can already be performed opens live; fresh artwork opens for rigging.
      const mode: Mode = doc.handles.some((h) => h.kind === 'control') ? 'perform' : 'rig';
      set((s) => ({ projectId, doc, past: [], future: [], coalesceKey: null, selection: { ...EMPTY_SELECTION, layer: doc.layers[0]?.id ?? null }, mode, tool: 'select', message: null, revision: s.revision + 1 }));
    },

    close() {
      set((s) => ({ projectId: null, doc: null, past: [], future: [], coalesceKey: null, selection: EMPTY_SELECTION, revision: s.revision + 1 }));
    },

    apply(label, command, options = {}) {
      const s = get();
      if (!s.doc) return false;
      let next: CharacterDocument;
      try {
        next = command(s.doc);
      } catch (e) {
        set({ message: { text: (e as Error).message, kind: 'error' }, coalesceKey: null });
        return false;
      }
      if (next === s.doc) {
        if (options.select) set({ selection: sanitizeSelection({ ...s.selection, ...options.select }, s.doc) });
        return false;
      }
      const merge = options.coalesce !== undefined && options.coalesce === s.coalesceKey && s.past.length > 0;
      const past = merge ? s.past : [...s.past, { doc: s.doc, label }].slice(-HISTORY_LIMIT);
      const selection = sanitizeSelection(options.select ? { ...s.selection, ...options.select } : s.selection, next);
      set({ doc: next, past, future: [], coalesceKey: options.coalesce ?? null, selection, message: null, revision: s.revision + 1 });
      return true;
    },

    endGesture() {
      if (get().coalesceKey !== null) set({ coalesceKey: null });
    },

    undo() {
      const s = get();
      const last = s.past[s.past.length - 1];
      if (!last || !s.doc) return false;
      set({
        doc: last.doc,
        past: s.past.slice(0, -1),
        future: [{ doc: s.doc, label: last.label }, ...s.future],
        coalesceKey: null,
        selection: sanitizeSelection(s.selection, last.doc),
        message: { text: `Undid ${last.label}`, kind: 'info' },
        revision: s.revision + 1,
      });
      return true;
    },

    redo() {
      const s = get();
      const next = s.future[0];
      if (!next || !s.doc) return false;
      set({
        doc: next.doc,
        past: [...s.past, { doc: s.doc, label: next.label }],
        future: s.future.slice(1),
        coalesceKey: null,
        selection: sanitizeSelection(s.selection, next.doc),
        message: { text: `Redid ${next.label}`, kind: 'info' },
        revision: s.revision + 1,
      });
      return true;
    },

    canUndo: () => get().past.length > 0,
    canRedo: () => get().future.length > 0,

    select(patch) {
      set((s) => ({ selection: sanitizeSelection({ ...s.selection, ...patch }, s.doc) }));
    },

    setTool(tool) {
      set({ tool, coalesceKey: null });
    },

    setMode(mode) {
      set({ mode, coalesceKey: null });
    },

    say(text, kind = 'info') {
      set({ message: { text, kind } });
    },
  }));

/** The app's editor store. */
export const useEditor = createEditorStore();
