/**
 * Textured triangle mesh for one layer, built from its raster alpha (paper:
 * WORKFLOW, "Layered representation"). Pipeline:
 *   threshold alpha → crop to the opaque box (downsample huge images) →
 *   distance transform → dilate by a radius (merge islands by a larger radius,
 *   or bridge them along a Voronoi spanning tree) → marching-squares boundary →
 *   drop tiny holes → greedy simplification + resampling to the target spacing
 *   (never cutting into the opaque pixels; verified by a scanline check) →
 *   earcut with Steiner points on a hexagonal lattice and at handle points →
 *   Lawson flips, Laplacian smoothing, flips → character-space mesh + UVs.
 *
 * Handle points (`options.points`):
 *   - a point inside the shape, at least `max(1, spacing/4)` px from the
 *     boundary, becomes a mesh vertex exactly at that position (lattice points
 *     closer than 0.6·spacing to it are removed);
 *   - a point outside the shape or nearer the boundary than that maps to the
 *     nearest mesh vertex; when it is within one spacing of the boundary its
 *     projection onto the boundary is first inserted as a boundary vertex, so
 *     the nearest vertex is close. `pointVertex[i]` reports the vertex.
 *   Two points on the same vertex throw MeshError, unless they are identical.
 *
 * Fallbacks (recorded in stats.notes):
 *   - tiny layer (opaque box ≤ 2×2 px, or a traced outline under ~1 px²):
 *     a quad around the opaque pixels, grown by the dilation radius and
 *     clamped to the image;
 *   - huge image (cropped box > 4.2 M px): traced on an OR-pooled downsampled
 *     grid (at least 1.5 cells of dilation), so time and memory stay bounded;
 *   - too many vertices for `maxVertices`: the spacing is increased.
 * Deterministic: no randomness, fixed iteration orders.
 */

import { MeshError } from './errors';
import { squaredDistanceTransform } from './distance';
import { traceContours, ringArea, type Ring } from './contour';
import { labelComponents, islandSpanningTree, drawBridge } from './islands';
import { buildWorkGrid, validateMask, type WorkGrid } from './mask';
import { SegmentGrid } from './segmentGrid';
import { localMaxLength, simplifyRing } from './simplify';
import { uncoveredCells } from './coverage';
import { triangulatePolygon, type Polygon } from './triangulate';
import { angleStats, boundaryVertices, buildOpposites, delaunayFlips, smoothInterior } from './quality';
import type { AlphaMask, TriMesh } from './types';

export { MeshError } from './errors';

export interface LayerMeshOptions {
  /** Character-space position of the image's top-left pixel corner. */
  originX: number;
  originY: number;
  /** Target interior edge length in px (default 24). */
  spacing?: number;
  /** Dilation radius in px (default 2). */
  dilate?: number;
  /** Pixels with alpha ≥ this (1–255) are opaque (default 8). */
  alphaThreshold?: number;
  /** Character-space points (handles) that must become mesh vertices. */
  points?: ArrayLike<readonly [number, number]>;
  /** Safety cap on the vertex count (default 20000). */
  maxVertices?: number;
}

export interface LayerMeshStats {
  vertices: number;
  triangles: number;
  minAngleDeg: number;
  meanMinAngleDeg: number;
  boundaryVertices: number;
  /** Number of extra opaque islands joined into the main one (0 for a single island). */
  islandsMerged: number;
  /** Interior holes kept in the mesh. */
  holes: number;
  notes: string[];
  /** Minimum angle over triangles with no boundary vertex (NaN if there are none). */
  interiorMinAngleDeg: number;
  /** Spacing actually used (may be larger than requested because of maxVertices). */
  spacingUsed: number;
  /** Dilation radius actually used, px. */
  dilateUsed: number;
  /** Image pixels per tracing cell (1 = full resolution). */
  downsample: number;
}

export interface LayerMesh {
  mesh: TriMesh;
  /** Vertex index for each input point. */
  pointVertex: Int32Array;
  /** Per-vertex texture coordinates, 0..1 across the image (u right, v down). */
  uv: Float32Array;
  stats: LayerMeshStats;
}

