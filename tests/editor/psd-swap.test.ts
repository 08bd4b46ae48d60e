/** PSD import of swap sets: a `[swap] Name` group becomes one layer with its image layers as alternatives (docs/swaps.md). */
import { describe, expect, it } from 'vitest';
import { writePsdUint8Array, type Layer } from 'ag-psd';
import { decode } from 'fast-png';
import { parseCharacter } from '../../src/core/format/validate';
import { characterFromPsd } from '../../src/io/psd';

/** A layer of `w`×`h` px at (left, top): an opaque ellipse filling its box in one colour. */
function blob(name: string, left: number, top: number, w: number, h: number, rgb: [number, number, number], extra: Partial<Layer> = {}): Layer {
  const data = new Uint8ClampedArray(w * h * 4);
  for (let y = 0; y < h; y++)
    for (let x = 0; x < w; x++) {
      const u = (x + 0.5) / w - 0.5, v = (y + 0.5) / h - 0.5;
      if (u * u + v * v <= 0.25) data.set([...rgb, 255], 4 * (y * w + x));
    }
  return { name, left, top, right: left + w, bottom: top + h, imageData: { width: w, height: h, data }, ...extra };
}

function swapPsd(): Uint8Array {
  return writePsdUint8Array({
    width: 300,
    height: 200,
    children: [
      {
        name: 'Head',
        children: [
          blob('Face', 50, 20, 200, 170, [240, 230, 220]),
          {
            name: '[swap] Eyes',
            children: [blob('Closed', 110, 80, 80, 20, [40, 30, 50], { hidden: true }), blob('Open', 100, 60, 100, 50, [40, 30, 50]), blob('Wide', 95, 55, 110, 60, [20, 20, 20], { hidden: true }), { name: 'Extra', children: [blob('X', 0, 0, 10, 10, [0, 0, 0])] }],
          },
        ],
      },
    ],
  });
}

describe('PSD swap sets', () => {
  it('a [swap] group becomes one layer: the bottom visible image is its own, the others are alternatives of the same size', () => {
    const art = characterFromPsd(swapPsd(), 'face.psd');
    const doc = parseCharacter(JSON.parse(JSON.stringify(art.doc)));
    expect(doc.layers.map((l) => l.id).sort()).toEqual(['eyes', 'face']);
    const eyes = doc.layers.find((l) => l.id === 'eyes')!;
    expect(eyes.name).toBe('Eyes');
    expect(eyes.parent).toBe('face');
    expect(eyes.visible).toBeUndefined(); // "Open" is shown: the set is visible
    // The union of the members' bounds: x 95..205, y 55..115.
    expect([eyes.x, eyes.y]).toEqual([95, 55]);
    expect(eyes.alternatives?.map((a) => [a.id, a.name])).toEqual([['closed', 'Closed'], ['wide', 'Wide']]);
    const own = decode(art.images.get(eyes.image)!);
    expect([own.width, own.height]).toEqual([110, 60]);
    for (const a of eyes.alternatives!) {
      const img = decode(art.images.get(a.image)!);
      expect([img.width, img.height]).toEqual([110, 60]);
    }
    // Each image keeps its pixels at their place in the PSD: "Open" is centred at (150, 85), "Closed" at (150, 90).
    const alphaAt = (png: Uint8Array, x: number, y: number) => {
      const d = decode(png);
      return (d.data as Uint8Array)[4 * ((y - 55) * d.width + (x - 95)) + 3];
    };
    expect(alphaAt(art.images.get(eyes.image)!, 150, 85)).toBe(255);
    expect(alphaAt(art.images.get(eyes.image)!, 97, 85)).toBe(0); // inside Wide's box only
    expect(alphaAt(art.images.get(eyes.alternatives![0].image)!, 150, 70)).toBe(0); // Closed is a thin band
    expect(alphaAt(art.images.get(eyes.alternatives![1].image)!, 97, 85)).toBe(255);
    // Wide reaches outside Open's silhouette (noted); the sub-group is skipped (noted).
    expect(art.notes.some((n) => /"Wide" in the swap set "Eyes" has \d+ px outside the silhouette of "Open"/.test(n))).toBe(true);
    expect(art.notes.some((n) => /"Closed" in the swap set/.test(n))).toBe(false);
    expect(art.notes.some((n) => /"Extra" is a group inside the swap set "Eyes" and was skipped/.test(n))).toBe(true);
  });

  it('a swap group with every member hidden is a hidden layer; an empty one is skipped with a note', () => {
    const psd = writePsdUint8Array({
      width: 100,
      height: 100,
      children: [
        blob('Base', 0, 0, 100, 100, [200, 200, 200]),
        { name: '[SWAP]Mouth', hidden: true, children: [blob('Smile', 30, 60, 40, 20, [200, 40, 40]), blob('Oh', 40, 55, 20, 30, [120, 20, 20])] },
        { name: '[swap] Nothing', children: [] },
      ],
    });
    const art = characterFromPsd(psd, 'm.psd');
    const mouth = art.doc.layers.find((l) => l.id === 'mouth')!;
    expect(mouth.visible).toBe(false);
    expect(mouth.alternatives?.map((a) => a.id)).toEqual(['oh']);
    expect(art.notes.some((n) => /swap set "Nothing" has no image layers/.test(n))).toBe(true);
  });
});
