/**
 * An export frame drawn on the CPU (raster.ts) instead of Pixi's WebGL: the same picture the
 * export stage draws (src/render/stage.ts with only the particles overlay on, offscreen.ts):
 *
 * - the background: a chosen colour over the whole frame, or the document's own over the
 *   document's area (letterboxed by the stage's fit), or nothing (transparent);
 * - every layer's mesh with its simulated vertices, in the stage's draw order (layer `order`,
 *   then document order), with its visibility, opacity and blend mode, and the image a swap set
 *   shows (alternatives by `alternativeKey`, toggles invert visibility), as `Stage.showSwaps`;
 * - the particles as the stage's dots (radius 2.5 px, #2266cc at 0.65: an export stage has no
 *   particle images).
 *
 * No DOM: the textures come in as premultiplied pixels.
 */
import type { Simulation } from '../core/sim/simulation';
import { alternativeKey, type SwapState } from '../core/sim/swaps';
import { Raster, parseColour, type RasterBlend, type RasterTexture, type RasterTransform } from './raster';
import type { Background } from './offscreen';

const WHITE: RasterTexture = { width: 1, height: 1, data: new Uint8Array([255, 255, 255, 255]) };
const DOT = { radius: 2.5, colour: parseColour(0x2266cc), alpha: 0.65 };

type Rgb = [number, number, number];

interface LayerDraw {
  id: string;
  uv: Float32Array;
  triangles: ArrayLike<number>;
  visible: boolean;
  opacity: number;
  blend: RasterBlend;
}

export class RasterStage {
  readonly raster: Raster;
  /** Canvas pixel = character × scale + offset, as `Stage.fit`. */
  readonly transform: RasterTransform;
  private readonly layers: LayerDraw[];
  private readonly fill: { rect: [number, number, number, number]; colour: Rgb } | null;
  /** Trigger state whose swaps and toggles are drawn (a replay's). */
  swaps: SwapState | null = null;

  /**
   * `sim` carries the background to draw for `document` (TakeReplay's `transparent` option);
   * `colourOf` reads a CSS colour (default: hex only; the worker passes Pixi's parser).
   */
  constructor(
    private readonly sim: Simulation,
    private readonly textures: Map<string, RasterTexture>,
    readonly width: number,
    readonly height: number,
    background: Background,
    colourOf: (css: string) => Rgb = parseColour,
  ) {
    this.raster = new Raster(width, height);
    const doc = sim.character.doc;
    const [dw, dh] = doc.size;
    const s = Math.min(width / dw, height / dh);
    this.transform = { scale: s, x: (width - dw * s) / 2, y: (height - dh * s) / 2 };
    const t = this.transform;
    if (background.kind === 'colour') this.fill = { rect: [0, 0, width, height], colour: colourOf(background.colour) };
    else if (background.kind === 'document' && doc.background) this.fill = { rect: [t.x, t.y, t.x + dw * s, t.y + dh * s], colour: colourOf(doc.background) };
    else this.fill = null;
    const byId = new Map(doc.layers.map((l, i) => [l.id, { l, i }]));
    const rank = (id: string) => {
      const d = byId.get(id);
      return d ? d.l.order * 1e6 + d.i : 0;
    };
    this.layers = sim.character.layers
      .map((l) => {
        const d = byId.get(l.def.id)?.l;
        return {
          id: l.def.id,
          uv: l.geometry.uv,
          triangles: l.geometry.mesh.triangles,
          visible: d ? d.visible !== false : true,
          opacity: d ? (d.opacity ?? 1) : 1,
          blend: (d?.blend ?? 'normal') as RasterBlend,
        };
      })
      .sort((a, b) => rank(a.id) - rank(b.id));
  }

  /** Draws the simulation's current frame; returns the raster holding it. */
  draw(): Raster {
    const r = this.raster;
    const f = this.fill;
    // A background over the whole frame writes every pixel: no clearing first.
    if (!f || f.rect[0] > 0 || f.rect[1] > 0 || f.rect[2] < this.width || f.rect[3] < this.height) r.clear();
    if (f) r.fillRect(...f.rect, f.colour);
    const t = this.transform;
    const swaps = this.swaps;
    for (const l of this.layers) {
      let visible = l.visible;
      let texture = this.textures.get(l.id);
      if (swaps && swaps.layers.has(l.id)) {
        const { alternative, toggled } = swaps.layer(l.id);
        if (alternative !== null) texture = this.textures.get(alternativeKey(l.id, alternative)) ?? texture;
        visible = visible !== toggled;
      }
      if (!visible) continue;
      r.drawMesh(this.sim.layerVertices(l.id), l.uv, l.triangles, texture ?? WHITE, t, l.opacity, l.blend);
    }
    for (const [x, y] of this.sim.particles()) r.fillCircle(x * t.scale + t.x, y * t.scale + t.y, DOT.radius, DOT.colour, DOT.alpha);
    return r;
  }
}
