/**
 * Layer images as bytes: PNG checks and sizes, data URLs, content hashes, and new characters
 * from a set of PNG files (each file one layer, placed at the top-left corner, stacked in name
 * order, all top-level until the layer panel gives them parents). No DOM needed (used in Node
 * tests and in workers too).
 */
import type { LayerDef } from '../core/format/types';
import { emptyDocument, type Doc } from '../editor/commands';
import { decodeBase64, encodeBase64 } from '../core/util/base64';
import { hashBytes } from '../core/util/hash';

const PNG_SIGNATURE = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];

export class ArtworkError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'ArtworkError';
  }
}

export function isPng(bytes: Uint8Array): boolean {
  return bytes.length >= 24 && PNG_SIGNATURE.every((b, i) => bytes[i] === b);
}

/** Width and height from the IHDR chunk; throws a readable error for a file that is not a PNG. */
export function pngSize(bytes: Uint8Array, label = 'image'): [number, number] {
  if (!isPng(bytes)) throw new ArtworkError(`${label} is not a PNG image`);
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const type = String.fromCharCode(bytes[12], bytes[13], bytes[14], bytes[15]);
  if (type !== 'IHDR') throw new ArtworkError(`${label}: a damaged PNG (no IHDR header)`);
  const w = dv.getUint32(16), h = dv.getUint32(20);
  if (w < 1 || h < 1 || w > 16384 || h > 16384) throw new ArtworkError(`${label}: ${w}×${h} px is outside 1–16384 px`);
  return [w, h];
}

export function pngDataUrl(bytes: Uint8Array): string {
  return `data:image/png;base64,${encodeBase64(bytes)}`;
}

export function dataUrlBytes(url: string): Uint8Array {
  const m = /^data:([^;,]*)(;base64)?,(.*)$/s.exec(url);
  if (!m) throw new ArtworkError('not a data: URL');
  return m[2] ? decodeBase64(m[3]) : new TextEncoder().encode(decodeURIComponent(m[3]));
}

/**
 * A stable content hash for content-addressed image storage: the engine's 64-bit hash and the
 * length (hex). Keys are only ever looked up as stored, so keys made by an earlier hash stay valid.
 */
export function contentHash(bytes: Uint8Array): string {
  return hashBytes(bytes) + bytes.length.toString(16);
}

/** A layer id from a file or layer name: lower-case, dashes, unique among `taken`. */
export function layerIdFrom(name: string, taken: Set<string>): string {
  const base = name.replace(/\.[a-z0-9]+$/i, '').toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-+|-+$/g, '') || 'layer';
  let id = base;
  for (let n = 2; taken.has(id); n++) id = `${base}-${n}`;
  taken.add(id);
  return id;
}

export interface ArtworkLayer {
  name: string;
  bytes: Uint8Array;
}

/** A character from artwork: one layer per image; returns the document and the image bytes by their `image` string. */
export interface Artwork {
  doc: Doc;
  images: Map<string, Uint8Array>;
  notes: string[];
}

export function characterFromPngs(files: readonly ArtworkLayer[], name = 'New character'): Artwork {
  if (files.length === 0) throw new ArtworkError('no PNG files to make layers from');
  const sorted = [...files].sort((a, b) => a.name.localeCompare(b.name, undefined, { numeric: true }));
  const bad = sorted.filter((f) => !isPng(f.bytes)).map((f) => f.name);
  if (bad.length) throw new ArtworkError(`not PNG images: ${bad.join(', ')} (layers must be PNG files; a layered PSD can be opened as a whole)`);
  const taken = new Set<string>();
  let W = 1, H = 1;
  const images = new Map<string, Uint8Array>();
  const layers: LayerDef[] = sorted.map((f, i) => {
    const [w, h] = pngSize(f.bytes, f.name);
    W = Math.max(W, w);
    H = Math.max(H, h);
    const id = layerIdFrom(f.name, taken);
    const image = `${id}.png`;
    images.set(image, f.bytes);
    return { id, name: f.name.replace(/\.png$/i, ''), image, x: 0, y: 0, parent: null, order: i };
  });
  return { doc: emptyDocument(name, [W, H], layers), images, notes: [] };
}
