/** The e2e helper that reads exported files without ffprobe: GIF frames counted from the block structure. */
import { describe, expect, it } from 'vitest';
import { GIFEncoder } from 'gifenc';
import { readGif } from '../../e2e/helpers/media';

function gif(width: number, height: number, frames: number): Uint8Array {
  const enc = GIFEncoder();
  const palette = [[0, 0, 0], [255, 0, 0], [0, 255, 0], [0, 0, 255]];
  for (let f = 0; f < frames; f++) {
    const index = new Uint8Array(width * height);
    for (let i = 0; i < index.length; i++) index[i] = (i * 7 + f * 13 + (i >> 3)) % 4; // noisy: several sub-blocks per image
    enc.writeFrame(index, width, height, { palette, delay: 40, repeat: 0 });
  }
  enc.finish();
  return enc.bytes();
}

describe('readGif', () => {
  it('counts every image and reads the logical screen size', () => {
    for (const [w, h, n] of [[1, 1, 1], [320, 240, 12], [37, 5, 30]] as const) {
      expect(readGif(gif(w, h, n))).toEqual({ width: w, height: h, frames: n });
    }
  });
  it('refuses a file cut off before its trailer', () => {
    const b = gif(64, 64, 3);
    expect(() => readGif(b.subarray(0, b.length - 200))).toThrow(/not a well-formed GIF/);
  });
});
