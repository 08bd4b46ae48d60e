/**
 * A CPU rasteriser for export frames: textured triangle meshes with per-vertex UVs, solid
 * rectangles and discs, composited in premultiplied alpha into an RGBA buffer, top row first.
 * Pure TypeScript (typed arrays, no DOM), so it runs in an export worker without WebGL and in
 * Node tests. It draws what the Pixi stage draws for an export (src/export/rasterStage.ts) the
 * way WebGL does:
 *
 * - a pixel is drawn when its centre (x + 0.5, y + 0.5) is inside a triangle; vertices are
 *   snapped to 1/256 px (or 1/16 px for meshes reaching far off the frame) and the edge functions
 *   are exact integers, with the top-left rule on ties, so triangles sharing an edge draw every
 *   pixel along it exactly once (no gaps, no seams blended twice);
 * - UVs are interpolated affinely at the pixel centre and the texture is sampled bilinearly at
 *   (u * width - 0.5, v * height - 0.5) with clamp-to-edge, on premultiplied texels (what Pixi
 *   uploads), with 8-bit weights;
 * - opacity multiplies the sample (Pixi's premultiplied tint); blending as Pixi's WebGL blend
 *   functions: normal (ONE, ONE_MINUS_SRC_ALPHA), add (ONE, ONE), multiply (DST_COLOR,
 *   ONE_MINUS_SRC_ALPHA; alpha ONE, ONE_MINUS_SRC_ALPHA), screen (ONE, ONE_MINUS_SRC_COLOR;
 *   alpha as multiply);
 * - rectangles and discs get their exact pixel coverage at the edges (WebGL's multisampling
 *   approximates the same with four samples), triangle edges none (samples at the centre).
 */

/** A texture: premultiplied RGBA, rows top first. */
export interface RasterTexture {
  width: number;
  height: number;
  data: Uint8Array | Uint8ClampedArray;
}

export type RasterBlend = 'normal' | 'add' | 'multiply' | 'screen';

const BLEND_CODE: Record<RasterBlend, number> = { normal: 0, add: 1, multiply: 2, screen: 3 };

/** Canvas pixel = character coordinate × scale + offset (the stage's fit). */
export interface RasterTransform {
  scale: number;
  x: number;
  y: number;
}

/** The rasteriser reads and writes pixels as 32-bit words in little-endian order (every browser's). */
const LITTLE_ENDIAN = new Uint8Array(new Uint32Array([1]).buffer)[0] === 1;

/** x / 255 rounded, for 0 ≤ x ≤ 255 × 255. */
const div255 = (x: number) => (x + 128 + ((x + 128) >> 8)) >> 8;

/** Straight RGBA (8 bits per channel, rows top first) to premultiplied, in a new array. */
export function premultiply(rgba: ArrayLike<number>, width: number, height: number): RasterTexture {
  const n = width * height * 4;
  if (rgba.length < n) throw new Error(`raster texture: ${rgba.length} bytes for ${width}x${height} pixels (${n} needed)`);
  const data = new Uint8Array(n);
  for (let i = 0; i < n; i += 4) {
    const a = rgba[i + 3];
    data[i + 3] = a;
    if (a === 255) {
      data[i] = rgba[i];
      data[i + 1] = rgba[i + 1];
      data[i + 2] = rgba[i + 2];
    } else if (a !== 0) {
      data[i] = div255(rgba[i] * a);
      data[i + 1] = div255(rgba[i + 1] * a);
      data[i + 2] = div255(rgba[i + 2] * a);
    }
  }
  return { width, height, data };
}

