/**
 * Plain input events, the editor's only input: what a pointer or a key did, with no DOM in it.
 * The app translates browser events into these (src/app/stageInput.ts, src/app/App.tsx); tests
 * write them directly (tests/editor/TestEditor.ts).
 */

export interface Modifiers {
  shift?: boolean;
  /** Ctrl (or ⌘ on a Mac: pass it as `meta`; both count as the command modifier). */
  ctrl?: boolean;
  meta?: boolean;
  alt?: boolean;
}

/** A pointer at a stage point: CSS pixels relative to the stage's canvas (not character space). */
export interface PointerInput extends Modifiers {
  x: number;
  y: number;
  /** Which pointer (a finger, the mouse, a pen); one gesture follows one pointer. */
  id?: number;
  /** The mouse button (0 primary); other pointer types always count as primary. */
  button?: number;
  mouse?: boolean;
}

export interface KeyInput extends Modifiers {
  /** KeyboardEvent.key: 'z', 'Z', 'Escape', ' ', '1', 'Delete'… */
  key: string;
  /** The focus is in a text field (typing there must not run shortcuts, except the few marked). */
  typing?: boolean;
}

/** Ctrl or ⌘. */
export const commandKey = (m: Modifiers): boolean => !!(m.ctrl || m.meta);
