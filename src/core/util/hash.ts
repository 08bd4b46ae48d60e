/**
 * FNV-1a, 64-bit (as two 32-bit halves), for cache keys and frame hashes. Not cryptographic.
 */
export function hashBytes(bytes: ArrayLike<number>, seed = 0): string {
  let h1 = 0x811c9dc5 ^ seed, h2 = 0xcbf29ce4;
  for (let i = 0; i < bytes.length; i++) {
    const b = bytes[i] & 0xff;
    h1 = Math.imul(h1 ^ b, 0x01000193);
    h2 = Math.imul(h2 ^ b ^ (h1 >>> 24), 0x01000193);
  }
  return (h1 >>> 0).toString(16).padStart(8, '0') + (h2 >>> 0).toString(16).padStart(8, '0');
}

export function hashString(s: string): string {
  return hashBytes(new TextEncoder().encode(s));
}

export function hashStrings(parts: string[]): string {
  return hashString(parts.join('\u0000'));
}
