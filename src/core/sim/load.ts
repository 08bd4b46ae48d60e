/**
 * One way from a character document to a running character, for every host: the editor's
 * session and the render page (src/host/layerSource.ts: images from IndexedDB or URLs, geometry
 * from the prepare worker and its cache, textures) and Node (src/node/load.ts: the CLIs, the
 * benchmarks, the tests and the fuzz suite: files, geometry computed inline).
 *
 * The host says where things come from (`LayerSource`); the steps are the same everywhere:
 *  1. read every layer's image and its size from the PNG header;
 *  2. the budgets (checkPrepareBudget: image sides and pixels, mesh vertices);
 *  3. decode every image (the host's decoding: an alpha mask in Node, a texture in the browser);
 *  4. each layer's mesh and weights (the host may have them cached);
 *  5. assemble the prepared character; `startCharacter` (start.ts) then builds its rigs and
 *     Simulation.
 * Steps 1–3 refuse the document with every problem found, each with its JSON path
 * (`layers[i].image`, `layers[i].mesh.spacing`); step 4 with the layer's problem. A source that
 * stops (PrepareCancelled) or fails otherwise (a bug) is not a refusal: it is rethrown.
 *
 * The steps are written once, as generators that hand each of the source's answers back through
 * `yield`, so that one body serves a synchronous source (`runSync`: Node) and an asynchronous one
 * (`runAsync`: the browser's worker and IndexedDB).
 */
import type { CharacterDocument, LayerDef } from '../format/types';
import type { PreparedCharacter, LayerGeometry, LayerJob } from './prepare';
import { assembleCharacter, checkPrepareBudget, layerJob, LayerPrepareError, prepareRefusal } from './prepare';

const now = (): number => (typeof performance !== 'undefined' ? performance.now() : Date.now());

/** A value now (a synchronous source) or later (an asynchronous one). */
export type Maybe<T> = T | Promise<T>;

export interface GeometryResult {
  geometry: LayerGeometry;
  /** Came from a cache rather than being computed. */
  cached: boolean;
}

/**
 * Where a host's images and geometry come from. `Image` is what it reads (PNG bytes); `Decoded`
 * what decoding gives (an alpha mask, a texture). Each method throws (or rejects) saying what is
 * wrong; a LayerPrepareError keeps its field or handle.
 */
export interface LayerSource<Image, Decoded> {
  read(layer: LayerDef): Maybe<Image>;
  /** Width and height from the image's header, without decoding it; throws for what is not a PNG. */
  size(image: Image): { width: number; height: number };
  decode(layer: LayerDef, image: Image): Maybe<Decoded>;
  geometry: GeometrySource<Image, Decoded>;
}

/** A layer's mesh and weights for its job (computed, or from the host's cache). */
export type GeometrySource<Image, Decoded> = (layer: LayerDef, job: LayerJob, image: Image, decoded: Decoded) => Maybe<GeometryResult>;

/** Per layer: seconds spent preparing it (0 from a cache), and its mesh. */
export type LayerTimings = Record<string, { seconds: number; cached: boolean; vertices: number; minAngleDeg: number }>;

export interface CheckedImage<Image, Decoded> {
  image: Image;
  decoded: Decoded;
}

export interface PreparedDocument {
  prepared: PreparedCharacter;
  timings: LayerTimings;
}

/** The steps' type: each `yield` hands out a source's answer (or its promise) and gets it back. */
export type Steps<T> = Generator<unknown, T, unknown>;

function imageProblem(layer: LayerDef, e: unknown): LayerPrepareError {
  return e instanceof LayerPrepareError ? e : new LayerPrepareError(layer.id, (e as Error).message, { field: 'image' });
}

/** Steps 1–3: every layer's image read, within the budgets and decoded, or a refusal naming each problem. */
export function* checkImages<Image, Decoded>(doc: CharacterDocument, source: LayerSource<Image, Decoded>): Steps<Map<string, CheckedImage<Image, Decoded>>> {
  const problems: LayerPrepareError[] = [];
  const images = new Map<string, Image>();
  const sizes = new Map<string, { width: number; height: number }>();
  for (const layer of doc.layers) {
    try {
      const image = (yield source.read(layer)) as Image;
      sizes.set(layer.id, source.size(image));
      images.set(layer.id, image);
    } catch (e) {
      problems.push(imageProblem(layer, e));
    }
  }
  problems.push(...checkPrepareBudget(doc, sizes));
  if (problems.length > 0) throw prepareRefusal(doc, problems);
  const out = new Map<string, CheckedImage<Image, Decoded>>();
  for (const layer of doc.layers) {
    const image = images.get(layer.id)!;
    try {
      out.set(layer.id, { image, decoded: (yield source.decode(layer, image)) as Decoded });
    } catch (e) {
      problems.push(imageProblem(layer, e));
    }
  }
  if (problems.length > 0) throw prepareRefusal(doc, problems);
  return out;
}

/** Steps 4–5: each layer's geometry (in document order), then the prepared character. */
export function* prepareLayers<Image, Decoded>(doc: CharacterDocument, images: Map<string, CheckedImage<Image, Decoded>>, geometry: GeometrySource<Image, Decoded>): Steps<PreparedDocument> {
  const geometries = new Map<string, LayerGeometry>();
  const timings: LayerTimings = {};
  try {
    for (const layer of doc.layers) {
      const checked = images.get(layer.id);
      if (!checked) throw new LayerPrepareError(layer.id, `no image was loaded for ${JSON.stringify(layer.image.slice(0, 60))}`, { field: 'image' });
      const t0 = now();
      const r = (yield geometry(layer, layerJob(doc, layer), checked.image, checked.decoded)) as GeometryResult;
      geometries.set(layer.id, r.geometry);
      timings[layer.id] = { seconds: r.cached ? 0 : (now() - t0) / 1000, cached: r.cached, vertices: r.geometry.mesh.vertices.length / 2, minAngleDeg: r.geometry.stats.minAngleDeg };
    }
    return { prepared: assembleCharacter(doc, geometries), timings };
  } catch (e) {
    if (e instanceof LayerPrepareError) throw prepareRefusal(doc, [e]);
    throw e;
  }
}

/** Steps 1–5. */
export function* prepareDocument<Image, Decoded>(doc: CharacterDocument, source: LayerSource<Image, Decoded>): Steps<PreparedDocument & { images: Map<string, CheckedImage<Image, Decoded>> }> {
  const images = yield* checkImages(doc, source);
  return { ...(yield* prepareLayers(doc, images, source.geometry)), images };
}

/** Runs steps whose source answers at once (Node); a promise from the source is a mistake. */
export function runSync<T>(steps: Steps<T>): T {
  let r = steps.next();
  while (!r.done) {
    if (r.value instanceof Promise) throw new Error('a synchronous load was given a source that answers later (use runAsync)');
    r = steps.next(r.value);
  }
  return r.value;
}

/** Runs steps whose source may answer later (the browser): a rejection is thrown where the step waited. */
export async function runAsync<T>(steps: Steps<T>): Promise<T> {
  let r = steps.next();
  while (!r.done) {
    let value: unknown;
    try {
      value = await r.value;
    } catch (e) {
      r = steps.throw(e);
      continue;
    }
    r = steps.next(value);
  }
  return r.value;
}
