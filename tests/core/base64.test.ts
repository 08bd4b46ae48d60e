import { describe, expect, it } from 'vitest';
import { Buffer } from 'node:buffer';
import { Base64Error, decodeBase64, encodeBase64 } from '../../src/core/util/base64';

describe('base64', () => {
  it('matches Node in both alphabets for every length, with seeded bytes of all values', () => {
    let seed = 7;
    for (let n = 0; n < 70; n++) {
      const b = Uint8Array.from({ length: n * 5 + (n % 3) }, () => ((seed = (seed * 1103515245 + 12345) >>> 0) >>> 16) & 255);
      const std = Buffer.from(b).toString('base64');
      const url = Buffer.from(b).toString('base64url');
      expect(encodeBase64(b)).toBe(std);
      expect(encodeBase64(b, { url: true })).toBe(url);
      expect(decodeBase64(std)).toEqual(b);
      expect(decodeBase64(url, { url: true })).toEqual(b);
      expect(decodeBase64(std.replace(/=+$/, ''))).toEqual(b);
    }
  });

  it('encodes a large buffer the same as Node (the chunked join)', () => {
    const b = Uint8Array.from({ length: 300_001 }, (_, i) => (i * 31) & 255);
    expect(encodeBase64(b)).toBe(Buffer.from(b).toString('base64'));
  });

  it('skips whitespace in the standard alphabet only, and names a bad character and its place', () => {
    expect(decodeBase64('aGVs\nbG8=')).toEqual(new TextEncoder().encode('hello'));
    expect(() => decodeBase64('aGVs\nbG8', { url: true })).toThrow('unexpected character "\\n" at 4');
    expect(() => decodeBase64('aGV+bG8', { url: true })).toThrow(Base64Error);
    expect(() => decodeBase64('aGV_bG8')).toThrow('unexpected character "_" at 3');
    expect(() => decodeBase64('aGVsb')).toThrow(/impossible length/);
  });
});
