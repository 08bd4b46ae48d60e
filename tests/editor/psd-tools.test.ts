/**
 * PSDs written by real tools (tests/fixtures/psd, made by make-fixtures.sh with GIMP 2.10 and
 * ImageMagick): 8- and 16-bit RGB(A) and grayscale, groups to the layer tree, hidden layers,
 * opacity, blend modes, cropped layer bounds, layer masks; and a layer's mesh depends on its
 * pixels only: the same tail from GIMP, from ImageMagick and as a PNG gives (nearly) the same mesh.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { decode } from 'fast-png';
import { characterFromPsd } from '../../src/io/psd';
import { decodeAlphaMask } from '../../src/core/geometry/png';
import { buildLayerMesh } from '../../src/core/geometry/layerMesh';
import { parseCharacter } from '../../src/core/format/validate';

const dir = new URL('../fixtures/psd/', import.meta.url);
const read = (f: string) => new Uint8Array(readFileSync(new URL(f, dir)));
const open = (f: string) => characterFromPsd(read(f), f);

function meshOf(png: Uint8Array, x: number, y: number) {
  return buildLayerMesh(decodeAlphaMask(png), { originX: x, originY: y, spacing: 12 });
}

function layer(f: string, id: string) {
  const art = open(f);
  const l = art.doc.layers.find((x) => x.id === id);
  if (!l) throw new Error(`${f}: no layer ${id} (has ${art.doc.layers.map((x) => x.id).join(', ')})`);
  return { art, l, png: art.images.get(l.image)! };
}

describe('PSDs from GIMP and ImageMagick', () => {
  for (const f of ['gimp-8bit.psd', 'gimp-16bit.psd', 'gimp-gray.psd']) {
    it(`${f}: the group is the tree, hidden stays hidden, opacity, multiply, cropped bounds, the mask applied`, () => {
      const art = open(f);
      expect(() => parseCharacter(JSON.parse(JSON.stringify(art.doc)))).not.toThrow();
      expect(art.doc.size).toEqual([200, 120]);
      const by = Object.fromEntries(art.doc.layers.map((l) => [l.id, l]));
      // The group "Fish": its bottom layer (Body) carries the others.
      expect(by.body.parent).toBeNull();
      expect(by.tail.parent).toBe('body');
      expect(by.fin.parent).toBe('body');
      expect([by.tail.x, by.tail.y, by.body.x, by.body.y, by.fin.x, by.fin.y]).toEqual([2, 36, 40, 30, 70, 14]);
      expect(by.fin.opacity).toBe(0.5);
      expect(by.shadow.blend).toBe('multiply');
      expect(by.bubble.visible).toBe(false);
      expect(by.body.visible).toBeUndefined();
      // Draw order: the shadow at the bottom, the group above it.
      expect(by.shadow.order).toBeLessThan(by.body.order);
      // The mask hides the right half of "Half bubble": alpha there is 0, the left half is drawn.
      const half = decode(art.images.get(by['half-bubble'].image)!);
      const alphaAt = (x: number, y: number) => half.data[4 * (y * half.width + x) + 3];
      expect(alphaAt(10, 20)).toBe(255);
      expect(alphaAt(30, 20)).toBe(0);
      expect(art.notes.join(' ')).toContain('"Half bubble": its layer mask is applied');
      // Colour: the body's orange comes through (grey in the grayscale file).
      const body = decode(art.images.get(by.body.image)!);
      const at = 4 * (28 * body.width + 30);
      const [r, g, b] = [body.data[at], body.data[at + 1], body.data[at + 2]];
      if (f === 'gimp-gray.psd') expect(Math.max(Math.abs(r - g), Math.abs(g - b))).toBeLessThanOrEqual(1);
      else [0xd9, 0x62, 0x2b].forEach((want, i) => expect(Math.abs([r, g, b][i] - want)).toBeLessThanOrEqual(1));
    });
  }

  for (const f of ['imagemagick-8bit.psd', 'imagemagick-16bit.psd']) {
    it(`${f}: named layers at their page offsets`, () => {
      const art = open(f);
      expect(art.doc.layers.map((l) => [l.name, l.x, l.y])).toEqual([
        ['Body', 40, 30],
        ['Tail', 2, 36],
      ]);
    });
  }

  it('16 bits per channel read as the same pixels as 8 (within rounding)', () => {
    for (const [a, b] of [['gimp-8bit.psd', 'gimp-16bit.psd'], ['imagemagick-8bit.psd', 'imagemagick-16bit.psd']]) {
      const p8 = decode(layer(a, 'tail').png), p16 = decode(layer(b, 'tail').png);
      expect([p16.width, p16.height]).toEqual([p8.width, p8.height]);
      let worst = 0;
      for (let i = 0; i < p8.data.length; i++) if (p8.data[i + 3 - (i % 4)] > 0) worst = Math.max(worst, Math.abs(p8.data[i] - p16.data[i]));
      expect(worst).toBeLessThanOrEqual(1);
    }
  });

  it('the same tail as a PNG, from GIMP (8, 16 bit, grey) and from ImageMagick (8, 16 bit, grey) gives meshes within a few vertices', () => {
    const reference = meshOf(read('tail-layer.png'), 2, 36);
    const n0 = reference.mesh.vertices.length / 2;
    const counts: Record<string, number> = { png: n0 };
    for (const f of ['gimp-8bit.psd', 'gimp-16bit.psd', 'gimp-gray.psd', 'imagemagick-8bit.psd', 'imagemagick-16bit.psd', 'imagemagick-gray.psd']) {
      const { l, png } = layer(f, 'tail');
      const m = meshOf(png, l.x, l.y);
      counts[f] = m.mesh.vertices.length / 2;
      // The outline lies where the PNG's does: every vertex's bounding box agrees to a pixel.
      const box = (v: ArrayLike<number>) => {
        let a = Infinity, b = Infinity, c = -Infinity, d = -Infinity;
        for (let i = 0; i < v.length; i += 2) (a = Math.min(a, v[i])), (c = Math.max(c, v[i])), (b = Math.min(b, v[i + 1])), (d = Math.max(d, v[i + 1]));
        return [a, b, c, d];
      };
      box(m.mesh.vertices).forEach((v, i) => expect(Math.abs(v - box(reference.mesh.vertices)[i])).toBeLessThanOrEqual(1));
    }
    console.log('tail mesh vertices:', JSON.stringify(counts));
    for (const n of Object.values(counts)) expect(Math.abs(n - n0)).toBeLessThanOrEqual(3);
  });
});
