/**
 * Export planning in Node: the frame schedule, ranges for parallel workers (covering every frame
 * once, each long enough, starting on a key frame) and GIF ranges that join into the same bytes
 * one encoder writes.
 */
import { describe, expect, it } from 'vitest';
import { SEEK_COST, defaultWorkers, exportSchedule, isKeyFrame, keyFrameInterval, minRangeFrames, splitFrames } from '../../src/export/plan';
import { emptyTiming, encodeGifRange } from '../../src/export/encode';
import { joinGif } from '../../src/export/mux';
import type { Take } from '../../src/core/take/types';

const take = (frames: number, trim: [number, number] = [0, frames]): Take => ({ fps: 24, frames: Array.from({ length: frames }, () => []), trim }) as unknown as Take;

describe('exportSchedule', () => {
  it('has round(duration × fps) frames, within the trim, never backwards', () => {
    const s = exportSchedule(take(50, [6, 30]), 30);
    expect(s).toHaveLength(30);
    expect(s[0]).toBe(6);
    expect(Math.max(...s)).toBe(29);
    for (let i = 1; i < s.length; i++) expect(s[i]).toBeGreaterThanOrEqual(s[i - 1]);
  });
});

describe('splitFrames', () => {
  it('covers 0..count in order, each range once, none shorter than the minimum', () => {
    for (const count of [1, 7, 8, 36, 48, 49, 240, 1001]) {
      for (const parts of [1, 2, 3, 8]) {
        const min = minRangeFrames(24);
        const r = splitFrames(count, parts, min);
        expect(r[0].from).toBe(0);
        expect(r.at(-1)!.to).toBe(count);
        for (let i = 1; i < r.length; i++) expect(r[i].from).toBe(r[i - 1].to);
        expect(r.length).toBeLessThanOrEqual(parts);
        if (r.length > 1) for (const x of r) expect(x.to - x.from).toBeGreaterThanOrEqual(min);
        const lengths = r.map((x) => x.to - x.from);
        expect(Math.max(...lengths) - Math.min(...lengths)).toBeLessThanOrEqual(1);
      }
    }
  });

  it('uses as many parts as asked when the take is long enough, one when it is short', () => {
    expect(splitFrames(48, 2, 12)).toEqual([{ from: 0, to: 24 }, { from: 24, to: 48 }]);
    expect(splitFrames(20, 4, 12)).toEqual([{ from: 0, to: 20 }]);
    expect(() => splitFrames(0, 2, 12)).toThrow(/at least one frame/);
  });

  it('with a seek cost, gives later ranges fewer frames so that simulating up to the start and encoding cost the same', () => {
    for (const count of [48, 240, 1001]) {
      for (const parts of [2, 3, 8]) {
        const r = splitFrames(count, parts, minRangeFrames(24), SEEK_COST);
        expect(r[0].from).toBe(0);
        expect(r.at(-1)!.to).toBe(count);
        for (let i = 1; i < r.length; i++) expect(r[i].from).toBe(r[i - 1].to);
        for (const x of r) expect(x.to - x.from).toBeGreaterThanOrEqual(minRangeFrames(24));
        // Balanced (each cut rounded to a whole frame) where no range is held at the minimum.
        const costs = r.map((x) => x.from * SEEK_COST + (x.to - x.from));
        if (r.every((x) => x.to - x.from > minRangeFrames(24))) expect(Math.max(...costs) - Math.min(...costs), `${count} in ${parts}`).toBeLessThanOrEqual(2);
        if (r.length > 1) expect(r[0].to - r[0].from).toBeGreaterThanOrEqual(r.at(-1)!.to - r.at(-1)!.from);
        if (count >= 240) expect(r[0].to - r[0].from).toBeGreaterThan(r.at(-1)!.to - r.at(-1)!.from);
      }
    }
    expect(splitFrames(48, 2, 12, 0.1)).toEqual([{ from: 0, to: 25 }, { from: 25, to: 48 }]);
    // Too short to shift: both ranges keep the minimum.
    expect(splitFrames(24, 2, 12, 0.1)).toEqual([{ from: 0, to: 12 }, { from: 12, to: 24 }]);
  });

  it('puts a key frame at every range start and then every two seconds', () => {
    const every = keyFrameInterval(24);
    expect(every).toBe(48);
    const keys = [];
    for (const r of splitFrames(200, 2, 12)) for (let k = r.from; k < r.to; k++) if (isKeyFrame(k, r.from, every)) keys.push(k);
    expect(keys).toEqual([0, 48, 96, 100, 148, 196]);
  });
});

describe('GIF ranges', () => {
  it('joined, they are byte for byte the GIF one range gives', async () => {
    const [w, h] = [24, 16];
    // Frames of moving colour bands, with transparency.
    const pixels = (k: number) => {
      const a = new Uint8ClampedArray(w * h * 4);
      for (let y = 0; y < h; y++)
        for (let x = 0; x < w; x++) {
          const i = 4 * (y * w + x);
          a.set([(x * 10 + k * 17) % 256, (y * 15) % 256, (k * 40) % 256, (x + k) % 5 === 0 ? 0 : 255], i);
        }
      return a;
    };
    let current = 0;
    const draw = async (k: number) => {
      current = k;
      return null as unknown as OffscreenCanvas;
    };
    const encode = (from: number, to: number) => encodeGifRange({ fps: 12, range: { from, to }, transparent: true, width: w, height: h }, draw, () => pixels(current), () => false, () => {});
    const whole = joinGif([await encode(0, 30)]);
    const parts = joinGif([await encode(0, 11), await encode(11, 20), await encode(20, 30)]);
    const a = new Uint8Array(await whole.arrayBuffer());
    const b = new Uint8Array(await parts.arrayBuffer());
    expect(a.length).toBeGreaterThan(30 * 20);
    expect(b).toEqual(a);
    expect(String.fromCharCode(...a.subarray(0, 6))).toBe('GIF89a');
    expect(a.at(-1)).toBe(0x3b);
    expect(emptyTiming().drawMs).toBe(0);
  });
});

describe('defaultWorkers', () => {
  it('runs one worker per two cores, from 1 to 8', () => {
    expect([1, 2, 3, 4, 5, 8, 16, 64].map(defaultWorkers)).toEqual([1, 1, 1, 2, 2, 4, 8, 8]);
    expect([0, NaN, -3, Infinity].map(defaultWorkers)).toEqual([1, 1, 1, 1]);
  });
});