const DEFAULTS = { spacing: 24, dilate: 2, alphaThreshold: 8, maxVertices: 20000 };
/** Largest cropped area traced at full resolution. */
const MAX_TRACE_CELLS = 2100 * 2100;

function checkNumber(name: string, v: unknown, min: number, max = Infinity, minExclusive = false): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) throw new MeshError(`option ${name} must be a finite number (got ${String(v)})`);
  if (minExclusive ? v <= min : v < min) throw new MeshError(`option ${name} must be ${minExclusive ? '>' : '≥'} ${min} (got ${v})`);
  if (v > max) throw new MeshError(`option ${name} must be ≤ ${max} (got ${v})`);
  return v;
}

export function buildLayerMesh(mask: AlphaMask, options: LayerMeshOptions): LayerMesh {
  validateMask(mask);
  if (!options || typeof options !== 'object') throw new MeshError('options {originX, originY, ...} are required');
  const originX = checkNumber('originX', options.originX, -Infinity);
  const originY = checkNumber('originY', options.originY, -Infinity);
  const spacing = checkNumber('spacing', options.spacing ?? DEFAULTS.spacing, 0.5, Infinity);
  const dilate = checkNumber('dilate', options.dilate ?? DEFAULTS.dilate, 0, 1000);
  const threshold = checkNumber('alphaThreshold', options.alphaThreshold ?? DEFAULTS.alphaThreshold, 0, 255);
  const maxVertices = Math.floor(checkNumber('maxVertices', options.maxVertices ?? DEFAULTS.maxVertices, 4));
  const pts: [number, number][] = [];
  const rawPts = options.points ?? [];
  for (let i = 0; i < rawPts.length; i++) {
    const p = rawPts[i];
    if (!p || typeof p[0] !== 'number' || typeof p[1] !== 'number' || !Number.isFinite(p[0]) || !Number.isFinite(p[1]))
      throw new MeshError(`option points[${i}] must be a pair of finite numbers`);
    pts.push([p[0], p[1]]);
  }
  const T = Math.max(1, Math.ceil(threshold));

  const notes: string[] = [];
  const bridgeMax = Math.max(dilate, spacing / 4, 2);
  const grid = buildWorkGrid(mask, T, Math.ceil(bridgeMax) + 3, 4, MAX_TRACE_CELLS);
  if (!grid) throw new MeshError(`layer image has no pixels with alpha ≥ ${T}`);
  if (grid.f > 1) notes.push(`huge image: traced on a ${grid.w}×${grid.h} grid downsampled ${grid.f}× (OR-pooled)`);

  let s = spacing;
  // a-priori estimate (hexagonal lattice over the opaque area) to avoid rebuilds
  const estimate = grid.opaquePixels / ((Math.sqrt(3) / 2) * s * s);
  if (estimate > 0.85 * maxVertices) {
    s = Math.sqrt(grid.opaquePixels / ((Math.sqrt(3) / 2) * 0.8 * maxVertices));
    notes.push(`spacing increased to ${s.toFixed(2)} px to stay within maxVertices=${maxVertices}`);
  }
  for (let attempt = 0; attempt < 6; attempt++) {
    const result = buildOnGrid(mask, grid, { originX, originY, spacing: s, dilate, points: pts, notes: [...notes] });
    if (result.stats.vertices <= maxVertices) return result;
    const factor = Math.max(1.15, Math.sqrt(result.stats.vertices / (0.9 * maxVertices)));
    s *= factor;
    notes.push(`spacing increased to ${s.toFixed(2)} px to stay within maxVertices=${maxVertices}`);
  }
  throw new MeshError(`layer outline is too complex for maxVertices=${maxVertices} even at spacing ${s.toFixed(1)} px`);
}

interface GridOptions {
  originX: number;
  originY: number;
  spacing: number;
  dilate: number;
  points: [number, number][];
  notes: string[];
}

