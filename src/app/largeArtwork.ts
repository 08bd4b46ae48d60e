/**
 * Artwork too large for a comfortable mesh: a layer's mesh and weights are built from its pixels
 * (outline tracing, triangulation, BBW solve), so time and memory grow with the image. Past
 * COMFORT_PX on the long side the editor asks before importing: downscale the whole character
 * (every layer, its place and the canvas by one factor), or keep it, knowing the cost.
 */
import type { Artwork } from '../io/images';
import { pngSize } from '../io/images';
import { ask } from './ui/ChoiceDialog';

/** Longest side (px) a layer may have before the editor asks. */
export const COMFORT_PX = 2048;

interface Big {
  name: string;
  w: number;
  h: number;
}

export function largeLayers(art: Artwork): Big[] {
  const out: Big[] = [];
  for (const l of art.doc.layers) {
    const bytes = art.images.get(l.image);
    if (!bytes) continue;
    const [w, h] = pngSize(bytes, l.name ?? l.id);
    if (Math.max(w, h) > COMFORT_PX) out.push({ name: l.name ?? l.id, w, h });
  }
  return out;
}

const mb = (bytes: number) => `${Math.round(bytes / (1024 * 1024))} MB`;

/** Asks what to do with large artwork: the artwork to use, or null (cancelled). */
export async function confirmLargeArtwork(art: Artwork, fileLabel: string): Promise<Artwork | null> {
  const big = largeLayers(art);
  if (!big.length) return art;
  const longest = Math.max(...big.map((b) => Math.max(b.w, b.h)));
  const factor = COMFORT_PX / longest;
  const memory = big.reduce((s, b) => s + b.w * b.h * 4, 0);
  const list = big.slice(0, 3).map((b) => `"${b.name}" ${b.w}×${b.h} px`).join(', ') + (big.length > 3 ? ` and ${big.length - 3} more` : '');
  const answer = await ask(
    'Large artwork',
    `${fileLabel}: ${list} ${big.length > 1 ? 'are' : 'is'} larger than ${COMFORT_PX} px. At full size each layer takes ${mb(memory)} of memory as pixels and a texture, and its mesh and weights take many times longer to prepare (an 8000×8000 px layer gives a mesh of about 15,000 vertices and tens of seconds of preparing on a laptop), and the live stage runs slower with every vertex.`,
    [
      { value: 'downscale', label: `Downscale to ${Math.round(factor * 100)} % (recommended)`, detail: `longest side ${COMFORT_PX} px; fine detail is softened, the mesh is much lighter` },
      { value: 'keep', label: 'Keep full size', detail: 'slow to prepare; heavy mesh' },
    ],
  );
  if (answer === 'keep') return art;
  if (answer === 'downscale') return downscale(art, factor);
  return null;
}

async function resizePng(bytes: Uint8Array, w: number, h: number): Promise<Uint8Array> {
  const bitmap = await createImageBitmap(new Blob([bytes as Uint8Array<ArrayBuffer>], { type: 'image/png' }), { resizeWidth: w, resizeHeight: h, resizeQuality: 'high', premultiplyAlpha: 'none' });
  const canvas = new OffscreenCanvas(w, h);
  canvas.getContext('2d')!.drawImage(bitmap, 0, 0);
  bitmap.close();
  return new Uint8Array(await (await canvas.convertToBlob({ type: 'image/png' })).arrayBuffer());
}

/** Every layer, its place and the canvas scaled by `factor` (< 1). */
export async function downscale(art: Artwork, factor: number): Promise<Artwork> {
  const images = new Map<string, Uint8Array>();
  for (const [ref, bytes] of art.images) {
    const [w, h] = pngSize(bytes, ref);
    images.set(ref, await resizePng(bytes, Math.max(1, Math.round(w * factor)), Math.max(1, Math.round(h * factor))));
  }
  const doc = {
    ...art.doc,
    size: [Math.max(1, Math.round(art.doc.size[0] * factor)), Math.max(1, Math.round(art.doc.size[1] * factor))] as [number, number],
    layers: art.doc.layers.map((l) => ({ ...l, x: Math.round(l.x * factor), y: Math.round(l.y * factor) })),
  };
  return { doc, images, notes: [...art.notes, `downscaled to ${Math.round(factor * 100)} % (longest layer side ${COMFORT_PX} px)`] };
}
