/**
 * A layered Photoshop file as a new character (ag-psd). Pixels are read as straight-alpha RGBA
 * (`useRawData`, then each layer's image data) and each layer is written as its own cropped
 * PNG (fast-png), so this runs
 * without a canvas (in Node tests, in a worker).
 *
 * The tree: a layer group becomes a branch of the layer tree. Its bottom-most image layer is the
 * group's own layer (the part the others hang from, e.g. a body under its arms), and every other
 * layer and sub-group of the group becomes its child. Layers outside any group are top-level.
 * Hidden layers (or layers in hidden groups) stay hidden; opacity is kept (a group's opacity
 * multiplies into its layers); blend modes normal, multiply, screen and linear dodge (add) are
 * kept, any other is drawn normal and listed in the notes. Empty layers are skipped (noted).
 *
 * Pixels: 8- and 16-bit integer and 32-bit float channels, RGB, grey and the other colour modes
 * ag-psd decodes, all become 8-bit straight-alpha RGBA (16-bit: v/257 rounded; 32-bit float:
 * linear light encoded to sRGB), and an enabled pixel layer mask multiplies into the alpha
 * (noted); a vector mask or clipping is not drawn (noted). So a layer's mesh depends on its
 * pixels only, not on the tool that wrote the file (tests/fixtures/psd, GIMP and ImageMagick).
 * Layers are decoded one by one after a size check; one that cannot be decoded is refused by name.
 *
 * Swap sets (docs/swaps.md): a group named `[swap] Name` becomes ONE layer called Name whose
 * image layers are its alternatives, all placed in the union of their bounds (so they have the
 * same size and share one mesh): the bottom-most visible one is the layer's own image, the others
 * are its `alternatives` (bottom first). Groups inside a swap group are skipped (noted), and
 * pixels of an alternative outside the own image's silhouette are noted (they are not drawn).
 */
import { decodeLayerPixels, initializeCanvas, readPsd, type Layer, type Psd } from 'ag-psd';
import { encode } from 'fast-png';
import type { LayerDef } from '../core/format/types';
import { emptyDocument } from '../editor/commands';
import { ArtworkError, layerIdFrom, type Artwork } from './images';

// Without a DOM (Node, workers) ag-psd needs a way to allocate pixel buffers; no canvas is ever drawn.
if (typeof document === 'undefined') {
  initializeCanvas(
    () => {
      throw new Error('no canvas here: pixels are read as image data');
    },
    (width, height) => ({ width, height, data: new Uint8ClampedArray(width * height * 4), colorSpace: 'srgb' }) as ImageData,
  );
}

const BLENDS: Record<string, LayerDef['blend']> = { normal: 'normal', 'pass through': 'normal', multiply: 'multiply', screen: 'screen', 'linear dodge': 'add' };

export function isPsd(bytes: Uint8Array): boolean {
  return bytes.length >= 4 && bytes[0] === 0x38 && bytes[1] === 0x42 && bytes[2] === 0x50 && bytes[3] === 0x53;
}

interface Ctx {
  taken: Set<string>;
  layers: LayerDef[];
  images: Map<string, Uint8Array>;
  notes: string[];
  /** The PSD layer each emitted layer came from, for the draw order. */
  source: Map<Layer, LayerDef>;
}

/** sRGB encoding of a linear value (32-bit float PSDs store linear light). */
function linearToSrgb(v: number): number {
  const c = Math.min(1, Math.max(0, v));
  return c <= 0.0031308 ? 12.92 * c : 1.055 * Math.pow(c, 1 / 2.4) - 0.055;
}

/**
 * A layer's pixels as 8-bit straight-alpha RGBA, whatever the file's depth (8, 16 or 32-bit
 * float per channel; grey and other colour modes arrive as RGBA from ag-psd), with its layer
 * mask applied to the alpha. So the same artwork gives the same pixels, hence the same mesh,
 * from any tool's PSD and from a PNG.
 */
