/**
 * The CPU rasteriser of export frames (src/export/raster.ts) on synthetic meshes: shared edges
 * drawn exactly once (no gaps, no seams blended twice), the top-left rule on pixel centres that
 * fall on an edge, UV mapping and bilinear sampling against hand-computed values, premultiplied
 * alpha, opacity, the blend modes and the coverage of rectangles and discs.
 */
import { describe, expect, it } from 'vitest';
import { Raster, parseColour, premultiply, type RasterTexture } from '../../src/export/raster';

const ID = { scale: 1, x: 0, y: 0 };
const px = (r: Raster, x: number, y: number) => Array.from(r.data.subarray((y * r.width + x) * 4, (y * r.width + x) * 4 + 4));
const solid = (rgba: [number, number, number, number]): RasterTexture => premultiply(rgba, 1, 1);

/** A rectangle [x0,x1]×[y0,y1] as a grid of n×n cells, inner vertices jittered (±0.15 cell: no triangle folds over), two triangles per cell (diagonal alternating). */
function jitteredGrid(x0: number, y0: number, x1: number, y1: number, n: number, seed: number) {
  let s = seed;
  const rnd = () => ((s = (s * 1664525 + 1013904223) >>> 0) / 2 ** 32);
  const pos: number[] = [];
  const uv: number[] = [];
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++) {
      const inner = i > 0 && i < n && j > 0 && j < n;
      const jx = inner ? (rnd() - 0.5) * 0.3 : 0, jy = inner ? (rnd() - 0.5) * 0.3 : 0;
      pos.push(x0 + ((i + jx) * (x1 - x0)) / n, y0 + ((j + jy) * (y1 - y0)) / n);
      uv.push(i / n, j / n);
    }
  }
  const idx: number[] = [];
  const v = (i: number, j: number) => j * (n + 1) + i;
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      // Mixed windings on purpose: both must draw.
      if ((i + j) % 2) idx.push(v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j), v(i, j + 1), v(i + 1, j + 1));
      else idx.push(v(i, j), v(i + 1, j), v(i, j + 1), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
    }
  }
  return { pos, uv, idx };
}

describe('Raster.drawMesh coverage', () => {
  it('draws every pixel whose centre is inside a jittered mesh exactly once, and nothing outside', () => {
    for (const seed of [1, 2, 3]) {
      const r = new Raster(40, 30);
      const [x0, y0, x1, y1] = [3.3, 2.7, 36.1, 27.2];
      const m = jitteredGrid(x0, y0, x1, y1, 7, seed);
      // Additive blend of 1/255: each pixel counts how often it was drawn.
      r.drawMesh(m.pos, m.uv, m.idx, solid([1, 1, 1, 255]), ID, 1, 'add');
      let inside = 0;
      for (let y = 0; y < 30; y++) {
        for (let x = 0; x < 40; x++) {
          const want = x + 0.5 > x0 && x + 0.5 < x1 && y + 0.5 > y0 && y + 0.5 < y1 ? 1 : 0;
          inside += want;
          expect(px(r, x, y)[0], `pixel ${x},${y} seed ${seed}`).toBe(want);
        }
      }
      expect(inside).toBe(33 * 24);
    }
  });

  it('assigns pixel centres lying exactly on a shared edge to one triangle (top-left rule)', () => {
    // A square of whole pixels split along its diagonal: the diagonal runs through pixel centres,
    // and the square's own edges run through no centre.
    const r = new Raster(10, 10);
    const pos = [1, 1, 9, 1, 9, 9, 1, 9];
    const uv = [0, 0, 1, 0, 1, 1, 0, 1];
    r.drawMesh(pos, uv, [0, 1, 2, 0, 2, 3], solid([1, 1, 1, 255]), ID, 1, 'add');
    for (let y = 0; y < 10; y++) for (let x = 0; x < 10; x++) expect(px(r, x, y)[0], `${x},${y}`).toBe(x >= 1 && x < 9 && y >= 1 && y < 9 ? 1 : 0);
    // Edges through centres: a triangle whose left and top edges lie on centres draws them, its
    // right and bottom ones not: x = 0.5 is in (left edge) and x = 4.5 is out (right edge).
    const t = new Raster(6, 6);
    t.drawMesh([0.5, 0.5, 4.5, 0.5, 4.5, 4.5, 0.5, 4.5], uv, [0, 1, 2, 0, 2, 3], solid([1, 1, 1, 255]), ID, 1, 'add');
    for (let y = 0; y < 6; y++) for (let x = 0; x < 6; x++) expect(px(t, x, y)[0], `${x},${y}`).toBe(x < 4 && y < 4 ? 1 : 0);
  });

  it('a semi-transparent mesh has no seams: one blend per pixel across all its triangles', () => {
    const r = new Raster(32, 32);
    const m = jitteredGrid(0, 0, 32, 32, 5, 9);
    r.drawMesh(m.pos, m.uv, m.idx, solid([255, 0, 0, 128]), ID);
    const values = new Set<string>();
    for (let y = 0; y < 32; y++) for (let x = 0; x < 32; x++) values.add(px(r, x, y).join());
    expect([...values]).toEqual(['128,0,0,128']);
  });

  it('skips degenerate triangles and clips triangles reaching far outside the frame', () => {
    const r = new Raster(8, 8);
    r.drawMesh([0, 0, 4, 4, 8, 8], [0, 0, 0, 0, 0, 0], [0, 1, 2], solid([255, 255, 255, 255]), ID);
    expect(r.data.every((v) => v === 0)).toBe(true);
    r.drawMesh([-1e6, -1e6, 1e6, -1e6, 0, 1e6], [0, 0, 1, 0, 0, 1], [0, 1, 2], solid([1, 1, 1, 255]), ID, 1, 'add');
    expect(r.data.filter((_, i) => i % 4 === 0).every((v) => v === 1)).toBe(true);
    expect(() => r.drawMesh([0, 0, NaN, 0, 0, 1], [0, 0, 1, 0, 0, 1], [0, 1, 2], solid([1, 1, 1, 255]), ID)).toThrow(/vertex 1 is not finite/);
  });
});