/** One build on the work grid: the mask, the grid, the options and the handle points in grid units. */
interface GridBuild {
  mask: AlphaMask;
  g: WorkGrid;
  o: GridOptions;
  /** `o.points` in grid units. */
  gp: [number, number][];
  /** Target spacing in grid units. */
  sG: number;
}

/** A triangulation on the work grid, ready for `finish`. */
interface GridMesh {
  vertices: number[];
  triangles: number[];
  /** Indices of the points that became exact vertices. */
  exact: number[];
  islandsMerged: number;
  holes: number;
  /** Dilation radius used, px. */
  dilateUsed: number;
}

function buildOnGrid(mask: AlphaMask, g: WorkGrid, o: GridOptions): LayerMesh {
  const b: GridBuild = {
    mask, g, o,
    gp: o.points.map(([x, y]) => [(x - o.originX - g.x0) / g.f, (y - o.originY - g.y0) / g.f]),
    sG: o.spacing / g.f,
  };
  const fallback = (why: string): LayerMesh => {
    o.notes.push(why);
    return quadFallback(b);
  };
  const [bx0, by0, bx1, by1] = g.bbox;
  if (bx1 - bx0 <= 2 && by1 - by0 <= 2) return fallback(`tiny layer (${bx1 - bx0}×${by1 - by0} px opaque): quad fallback`);

  const d2 = squaredDistanceTransform(g.w, g.h, g.bin);
  const joinedR = joinIslands(b, d2);
  const opaqueIslands = labelComponents(g.w, g.h, g.bin, true).count;
  const { outline, rG } = traceSimplestOutline(b, d2, joinedR);
  if (!outline) return fallback('outline under 1 px²: quad fallback');

  const { exact, insertions } = placeHandlePoints(b, outline.simple);
  const rings = insertBoundaryPoints(outline.simple, insertions);
  const outers = rings.slice(0, outline.outerCount);
  const holes = rings.slice(outline.outerCount).filter((r) => r.length >= 6);
  const steiner = steinerPoints(b, exact, rings, outers);
  const { vertices, triangles } = triangulateOutlines(outers, holes, steiner, o.notes);
  if (triangles.length === 0) return fallback('triangulation failed: quad fallback');
  return finish(b, { vertices, triangles, exact, islandsMerged: Math.max(0, opaqueIslands - outline.outerCount), holes: holes.length, dilateUsed: rG * g.f });
}

/**
 * Joins the opaque islands: by dilating further when a radius within max(r, spacing/4) merges
 * them, else by bridges drawn into `d2` along their spanning tree. Returns the radius (grid units).
 */
function joinIslands({ g, o, sG }: GridBuild, d2: Float32Array): number {
  const { w, h, f } = g;
  const notes = o.notes;
  let rG = Math.max(o.dilate / f, f > 1 ? 1.5 : 0);
  const insideAt = (t: number): Uint8Array => {
    const t2 = t * t;
    const m = new Uint8Array(w * h);
    for (let i = 0; i < m.length; i++) m[i] = d2[i] <= t2 ? 1 : 0;
    return m;
  };
  let comps = labelComponents(w, h, insideAt(rG + 0.5));
  const islands = comps.count;
  if (comps.count <= 1) return rG;
  const feature = new Int32Array(w * h);
  squaredDistanceTransform(w, h, g.bin, feature);
  const tree = islandSpanningTree(w, h, comps, feature);
  const need = tree.reduce((m, e) => Math.max(m, e.length / 2 + 0.5), 0);
  const mergeMax = Math.max(rG, sG / 4);
  if (need <= mergeMax) {
    rG = need;
    comps = labelComponents(w, h, insideAt(rG + 0.5));
    notes.push(`${islands} islands merged by dilating to ${(rG * f).toFixed(2)} px`);
  }
  if (comps.count > 1) {
    const t = rG + 0.5;
    const radius = Math.max(t, 1.5, sG / 6);
    for (const e of tree) drawBridge(w, h, d2, e.a, e.b, radius, t);
    notes.push(`${islands} islands joined by ${tree.length} bridges of width ${(2 * radius * f).toFixed(1)} px`);
  }
  return rG;
}