function layerRgba8(l: Layer, name: string, ctx: Ctx): { width: number; height: number; data: Uint8Array } | null {
  const d = l.imageData;
  if (!d || d.width < 1 || d.height < 1) return null;
  const n = d.width * d.height;
  const src = d.data as ArrayLike<number>;
  if (src.length < n * 4) throw new ArtworkError(`layer "${name}": its pixel data is shorter than its ${d.width}×${d.height} px bounds (the file is damaged)`);
  const out = new Uint8Array(n * 4);
  if (src instanceof Float32Array) {
    for (let i = 0; i < n * 4; i++) out[i] = Math.round(((i & 3) === 3 ? Math.min(1, Math.max(0, src[i])) : linearToSrgb(src[i])) * 255);
  } else if (src instanceof Uint16Array) {
    for (let i = 0; i < n * 4; i++) out[i] = Math.round(src[i] / 257);
  } else out.set(src as Uint8ClampedArray);
  applyMask(l, name, d.width, d.height, out, ctx);
  return { width: d.width, height: d.height, data: out };
}

/** Multiplies a layer's alpha by its (enabled) pixel mask; a vector mask is not drawn and is noted. */
function applyMask(l: Layer, name: string, width: number, height: number, rgba: Uint8Array, ctx: Ctx): void {
  if (l.vectorMask) ctx.notes.push(`"${name}" has a vector mask, which is not applied (rasterise it into a layer mask, or into the layer, to keep its shape)`);
  const m = l.mask;
  if (!m || m.disabled || m.fromVectorData) return;
  const md = m.imageData;
  const def = (m.defaultColor ?? 255) / 255;
  const mw = md?.width ?? 0, mh = md?.height ?? 0;
  const scale = md?.data instanceof Uint16Array ? 1 / 65535 : md?.data instanceof Float32Array ? 1 : 1 / 255;
  const left = (m.left ?? 0) - (l.left ?? 0), top = (m.top ?? 0) - (l.top ?? 0);
  let changed = false;
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      const mx = x - left, my = y - top;
      const v = md && mx >= 0 && my >= 0 && mx < mw && my < mh ? Math.min(1, Math.max(0, (md.data as ArrayLike<number>)[4 * (my * mw + mx)] * scale)) : def;
      if (v >= 1) continue;
      const i = 4 * (y * width + x) + 3;
      rgba[i] = Math.round(rgba[i] * v);
      changed = true;
    }
  if (changed) ctx.notes.push(`"${name}": its layer mask is applied to the layer's pixels`);
}

function hasAlpha(rgba: Uint8Array): boolean {
  for (let i = 3; i < rgba.length; i += 4) if (rgba[i] > 0) return true;
  return false;
}

/** Decoded layers (8-bit RGBA, masks applied), so each is converted once. */
const pixels = new WeakMap<Layer, { width: number; height: number; data: Uint8Array } | null>();
function pixelsOf(l: Layer, name: string, ctx: Ctx) {
  if (!pixels.has(l)) pixels.set(l, layerRgba8(l, name, ctx));
  return pixels.get(l)!;
}

function hasPixels(l: Layer, ctx: Ctx): boolean {
  const p = pixelsOf(l, l.name?.trim() || 'Layer', ctx);
  return !!p && hasAlpha(p.data);
}

function emit(l: Layer, parent: string | null, hidden: boolean, opacity: number, ctx: Ctx, fallbackName?: string): string | null {
  const name = l.name?.trim() || fallbackName?.trim() || 'Layer';
  const d = pixelsOf(l, name, ctx);
  if (!d || !hasAlpha(d.data)) {
    ctx.notes.push(`"${name}" is empty and was skipped`);
    return null;
  }
  const id = layerIdFrom(name, ctx.taken);
  const png = encode({ width: d.width, height: d.height, data: d.data, channels: 4, depth: 8 });
  const image = `${id}.png`;
  ctx.images.set(image, png);
  const def: LayerDef = { id, name, image, x: l.left ?? 0, y: l.top ?? 0, parent, order: 0 };
  if (hidden || l.hidden) def.visible = false;
  // PSD stores opacity as a byte: two decimals are what the user typed.
  const alpha = Math.round(opacity * (l.opacity ?? 1) * 100) / 100;
  if (alpha < 1) def.opacity = Math.max(0, alpha);
  const mode = l.blendMode ?? 'normal';
  const blend = BLENDS[mode];
  if (!blend) ctx.notes.push(`"${name}" uses the ${mode} blend mode, which the stage cannot draw; it is drawn normal`);
  else if (blend !== 'normal') def.blend = blend;
  if (l.clipping) ctx.notes.push(`"${name}" is clipped to the layer below in the PSD; here it is a layer of its own, not clipped`);
  ctx.layers.push(def);
  ctx.source.set(l, def);
  return id;
}

