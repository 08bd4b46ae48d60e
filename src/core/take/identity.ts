/**
 * A character document's identity for takes: content hashes of its canonical JSON (keys sorted,
 * no whitespace), so the same document gives the same hash however it was saved.
 */
import type { CharacterDocument } from '../format/types';
import { hashString } from '../util/hash';
import type { TakeCharacterRef } from './types';

/** JSON with object keys sorted at every level; undefined members are left out. */
export function canonicalJson(value: unknown): string {
  if (value === null || typeof value !== 'object') return JSON.stringify(value) ?? 'null';
  if (Array.isArray(value)) return `[${value.map((v) => (v === undefined ? 'null' : canonicalJson(v))).join(',')}]`;
  const obj = value as Record<string, unknown>;
  const keys = Object.keys(obj).filter((k) => obj[k] !== undefined).sort();
  return `{${keys.map((k) => `${JSON.stringify(k)}:${canonicalJson(obj[k])}`).join(',')}}`;
}

export function documentHash(doc: CharacterDocument): string {
  return hashString(canonicalJson(doc));
}

/**
 * What primary motion depends on: the stage size, the layers and the handles. Image references
 * are left out, so a copy of the document carrying its images as data: URLs (a shared take)
 * has the same shape as the original.
 */
export function shapeHash(doc: CharacterDocument): string {
  const layers = doc.layers.map(({ image: _image, alternatives, ...rest }) => (alternatives ? { ...rest, alternatives: alternatives.map(({ image: _a, ...a }) => a) } : rest));
  return hashString(canonicalJson({ size: doc.size, layers, handles: doc.handles }));
}

export function characterRef(doc: CharacterDocument): TakeCharacterRef {
  return { name: doc.name, version: doc.version, hash: documentHash(doc), shape: shapeHash(doc) };
}