/**
 * The outline at radius rG; an over-complex outline (many more vertices than the spacing calls
 * for) is retried with a larger dilation, as in the paper. Returns the outline and its radius.
 */
function traceSimplestOutline({ g, o, sG }: GridBuild, d2: Float32Array, r0: number): { outline: Outline | null; rG: number } {
  let rG = r0;
  const rComplexMax = Math.max(rG, sG / 3);
  let outline = traceOutline(g, d2, rG, sG, o.notes);
  for (let k = 0; k < 3 && outline && outline.complexity > 1.6 && rG < rComplexMax; k++) {
    const r2 = Math.min(rComplexMax, Math.max(rG * 2, rG + 1));
    const next = traceOutline(g, d2, r2, sG, []);
    if (!next) break;
    o.notes.push(`over-complex outline (${outline.complexity.toFixed(2)}× the expected vertices): dilating to ${(r2 * g.f).toFixed(2)} px`);
    rG = r2;
    outline = next;
  }
  return { outline, rG };
}

/** A handle point's projection onto outline segment `index` of `ring`, at fraction t along it. */
interface BoundaryInsertion {
  ring: number;
  index: number;
  t: number;
  x: number;
  y: number;
}

/**
 * Which handle points become exact vertices (inside, clear of the boundary) and which are
 * projected onto the outline as new boundary vertices (near it, not too near another vertex).
 */
function placeHandlePoints({ g, gp, sG }: GridBuild, simple: Float64Array[]): { exact: number[]; insertions: BoundaryInsertion[] } {
  const all = SegmentGrid.forRings(simple, Math.max(1, sG / 2));
  const clearance = Math.max(1 / g.f, sG / 4);
  const minGap = Math.max(0.3 * sG, 0.5);
  const exact: number[] = [];
  const insertions: BoundaryInsertion[] = [];
  for (let i = 0; i < gp.length; i++) {
    const [x, y] = gp[i];
    const inPoly = all.contains(x, y);
    const near = all.nearest(x, y, Math.max(clearance, sG));
    if (inPoly && (!near || near.dist >= clearance)) { exact.push(i); continue; }
    if (!near) continue;
    const sid = near.seg;
    const ax = all.ax[sid], ay = all.ay[sid], bx = all.bx[sid], by = all.by[sid];
    if (Math.hypot(near.x - ax, near.y - ay) < minGap || Math.hypot(near.x - bx, near.y - by) < minGap) continue;
    if (insertions.some((q) => Math.hypot(q.x - near.x, q.y - near.y) < minGap)) continue;
    const len = Math.hypot(bx - ax, by - ay);
    insertions.push({ ring: all.ring[sid], index: all.index[sid], t: Math.hypot(near.x - ax, near.y - ay) / len, x: near.x, y: near.y });
  }
  return { exact, insertions };
}

/** The rings with the insertions spliced in after their segments' start vertices. */
function insertBoundaryPoints(simple: Float64Array[], insertions: BoundaryInsertion[]): Float64Array[] {
  return simple.map((r, ri) => {
    const ins = insertions.filter((q) => q.ring === ri).sort((a, b) => a.index - b.index || a.t - b.t);
    if (!ins.length) return r;
    const out: number[] = [];
    const n = r.length >> 1;
    let k = 0;
    for (let i = 0; i < n; i++) {
      out.push(r[2 * i], r[2 * i + 1]);
      while (k < ins.length && ins[k].index === i) { out.push(ins[k].x, ins[k].y); k++; }
    }
    return Float64Array.from(out);
  });
}

/**
 * Steiner points: the exact handle points first (each distinct position once), then a hexagonal
 * lattice over the outers' box.
 */