/** A group named `[swap] Name` (case and spaces around the brackets free). */
export const SWAP_GROUP = /^\s*\[\s*swap\s*\]\s*/i;

/** One layer from a `[swap]` group: its image layers padded to their union box, the bottom-most visible one as the layer's image. */
function emitSwapSet(g: Layer, parent: string | null, hidden: boolean, opacity: number, ctx: Ctx): string | null {
  const groupName = (g.name ?? '').replace(SWAP_GROUP, '').trim() || 'Swap set';
  const members: { l: Layer; name: string; d: { width: number; height: number; data: Uint8Array } }[] = [];
  for (const c of g.children ?? []) {
    const name = c.name?.trim() || 'Layer';
    if (c.children) {
      ctx.notes.push(`"${name}" is a group inside the swap set "${groupName}" and was skipped (a swap set's alternatives are its image layers)`);
      continue;
    }
    const d = pixelsOf(c, name, ctx);
    if (!d || !hasAlpha(d.data)) ctx.notes.push(`"${name}" is empty and was skipped`);
    else members.push({ l: c, name, d });
  }
  if (members.length === 0) {
    ctx.notes.push(`the swap set "${groupName}" has no image layers with visible pixels and was skipped`);
    return null;
  }
  const x0 = Math.min(...members.map((m) => m.l.left ?? 0)), y0 = Math.min(...members.map((m) => m.l.top ?? 0));
  const x1 = Math.max(...members.map((m) => (m.l.left ?? 0) + m.d.width)), y1 = Math.max(...members.map((m) => (m.l.top ?? 0) + m.d.height));
  const w = x1 - x0, h = y1 - y0;
  const padded = (m: (typeof members)[number]) => {
    const out = new Uint8Array(w * h * 4);
    const dx = (m.l.left ?? 0) - x0, dy = (m.l.top ?? 0) - y0;
    for (let y = 0; y < m.d.height; y++) out.set(m.d.data.subarray(4 * y * m.d.width, 4 * (y + 1) * m.d.width), 4 * ((y + dy) * w + dx));
    return out;
  };
  const own = members.find((m) => !m.l.hidden) ?? members[0];
  const ownPixels = padded(own);
  const id = layerIdFrom(groupName, ctx.taken);
  const png = (data: Uint8Array) => encode({ width: w, height: h, data, channels: 4, depth: 8 });
  ctx.images.set(`${id}.png`, png(ownPixels));
  const def: LayerDef = { id, name: groupName, image: `${id}.png`, x: x0, y: y0, parent, order: 0 };
  if (hidden || g.hidden) def.visible = false;
  const alpha = Math.round(opacity * (g.opacity ?? 1) * 100) / 100;
  if (alpha < 1) def.opacity = Math.max(0, alpha);
  const taken = new Set<string>();
  def.alternatives = members
    .filter((m) => m !== own)
    .map((m) => {
      const altId = layerIdFrom(m.name, taken);
      const data = padded(m);
      let outside = 0;
      for (let i = 3; i < data.length; i += 4) if (data[i] > 0 && ownPixels[i] === 0) outside++;
      if (outside > 0) ctx.notes.push(`"${m.name}" in the swap set "${groupName}" has ${outside} px outside the silhouette of "${own.name}", which are not drawn (the alternatives share its mesh: make "${own.name}" cover them all)`);
      const image = `${id}--${altId}.png`;
      ctx.images.set(image, png(data));
      return { id: altId, name: m.name, image };
    });
  if (def.alternatives.length === 0) delete def.alternatives;
  ctx.layers.push(def);
  ctx.source.set(g, def);
  return id;
}

