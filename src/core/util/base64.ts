/**
 * Base64 (RFC 4648) both ways, in the standard alphabet (data: URLs, padded) or the URL-safe one
 * (share links, unpadded). Plain code, no atob/btoa, so it runs the same in the engine, a worker,
 * Node and the page.
 */

const STANDARD = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';
const URL_SAFE = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';

function indexOf(alphabet: string): Int16Array {
  const index = new Int16Array(128).fill(-1);
  for (let i = 0; i < 64; i++) index[alphabet.charCodeAt(i)] = i;
  return index;
}
const STANDARD_INDEX = indexOf(STANDARD);
const URL_SAFE_INDEX = indexOf(URL_SAFE);

/** What is wrong with a base64 text, and where. */
export class Base64Error extends Error {
  constructor(message: string, readonly index: number | null) {
    super(message);
    this.name = 'Base64Error';
  }
}

export interface Base64Options {
  /** The URL-safe alphabet ('-', '_') instead of the standard one ('+', '/'). */
  url?: boolean;
  /** Pad to a multiple of 4 with '=' (default: padded for standard, unpadded for URL-safe). */
  pad?: boolean;
}

export function encodeBase64(bytes: Uint8Array, options: Base64Options = {}): string {
  const A = options.url ? URL_SAFE : STANDARD;
  const pad = options.pad ?? !options.url;
  const parts: string[] = [];
  let out = '';
  let i = 0;
  for (; i + 2 < bytes.length; i += 3) {
    const n = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out += A[n >> 18] + A[(n >> 12) & 63] + A[(n >> 6) & 63] + A[n & 63];
    if (out.length >= 0x10000) {
      parts.push(out);
      out = '';
    }
  }
  const rest = bytes.length - i;
  if (rest === 1) out += A[bytes[i] >> 2] + A[(bytes[i] & 3) << 4] + (pad ? '==' : '');
  else if (rest === 2) {
    const n = (bytes[i] << 8) | bytes[i + 1];
    out += A[n >> 10] + A[(n >> 4) & 63] + A[(n & 15) << 2] + (pad ? '=' : '');
  }
  parts.push(out);
  return parts.join('');
}

/**
 * Decodes base64 in one alphabet. Trailing '=' padding is accepted; in the standard alphabet
 * ASCII whitespace is skipped too (as in data: URLs written over several lines). Throws a
 * `Base64Error` naming the first character that does not belong, or an impossible length.
 */
export function decodeBase64(text: string, options: Pick<Base64Options, 'url'> = {}): Uint8Array {
  const index = options.url ? URL_SAFE_INDEX : STANDARD_INDEX;
  let end = text.length;
  while (end > 0 && text.charCodeAt(end - 1) === 61 /* = */) end--;
  const out = new Uint8Array(Math.floor((end * 3) / 4));
  let o = 0, acc = 0, bits = 0, count = 0;
  for (let i = 0; i < end; i++) {
    const c = text.charCodeAt(i);
    const v = c < 128 ? index[c] : -1;
    if (v < 0) {
      if (!options.url && (c === 32 || c === 9 || c === 10 || c === 12 || c === 13)) continue;
      throw new Base64Error(`unexpected character ${JSON.stringify(text[i])} at ${i}`, i);
    }
    count++;
    acc = ((acc << 6) | v) & 0xffffff;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out[o++] = (acc >> bits) & 255;
    }
  }
  if (count % 4 === 1) throw new Base64Error('impossible length (was it cut off?)', null);
  return out.subarray(0, o);
}
