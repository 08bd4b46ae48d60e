/**
 * Rasterise the hand-drawn layer artwork of the bundled examples.
 *
 *   npm run art              # every example under public/examples/
 *   npm run art -- airplane  # just one
 *
 * For each `public/examples/<name>/art/<layer>.svg` this renders
 * `public/examples/<name>/<layer>.png` at 1:1 scale with @resvg/resvg-js.
 *
 * Convention: a layer SVG's viewBox is exactly that layer's box in character space, so the
 * artwork is drawn in character-space coordinates and
 *   character.json layer.x, layer.y  ==  viewBox min-x, min-y
 *   PNG width, height                ==  viewBox width, height.
 * The script checks this for every layer of character.json, and also checks that every handle
 * lies on an opaque pixel of its layer (attachment handles also on the parent's artwork), that
 * the layers form a tree hanging from the stage (one or more top-level layers), that rigs reference existing handles, that the document passes the
 * app's own validator, and that performance.json (if any) drives control handles. Any problem is
 * an error.
 *
 * SVGs that are not layers (e.g. a particle image such as drop.svg) are rendered the same way.
 * Output is deterministic: no system fonts are loaded and nothing depends on time or locale.
 */
import { readFileSync, writeFileSync, readdirSync, existsSync, statSync } from 'node:fs';
import { join, basename, dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Resvg } from '@resvg/resvg-js';
import type { CharacterDocument } from '../src/core/format/types';
import { parseCharacterJson } from '../src/core/format/validate';

const here = dirname(fileURLToPath(import.meta.url));
const examplesDir = resolve(here, '..', 'public', 'examples');

interface ViewBox {
  x: number;
  y: number;
  w: number;
  h: number;
}

interface Raster {
  width: number;
  height: number;
  /** RGBA, row-major. */
  pixels: Uint8Array;
  box: ViewBox;
}

class ArtError extends Error {}

function parseViewBox(svg: string, file: string): ViewBox {
  const open = /<svg\b[^>]*>/s.exec(svg);
  if (!open) throw new ArtError(`${file}: no <svg> element`);
  const tag = open[0];
  const vb = /\bviewBox\s*=\s*["']([^"']+)["']/.exec(tag);
  if (!vb) throw new ArtError(`${file}: the <svg> element needs a viewBox (the layer's box in character space)`);
  const nums = vb[1].trim().split(/[\s,]+/).map(Number);
  if (nums.length !== 4 || nums.some((n) => !Number.isFinite(n))) {
    throw new ArtError(`${file}: cannot parse viewBox "${vb[1]}"`);
  }
  const [x, y, w, h] = nums;
  if (![x, y, w, h].every(Number.isInteger) || w <= 0 || h <= 0) {
    throw new ArtError(`${file}: viewBox "${vb[1]}" must be whole pixels with a positive size`);
  }
  for (const [attr, want] of [
    ['width', w],
    ['height', h],
  ] as const) {
    const m = new RegExp(`\\b${attr}\\s*=\\s*["']([^"']+)["']`).exec(tag);
    if (m && Number(m[1].replace(/px$/, '')) !== want) {
      throw new ArtError(`${file}: ${attr}="${m[1]}" differs from the viewBox ${attr} ${want} (art is rendered 1:1)`);
    }
  }
  return { x, y, w, h };
}

function render(svgFile: string, pngFile: string): Raster {
  const svg = readFileSync(svgFile, 'utf8');
  const box = parseViewBox(svg, svgFile);
  const resvg = new Resvg(svg, {
    fitTo: { mode: 'original' },
    font: { loadSystemFonts: false },
    shapeRendering: 2,
    logLevel: 'error',
  });
  const image = resvg.render();
  if (image.width !== box.w || image.height !== box.h) {
    throw new ArtError(`${svgFile}: rendered ${image.width}x${image.height}, expected the viewBox size ${box.w}x${box.h}`);
  }
  writeFileSync(pngFile, image.asPng());
  return { width: image.width, height: image.height, pixels: new Uint8Array(image.pixels), box };
}

