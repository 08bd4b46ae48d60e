/**
 * What the CPU rasteriser needs from the browser, without Pixi (an export worker drawing on the
 * CPU loads no WebGL code): layer images as premultiplied pixels and CSS colours as components.
 */
import { premultiply, type RasterTexture } from './raster';

/** An image's pixels, premultiplied, read through a 2D canvas of its size. */
export function rasterTexture(image: ImageBitmap): RasterTexture {
  const { width, height } = image;
  const ctx = new OffscreenCanvas(width, height).getContext('2d', { willReadFrequently: true });
  if (!ctx) throw new Error('export: no 2D canvas to read layer images through');
  ctx.drawImage(image, 0, 0);
  return premultiply(ctx.getImageData(0, 0, width, height).data, width, height);
}

let parser: OffscreenCanvasRenderingContext2D | null = null;

/**
 * A CSS colour's components 0..1 (any CSS colour: the 2D canvas reads it and gives it back as
 * #rrggbb, or rgba(…) when it has alpha, whose alpha is then ignored as Pixi's fill colour does).
 */
export function cssColour(css: string): [number, number, number] {
  parser ??= new OffscreenCanvas(1, 1).getContext('2d');
  if (!parser) throw new Error('export: no 2D canvas to read colours with');
  parser.fillStyle = '#000000';
  parser.fillStyle = css;
  const v = String(parser.fillStyle);
  const hex = /^#([0-9a-f]{6})$/i.exec(v);
  if (hex) {
    const n = parseInt(hex[1], 16);
    return [((n >> 16) & 255) / 255, ((n >> 8) & 255) / 255, (n & 255) / 255];
  }
  const rgb = /^rgba?\(\s*([\d.]+)\s*,\s*([\d.]+)\s*,\s*([\d.]+)/i.exec(v);
  if (rgb) return [Number(rgb[1]) / 255, Number(rgb[2]) / 255, Number(rgb[3]) / 255];
  throw new Error(`export: cannot read the colour "${css}"`);
}
