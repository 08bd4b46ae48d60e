/**
 * A Stage of its own for offline rendering, of exactly the export size, resolution 1, no editing
 * overlays, never resized by a window: in an export worker on an OffscreenCanvas
 * (`Stage.createOffscreen`), or on the page in a hidden host (the fallback where workers cannot
 * draw WebGL). A chosen background colour is drawn by the same WebGL renderer (a rectangle under
 * the character), so a video frame is taken straight from the WebGL canvas; only GIF export reads
 * pixels back (through a 2D canvas).
 */
import { Color, Graphics, type Texture } from 'pixi.js';
import { Stage, type OverlayFlags } from '../render/stage';
import type { Simulation } from '../core/sim/simulation';
export { frameDrawer } from './frames';

export type Background = { kind: 'document' } | { kind: 'colour'; colour: string } | { kind: 'transparent' };

const COLOUR_RECT = 'export-background';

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
  if (background.kind === 'colour') {
    const rect = new Graphics().rect(0, 0, width, height).fill({ color: background.colour });
    rect.label = COLOUR_RECT;
    stage.app.stage.addChildAt(rect, 0);
  }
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
 * A faster way to draw an export frame with a solid background. Drawn as a rectangle, a
 * background costs software WebGL (SwiftShader) more than the whole character: every pixel runs
 * Pixi's batch shader. Here the whole pixels of the rectangle are cleared to its colour instead
 * (glClear with a scissor box, nearly free), and only the fractional pixel rows and columns at
 * its edges are still drawn by Pixi, so the picture is the same as the rectangle's. Returns the
 * function that renders the current frame.
 */
export function clearedBackgroundRenderer(stage: Stage, canvas: HTMLCanvasElement | OffscreenCanvas, sim: Simulation, width: number, height: number, background: Background): () => void {
  const gl = canvas.getContext('webgl2') ?? canvas.getContext('webgl');
  const colour = background.kind === 'colour' ? background.colour : background.kind === 'document' ? sim.character.doc.background : undefined;
  if (!gl || !colour) return () => stage.render();
  // The rectangle in canvas pixels: the whole frame for a chosen colour, the document's area for its own.
  const [x0, y0] = background.kind === 'colour' ? [0, 0] : stage.toCanvas(0, 0);
  const [x1, y1] = background.kind === 'colour' ? [width, height] : stage.toCanvas(...sim.character.doc.size);
  const [ix0, iy0, ix1, iy1] = [Math.max(0, Math.ceil(x0 - 1e-9)), Math.max(0, Math.ceil(y0 - 1e-9)), Math.min(width, Math.floor(x1 + 1e-9)), Math.min(height, Math.floor(y1 + 1e-9))];
  stage.backdropVisible = false;
  for (const c of stage.app.stage.children.filter((c) => c.label === COLOUR_RECT)) c.visible = false;
  // The edge strips, in character space (the world's coordinates).
  const edges = new Graphics();
  const strip = (a: [number, number], b: [number, number]) => {
    const [p, q] = [stage.toCharacter(...a), stage.toCharacter(...b)];
    if (b[0] - a[0] > 1e-9 && b[1] - a[1] > 1e-9) edges.rect(p[0], p[1], q[0] - p[0], q[1] - p[1]);
  };
  strip([x0, y0], [x1, iy0]);
  strip([x0, iy1], [x1, y1]);
  strip([x0, iy0], [ix0, iy1]);
  strip([ix1, iy0], [x1, iy1]);
  edges.fill({ color: colour });
  stage.world.addChildAt(edges, 0);
  const [r, g, b] = new Color(colour).toRgbArray();
  return () => {
    stage.sync();
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.disable(gl.SCISSOR_TEST);
    gl.clearColor(0, 0, 0, 0);
    gl.clear(gl.COLOR_BUFFER_BIT);
    if (ix1 > ix0 && iy1 > iy0) {
      gl.enable(gl.SCISSOR_TEST);
      // WebGL's scissor box counts rows from the bottom.
      gl.scissor(ix0, height - iy1, ix1 - ix0, iy1 - iy0);
      gl.clearColor(r, g, b, 1);
      gl.clear(gl.COLOR_BUFFER_BIT);
      gl.disable(gl.SCISSOR_TEST);
    }
    stage.renderer.render({ container: stage.app.stage, clear: false });
  };
}