/** Alpha of the layer's image at a character-space point (0 outside the image). */
function alphaAt(r: Raster, x: number, y: number): number {
  const px = Math.floor(x - r.box.x);
  const py = Math.floor(y - r.box.y);
  if (px < 0 || py < 0 || px >= r.width || py >= r.height) return 0;
  return r.pixels[(py * r.width + px) * 4 + 3];
}

function checkDocument(name: string, doc: CharacterDocument, rasters: Map<string, Raster>): string[] {
  const problems: string[] = [];
  const layers = new Map(doc.layers.map((l) => [l.id, l]));
  if (layers.size !== doc.layers.length) problems.push('duplicate layer ids');
  // The stage is the root of the layer tree: at least one top-level layer ("parent": null).
  const roots = doc.layers.filter((l) => l.parent === null);
  if (roots.length === 0) problems.push('no top-level layer: at least one layer must have "parent": null');
  for (const l of doc.layers) {
    if (l.parent !== null && !layers.has(l.parent)) problems.push(`layer ${l.id}: unknown parent ${l.parent}`);
    // Cycle check: walk up to the root.
    const seen = new Set<string>();
    for (let cur: string | null = l.id; cur !== null; cur = layers.get(cur)?.parent ?? null) {
      if (seen.has(cur)) {
        problems.push(`layer ${l.id}: parent chain has a cycle`);
        break;
      }
      seen.add(cur);
    }
    const svgName = basename(l.image).replace(/\.png$/, '');
    const r = rasters.get(svgName);
    if (!r) {
      problems.push(`layer ${l.id}: image ${l.image} has no art/${svgName}.svg`);
      continue;
    }
    if (l.x !== r.box.x || l.y !== r.box.y) {
      problems.push(
        `layer ${l.id}: character.json places it at (${l.x}, ${l.y}) but art/${svgName}.svg has viewBox min (${r.box.x}, ${r.box.y}); they must match`,
      );
    }
  }
  const handles = new Map(doc.handles.map((h) => [h.id, h]));
  if (handles.size !== doc.handles.length) problems.push('duplicate handle ids');
  const attachments = new Map<string, number>();
  for (const h of doc.handles) {
    const layer = layers.get(h.layer);
    if (!layer) {
      problems.push(`handle ${h.id}: unknown layer ${h.layer}`);
      continue;
    }
    const r = rasters.get(basename(layer.image).replace(/\.png$/, ''));
    if (r && alphaAt(r, h.x, h.y) < 128) {
      problems.push(`handle ${h.id} (${h.x}, ${h.y}) is not on an opaque pixel of layer ${h.layer}`);
    }
    if (h.kind === 'attachment') {
      attachments.set(h.layer, (attachments.get(h.layer) ?? 0) + 1);
      if (!h.attach) problems.push(`attachment ${h.id}: needs attach "hinge" or "weld"`);
      const parent = layer.parent ? layers.get(layer.parent) : undefined;
      if (!parent) {
        problems.push(`attachment ${h.id} is on the top-level layer ${h.layer}`);
      } else {
        const pr = rasters.get(basename(parent.image).replace(/\.png$/, ''));
        if (pr && alphaAt(pr, h.x, h.y) < 128) {
          problems.push(`attachment ${h.id} (${h.x}, ${h.y}) is not on an opaque pixel of the parent layer ${parent.id}`);
        }
      }
    }
    if (h.kind === 'response' && !(h.tags && h.tags.length)) problems.push(`response ${h.id}: has no tags`);
  }
  for (const l of doc.layers) {
    if (l.parent !== null && attachments.get(l.id) !== 1) {
      problems.push(`layer ${l.id}: expected exactly one attachment handle, found ${attachments.get(l.id) ?? 0}`);
    }
  }
  const tagFor = { follow: 'trailing', rest: 'rest', collision: 'collision' } as const;
  for (const rig of doc.rigs) {
    const origins = rig.type === 'follow' ? (rig.origin ? [rig.origin] : []) : rig.origins;
    for (const o of origins) {
      const h = handles.get(o);
      if (!h) problems.push(`rig ${rig.id}: unknown origin ${o}`);
      else if (h.kind === 'response') problems.push(`rig ${rig.id}: origin ${o} is a response handle`);
    }
    for (const id of rig.handles) {
      const h = handles.get(id);
      if (!h) problems.push(`rig ${rig.id}: unknown handle ${id}`);
      else if (h.kind !== 'response' || !h.tags?.includes(tagFor[rig.type])) {
        problems.push(`rig ${rig.id}: handle ${id} should be a response tagged ${tagFor[rig.type]}`);
      }
    }
  }
  return problems.map((p) => `${name}: ${p}`);
}