function steinerPoints({ gp, sG }: GridBuild, exact: number[], rings: Float64Array[], outers: Float64Array[]): number[] {
  const steiner: number[] = [];
  const seen = new Set<string>();
  for (const i of exact) {
    const key = `${gp[i][0]},${gp[i][1]}`;
    if (seen.has(key)) continue;
    seen.add(key);
    steiner.push(gp[i][0], gp[i][1]);
  }
  appendLattice(steiner, sG, rings, outers);
  return steiner;
}

/** Hexagonal lattice rows (serpentine) inside the rings, clear of them and of the points already in `steiner`. */
function appendLattice(steiner: number[], sG: number, rings: Float64Array[], outers: Float64Array[]): void {
  const handleCount = steiner.length >> 1;
  const latticeClear = 0.6 * sG;
  const rowH = (sG * Math.sqrt(3)) / 2;
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
  for (const r of outers) for (let i = 0; i < r.length; i += 2) {
    minX = Math.min(minX, r[i]); maxX = Math.max(maxX, r[i]); minY = Math.min(minY, r[i + 1]); maxY = Math.max(maxY, r[i + 1]);
  }
  const finalGrid = SegmentGrid.forRings(rings, Math.max(1, sG / 2));
  // serpentine row order keeps the incremental insertion walks short
  for (let row = 0; minY + (row + 0.5) * rowH < maxY; row++) {
    const y = minY + (row + 0.5) * rowH;
    const rowPts: number[] = [];
    for (let col = 0; ; col++) {
      const x = minX + (col + (row % 2 ? 1 : 0.5)) * sG;
      if (x >= maxX) break;
      if (!finalGrid.contains(x, y)) continue;
      if (finalGrid.nearest(x, y, latticeClear)) continue;
      let close = false;
      for (let k = 0; k < handleCount; k++) {
        if (Math.hypot(steiner[2 * k] - x, steiner[2 * k + 1] - y) < latticeClear) { close = true; break; }
      }
      if (close) continue;
      // tiny deterministic jitter so no lattice point lies exactly on an edge
      const hsh = Math.sin((row * 7919 + col) * 12.9898) * 43758.5453;
      const fr = hsh - Math.floor(hsh);
      rowPts.push(x + (fr - 0.5) * 2e-3 * sG, y + (((fr * 97) % 1) - 0.5) * 2e-3 * sG);
    }
    if (row % 2) for (let i = rowPts.length - 2; i >= 0; i -= 2) steiner.push(rowPts[i], rowPts[i + 1]);
    else for (const c of rowPts) steiner.push(c);
  }
}

function ringContains(ring: Float64Array, x: number, y: number): boolean {
  let c = false;
  const n = ring.length >> 1;
  for (let i = 0, j = n - 1; i < n; j = i++) {
    const yi = ring[2 * i + 1], yj = ring[2 * j + 1];
    if ((yi > y) !== (yj > y) && x < ring[2 * j] + ((y - yj) / (yi - yj)) * (ring[2 * i] - ring[2 * j])) c = !c;
  }
  return c;
}

/** Triangulates each outer with the holes and Steiner points inside it; one vertex/triangle list. */
function triangulateOutlines(outers: Float64Array[], holes: Float64Array[], steiner: number[], notes: string[]): { vertices: number[]; triangles: number[] } {
  const polys: { poly: Polygon; steiner: number[] }[] = outers.map((outer) => ({ poly: { outer, holes: [] }, steiner: [] }));
  const owner = (x: number, y: number): number => {
    if (polys.length === 1) return 0;
    for (let k = 0; k < polys.length; k++) if (ringContains(polys[k].poly.outer, x, y)) return k;
    return -1;
  };
  for (const hr of holes) {
    const k = owner(hr[0], hr[1]);
    if (k >= 0) polys[k].poly.holes.push(hr);
  }
  for (let i = 0; i < steiner.length; i += 2) {
    const k = owner(steiner[i], steiner[i + 1]);
    if (k >= 0) polys[k].steiner.push(steiner[i], steiner[i + 1]);
  }
  const vertices: number[] = [];
  const triangles: number[] = [];
  let reinserted = 0;
  for (const { poly, steiner: st } of polys) {
    const tri = triangulatePolygon(poly, st);
    const off = vertices.length >> 1;
    for (const x of tri.vertices) vertices.push(x);
    for (const t of tri.triangles) triangles.push(t + off);
    reinserted += tri.reinserted;
    if (tri.triangles.length / 3 !== tri.expectedTriangles)
      notes.push(`warning: triangulation has ${tri.triangles.length / 3} triangles, expected ${tri.expectedTriangles}`);
  }
  if (reinserted) notes.push(`${reinserted} vertices re-inserted after earcut`);
  return { vertices, triangles };
}

