/** UI state (zustand). The character's running state lives in the Player, not here. */
import { create } from 'zustand';
import type { OverlayFlags } from '../render/stage';

export interface ExampleEntry {
  name: string;
  title: string;
  figure?: string;
  rigs?: string[];
}

interface UiState {
  examples: ExampleEntry[];
  current: string | null;
  status: string;
  error: string | null;
  progress: number | null;
  overlays: OverlayFlags;
  hiddenLayers: string[];
  paused: boolean;
  set: (patch: Partial<Omit<UiState, 'set'>>) => void;
}

export const useUi = create<UiState>((set) => ({
  examples: [],
  current: null,
  status: 'Starting…',
  error: null,
  progress: null,
  overlays: { handles: true, references: false, particles: true, mesh: false },
  hiddenLayers: [],
  paused: false,
  set: (patch) => set(patch),
}));
