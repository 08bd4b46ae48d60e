import { describe, expect, it } from 'vitest';
import { layerOffsets, parseLiveOptions } from '../../src/live/protocol';
import { LatencyStats } from '../../src/live/latency';

describe('live output options', () => {
  it('reads size and background, with named chroma keys', () => {
    expect(parseLiveOptions('?size=1280x720&bg=green')).toEqual({ size: [1280, 720], background: '#00ff00', hud: false });
    expect(parseLiveOptions('?bg=%23123abc&hud')).toEqual({ size: null, background: '#123abc', hud: true });
    expect(parseLiveOptions('')).toEqual({ size: null, background: null, hud: false });
  });
  it('says what is wrong with a bad size or colour', () => {
    expect(() => parseLiveOptions('?size=big')).toThrow(/\?size=big: expected WIDTHxHEIGHT/);
    expect(() => parseLiveOptions('?bg=red;x')).toThrow(/\?bg=red;x: expected transparent/);
  });
  it('lays layers out one after another in a frame', () => {
    expect(layerOffsets([{ rest: new Float32Array(6) }, { rest: new Float32Array(4) }, { rest: new Float32Array(2) }])).toEqual({ offsets: [0, 6, 10], total: 12 });
  });
});

describe('latency window', () => {
  it('gives median, p95 and max of the newest samples, ignoring non-finite ones', () => {
    const s = new LatencyStats(100);
    for (let i = 1; i <= 200; i++) s.add(i);
    s.add(NaN);
    expect(s.summary()).toEqual({ median: 151, p95: 195, max: 200, n: 100 });
    s.clear();
    expect(s.summary().n).toBe(0);
  });
});
