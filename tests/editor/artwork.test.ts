import { describe, expect, it } from 'vitest';
import { writePsdUint8Array, type Layer } from 'ag-psd';
import { encode } from 'fast-png';
import { parseCharacter } from '../../src/core/format/validate';
import { characterFromPsd } from '../../src/io/psd';
import { characterFromPngs, pngSize } from '../../src/io/images';

function square(w: number, h: number, rgb: [number, number, number]): { width: number; height: number; data: Uint8ClampedArray } {
  const data = new Uint8ClampedArray(w * h * 4);
  for (let i = 0; i < w * h; i++) data.set([...rgb, 255], 4 * i);
  return { width: w, height: h, data };
}

function layer(name: string, left: number, top: number, w: number, h: number, extra: Partial<Layer> = {}): Layer {
  return { name, left, top, right: left + w, bottom: top + h, imageData: square(w, h, [200, 40, 40]), ...extra };
}

export function testPsd(): Uint8Array {
  return writePsdUint8Array({
    width: 300,
    height: 200,
    children: [
      layer('Sky glow', 0, 0, 300, 40, { blendMode: 'screen', opacity: 0.5 }),
      {
        name: 'Body',
        opened: true,
        children: [layer('Torso', 100, 60, 80, 100), layer('Arm', 180, 70, 60, 20), layer('Hat', 110, 30, 50, 30, { hidden: true })],
      },
      layer('Fog', 0, 150, 300, 50, { blendMode: 'overlay' }),
    ],
  });
}

describe('new characters from artwork', () => {
  it('a layered PSD: groups become the tree, hidden stays hidden, opacity and blend kept', () => {
    const art = characterFromPsd(testPsd(), 'figure.psd');
    const doc = art.doc;
    expect(() => parseCharacter(JSON.parse(JSON.stringify(doc)))).not.toThrow();
    expect(doc.size).toEqual([300, 200]);
    const by = Object.fromEntries(doc.layers.map((l) => [l.id, l]));
    expect(Object.keys(by).sort()).toEqual(['arm', 'fog', 'hat', 'sky-glow', 'torso']);
    expect(by.torso.parent).toBeNull();
    expect(by.arm.parent).toBe('torso');
    expect(by.hat.parent).toBe('torso');
    expect(by.hat.visible).toBe(false);
    expect(by['sky-glow']).toMatchObject({ blend: 'screen', opacity: 0.5, x: 0, y: 0 });
    expect(by.arm).toMatchObject({ x: 180, y: 70 });
    expect(by.fog.blend).toBeUndefined();
    expect(art.notes.join()).toMatch(/overlay/);
    // Stacking order bottom to top.
    expect([...doc.layers].sort((a, b) => a.order - b.order).map((l) => l.id)).toEqual(['sky-glow', 'torso', 'arm', 'hat', 'fog']);
    expect(pngSize(art.images.get(by.arm.image)!)).toEqual([60, 20]);
  });

  it('a corrupt or foreign file is refused with a clear message', () => {
    const psd = testPsd();
    expect(() => characterFromPsd(psd.slice(0, 60), 'cut.psd')).toThrow(/cut\.psd could not be read/);
    expect(() => characterFromPsd(new TextEncoder().encode('hello world'), 'note.psd')).toThrow(/not a Photoshop document/);
  });

  it('several PNGs: one layer each, in name order, sized to the largest', () => {
    const png = (w: number, h: number) => encode({ width: w, height: h, data: new Uint8Array(w * h * 4).fill(255), channels: 4, depth: 8 });
    const art = characterFromPngs([
      { name: 'b-arm.png', bytes: png(40, 30) },
      { name: 'a-body.png', bytes: png(120, 90) },
    ]);
    expect(art.doc.layers.map((l) => [l.id, l.order, l.parent])).toEqual([['a-body', 0, null], ['b-arm', 1, null]]);
    expect(art.doc.size).toEqual([120, 90]);
    expect(() => parseCharacter(JSON.parse(JSON.stringify(art.doc)))).not.toThrow();
    expect(() => characterFromPngs([{ name: 'x.png', bytes: new Uint8Array(30) }])).toThrow(/not PNG images: x\.png/);
  });
});