/** 0..1 components of a CSS hex colour (#rgb, #rrggbb) or a 0xRRGGBB number. */
export function parseColour(colour: string | number): [number, number, number] {
  let n: number;
  if (typeof colour === 'number') n = colour;
  else {
    const s = colour.trim().replace(/^#/, '');
    const full = s.length === 3 ? s.replace(/./g, (c) => c + c) : s;
    if (!/^[0-9a-f]{6}$/i.test(full)) throw new Error(`raster: cannot read the colour "${colour}" (expected #rrggbb)`);
    n = parseInt(full, 16);
  }
  return [((n >> 16) & 255) / 255, ((n >> 8) & 255) / 255, (n & 255) / 255];
}

/** log2 of a dirty tile's side: 32 pixels. */
const TILE_SHIFT = 5;

/**
 * The pixels a frame redraws (the rest keeps the previous frame's): square tiles of 32 pixels,
 * marked by the boxes of what moved, read by the rasteriser as runs of whole pixels per band of
 * tile rows.
 */
export class DirtyRegion {
  readonly cols: number;
  readonly rows: number;
  private readonly tiles: Uint8Array;
  /** Per band of rows: the marked runs as x0, x1 pixel pairs (x1 exclusive), `counts[band]` of them. */
  readonly runs: Int32Array[];
  readonly counts: Int32Array;
  /** Pixel bounds of the marked tiles (x1, y1 exclusive); empty when x0 ≥ x1. */
  x0 = 0;
  y0 = 0;
  x1 = 0;
  y1 = 0;
  /** Whether every tile is marked. */
  whole = false;

  constructor(
    readonly width: number,
    readonly height: number,
  ) {
    this.cols = (width + (1 << TILE_SHIFT) - 1) >> TILE_SHIFT;
    this.rows = (height + (1 << TILE_SHIFT) - 1) >> TILE_SHIFT;
    this.tiles = new Uint8Array(this.cols * this.rows);
    this.runs = Array.from({ length: this.rows }, () => new Int32Array(this.cols + 1));
    this.counts = new Int32Array(this.rows);
  }

  /** Nothing marked. */
  reset(): void {
    this.tiles.fill(0);
    this.counts.fill(0);
    this.x0 = this.y0 = this.x1 = this.y1 = 0;
    this.whole = false;
  }

  get empty(): boolean {
    return this.x0 >= this.x1;
  }

  /** How many pixels the runs hold (after `seal`). */
  area(): number {
    let n = 0;
    for (let r = 0; r < this.rows; r++) {
      const rowsIn = Math.min(this.height, (r + 1) << TILE_SHIFT) - (r << TILE_SHIFT);
      for (let i = 0; i < this.counts[r]; i += 2) n += rowsIn * (this.runs[r][i + 1] - this.runs[r][i]);
    }
    return n;
  }

  markAll(): void {
    this.tiles.fill(1);
  }

  /** Marks the tiles of pixels x0..x1, y0..y1 (inclusive, clamped to the frame; non-finite marks all). */
  mark(x0: number, y0: number, x1: number, y1: number): void {
    if (Number.isNaN(x0 + y0 + x1 + y1)) {
      this.markAll();
      return;
    }
    const W1 = this.width - 1, H1 = this.height - 1;
    if (x0 > x1 || y0 > y1 || x1 < 0 || y1 < 0 || x0 >= this.width || y0 >= this.height) return;
    // Clamped to the frame before the integer shift (coordinates far off the frame stay in range).
    const c0 = Math.floor(Math.max(0, x0)) >> TILE_SHIFT, c1 = Math.floor(Math.min(W1, x1)) >> TILE_SHIFT;
    const r0 = Math.floor(Math.max(0, y0)) >> TILE_SHIFT, r1 = Math.floor(Math.min(H1, y1)) >> TILE_SHIFT;
    for (let r = r0; r <= r1; r++) this.tiles.fill(1, r * this.cols + c0, r * this.cols + c1 + 1);
  }

  /** Turns the marked tiles into runs and bounds (call after marking, before drawing). */
  seal(): void {
    const T = 1 << TILE_SHIFT;
    let bx0 = this.width, bx1 = 0, by0 = this.height, by1 = 0, all = true;
    for (let r = 0; r < this.rows; r++) {
      const runs = this.runs[r];
      let n = 0;
      for (let c = 0; c < this.cols; c++) {
        if (!this.tiles[r * this.cols + c]) {
          all = false;
          continue;
        }
        let e = c;
        while (e + 1 < this.cols && this.tiles[r * this.cols + e + 1]) e++;
        runs[n++] = c * T;
        runs[n++] = Math.min(this.width, (e + 1) * T);
        c = e;
      }
      this.counts[r] = n;
      if (n) {
        bx0 = Math.min(bx0, runs[0]);
        bx1 = Math.max(bx1, runs[n - 1]);
        by0 = Math.min(by0, r * T);
        by1 = Math.min(this.height, (r + 1) * T);
      }
    }
    [this.x0, this.y0, this.x1, this.y1] = bx0 < bx1 ? [bx0, by0, bx1, by1] : [0, 0, 0, 0];
    this.whole = all;
  }
}

export class Raster {
  /** Premultiplied RGBA, rows top first. */
  readonly data: Uint8ClampedArray<ArrayBuffer>;
  private readonly words: Uint32Array;
  /** Scratch: a mesh's vertices in fixed point. */
  private fixed = new Float64Array(0);
  /** While set, drawing changes only the pixels of this region (sealed, of this raster's size). */
  clip: DirtyRegion | null = null;
  /** Scratch: the runs of one row when nothing clips. */
  private readonly wholeRow = new Int32Array(2);

  constructor(
    readonly width: number,
    readonly height: number,
  ) {
    if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1) throw new Error(`raster: size must be whole pixels, got ${width}x${height}`);
    if (!LITTLE_ENDIAN) throw new Error('raster: this platform stores words big-endian; export with drawWith "webgl"');
    this.data = new Uint8ClampedArray(width * height * 4);
    this.words = new Uint32Array(this.data.buffer);
  }

  /** The 32-bit word of a premultiplied pixel in this platform's byte order. */
  private static word(r: number, g: number, b: number, a: number): number {
    const px = new Uint8Array([r, g, b, a]);
    return new Uint32Array(px.buffer)[0];
  }

  /** The runs of whole pixels (x0, x1 pairs, x1 exclusive) of row y that drawing may change; `rowRunCount(y)` numbers of it. */
  private rowRuns(y: number): Int32Array {
    const c = this.clip;
    if (!c) {
      this.wholeRow[0] = 0;
      this.wholeRow[1] = this.width;
      return this.wholeRow;
    }
    return c.runs[y >> TILE_SHIFT];
  }

  private rowRunCount(y: number): number {
    return this.clip ? this.clip.counts[y >> TILE_SHIFT] : 2;
  }

  /** Every pixel (of the clip, when one is set) to transparent. */
  clear(): void {
    const c = this.clip;
    if (!c) {
      this.words.fill(0);
      return;
    }
    const W = this.width;
    for (let y = c.y0; y < c.y1; y++) {
      const runs = c.runs[y >> TILE_SHIFT], n = c.counts[y >> TILE_SHIFT];
      for (let i = 0; i < n; i += 2) this.words.fill(0, y * W + runs[i], y * W + runs[i + 1]);
    }
  }

  /**
   * A rectangle of canvas pixels [x0, x1) × [y0, y1) (fractional edges get their coverage) in a
   * straight colour (components 0..1) at `alpha`, blended normally.
   */
  fillRect(x0: number, y0: number, x1: number, y1: number, colour: [number, number, number], alpha = 1): void {
    const W = this.width, H = this.height;
    const px0 = Math.max(0, Math.floor(x0)), px1 = Math.min(W, Math.ceil(x1));
    const py0 = Math.max(0, Math.floor(y0)), py1 = Math.min(H, Math.ceil(y1));
    if (px0 >= px1 || py0 >= py1 || !(alpha > 0)) return;
    const cover = (p: number, lo: number, hi: number) => Math.max(0, Math.min(p + 1, hi) - Math.max(p, lo));
    const a255 = Math.round(alpha * 255);
    const solid = a255 === 255 ? Raster.word(Math.round(colour[0] * 255), Math.round(colour[1] * 255), Math.round(colour[2] * 255), 255) : -1;
    // The columns every pixel of which the rectangle covers whole.
    const fx0 = Math.max(px0, Math.ceil(x0)), fx1 = Math.max(fx0, Math.min(px1, Math.floor(x1)));
    for (let y = py0; y < py1; y++) {
      const cy = cover(y, y0, y1);
      const runs = this.rowRuns(y), n = this.rowRunCount(y);
      for (let i = 0; i < n; i += 2) {
        const a = Math.max(px0, runs[i]), b = Math.min(px1, runs[i + 1]);
        if (a >= b) continue;
        if (cy >= 1 && solid !== -1) {
          // Whole pixels at once; the fractional columns at the edges blended.
          const m0 = Math.min(b, Math.max(a, fx0)), m1 = Math.max(m0, Math.min(b, fx1));
          for (let x = a; x < m0; x++) this.blendSolid(y * W + x, colour, alpha * (cy * cover(x, x0, x1)));
          this.words.fill(solid, y * W + m0, y * W + m1);
          for (let x = m1; x < b; x++) this.blendSolid(y * W + x, colour, alpha * (cy * cover(x, x0, x1)));
        } else for (let x = a; x < b; x++) this.blendSolid(y * W + x, colour, alpha * (cy * cover(x, x0, x1)));
      }
    }
  }

  /** A disc centred at (cx, cy) canvas pixels, radius r, coverage 1 px wide at its rim. */
  fillCircle(cx: number, cy: number, r: number, colour: [number, number, number], alpha = 1): void {
    if (!(r > 0) || !(alpha > 0) || !Number.isFinite(cx) || !Number.isFinite(cy)) return;
    const W = this.width, H = this.height;
    const x0 = Math.max(0, Math.floor(cx - r - 1)), x1 = Math.min(W - 1, Math.ceil(cx + r + 1));
    const y0 = Math.max(0, Math.floor(cy - r - 1)), y1 = Math.min(H - 1, Math.ceil(cy + r + 1));
    for (let y = y0; y <= y1; y++) {
      const dy = y + 0.5 - cy;
      const runs = this.rowRuns(y), n = this.rowRunCount(y);
      for (let i = 0; i < n; i += 2) {
        const a = Math.max(x0, runs[i]), b = Math.min(x1, runs[i + 1] - 1);
        for (let x = a; x <= b; x++) {
          const dx = x + 0.5 - cx;
          const c = Math.min(1, r + 0.5 - Math.sqrt(dx * dx + dy * dy));
          if (c > 0) this.blendSolid(y * W + x, colour, alpha * c);
        }
      }
    }
  }

  private blendSolid(p: number, colour: [number, number, number], alpha: number): void {
    const a = Math.round(alpha * 255);
    if (a <= 0) return;
    const d = this.data, i = p * 4, inv = 255 - a;
    d[i] = Math.round(colour[0] * a) + div255(d[i] * inv);
    d[i + 1] = Math.round(colour[1] * a) + div255(d[i + 1] * inv);
    d[i + 2] = Math.round(colour[2] * a) + div255(d[i + 2] * inv);
    d[i + 3] = a + div255(d[i + 3] * inv);
  }

  /**
   * A textured triangle mesh. `positions`: x, y per vertex (character space, mapped to canvas
   * pixels by `t`); `uvs`: u, v per vertex (0..1 over the texture); `indices`: three per
   * triangle. Triangles of either winding are drawn; degenerate ones draw nothing.
   */
  drawMesh(positions: ArrayLike<number>, uvs: ArrayLike<number>, indices: ArrayLike<number>, tex: RasterTexture, t: RasterTransform, opacity = 1, blend: RasterBlend = 'normal'): void {
    const n = positions.length >> 1;
    if (uvs.length < 2 * n) throw new Error(`raster mesh: ${uvs.length / 2} UVs for ${n} vertices`);
    if (tex.data.length < tex.width * tex.height * 4 || tex.width < 1 || tex.height < 1) throw new Error(`raster mesh: texture data does not hold ${tex.width}x${tex.height} pixels`);
    const op = Math.round(Math.min(1, Math.max(0, opacity)) * 256);
    if (op === 0 || n === 0) return;
    // Snap to fixed point: 8 fractional bits, or 4 when the mesh reaches far outside the frame
    // (the edge functions must stay exact integers in a double).
    let reach = 0;
    for (let i = 0; i < 2 * n; i += 2) {
      const x = positions[i] * t.scale + t.x, y = positions[i + 1] * t.scale + t.y;
      if (!Number.isFinite(x) || !Number.isFinite(y)) throw new Error(`raster mesh: vertex ${i / 2} is not finite`);
      reach = Math.max(reach, Math.abs(x), Math.abs(y));
    }
    const bits = reach < 65536 ? 8 : 4;
    const one = 1 << bits, half = one >> 1;
    const limit = 2 ** 22;
    if (this.fixed.length < 2 * n) this.fixed = new Float64Array(2 * n);
    const F = this.fixed;
    for (let i = 0; i < 2 * n; i++) {
      const c = (i & 1 ? positions[i] * t.scale + t.y : positions[i] * t.scale + t.x) * one;
      F[i] = Math.round(Math.max(-limit * one, Math.min(limit * one, c)));
    }
    const mode = BLEND_CODE[blend];
    const clip = this.clip;
    const W = this.width, H = this.height;
    const tw = tex.width, th = tex.height, tw1 = tw - 1, th1 = th - 1, D = this.data, D32 = this.words;
    const T32 = tex.data.byteOffset % 4 === 0 ? new Uint32Array(tex.data.buffer, tex.data.byteOffset, tw * th) : new Uint32Array(new Uint8Array(tex.data.subarray(0, tw * th * 4)).buffer);
    for (let k = 0; k + 2 < indices.length; k += 3) {
      let ia = indices[k], ib = indices[k + 1], ic = indices[k + 2];
      let ax = F[2 * ia], ay = F[2 * ia + 1], bx = F[2 * ib], by = F[2 * ib + 1], cx = F[2 * ic], cy = F[2 * ic + 1];
      let area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
      if (area === 0) continue;
      if (area < 0) {
        [ib, ic] = [ic, ib];
        [bx, by, cx, cy] = [cx, cy, bx, by];
        area = -area;
      }
      // Pixel centres p with p·one + half inside the triangle's box.
      const minX = Math.max(0, Math.ceil((Math.min(ax, bx, cx) - half) / one));
      const maxX = Math.min(W - 1, Math.floor((Math.max(ax, bx, cx) - half) / one));
      const minY = Math.max(0, Math.ceil((Math.min(ay, by, cy) - half) / one));
      const maxY = Math.min(H - 1, Math.floor((Math.max(ay, by, cy) - half) / one));
      if (minX > maxX || minY > maxY) continue;
      if (clip && (maxX < clip.x0 || minX >= clip.x1 || maxY < clip.y0 || minY >= clip.y1)) continue;
      // Edge functions E(p) = (end - start) × (p - start); weight of the vertex opposite each edge.
      // Per pixel step in x: -dy·one; the top-left rule: ties (E = 0) count on top and left edges only.
      const e0dx = cx - bx, e0dy = cy - by; // edge b→c, weight of a
      const e1dx = ax - cx, e1dy = ay - cy; // edge c→a, weight of b
      const e2dx = bx - ax, e2dy = by - ay; // edge a→b, weight of c
      const bias0 = e0dy < 0 || (e0dy === 0 && e0dx > 0) ? 0 : -1;
      const bias1 = e1dy < 0 || (e1dy === 0 && e1dx > 0) ? 0 : -1;
      const bias2 = e2dy < 0 || (e2dy === 0 && e2dx > 0) ? 0 : -1;
      const A0 = -e0dy * one, A1 = -e1dy * one, A2 = -e2dy * one;
      // Texel coordinates (u·w − ½, v·h − ½) as functions of the weights.
      const ua = uvs[2 * ia] * tw - 0.5, va = uvs[2 * ia + 1] * th - 0.5;
      const ub = uvs[2 * ib] * tw - 0.5, vb = uvs[2 * ib + 1] * th - 0.5;
      const uc = uvs[2 * ic] * tw - 0.5, vc = uvs[2 * ic + 1] * th - 0.5;
      const dUdx = (A0 * ua + A1 * ub + A2 * uc) / area, dVdx = (A0 * va + A1 * vb + A2 * vc) / area;
      const px0 = minX * one + half;
      for (let y = minY; y <= maxY; y++) {
        const runs = clip ? clip.runs[y >> TILE_SHIFT] : null, nRuns = clip ? clip.counts[y >> TILE_SHIFT] : 2;
        if (nRuns === 0) continue;
        const py = y * one + half;
        const w0 = e0dx * (py - by) - e0dy * (px0 - bx);
        const w1 = e1dx * (py - cy) - e1dy * (px0 - cx);
        const w2 = e2dx * (py - ay) - e2dy * (px0 - ax);
        // The span of x offsets where every edge passes.
        let lo = 0, hi = maxX - minX;
        let s = span(w0 + bias0, A0, lo, hi);
        if (s < 0) continue;
        lo = s & 0xffff;
        hi = s >>> 16;
        s = span(w1 + bias1, A1, lo, hi);
        if (s < 0) continue;
        lo = s & 0xffff;
        hi = s >>> 16;
        s = span(w2 + bias2, A2, lo, hi);
        if (s < 0) continue;
        lo = s & 0xffff;
        hi = s >>> 16;
        // U, V at offset x from minX: U0 + dUdx·x, the same wherever a run starts (clipped or not).
        const U0 = (w0 * ua + w1 * ub + w2 * uc) / area, V0 = (w0 * va + w1 * vb + w2 * vc) / area;
        const row = (y * W + minX) * 4;
        for (let ri = 0; ri < nRuns; ri += 2) {
          const from = runs ? Math.max(lo, runs[ri] - minX) : lo, to = runs ? Math.min(hi, runs[ri + 1] - 1 - minX) : hi;
          let o = row + from * 4;
          for (let x = from; x <= to; x++, o += 4) {
            const U = U0 + dUdx * x, V = V0 + dVdx * x;
            // Bilinear, clamp to edge, 8-bit weights; texels as little-endian words (r | g << 8 | b << 16 | a << 24).
            const fu = Math.floor(U), fv = Math.floor(V);
            let p00: number, p10: number, p01: number, p11: number;
            if (fu >= 0 && fv >= 0 && fu < tw1 && fv < th1) {
              // Inside the texture (nearly every pixel): no clamping.
              const i = fv * tw + fu;
              p00 = T32[i];
              p10 = T32[i + 1];
              p01 = T32[i + tw];
              p11 = T32[i + tw + 1];
            } else {
              const x0 = fu < 0 ? 0 : fu >= tw ? tw - 1 : fu;
              const x1 = fu + 1 < 0 ? 0 : fu + 1 >= tw ? tw - 1 : fu + 1;
              const r0 = (fv < 0 ? 0 : fv >= th ? th - 1 : fv) * tw;
              const r1 = (fv + 1 < 0 ? 0 : fv + 1 >= th ? th - 1 : fv + 1) * tw;
              p00 = T32[r0 + x0];
              p10 = T32[r0 + x1];
              p01 = T32[r1 + x0];
              p11 = T32[r1 + x1];
            }
            let sr: number, sg: number, sb: number, sa: number;
            if (p00 === p10 && p00 === p01 && p00 === p11) {
              // A flat patch (most of a cartoon's pixels): no weighting needed.
              if (p00 === 0) continue;
              if (p00 >>> 24 === 255 && op === 256 && mode === 0) {
                D32[o >> 2] = p00;
                continue;
              }
              sr = p00 & 255;
              sg = (p00 >>> 8) & 255;
              sb = (p00 >>> 16) & 255;
              sa = p00 >>> 24;
            } else {
              const wx = ((U - fu) * 256 + 0.5) | 0, wy = ((V - fv) * 256 + 0.5) | 0;
              const k00 = (256 - wx) * (256 - wy), k10 = wx * (256 - wy), k01 = (256 - wx) * wy, k11 = wx * wy;
              sa = ((p00 >>> 24) * k00 + (p10 >>> 24) * k10 + (p01 >>> 24) * k01 + (p11 >>> 24) * k11 + 32768) >> 16;
              if (sa === 0) continue;
              sr = ((p00 & 255) * k00 + (p10 & 255) * k10 + (p01 & 255) * k01 + (p11 & 255) * k11 + 32768) >> 16;
              sg = (((p00 >>> 8) & 255) * k00 + ((p10 >>> 8) & 255) * k10 + ((p01 >>> 8) & 255) * k01 + ((p11 >>> 8) & 255) * k11 + 32768) >> 16;
              sb = (((p00 >>> 16) & 255) * k00 + ((p10 >>> 16) & 255) * k10 + ((p01 >>> 16) & 255) * k01 + ((p11 >>> 16) & 255) * k11 + 32768) >> 16;
            }
            if (op !== 256) {
              sa = (sa * op + 128) >> 8;
              sr = (sr * op + 128) >> 8;
              sg = (sg * op + 128) >> 8;
              sb = (sb * op + 128) >> 8;
            }
            if (mode === 0) {
              if (sa === 255) {
                D[o] = sr;
                D[o + 1] = sg;
                D[o + 2] = sb;
                D[o + 3] = 255;
              } else {
                const inv = 255 - sa;
                D[o] = sr + div255(D[o] * inv);
                D[o + 1] = sg + div255(D[o + 1] * inv);
                D[o + 2] = sb + div255(D[o + 2] * inv);
                D[o + 3] = sa + div255(D[o + 3] * inv);
              }
            } else blendOther(D, o, sr, sg, sb, sa, mode);
          }
        }
      }
    }
  }

  /** Straight (not premultiplied) RGBA of the frame, for GIF and frames with alpha. */
  straight(out: Uint8ClampedArray<ArrayBuffer> = new Uint8ClampedArray(this.data.length)): Uint8ClampedArray<ArrayBuffer> {
    const d = this.data;
    for (let i = 0; i < d.length; i += 4) {
      const a = d[i + 3];
      out[i + 3] = a;
      if (a === 255 || a === 0) {
        out[i] = d[i];
        out[i + 1] = d[i + 1];
        out[i + 2] = d[i + 2];
      } else {
        out[i] = (d[i] * 255 + (a >> 1)) / a;
        out[i + 1] = (d[i + 1] * 255 + (a >> 1)) / a;
        out[i + 2] = (d[i + 2] * 255 + (a >> 1)) / a;
      }
    }
    return out;
  }
}

