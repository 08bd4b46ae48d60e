/**
 * Node-side loading (the CLIs, benchmarks, tests and the fuzz suite): a character document from a
 * file or an example name, its layer images from disk, prepared inline, through the one loader
 * (src/core/sim/load.ts, run synchronously) that the browser runs with its own source.
 */
import { existsSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseCharacterJson } from '../core/format/validate';
import { ValidationError } from '../core/format/check';
import type { CharacterDocument } from '../core/format/types';
import type { AlphaMask } from '../core/geometry/types';
import { decodeAlphaMask } from '../core/geometry/png';
import { pngSize, type LayerGeometry, type PrepareSignal, type PreparedCharacter } from '../core/sim/prepare';
import { inlineGeometry } from '../core/sim/build';
import { checkImages, prepareDocument, runSync, type LayerSource, type PreparedDocument } from '../core/sim/load';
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

/** Largest image file read (bytes): a PNG within the pixel budget is far smaller. */
const MAX_IMAGE_BYTES = 256 * 1024 * 1024;

export function readImageBytes(image: string, baseDir: string): Uint8Array {
  const m = /^data:image\/png;base64,(.*)$/s.exec(image);
  if (m) return new Uint8Array(Buffer.from(m[1], 'base64'));
  if (/^[a-z]+:/i.test(image)) throw new Error(`image ${JSON.stringify(image.slice(0, 40))}: only relative paths and data:image/png;base64 URLs are supported`);
  const p = join(baseDir, image);
  if (!existsSync(p)) throw new Error(`image ${JSON.stringify(image.slice(0, 200))} not found (looked in ${baseDir})`);
  const st = statSync(p);
  if (!st.isFile()) throw new Error(`image ${JSON.stringify(image.slice(0, 200))} is not a file (a folder?)`);
  if (st.size > MAX_IMAGE_BYTES) throw new Error(`image ${JSON.stringify(image.slice(0, 200))} is ${st.size} bytes; at most ${MAX_IMAGE_BYTES} are read`);
  return new Uint8Array(readFileSync(p));
}

/**
 * The files' side of the one loader (src/core/sim/load.ts): images read from disk (relative to
 * `baseDir`, or data: URLs), decoded into alpha masks by `decode` (a caller may memoise it),
 * geometry computed inline (`cache`, `signal`: inlineGeometry).
 */
export function fileSource(baseDir: string, decode: (png: Uint8Array) => AlphaMask = decodeAlphaMask, signal?: PrepareSignal, cache?: Map<string, LayerGeometry>): LayerSource<Uint8Array, AlphaMask> {
  return {
    read: (layer) => readImageBytes(layer.image, baseDir),
    size: pngSize,
    decode: (_layer, png) => decode(png),
    geometry: inlineGeometry(signal, cache),
  };
}

/**
 * Every layer's image, checked before any work: found and a file, a PNG whose header is within
 * the image budget, the layers' vertex budget (checkPrepareBudget), then decoded. Problems refuse
 * the document with the JSON path of the layer's image (all of them, not just the first).
 */
export function loadMasks(doc: CharacterDocument, baseDir: string, decode: (png: Uint8Array) => AlphaMask = decodeAlphaMask): Map<string, AlphaMask> {
  const checked = runSync(checkImages(doc, fileSource(baseDir, decode)));
  return new Map([...checked].map(([id, c]) => [id, c.decoded]));
}

/** A document whose images are relative to `baseDir`, prepared (load.ts, steps 1–5). */
export function prepareFromDisk(doc: CharacterDocument, baseDir: string, options: { decode?: (png: Uint8Array) => AlphaMask; signal?: PrepareSignal; cache?: Map<string, LayerGeometry> } = {}): PreparedDocument {
  return runSync(prepareDocument(doc, fileSource(baseDir, options.decode, options.signal, options.cache)));
}

export interface LoadedCharacter {
  path: string;
  doc: CharacterDocument;
  prepared: PreparedCharacter;
}

/** `signal` stops the preparation (PrepareCancelled); see `deadlineSignal`. */
export function loadCharacter(arg: string, signal?: PrepareSignal): LoadedCharacter {
  const path = resolveCharacterPath(arg);
  try {
    const doc = parseCharacterJson(readFileSync(path, 'utf8'));
    const { prepared } = prepareFromDisk(doc, dirname(path), { signal });
    return { path, doc, prepared };
  } catch (e) {
    if (e instanceof ValidationError) throw new Error(`${path}: ${e.message}`, { cause: e });
    throw e;
  }
}

/** A signal that aborts once `seconds` have passed (a CLI's --time-limit). */
export function deadlineSignal(seconds: number, what = '--time-limit'): PrepareSignal {
  const deadline = Date.now() + seconds * 1000;
  return {
    get aborted() {
      return Date.now() > deadline;
    },
    reason: `preparation took longer than ${seconds} s (${what}); stopped`,
  };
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
