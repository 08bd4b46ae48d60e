/**
 * A Stage of its own for offline rendering: a hidden host of exactly the export size, resolution
 * 1, no editing overlays, never resized by the window. A chosen background colour is drawn by
 * the same WebGL renderer (a rectangle under the character), so a video frame is taken straight
 * from the WebGL canvas; only GIF export reads pixels back (through a 2D canvas).
 */
import { Graphics, type Texture } from 'pixi.js';
import { Stage } from '../render/stage';
import type { Simulation } from '../core/sim/simulation';

export type Background = { kind: 'document' } | { kind: 'colour'; colour: string } | { kind: 'transparent' };

export class OffscreenStage {
  private ctx: CanvasRenderingContext2D | null = null;

  private constructor(
    readonly stage: Stage,
    private readonly host: HTMLDivElement,
    readonly width: number,
    readonly height: number,
  ) {}

  /** The WebGL canvas frames are taken from. */
  get canvas(): HTMLCanvasElement {
    return this.stage.app.canvas;
  }

  /**
   * `sim` must already carry the background it should draw: its document's own for
   * `document`, none otherwise (TakeReplay's `transparent` option).
   */
  static async create(sim: Simulation, textures: Map<string, Texture>, width: number, height: number, background: Background): Promise<OffscreenStage> {
    const host = document.createElement('div');
    host.setAttribute('aria-hidden', 'true');
    host.dataset.export = 'stage';
    Object.assign(host.style, { position: 'fixed', left: '-20000px', top: '0', width: `${width}px`, height: `${height}px`, pointerEvents: 'none', overflow: 'hidden' });
    document.body.appendChild(host);
    const stage = await Stage.create(host, { preserveDrawingBuffer: true });
    const app = stage.app as unknown as { resizeTo: unknown };
    app.resizeTo = null;
    stage.renderer.resize(width, height, 1);
    // Only the particles (rain, petals) are part of the picture; every editing overlay is off.
    stage.overlays = Object.fromEntries(Object.keys(stage.overlays).map((k) => [k, k === 'particles'])) as unknown as Stage['overlays'];
    stage.setCharacter(sim, textures);
    stage.fit();
    if (background.kind === 'colour') stage.app.stage.addChildAt(new Graphics().rect(0, 0, width, height).fill({ color: background.colour }), 0);
    return new OffscreenStage(stage, host, width, height);
  }

  /** Renders the simulation's current frame onto `canvas`. */
  draw(): HTMLCanvasElement {
    this.stage.render();
    return this.canvas;
  }

  /** The drawn frame's RGBA pixels (not premultiplied), top row first. */
  pixels(): Uint8ClampedArray {
    if (!this.ctx) {
      const c = document.createElement('canvas');
      c.width = this.width;
      c.height = this.height;
      this.ctx = c.getContext('2d', { willReadFrequently: true })!;
    }
    this.ctx.clearRect(0, 0, this.width, this.height);
    this.ctx.drawImage(this.canvas, 0, 0);
    return this.ctx.getImageData(0, 0, this.width, this.height).data;
  }

  destroy(): void {
    this.stage.destroy();
    this.host.remove();
  }
}
