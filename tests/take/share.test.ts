/** Share links: round trip, embedding, and every refusal with a clear message. */
import { join } from 'node:path';
import { readFileSync } from 'node:fs';
import { deflateSync, strToU8 } from 'fflate';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCharacter, loadPerformance, REPO_ROOT } from '../../src/node/load';
import { takeFromScript, type Take } from '../../src/core/take/index';
import { hashString } from '../../src/core/util/hash';
import { Random } from '../../src/core/util/random';
import { EMBED_BUDGET_CHARS, MAX_LINK_CHARS, base64urlDecode, base64urlEncode, decodeShare, encodeShare, shareFragment, shareUrl } from '../../src/io/share';
import type { CharacterDocument } from '../../src/core/format/types';

let take: Take;
let doc: CharacterDocument;

beforeAll(() => {
  const a = loadCharacter('airplane');
  doc = a.doc;
  take = takeFromScript(a.doc, loadPerformance(join(REPO_ROOT, 'public/examples/airplane/performance.json'), a.doc), 120);
});

function inlined(d: CharacterDocument): CharacterDocument {
  const copy = JSON.parse(JSON.stringify(d)) as CharacterDocument;
  for (const l of copy.layers) l.image = `data:image/png;base64,${readFileSync(join(REPO_ROOT, 'public/examples/airplane', l.image)).toString('base64')}`;
  return copy;
}

const link = (json: string) => `take=1.${hashString(json)}.${base64urlEncode(deflateSync(strToU8(json)))}`;

describe('share links', () => {
  it('base64url round-trips every length', () => {
    for (let n = 0; n < 40; n++) {
      const b = Uint8Array.from({ length: n }, (_, i) => (i * 97 + n) & 255);
      expect(base64urlDecode(base64urlEncode(b))).toEqual(b);
    }
  });

  it('round-trips a take through a URL', () => {
    const { fragment, embedded } = encodeShare(take);
    expect(embedded).toBe(false);
    const url = shareUrl('https://example.test/app/?x=1#old', fragment);
    expect(shareFragment(url)).toBe(fragment.slice('take='.length));
    expect(decodeShare(url)).toEqual(take);
    expect(fragment.length).toBeLessThan(6000);
  });

  it('carries the character when it fits', () => {
    const withDoc = inlined(doc);
    const s = encodeShare(take, withDoc);
    expect(s.embedded).toBe(true);
    expect(s.fragment.length).toBeLessThanOrEqual(EMBED_BUDGET_CHARS);
    expect(decodeShare(s.fragment).document?.layers.map((l) => l.id)).toEqual(doc.layers.map((l) => l.id));
  });

  it('leaves out a character that is too big', () => {
    const big = inlined(doc);
    const rng = new Random(7);
    const noise = base64urlEncode(Uint8Array.from({ length: 400_000 }, () => rng.int(256))).replace(/-/g, '+').replace(/_/g, '/');
    big.layers[0].image = `data:image/png;base64,${noise}`;
    const s = encodeShare(take, big);
    expect(s.embedded).toBe(false);
    expect(decodeShare(s.fragment).document).toBeUndefined();
  });

  it('refuses truncated, tampered, oversized and malformed links', () => {
    const { fragment } = encodeShare(take);
    expect(() => decodeShare(fragment.slice(0, fragment.length - 40))).toThrow(/damaged/);
    const i = fragment.length - 30;
    const flipped = fragment.slice(0, i) + (fragment[i] === 'A' ? 'B' : 'A') + fragment.slice(i + 1);
    expect(() => decodeShare(flipped)).toThrow(/damaged/);
    expect(() => decodeShare(fragment.replace(/\.[0-9a-f]{16}\./, '.0123456789abcdef.'))).toThrow(/checksum/);
    expect(() => decodeShare('take=' + 'A'.repeat(MAX_LINK_CHARS + 10))).toThrow(/too long/);
    expect(() => decodeShare('take=hello')).toThrow(/not a take link/);
    expect(() => decodeShare('take=2.0123456789abcdef.AAAA')).toThrow(/version 2/);
    expect(() => decodeShare(link('{"a":'))).toThrow(/not JSON/);
    expect(() => decodeShare(link(JSON.stringify({ ...take, fps: 7 })))).toThrow(/invalid: fps/);
  });

  it('refuses a compression bomb', () => {
    const json = JSON.stringify({ pad: ' '.repeat(20 * 1024 * 1024) });
    expect(() => decodeShare(link(json))).toThrow(/more than 16 MB/);
  });

  it('refuses an embedded character with outside images', () => {
    const d = inlined(doc);
    d.layers[0].image = 'https://evil.test/track.png';
    expect(() => decodeShare(link(JSON.stringify({ ...take, document: d })))).toThrow(/outside images/);
  });

  it('refuses too long a take with a clear message', () => {
    // Eight hands for ten minutes at 60 FPS, moving at random: valid, but no link holds it.
    const rng = new Random(3);
    const controls = Array.from({ length: 8 }, (_, i) => `c${i}`);
    const frames = Array.from({ length: 36000 }, () => controls.map((_, i) => [i, rng.int(1e6) / 1000, rng.int(1e6) / 1000]));
    const long = { ...take, controls, frames, trim: [0, 36000] } as Take;
    expect(() => encodeShare(long)).toThrow(/too long for a link/);
  });
});