interface Outline {
  simple: Float64Array[];
  outerCount: number;
  /** Simplified vertex count / the count the local edge lengths call for. */
  complexity: number;
}

/** Trace at radius rG, drop tiny holes, simplify with a coverage guarantee. */
function traceOutline(g: WorkGrid, d2: Float32Array, rG: number, sG: number, notes: string[]): Outline | null {
  const { w, h, f } = g;
  const iso = rG + 0.5;
  const iso2 = iso * iso;
  let rings = traceContours(w, h, d2, iso, g.clampW, g.clampH);
  if (rings.length === 0) return null;
  let big = rings[0];
  for (const r of rings) if (Math.abs(r.area) > Math.abs(big.area)) big = r;
  if (big.area < 0) rings = rings.map((r) => ({ points: reverseRing(r.points), area: -r.area }));
  const minHole = Math.max(4, (0.5 * sG) ** 2);
  const outers = rings.filter((r) => r.area > 0);
  const allHoles = rings.filter((r) => r.area < 0);
  const holes = allHoles.filter((r) => -r.area >= minHole);
  if (allHoles.length > holes.length) notes.push(`${allHoles.length - holes.length} small holes filled`);
  if (outers.length > 1) notes.push(`warning: ${outers.length} separate outlines after merging`);
  const totalArea = outers.reduce((a, r) => a + r.area, 0);
  if (totalArea < 1 / (f * f)) return null;

  const kept: Ring[] = [...outers, ...holes];
  const inside = new Uint8Array(w * h);
  for (let i = 0; i < inside.length; i++) inside[i] = d2[i] <= iso2 ? 1 : 0;
  const din2 = squaredDistanceTransform(w, h, inside, undefined, true);
  const traced = SegmentGrid.forRings(kept.map((r) => r.points), Math.max(2, sG / 2));
  const maxLens = kept.map((r) => localMaxLength(r.points, din2, w, h, sG, Math.min(sG, 2)));
  const offsets = f > 1 ? [0.5 / f, 0.5, 1 - 0.5 / f] : [0.5];
  let epsIn = Math.min(3, Math.max(0.15, 0.75 * rG));
  let epsOut = Math.max(epsIn, 0.125 * sG);
  let simple: Float64Array[] = [];
  for (let attempt = 0; ; attempt++) {
    simple = kept.map((r, i) =>
      attempt >= 2 ? r.points : simplifyRing(r.points, { epsIn, epsOut, maxLen: maxLens[i], grid: traced, ringId: i }));
    const bad = attempt < 2 ? selfIntersecting(simple) : false;
    const miss = bad ? 1 : uncoveredCells(simple, g.bin, w, h, offsets);
    if (!bad && miss === 0) break;
    if (attempt >= 2) { notes.push(`warning: ${miss} opaque pixel samples outside the outline`); break; }
    notes.push(bad ? 'simplified outline self-intersected: retrying tighter' : `simplified outline missed ${miss} opaque pixels: retrying tighter`);
    epsIn = Math.min(epsIn, attempt === 0 ? 0.5 * epsIn : 0.1);
    epsOut = attempt === 0 ? epsOut : epsIn;
  }
  // expected edge count: contour length measured in local maximum edge lengths
  let expected = 0, actual = 0;
  kept.forEach((r, i) => {
    const p = r.points, n = p.length >> 1;
    for (let k = 0; k < n; k++) {
      const j = (k + 1) % n;
      expected += Math.hypot(p[2 * j] - p[2 * k], p[2 * j + 1] - p[2 * k + 1]) / maxLens[i][k];
    }
    actual += simple[i].length >> 1;
  });
  return { simple, outerCount: outers.length, complexity: actual / (expected + 3 * kept.length) };
}

