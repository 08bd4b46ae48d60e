/**
 * A Stage of its own for offline rendering: a hidden host of exactly the export size, resolution
 * 1, no overlays, never resized by the window; each frame is composited onto a 2D canvas over
 * the chosen background (or left transparent).
 */
import type { Texture } from 'pixi.js';
import { Stage } from '../render/stage';
import type { Simulation } from '../core/sim/simulation';

export type Background = { kind: 'document' } | { kind: 'colour'; colour: string } | { kind: 'transparent' };

export class OffscreenStage {
  readonly canvas: HTMLCanvasElement;
  readonly ctx: CanvasRenderingContext2D;

  private constructor(
    readonly stage: Stage,
    private readonly host: HTMLDivElement,
    readonly width: number,
    readonly height: number,
    private readonly fill: string | null,
  ) {
    this.canvas = document.createElement('canvas');
    this.canvas.width = width;
    this.canvas.height = height;
    this.ctx = this.canvas.getContext('2d', { willReadFrequently: true, alpha: true })!;
  }

  /** `sim` must already carry the background it should draw (none unless `document`). */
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
    const fill = background.kind === 'colour' ? background.colour : null;
    return new OffscreenStage(stage, host, width, height, fill);
  }

  /** Renders the simulation's current frame; the result is on `canvas`. */
  draw(): HTMLCanvasElement {
    this.stage.render();
    const ctx = this.ctx;
    ctx.clearRect(0, 0, this.width, this.height);
    if (this.fill) {
      ctx.fillStyle = this.fill;
      ctx.fillRect(0, 0, this.width, this.height);
    }
    ctx.drawImage(this.stage.app.canvas, 0, 0, this.width, this.height);
    return this.canvas;
  }

  pixels(): Uint8ClampedArray {
    return this.ctx.getImageData(0, 0, this.width, this.height).data;
  }

  destroy(): void {
    this.stage.destroy();
    this.host.remove();
  }
}