describe('Raster.drawMesh sampling and compositing', () => {
  const quad = (w: number, h: number, x = 0, y = 0) => ({ pos: [x, y, x + w, y, x + w, y + h, x, y + h], uv: [0, 0, 1, 0, 1, 1, 0, 1], idx: [0, 1, 2, 0, 2, 3] });

  it('maps texels one to one when the mesh covers the texture pixel for pixel', () => {
    const straight = [10, 20, 30, 255, 40, 50, 60, 255, 70, 80, 90, 255, 200, 100, 0, 255, 1, 2, 3, 255, 4, 5, 6, 255];
    const tex = premultiply(straight, 3, 2);
    const r = new Raster(3, 2);
    const q = quad(3, 2);
    r.drawMesh(q.pos, q.uv, q.idx, tex, ID);
    expect(Array.from(r.data)).toEqual(straight);
  });

  it('samples bilinearly at (u·w − ½, v·h − ½) with clamp to edge: hand-computed values', () => {
    // A red and a blue texel stretched over 4 pixels: centres at u = 1/8, 3/8, 5/8, 7/8 →
    // texel x −0.25 (clamped: red), 0.25 (¾ red, ¼ blue), 0.75, 1.25 (clamped: blue).
    const tex = premultiply([255, 0, 0, 255, 0, 0, 255, 255], 2, 1);
    const r = new Raster(4, 1);
    const q = quad(4, 1);
    r.drawMesh(q.pos, q.uv, q.idx, tex, ID);
    expect(px(r, 0, 0)).toEqual([255, 0, 0, 255]);
    expect(px(r, 1, 0)).toEqual([191, 0, 64, 255]);
    expect(px(r, 2, 0)).toEqual([64, 0, 191, 255]);
    expect(px(r, 3, 0)).toEqual([0, 0, 255, 255]);
  });

  it('follows a transform and flipped UVs', () => {
    const tex = premultiply([255, 0, 0, 255, 0, 255, 0, 255], 2, 1);
    const r = new Raster(8, 4);
    // Character space 0..2 × 0..1, scale 2, offset (4, 2): pixels x 4..7, y 2..3; u runs right to left.
    r.drawMesh([0, 0, 2, 0, 2, 1, 0, 1], [1, 0, 0, 0, 0, 1, 1, 1], [0, 1, 2, 0, 2, 3], tex, { scale: 2, x: 4, y: 2 });
    expect(px(r, 4, 2)).toEqual([0, 255, 0, 255]);
    expect(px(r, 7, 3)).toEqual([255, 0, 0, 255]);
    expect(px(r, 3, 2)).toEqual([0, 0, 0, 0]);
    expect(px(r, 4, 1)).toEqual([0, 0, 0, 0]);
  });

  it('composites premultiplied source-over, with opacity, in draw order', () => {
    const r = new Raster(2, 2);
    const q = quad(2, 2);
    r.drawMesh(q.pos, q.uv, q.idx, solid([0, 0, 255, 255]), ID);
    // 50 % red over opaque blue: red 128 + 0, blue 0 + 255 × (1 − 128/255) = 127, alpha 255.
    r.drawMesh(q.pos, q.uv, q.idx, solid([255, 0, 0, 128]), ID);
    expect(px(r, 0, 0)).toEqual([128, 0, 127, 255]);
    // Opaque green at opacity 0.25 (64/256 of 255 = 64): 64 + 128 × 191/255, 127 × 191/255.
    r.drawMesh(q.pos, q.uv, q.idx, solid([0, 255, 0, 255]), ID, 0.25);
    expect(px(r, 1, 1)).toEqual([96, 64, 95, 255]);
    // Onto transparent, 50 % white stays 50 % (premultiplied 128s).
    const t = new Raster(1, 1);
    t.drawMesh(quad(1, 1).pos, q.uv, q.idx, solid([255, 255, 255, 128]), ID);
    expect(px(t, 0, 0)).toEqual([128, 128, 128, 128]);
    expect(Array.from(t.straight())).toEqual([255, 255, 255, 128]);
  });

  it('multiply, screen and add as Pixi’s WebGL blend functions', () => {
    const run = (blend: 'multiply' | 'screen' | 'add', src: [number, number, number, number]) => {
      const r = new Raster(1, 1);
      const q = quad(1, 1);
      r.drawMesh(q.pos, q.uv, q.idx, solid([200, 100, 50, 255]), ID);
      r.drawMesh(q.pos, q.uv, q.idx, solid(src), ID, 1, blend);
      return px(r, 0, 0);
    };
    // multiply, opaque grey 128: dst × 128/255.
    expect(run('multiply', [128, 128, 128, 255])).toEqual([100, 50, 25, 255]);
    // screen, grey 128: 128 + dst × 127/255.
    expect(run('screen', [128, 128, 128, 255])).toEqual([228, 178, 153, 255]);
    // add: sums, clamped.
    expect(run('add', [100, 200, 10, 255])).toEqual([255, 255, 60, 255]);
  });
});