function reverseRing(p: Float64Array): Float64Array {
  const n = p.length >> 1;
  const out = new Float64Array(p.length);
  for (let i = 0; i < n; i++) { out[2 * i] = p[2 * (n - 1 - i)]; out[2 * i + 1] = p[2 * (n - 1 - i) + 1]; }
  return out;
}

/** True if any two non-adjacent segments of the rings intersect. */
function selfIntersecting(rings: Float64Array[]): boolean {
  const grid = SegmentGrid.forRings(rings, 4);
  for (let id = 0; id < grid.size; id++) {
    const ri = grid.ring[id], ii = grid.index[id];
    const n = rings[ri].length >> 1;
    const hit = grid.crosses(grid.ax[id], grid.ay[id], grid.bx[id], grid.by[id], (o) => {
      if (o === id) return true;
      if (grid.ring[o] !== ri) return false;
      const d = (grid.index[o] - ii + n) % n;
      return d === 1 || d === n - 1;
    });
    if (hit) return true;
  }
  return false;
}

/** Quad around the opaque pixels grown by the dilation radius, clamped to the image. */
function quadFallback(b: GridBuild): LayerMesh {
  const { mask, g, o, gp } = b;
  const f = g.f;
  const [bx0, by0, bx1, by1] = g.bbox;
  const r = Math.max(o.dilate, 0.5);
  const x0 = (Math.max(0, bx0 - r) - g.x0) / f, y0 = (Math.max(0, by0 - r) - g.y0) / f;
  const x1 = (Math.min(mask.width, bx1 + r) - g.x0) / f, y1 = (Math.min(mask.height, by1 + r) - g.y0) / f;
  const outer = Float64Array.from([x0, y0, x0, y1, x1, y1, x1, y0]);
  const exact: number[] = [];
  const steiner: number[] = [];
  const seen = new Set<string>();
  gp.forEach(([x, y], i) => {
    if (x > x0 && x < x1 && y > y0 && y < y1) {
      exact.push(i);
      const key = `${x},${y}`;
      if (!seen.has(key)) { seen.add(key); steiner.push(x, y); }
    }
  });
  const tri = triangulatePolygon({ outer, holes: [] }, steiner);
  return finish(b, { vertices: tri.vertices, triangles: tri.triangles, exact, islandsMerged: 0, holes: 0, dilateUsed: o.dilate });
}

/** Relaxes the grid mesh, moves it to character space and assembles the result. */
function finish(b: GridBuild, m: GridMesh): LayerMesh {
  const verts = Float64Array.from(m.vertices);
  const tris = Uint32Array.from(m.triangles);
  const { isBoundary, exactVertex } = relax(b, verts, tris, m.exact);
  const { out, uv } = toCharacterSpace(b, verts);
  const pointVertex = assignPointVertices(b, out, exactVertex);
  checkDistinctPointVertices(b.o.points, pointVertex);
  return { mesh: { vertices: out, triangles: tris }, pointVertex, uv, stats: meshStats(b, m, out, tris, isBoundary) };
}

/**
 * Lawson flips, Laplacian smoothing of the interior (boundary and exact handle vertices fixed),
 * flips again. Returns the boundary flags and the vertex of each exact handle point.
 */