/** Children bottom first (ag-psd's order). */
function visit(children: readonly Layer[], parent: string | null, hidden: boolean, opacity: number, ctx: Ctx): void {
  for (const l of children) {
    if (l.children && SWAP_GROUP.test(l.name ?? '')) {
      emitSwapSet(l, parent, hidden, opacity, ctx);
    } else if (l.children) {
      const groupHidden = hidden || !!l.hidden;
      const groupOpacity = opacity * (l.opacity ?? 1);
      const base = l.children.find((c) => !c.children && hasPixels(c, ctx));
      if (!base) {
        visit(l.children, parent, groupHidden, groupOpacity, ctx);
        continue;
      }
      const baseId = emit(base, parent, groupHidden, groupOpacity, ctx, l.name);
      visit(l.children.filter((c) => c !== base), baseId, groupHidden, groupOpacity, ctx);
    } else {
      emit(l, parent, hidden, opacity, ctx);
    }
  }
}

/** Most pixels one layer may have (its bounds, before cropping to visible pixels). */
const MAX_LAYER_PIXELS = 64 * 1024 * 1024;

/** Decodes every layer's pixels (and mask); a layer that cannot be decoded is refused by name. */
function decodeLayers(children: readonly Layer[], bits: number, fileName: string): void {
  for (const l of children) {
    if (l.children) {
      decodeLayers(l.children, bits, fileName);
      continue;
    }
    const name = l.name?.trim() || 'Layer';
    const w = (l.right ?? 0) - (l.left ?? 0), h = (l.bottom ?? 0) - (l.top ?? 0);
    if (w > 16384 || h > 16384 || w * h > MAX_LAYER_PIXELS) throw new ArtworkError(`${fileName}: layer "${name}" is ${w}×${h} px; layers up to 16384 px a side and ${MAX_LAYER_PIXELS / (1024 * 1024)} M pixels are read (crop it to its artwork in your editor)`);
    if (![1, 8, 16, 32].includes(bits)) throw new ArtworkError(`${fileName}: layer "${name}" has ${bits} bits per channel; 8, 16 and 32 are read`);
    try {
      decodeLayerPixels(l, true);
    } catch (e) {
      throw new ArtworkError(`${fileName}: layer "${name}" could not be decoded: ${(e as Error).message || 'its pixel data is damaged'}`);
    }
  }
}

export function characterFromPsd(bytes: Uint8Array, fileName = 'artwork.psd'): Artwork {
  if (!isPsd(bytes)) throw new ArtworkError(`${fileName} is not a Photoshop document (it does not start with the "8BPS" signature)`);
  let psd: Psd;
  try {
    // The structure first; each layer's pixels are decoded below, after its size is checked.
    psd = readPsd(bytes, { useRawData: true, skipCompositeImageData: true, skipThumbnail: true, skipLinkedFilesData: true });
  } catch (e) {
    throw new ArtworkError(`${fileName} could not be read: ${(e as Error).message || 'the file is damaged'}`);
  }
  if (!psd.width || !psd.height || psd.width > 16384 || psd.height > 16384) throw new ArtworkError(`${fileName}: a ${psd.width}×${psd.height} px canvas is outside 1–16384 px`);
  decodeLayers(psd.children ?? [], psd.bitsPerChannel ?? 8, fileName);
  const ctx: Ctx = { taken: new Set(), layers: [], images: new Map(), notes: [], source: new Map() };
  visit(psd.children ?? [], null, false, 1, ctx);
  if (ctx.layers.length === 0) throw new ArtworkError(`${fileName} has no image layers with visible pixels (a flattened PSD has no layers: save it with layers, or export the layers as PNGs)`);
  // Draw order: the PSD's stacking order, bottom first.
  let order = 0;
  const walk = (children: readonly Layer[]) => {
    for (const l of children) {
      if (l.children) walk(l.children);
      const def = ctx.source.get(l);
      if (def) def.order = order++;
    }
  };
  walk(psd.children ?? []);
  const name = fileName.replace(/\.psd$/i, '') || 'PSD character';
  const doc = emptyDocument(name, [psd.width, psd.height], ctx.layers);
  return { doc, images: ctx.images, notes: ctx.notes };
}

