/**
 * A Stage of its own for offline rendering, of exactly the export size, resolution 1, no editing
 * overlays, never resized by a window: in an export worker on an OffscreenCanvas
 * (`Stage.createOffscreen`), or on the page in a hidden host (the fallback where workers cannot
 * draw WebGL). A chosen background colour is drawn by the same WebGL renderer (a rectangle under
 * the character), so a video frame is taken straight from the WebGL canvas; only GIF export reads
 * pixels back (through a 2D canvas).
 */
import { Graphics, type Texture } from 'pixi.js';
import { Stage, type OverlayFlags } from '../render/stage';
import type { Simulation } from '../core/sim/simulation';
import type { TakeReplay } from '../core/take/replay';
import type { RangeTiming } from './encode';

export type Background = { kind: 'document' } | { kind: 'colour'; colour: string } | { kind: 'transparent' };

/** Only the particles (rain, petals) are part of the picture; every editing overlay is off. */
const PICTURE_ONLY: OverlayFlags = { handles: false, springs: false, references: false, collision: false, particles: true, mesh: false };

/**
 * Sets a fresh stage up for export. `sim` must already carry the background it should draw: its
 * document's own for `document`, none otherwise (TakeReplay's `transparent` option).
 */
export function dressExportStage(stage: Stage, sim: Simulation, textures: Map<string, Texture>, width: number, height: number, background: Background): void {
  stage.renderer.resize(width, height, 1);
  stage.overlays = { ...PICTURE_ONLY };
  stage.setCharacter(sim, textures);
  stage.fit();
  if (background.kind === 'colour') stage.app.stage.addChildAt(new Graphics().rect(0, 0, width, height).fill({ color: background.colour }), 0);
}

/** Reads a canvas's RGBA pixels (not premultiplied), top row first, through a 2D canvas of its size. */
export function pixelReader(source: HTMLCanvasElement | OffscreenCanvas, width: number, height: number): () => Uint8ClampedArray {
  const ctx = new OffscreenCanvas(width, height).getContext('2d', { willReadFrequently: true });
  if (!ctx) throw new Error('export: no 2D canvas to read GIF pixels through');
  return () => {
    ctx.clearRect(0, 0, width, height);
    ctx.drawImage(source, 0, 0);
    return ctx.getImageData(0, 0, width, height).data;
  };
}

/** The page fallback: a stage in a hidden host element. */
export class OffscreenStage {
  readonly pixels: () => Uint8ClampedArray;

  private constructor(
    readonly stage: Stage,
    private readonly host: HTMLDivElement,
    readonly width: number,
    readonly height: number,
  ) {
    this.pixels = pixelReader(this.canvas, width, height);
  }

  /** The WebGL canvas frames are taken from. */
  get canvas(): HTMLCanvasElement {
    return this.stage.app.canvas;
  }

  static async create(sim: Simulation, textures: Map<string, Texture>, width: number, height: number, background: Background): Promise<OffscreenStage> {
    const host = document.createElement('div');
    host.setAttribute('aria-hidden', 'true');
    host.dataset.export = 'stage';
    Object.assign(host.style, { position: 'fixed', left: '-20000px', top: '0', width: `${width}px`, height: `${height}px`, pointerEvents: 'none', overflow: 'hidden' });
    document.body.appendChild(host);
    const stage = await Stage.create(host, { preserveDrawingBuffer: true });
    // Never follow the host's size: the export size is fixed.
    stage.app.resizeTo = null as unknown as HTMLElement;
    dressExportStage(stage, sim, textures, width, height, background);
    return new OffscreenStage(stage, host, width, height);
  }

  /** Renders the simulation's current frame onto `canvas`. */
  draw(): HTMLCanvasElement {
    this.stage.render();
    return this.canvas;
  }

  destroy(): void {
    this.stage.destroy();
    this.host.remove();
  }
}

/**
 * Draws output frame k: replays the take up to the frame the schedule shows there (forwards
 * only), then renders. Timing goes to `simulateMs` and `drawMs`.
 */
export function frameDrawer<C extends HTMLCanvasElement | OffscreenCanvas>(replay: TakeReplay, schedule: number[], render: () => C): (k: number, timing: RangeTiming) => Promise<C> {
  return async (k, timing) => {
    const a = performance.now();
    replay.seek(schedule[k]);
    const b = performance.now();
    const canvas = render();
    timing.simulateMs += b - a;
    timing.drawMs += performance.now() - b;
    return canvas;
  };
}
