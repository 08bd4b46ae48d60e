/**
 * Node-side loading (the CLIs, benchmarks and tests): a character document from a file or an
 * example name, its layer images from disk, prepared inline.
 */
import { existsSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseCharacterJson } from '../core/format/validate';
import type { CharacterDocument } from '../core/format/types';
import type { AlphaMask } from '../core/geometry/types';
import { decodeAlphaMask } from '../core/geometry/png';
import type { PreparedCharacter } from '../core/sim/prepare';
import { prepareCharacter } from '../core/sim/build';
import { parsePerformance, type PerformanceScript } from '../core/sim/performance';

export const REPO_ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const EXAMPLES_DIR = join(REPO_ROOT, 'public', 'examples');

/** A path to character.json, a folder holding one, or the name of a built-in example. */
export function resolveCharacterPath(arg: string): string {
  const candidates = [arg, join(arg, 'character.json'), join(EXAMPLES_DIR, arg, 'character.json')];
  for (const c of candidates) {
    if (existsSync(c) && statSync(c).isFile()) return resolve(c);
  }
  throw new Error(`no character at "${arg}" (tried a file, a folder with character.json, and the examples in public/examples/)`);
}

export function readImageBytes(image: string, baseDir: string): Uint8Array {
  const m = /^data:image\/png;base64,(.*)$/s.exec(image);
  if (m) return new Uint8Array(Buffer.from(m[1], 'base64'));
  if (/^[a-z]+:/i.test(image)) throw new Error(`image "${image.slice(0, 40)}": only relative paths and data:image/png;base64 URLs are supported`);
  const p = join(baseDir, image);
  if (!existsSync(p)) throw new Error(`image "${image}" not found (looked in ${baseDir})`);
  return new Uint8Array(readFileSync(p));
}

export function loadMasks(doc: CharacterDocument, baseDir: string): Map<string, AlphaMask> {
  const masks = new Map<string, AlphaMask>();
  for (const l of doc.layers) {
    try {
      masks.set(l.id, decodeAlphaMask(readImageBytes(l.image, baseDir)));
    } catch (e) {
      throw new Error(`layer "${l.id}": ${(e as Error).message}`);
    }
  }
  return masks;
}

export interface LoadedCharacter {
  path: string;
  doc: CharacterDocument;
  prepared: PreparedCharacter;
}

export function loadCharacter(arg: string): LoadedCharacter {
  const path = resolveCharacterPath(arg);
  let doc: CharacterDocument;
  try {
    doc = parseCharacterJson(readFileSync(path, 'utf8'));
  } catch (e) {
    throw new Error(`${path}: ${(e as Error).message}`);
  }
  const prepared = prepareCharacter(doc, loadMasks(doc, dirname(path)));
  return { path, doc, prepared };
}

export function loadPerformance(path: string, doc?: CharacterDocument): PerformanceScript {
  let json: unknown;
  try {
    json = JSON.parse(readFileSync(path, 'utf8'));
  } catch (e) {
    throw new Error(`${path}: not valid JSON: ${(e as Error).message}`);
  }
  try {
    return parsePerformance(json, doc);
  } catch (e) {
    throw new Error(`${path}: ${(e as Error).message}`);
  }
}