function relax({ gp }: GridBuild, verts: Float64Array, tris: Uint32Array, exact: number[]): { isBoundary: Uint8Array; exactVertex: Map<number, number> } {
  const nv = verts.length >> 1;
  const fixed = boundaryVertices(tris, nv);
  const isBoundary = fixed.slice();
  const exactVertex = new Map<number, number>();
  for (const i of exact) {
    const v = nearestVertex(verts, gp[i][0], gp[i][1]);
    exactVertex.set(i, v);
    fixed[v] = 1;
  }
  delaunayFlips(verts, tris);
  smoothInterior(verts, tris, fixed, 3);
  delaunayFlips(verts, tris, buildOpposites(tris, nv));
  return { isBoundary, exactVertex };
}

/** Grid vertices to character space, and their texture coordinates across the image. */
function toCharacterSpace({ mask, g, o }: GridBuild, verts: Float64Array): { out: Float64Array; uv: Float32Array } {
  const f = g.f;
  const out = new Float64Array(verts.length);
  const uv = new Float32Array(verts.length);
  for (let i = 0; i < verts.length >> 1; i++) {
    const ix = g.x0 + verts[2 * i] * f, iy = g.y0 + verts[2 * i + 1] * f;
    out[2 * i] = o.originX + ix;
    out[2 * i + 1] = o.originY + iy;
    uv[2 * i] = ix / mask.width;
    uv[2 * i + 1] = iy / mask.height;
  }
  return { out, uv };
}

/** Each point's vertex: its exact vertex (moved exactly onto the point) or the nearest one. */
function assignPointVertices({ o, gp }: GridBuild, out: Float64Array, exactVertex: Map<number, number>): Int32Array {
  const pointVertex = new Int32Array(gp.length);
  for (let i = 0; i < gp.length; i++) {
    const ev = exactVertex.get(i);
    if (ev !== undefined) {
      pointVertex[i] = ev;
      out[2 * ev] = o.points[i][0];
      out[2 * ev + 1] = o.points[i][1];
    } else {
      pointVertex[i] = nearestVertex(out, o.points[i][0], o.points[i][1]);
    }
  }
  return pointVertex;
}

/** Two different points on one vertex throw MeshError naming both. */
function checkDistinctPointVertices(points: [number, number][], pointVertex: Int32Array): void {
  const byVertex = new Map<number, number>();
  for (let i = 0; i < points.length; i++) {
    const prev = byVertex.get(pointVertex[i]);
    if (prev === undefined) { byVertex.set(pointVertex[i], i); continue; }
    const a = points[prev], b = points[i];
    if (a[0] !== b[0] || a[1] !== b[1])
      throw new MeshError(`points[${prev}] (${a[0]}, ${a[1]}) and points[${i}] (${b[0]}, ${b[1]}) map to the same mesh vertex ${pointVertex[i]}; move them apart or use a smaller spacing`);
  }
}

function meshStats({ g, o }: GridBuild, m: GridMesh, out: Float64Array, tris: Uint32Array, isBoundary: Uint8Array): LayerMeshStats {
  const nv = out.length >> 1;
  const st = angleStats(out, tris, isBoundary);
  let nb = 0;
  for (let i = 0; i < nv; i++) nb += isBoundary[i];
  if (st.minArea <= 0) o.notes.push(`warning: degenerate triangle (area ${st.minArea})`);
  return {
    vertices: nv,
    triangles: tris.length / 3,
    minAngleDeg: st.minAngleDeg,
    meanMinAngleDeg: st.meanMinAngleDeg,
    boundaryVertices: nb,
    islandsMerged: m.islandsMerged,
    holes: m.holes,
    notes: o.notes,
    interiorMinAngleDeg: st.interiorMinAngleDeg,
    spacingUsed: o.spacing,
    dilateUsed: m.dilateUsed,
    downsample: g.f,
  };
}

function nearestVertex(v: ArrayLike<number>, x: number, y: number): number {
  let best = 0, bd = Infinity;
  for (let i = 0; i < v.length >> 1; i++) {
    const d = (v[2 * i] - x) ** 2 + (v[2 * i + 1] - y) ** 2;
    if (d < bd) { bd = d; best = i; }
  }
  return best;
}

/** Exported for tests and tools: area of a ring (positive for the outer boundary). */
export { ringArea };