/**
 * Narrows [lo, hi] to the offsets k where e + A·k ≥ 0 (e already carries the tie bias). Returns
 * lo | hi << 16, or −1 when nothing is left. Exact: the division is checked against the integers.
 */
function span(e: number, A: number, lo: number, hi: number): number {
  if (A > 0) {
    let k = Math.ceil(-e / A);
    if (e + A * (k - 1) >= 0) k--;
    else if (e + A * k < 0) k++;
    if (k > lo) lo = k;
  } else if (A < 0) {
    let k = Math.floor(e / -A);
    if (e + A * (k + 1) >= 0) k++;
    else if (e + A * k < 0) k--;
    if (k < hi) hi = k;
  } else if (e < 0) return -1;
  return lo > hi ? -1 : lo | (hi << 16);
}

/** The other blend functions, on premultiplied values (Pixi's WebGL blend map). */
function blendOther(D: Uint8ClampedArray, o: number, sr: number, sg: number, sb: number, sa: number, mode: number): void {
  const inv = 255 - sa;
  if (mode === 1) {
    D[o] = sr + D[o];
    D[o + 1] = sg + D[o + 1];
    D[o + 2] = sb + D[o + 2];
    D[o + 3] = sa + D[o + 3];
    return;
  }
  if (mode === 2) {
    // colour: src × dst + dst × (1 − srcα)
    D[o] = div255(sr * D[o]) + div255(D[o] * inv);
    D[o + 1] = div255(sg * D[o + 1]) + div255(D[o + 1] * inv);
    D[o + 2] = div255(sb * D[o + 2]) + div255(D[o + 2] * inv);
  } else {
    // colour: src + dst × (1 − src)
    D[o] = sr + div255(D[o] * (255 - sr));
    D[o + 1] = sg + div255(D[o + 1] * (255 - sg));
    D[o + 2] = sb + div255(D[o + 2] * (255 - sb));
  }
  D[o + 3] = sa + div255(D[o + 3] * inv);
}
