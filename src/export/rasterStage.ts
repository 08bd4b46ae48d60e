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
import { DirtyRegion, Raster, parseColour, type RasterBlend, type RasterTexture, type RasterTransform } from './raster';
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
  /** What the last frame drew of it: its vertices (character space; null when not drawn) and texture. */
  drawn: Float64Array | null;
  drawnTexture: RasterTexture | null;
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
   * Redraw only what changed since the last frame (default): the tiles under every triangle of a
   * layer that moved, changed image or visibility (where it was and where it is) and under the
   * particles when they moved; the other pixels keep the last frame's, which are what a full draw
   * would give them (nothing covering them changed), so the frame is the same bit for bit.
   * False: every pixel every frame.
   */
  incremental = true;
  private readonly region: DirtyRegion;
  /** Whether the raster holds a whole frame drawn by this stage (false at first and after a failed draw). */
  private valid = false;
  private drawnParticles: number[] = [];
  /** How many pixels the last draw redrew (the whole frame, or its dirty tiles; 0 when nothing changed). */
  redrawnPixels = 0;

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
          drawn: null,
          drawnTexture: null,
        };
      })
      .sort((a, b) => rank(a.id) - rank(b.id));
    this.region = new DirtyRegion(width, height);
  }

  /** Draws the simulation's current frame; returns the raster holding it. */
  draw(): Raster {
    const r = this.raster;
    const t = this.transform;
    // What each layer shows this frame.
    const shown: (RasterTexture | null)[] = [];
    const swaps = this.swaps;
    for (const l of this.layers) {
      let visible = l.visible;
      let texture = this.textures.get(l.id);
      if (swaps && swaps.layers.has(l.id)) {
        const { alternative, toggled } = swaps.layer(l.id);
        if (alternative !== null) texture = this.textures.get(alternativeKey(l.id, alternative)) ?? texture;
        visible = visible !== toggled;
      }
      shown.push(visible ? (texture ?? WHITE) : null);
    }
    const particles = this.sim.particles();
    const region = this.region;
    region.reset();
    if (!this.incremental || !this.valid) region.markAll();
    else {
      this.layers.forEach((l, i) => {
        const verts = shown[i] ? this.sim.layerVertices(l.id) : null;
        if (sameDraw(l, verts, shown[i])) return;
        if (l.drawn) markMesh(region, l.drawn, l.triangles, t);
        if (verts) markMesh(region, verts, l.triangles, t);
      });
      if (!sameParticles(this.drawnParticles, particles)) {
        markDots(region, this.drawnParticles, t);
        markDots(region, particles.flat(), t);
      }
    }
    region.seal();
    this.redrawnPixels = region.area();
    if (region.empty) return r;
    this.valid = false;
    r.clip = region.whole ? null : region;
    try {
      const f = this.fill;
      // A background over the whole frame writes every pixel: no clearing first.
      if (!f || f.rect[0] > 0 || f.rect[1] > 0 || f.rect[2] < this.width || f.rect[3] < this.height) r.clear();
      if (f) r.fillRect(...f.rect, f.colour);
      this.layers.forEach((l, i) => {
        const texture = shown[i];
        const verts = texture ? this.sim.layerVertices(l.id) : null;
        if (verts && texture) r.drawMesh(verts, l.uv, l.triangles, texture, t, l.opacity, l.blend);
        l.drawn = verts ? copyInto(l.drawn, verts) : null;
        l.drawnTexture = texture;
      });
      for (const [x, y] of particles) r.fillCircle(x * t.scale + t.x, y * t.scale + t.y, DOT.radius, DOT.colour, DOT.alpha);
      this.drawnParticles = particles.flat();
    } finally {
      r.clip = null;
    }
    this.valid = true;
    return r;
  }
}

/** Whether a layer draws the same as in the last frame: same image (or hidden both times) and the same vertices. */
function sameDraw(l: LayerDraw, verts: Float64Array | null, texture: RasterTexture | null): boolean {
  if (texture !== l.drawnTexture) return false;
  const d = l.drawn;
  if (!verts || !d) return !verts && !d;
  if (d.length !== verts.length) return false;
  for (let i = 0; i < d.length; i++) if (d[i] !== verts[i]) return false;
  return true;
}

function sameParticles(a: number[], b: [number, number][]): boolean {
  if (a.length !== 2 * b.length) return false;
  for (let i = 0; i < b.length; i++) if (a[2 * i] !== b[i][0] || a[2 * i + 1] !== b[i][1]) return false;
  return true;
}

function copyInto(out: Float64Array | null, v: Float64Array): Float64Array {
  if (!out || out.length !== v.length) return Float64Array.from(v);
  out.set(v);
  return out;
}

/** Marks the pixels each triangle of a mesh can draw (its box in canvas pixels, with a pixel to spare). */
function markMesh(region: DirtyRegion, verts: Float64Array, triangles: ArrayLike<number>, t: RasterTransform): void {
  for (let k = 0; k + 2 < triangles.length; k += 3) {
    const a = 2 * triangles[k], b = 2 * triangles[k + 1], c = 2 * triangles[k + 2];
    const ax = verts[a] * t.scale + t.x, bx = verts[b] * t.scale + t.x, cx = verts[c] * t.scale + t.x;
    const ay = verts[a + 1] * t.scale + t.y, by = verts[b + 1] * t.scale + t.y, cy = verts[c + 1] * t.scale + t.y;
    region.mark(Math.min(ax, bx, cx) - 1, Math.min(ay, by, cy) - 1, Math.max(ax, bx, cx) + 1, Math.max(ay, by, cy) + 1);
  }
}

/** Marks the pixels of the particles' dots (x, y pairs in character space). */
function markDots(region: DirtyRegion, xy: number[], t: RasterTransform): void {
  const reach = DOT.radius + 2;
  for (let i = 0; i + 1 < xy.length; i += 2) {
    const x = xy[i] * t.scale + t.x, y = xy[i + 1] * t.scale + t.y;
    region.mark(x - reach, y - reach, x + reach, y + reach);
  }
}
