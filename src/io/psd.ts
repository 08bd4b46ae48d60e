/**
 * A layered Photoshop file as a new character (ag-psd). Pixels are read as straight-alpha RGBA
 * (`useImageData`) and each layer is written as its own cropped PNG (fast-png), so this runs
 * without a canvas (in Node tests, in a worker).
 *
 * The tree: a layer group becomes a branch of the layer tree. Its bottom-most image layer is the
 * group's own layer (the part the others hang from, e.g. a body under its arms), and every other
 * layer and sub-group of the group becomes its child. Layers outside any group are top-level.
 * Hidden layers (or layers in hidden groups) stay hidden; opacity is kept (a group's opacity
 * multiplies into its layers); blend modes normal, multiply, screen and linear dodge (add) are
 * kept, any other is drawn normal and listed in the notes. Empty layers are skipped (noted).
 */
import { initializeCanvas, readPsd, type Layer, type Psd } from 'ag-psd';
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

function hasPixels(l: Layer): boolean {
  const d = l.imageData;
  if (!d || d.width < 1 || d.height < 1) return false;
  for (let i = 3; i < d.data.length; i += 4) if (d.data[i] > 0) return true;
  return false;
}

function emit(l: Layer, parent: string | null, hidden: boolean, opacity: number, ctx: Ctx, fallbackName?: string): string | null {
  const name = l.name?.trim() || fallbackName?.trim() || 'Layer';
  if (!hasPixels(l)) {
    ctx.notes.push(`"${name}" is empty and was skipped`);
    return null;
  }
  const d = l.imageData!;
  const id = layerIdFrom(name, ctx.taken);
  const png = encode({ width: d.width, height: d.height, data: new Uint8Array(d.data.buffer, d.data.byteOffset, d.data.byteLength), channels: 4, depth: 8 });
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
  ctx.layers.push(def);
  ctx.source.set(l, def);
  return id;
}

/** Children bottom first (ag-psd's order). */
function visit(children: readonly Layer[], parent: string | null, hidden: boolean, opacity: number, ctx: Ctx): void {
  for (const l of children) {
    if (l.children) {
      const groupHidden = hidden || !!l.hidden;
      const groupOpacity = opacity * (l.opacity ?? 1);
      const base = l.children.find((c) => !c.children && hasPixels(c));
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

export function characterFromPsd(bytes: Uint8Array, fileName = 'artwork.psd'): Artwork {
  if (!isPsd(bytes)) throw new ArtworkError(`${fileName} is not a Photoshop document (it does not start with the "8BPS" signature)`);
  let psd: Psd;
  try {
    psd = readPsd(bytes, { useImageData: true, skipCompositeImageData: true, skipThumbnail: true, skipLinkedFilesData: true });
  } catch (e) {
    throw new ArtworkError(`${fileName} could not be read: ${(e as Error).message || 'the file is damaged'}`);
  }
  if (!psd.width || !psd.height || psd.width > 16384 || psd.height > 16384) throw new ArtworkError(`${fileName}: a ${psd.width}×${psd.height} px canvas is outside 1–16384 px`);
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