describe('Raster rectangles and discs', () => {
  it('gives fractional edges their coverage and fills whole pixels solid', () => {
    const r = new Raster(4, 2);
    r.fillRect(0.25, 0, 2.5, 1, parseColour('#ffffff'));
    expect(px(r, 0, 0)).toEqual([191, 191, 191, 191]);
    expect(px(r, 1, 0)).toEqual([255, 255, 255, 255]);
    expect(px(r, 2, 0)).toEqual([128, 128, 128, 128]);
    expect(px(r, 3, 0)).toEqual([0, 0, 0, 0]);
    expect(px(r, 1, 1)).toEqual([0, 0, 0, 0]);
    expect(parseColour('#336699').map((c) => Math.round(c * 255))).toEqual([0x33, 0x66, 0x99]);
    expect(() => parseColour('tomato')).toThrow(/cannot read the colour "tomato"/);
  });

  it('draws a disc of the right area, centred', () => {
    const r = new Raster(20, 20);
    r.fillCircle(10, 10, 5, [1, 1, 1], 1);
    let area = 0;
    for (let i = 3; i < r.data.length; i += 4) area += r.data[i] / 255;
    expect(area).toBeGreaterThan(Math.PI * 25 * 0.97);
    expect(area).toBeLessThan(Math.PI * 25 * 1.03);
    expect(px(r, 9, 9)).toEqual([255, 255, 255, 255]);
    expect(px(r, 0, 0)).toEqual([0, 0, 0, 0]);
  });
});
