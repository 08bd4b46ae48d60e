/**
 * The editor's state (zustand). The character document is the state: every edit is a command
 * (a pure function, commands.ts) applied through `apply`, which pushes the previous document on
 * the undo stack. Documents are immutable, so undo and redo restore the exact document.
 *
 * Continuous gestures (a slider drag, typing a number) pass a `coalesce` key: consecutive edits
 * with the same key merge into one undo step.
 *
 * An edit carries its kind (changes.ts: `change`, e.g. EDIT.params([rig])) from the command to
 * the running character: `lastEdit` says, for the newest document, which document it replaced
 * and what that invalidates. Undo and redo carry the kind of the step they undo or redo (the
 * inverse of an edit touches what the edit touched); a coalesced step carries every kind merged
 * into it. Unknown (null): a document opened whole, or an edit applied without a kind.
 */
import { create } from 'zustand';
import type { CharacterDocument } from '../core/format/types';
import type { RigKind } from './commands';
import { mergeChanges, type ChangeSet, type Edit } from './changes';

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
  /** What the step between this document and its neighbour (the next one in `past`, the previous in `future`) changes; null: unknown. */
  change: ChangeSet | null;
}

/** The newest document change: from which document, to which, and what it invalidates (null: unknown). */
export type LastEdit = Edit;

export interface ApplyOptions {
  coalesce?: string;
  select?: Partial<Selection>;
  /** What the command changes (changes.ts, EDIT); without it the session compares documents. */
  change?: ChangeSet;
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
  /** The newest document change and its kind (null when no document is open). */
  lastEdit: LastEdit | null;

  open(projectId: string, doc: CharacterDocument): void;
  close(): void;
  /** Applies a command. A command that throws changes nothing and reports its message. Returns whether the document changed. */
  apply(label: string, command: (doc: CharacterDocument) => CharacterDocument, options?: ApplyOptions): boolean;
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
    lastEdit: null,

    open(projectId, doc) {
      // A character that can already be performed opens live; fresh artwork opens for rigging.
      const mode: Mode = doc.handles.some((h) => h.kind === 'control') ? 'perform' : 'rig';
      set((s) => ({ projectId, doc, past: [], future: [], coalesceKey: null, selection: { ...EMPTY_SELECTION, layer: doc.layers[0]?.id ?? null }, mode, tool: 'select', message: null, revision: s.revision + 1, lastEdit: { from: null, to: doc, change: null } }));
    },

    close() {
      set((s) => ({ projectId: null, doc: null, past: [], future: [], coalesceKey: null, selection: EMPTY_SELECTION, revision: s.revision + 1, lastEdit: null }));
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
      const change = options.change ?? null;
      const merge = options.coalesce !== undefined && options.coalesce === s.coalesceKey && s.past.length > 0;
      const top = s.past[s.past.length - 1];
      const past = merge ? [...s.past.slice(0, -1), { ...top, change: top.change && change && mergeChanges(top.change, change) }] : [...s.past, { doc: s.doc, label, change }].slice(-HISTORY_LIMIT);
      const selection = sanitizeSelection(options.select ? { ...s.selection, ...options.select } : s.selection, next);
      set({ doc: next, past, future: [], coalesceKey: options.coalesce ?? null, selection, message: null, revision: s.revision + 1, lastEdit: { from: s.doc, to: next, change } });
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
        future: [{ doc: s.doc, label: last.label, change: last.change }, ...s.future],
        coalesceKey: null,
        selection: sanitizeSelection(s.selection, last.doc),
        message: { text: `Undid ${last.label}`, kind: 'info' },
        revision: s.revision + 1,
        lastEdit: { from: s.doc, to: last.doc, change: last.change },
      });
      return true;
    },

    redo() {
      const s = get();
      const next = s.future[0];
      if (!next || !s.doc) return false;
      set({
        doc: next.doc,
        past: [...s.past, { doc: s.doc, label: next.label, change: next.change }],
        future: s.future.slice(1),
        coalesceKey: null,
        selection: sanitizeSelection(s.selection, next.doc),
        message: { text: `Redid ${next.label}`, kind: 'info' },
        revision: s.revision + 1,
        lastEdit: { from: s.doc, to: next.doc, change: next.change },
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