function checkPerformance(name: string, file: string, doc: CharacterDocument): string[] {
  if (!existsSync(file)) return [];
  const problems: string[] = [];
  const perf = JSON.parse(readFileSync(file, 'utf8')) as { fps?: number; tracks?: { handle: string; keys: number[][] }[] };
  for (const track of perf.tracks ?? []) {
    const h = doc.handles.find((d) => d.id === track.handle);
    if (!h || h.kind !== 'control') problems.push(`performance track drives ${track.handle}, which is not a control handle`);
    let last = -Infinity;
    for (const k of track.keys) {
      if (k.length !== 3 || !k.every(Number.isFinite)) problems.push(`performance key ${JSON.stringify(k)} is not [t, x, y]`);
      else if (k[0] <= last) problems.push(`performance keys of ${track.handle} are not in increasing time at t=${k[0]}`);
      else last = k[0];
    }
  }
  return problems.map((p) => `${name}: ${p}`);
}

function rasterizeExample(name: string): string[] {
  const dir = join(examplesDir, name);
  const artDir = join(dir, 'art');
  if (!existsSync(artDir)) throw new ArtError(`${name}: no art/ folder at ${artDir}`);
  const rasters = new Map<string, Raster>();
  let bytes = 0;
  for (const file of readdirSync(artDir).filter((f) => f.endsWith('.svg')).sort()) {
    const layerName = file.slice(0, -4);
    const png = join(dir, `${layerName}.png`);
    rasters.set(layerName, render(join(artDir, file), png));
    bytes += statSync(png).size;
  }
  const docFile = join(dir, 'character.json');
  let problems: string[] = [];
  if (existsSync(docFile)) {
    const text = readFileSync(docFile, 'utf8');
    const doc = JSON.parse(text) as CharacterDocument;
    problems = checkDocument(name, doc, rasters);
    try {
      parseCharacterJson(text);
    } catch (e) {
      const details = (e as { problems?: { path: string; message: string }[] }).problems;
      problems.push(`${name}: character.json is refused by the validator: ${details ? details.map((p) => `${p.path}: ${p.message}`).join('; ') : (e as Error).message}`);
    }
    problems.push(...checkPerformance(name, join(dir, 'performance.json'), doc));
  } else {
    problems.push(`${name}: no character.json`);
  }
  console.log(`${name}: ${rasters.size} PNGs, ${(bytes / 1024).toFixed(1)} KiB${problems.length ? '' : ', character.json OK'}`);
  return problems;
}

function main(): void {
  const only = process.argv[2];
  const names = only
    ? [only]
    : readdirSync(examplesDir)
        .filter((n) => statSync(join(examplesDir, n)).isDirectory() && existsSync(join(examplesDir, n, 'art')))
        .sort();
  if (only && !existsSync(join(examplesDir, only))) throw new ArtError(`no example "${only}" in ${examplesDir}`);
  const problems = names.flatMap(rasterizeExample);
  if (problems.length) {
    for (const p of problems) console.error(`error: ${p}`);
    process.exit(1);
  }
}

try {
  main();
} catch (e) {
  if (e instanceof ArtError) {
    console.error(`error: ${e.message}`);
    process.exit(1);
  }
  throw e;
}
