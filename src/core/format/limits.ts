/**
 * Limits of the character document, performance scripts and takes (docs/character-format.md,
 * "Limits"). Each is far above what a real character needs and below what makes preparation or
 * the simulation hang, run out of memory or lose precision. The validator enforces them with the
 * JSON path; the preparation budgets (`layerVertexEstimate`, `PREPARE_BUDGET`) are checked before
 * any meshing or solving starts.
 */

export const LIMITS = {
  /** Coordinates and key positions: within ±16 × the larger stage side around the origin. */
  coordinateSpan: 16,
  layers: 256,
  handles: 4096,
  handlesPerLayer: 512,
  /** Entries in one rig's `handles` or `origins`. */
  handlesPerRig: 512,
  rigs: 256,
  groups: 256,
  /** Entries in one group's `overrides`. */
  overridesPerGroup: 256,
  emitters: 32,
  /** Alternatives in one layer's swap set, and triggers in a document. */
  alternativesPerLayer: 64,
  triggers: 256,
  /** Particles alive at once, over all emitters: `rate × lifetime` summed (the simulator draws at most 1,500). */
  particlesAlive: 20_000,
  /** Tracks in a performance script, keys in one track. */
  tracks: 64,
  keysPerTrack: 100_000,
  /** Ids, names, colours, file names (characters). */
  idChars: 200,
  /** A layer image reference: a relative path, or a data: URL (about 24 MB of PNG). */
  imageRefChars: 32 * 1024 * 1024,
  /** A layer image: each side, and the pixel count. */
  imageSide: 8192,
  imagePixels: 16 * 1024 * 1024,
  /** All layer images together, pixels (meshing reads every pixel: about a second per few M). */
  characterPixels: 32 * 1024 * 1024,
  /** Most mesh vertices one layer may ask for (image area over the mesh spacing). */
  layerVertices: 20_000,
  /** Most mesh vertices over the whole character. */
  totalVertices: 120_000,
} as const;

/** Half-width of the box coordinates must lie in, for a stage of `size`. */
export function coordinateBound(size: readonly [number, number]): number {
  return LIMITS.coordinateSpan * Math.max(size[0], size[1]);
}

/**
 * Upper estimate of a layer's mesh vertex count before meshing: the (dilated) image area over
 * the area of one lattice cell at the spacing (a hexagonal lattice: √3/2 · s² per vertex), plus
 * its boundary at one vertex per spacing. The mesher never makes more than this (it works on the
 * opaque part of the image only).
 */
export function layerVertexEstimate(width: number, height: number, spacing: number, dilate = 0): number {
  const w = width + 2 * dilate, h = height + 2 * dilate;
  return Math.ceil((w * h) / ((Math.sqrt(3) / 2) * spacing * spacing) + (2 * (w + h)) / spacing);
}

/** A string for a message: quoted, and cut to 40 characters so a huge value cannot flood it. */
export function quote(s: string): string {
  return JSON.stringify(s.length > 40 ? `${s.slice(0, 37)}…` : s);
}
