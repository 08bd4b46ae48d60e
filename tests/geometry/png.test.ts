// PNG → alpha mask decoding across colour types and depths, and corrupt input.
import { describe, expect, it } from 'vitest';
import { encode } from 'fast-png';
import { decodeAlphaMask } from '../../src/core/geometry/png';
import { MeshError } from '../../src/core/geometry/errors';

describe('decodeAlphaMask', () => {
  it('RGBA 8-bit keeps the alpha channel', () => {
    const data = new Uint8Array(3 * 2 * 4);
    for (let i = 0; i < 6; i++) data[4 * i + 3] = i * 40;
    const m = decodeAlphaMask(encode({ width: 3, height: 2, data, channels: 4, depth: 8 }));
    expect(m.width).toBe(3);
    expect(m.height).toBe(2);
    expect(Array.from(m.data)).toEqual([0, 40, 80, 120, 160, 200]);
  });
  it('RGB and grey are fully opaque', () => {
    const rgb = decodeAlphaMask(encode({ width: 2, height: 2, data: new Uint8Array(12).fill(9), channels: 3, depth: 8 }));
    expect(Array.from(rgb.data)).toEqual([255, 255, 255, 255]);
    const grey = decodeAlphaMask(encode({ width: 2, height: 1, data: new Uint8Array([0, 7]), channels: 1, depth: 8 }));
    expect(Array.from(grey.data)).toEqual([255, 255]);
  });
  it('grey+alpha and 16-bit RGBA', () => {
    const ga = decodeAlphaMask(encode({ width: 2, height: 1, data: new Uint8Array([10, 0, 20, 255]), channels: 2, depth: 8 }));
    expect(Array.from(ga.data)).toEqual([0, 255]);
    const d16 = new Uint16Array([0, 0, 0, 0x1234, 0, 0, 0, 0xffff]);
    const m16 = decodeAlphaMask(encode({ width: 2, height: 1, data: d16, channels: 4, depth: 16 }));
    expect(Array.from(m16.data)).toEqual([0x12, 0xff]);
  });
  it('palette with tRNS alpha', () => {
    const png = encode({ width: 2, height: 2, data: new Uint8Array([0, 1, 1, 0]), channels: 1, depth: 8, palette: [[255, 0, 0, 0], [0, 255, 0, 200]] });
    expect(Array.from(decodeAlphaMask(png).data)).toEqual([0, 200, 200, 0]);
  });
  it('corrupt, truncated and non-PNG input raise MeshError', () => {
    const good = encode({ width: 8, height: 8, data: new Uint8Array(256).fill(255), channels: 4, depth: 8 });
    expect(() => decodeAlphaMask(new Uint8Array([1, 2, 3]))).toThrow(MeshError);
    expect(() => decodeAlphaMask(new Uint8Array([1, 2, 3]))).toThrow(/not a PNG/);
    expect(() => decodeAlphaMask(good.slice(0, good.length - 20))).toThrow(/corrupt or truncated PNG/);
    const flipped = good.slice();
    flipped[40] ^= 0xff;
    expect(() => decodeAlphaMask(flipped)).toThrow(MeshError);
  });
});
