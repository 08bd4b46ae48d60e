/** The app's long-lived objects (one stage, one running character, one set of tools) and its view state. */
import type { Stage } from '../render/stage';
import type { Session, SessionStatus } from './session';
import type { bindStageTools } from './stageInput';
import { create } from 'zustand';
import { DEFAULT_OVERLAYS, type OverlayFlags } from '../render/stage';

/** Made by the App (one per mounted editor) and handed to what needs it; filled in once the stage is up. */
export interface AppRuntime {
  stage: Stage | null;
  session: Session | null;
  tools: ReturnType<typeof bindStageTools> | null;
}

export const createRuntime = (): AppRuntime => ({ stage: null, session: null, tools: null });

export interface ExampleEntry {
  name: string;
  title: string;
  figure?: string;
  rigs?: string[];
}

/** View state (not part of the document, not undoable). */
interface ViewState {
  examples: ExampleEntry[];
  overlays: OverlayFlags;
  hud: boolean;
  paused: boolean;
  help: boolean;
  projects: boolean;
  gallery: boolean;
  panels: boolean;
  session: SessionStatus;
  saved: 'saved' | 'saving' | 'error';
  saveError: string | null;
  notes: string[];
  set: (patch: Partial<Omit<ViewState, 'set'>>) => void;
}

export const useView = create<ViewState>((set) => ({
  examples: [],
  overlays: { ...DEFAULT_OVERLAYS },
  hud: false,
  paused: false,
  help: false,
  projects: false,
  gallery: false,
  panels: true,
  session: { busy: false, progress: null, text: '', error: null, version: 0 },
  saved: 'saved',
  saveError: null,
  notes: [],
  set: (patch) => set(patch),
}));
