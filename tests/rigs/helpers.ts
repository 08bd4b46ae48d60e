/**
 * Rig test scenes built without artwork: grid meshes with inverse-distance stand-in weights
 * (tests/helpers/grid.ts), a document validated by parseCharacter, a RigSystem on a chosen
 * backend, and small measurement helpers.
 */
import { parseCharacter } from '../../src/core/format/validate';
import type { CharacterDocument, RigParams } from '../../src/core/format/types';
import type { BackendName } from '../../src/core/physics/types';
import { assembleCharacter, layerJob, type LayerGeometry, type PreparedCharacter } from '../../src/core/sim/prepare';
import { Simulation } from '../../src/core/sim/simulation';
import { createSecondaryMotion } from '../../src/core/rigs/index';
import type { RigSystem } from '../../src/core/rigs/system';
import { gridMesh, handGeometry } from '../helpers/grid';

export const BACKENDS: BackendName[] = ['planck', 'box2d3'];

export interface LayerSpec {
  id: string;
  x: number;
  y: number;
  w: number;
  h: number;
  cols: number;
  rows: number;
  parent?: string | null;
}

export interface SceneSpec {
  size?: [number, number];
  layers: LayerSpec[];
  handles: Record<string, unknown>[];
  rigs: Record<string, unknown>[];
  groups?: Record<string, unknown>[];
  forces?: Record<string, unknown>;
  emitters?: Record<string, unknown>[];
  simulation?: Record<string, unknown>;
}

export function buildScene(spec: SceneSpec): PreparedCharacter {
  const doc: CharacterDocument = parseCharacter({
    format: 'secondary-motion/character',
    version: 1,
    name: 'rig-test',
    size: spec.size ?? [800, 600],
    layers: spec.layers.map((l, i) => ({ id: l.id, image: `${l.id}.png`, x: l.x, y: l.y, parent: l.parent ?? null, order: i })),
    handles: spec.handles,
    rigs: spec.rigs,
    groups: spec.groups ?? [],
    forces: spec.forces ?? {},
    emitters: spec.emitters ?? [],
    simulation: { fps: 24, substeps: 4, seed: 7, backend: 'planck', ...(spec.simulation ?? {}) },
  });
  const geometries = new Map<string, LayerGeometry>();
  for (const l of spec.layers) {
    const layer = doc.layers.find((d) => d.id === l.id)!;
    const job = layerJob(doc, layer);
    const mesh = gridMesh(l.x, l.y, l.w, l.h, l.cols, l.rows);
    const deformers = [...job.primary, ...job.secondary].map((i) => job.points[i]);
    geometries.set(l.id, handGeometry(l.id, mesh, job.points, deformers, job.primary.length));
  }
  return assembleCharacter(doc, geometries);
}

export interface Run {
  sim: Simulation;
  rigs: RigSystem;
  prepared: PreparedCharacter;
}

export async function start(prepared: PreparedCharacter, backend: BackendName): Promise<Run> {
  prepared.doc.simulation.backend = backend;
  const secondary = await createSecondaryMotion(prepared, { backend });
  if (!secondary) throw new Error('scene has no active rigs');
  const sim = new Simulation(prepared, { secondary });
  return { sim, rigs: secondary as RigSystem, prepared };
}

/** Index of a handle. */
export function hi(run: Run, id: string): number {
  const i = run.prepared.handleIndex.get(id);
  if (i === undefined) throw new Error(`no handle ${id}`);
  return i;
}

export function pos(run: Run, id: string): [number, number] {
  const i = hi(run, id);
  return [run.sim.final[3 * i], run.sim.final[3 * i + 1]];
}

export function primaryPos(run: Run, id: string): [number, number] {
  const i = hi(run, id);
  return [run.sim.primary[3 * i], run.sim.primary[3 * i + 1]];
}

/** Throws if any handle pose or layer vertex is not finite. */
export function assertFinite(run: Run): void {
  const f = run.sim.final;
  for (let i = 0; i < f.length; i++) if (!Number.isFinite(f[i])) throw new Error(`final[${i}] = ${f[i]} at frame ${run.sim.frame}`);
  for (const l of run.prepared.doc.layers) {
    const v = run.sim.layerVertices(l.id);
    for (let i = 0; i < v.length; i++) if (!Number.isFinite(v[i])) throw new Error(`layer ${l.id} vertex ${i} = ${v[i]} at frame ${run.sim.frame}`);
  }
}

/** Steps `frames` frames with the control at `path(t)` (t seconds since this call's start). */
export function drive(run: Run, control: string | string[], path: (t: number, k: number) => [number, number], seconds: number, each?: (t: number) => void): void {
  const controls = Array.isArray(control) ? control : [control];
  const frames = Math.round(seconds * run.sim.fps);
  for (let f = 1; f <= frames; f++) {
    const t = f / run.sim.fps;
    controls.forEach((c, k) => {
      const [x, y] = path(t, k);
      run.sim.setControl(c, x, y);
    });
    run.sim.step();
    assertFinite(run);
    each?.(t);
  }
}

/** Holds every listed control where it is for `seconds`. */
export function hold(run: Run, control: string | string[], seconds: number, each?: (t: number) => void): void {
  const controls = Array.isArray(control) ? control : [control];
  const at = controls.map((c) => primaryPos(run, c));
  drive(run, controls, (_, k) => at[k], seconds, each);
}

// ------------------------------------------------------------------ scenes

/**
 * A horizontal strip 300 x 20 px at y = 100: the control (and origin) at its right end (300, 100),
 * responses r1..r10 every 30 px to the left. Optional follow and rest (rope or lattice) rigs on
 * the same responses.
 */
export interface StripOptions {
  follow?: RigParams | null;
  rest?: (RigParams & { structure?: 'rope' | 'lattice' }) | null;
  n?: number;
  spacing?: number;
  forces?: Record<string, unknown>;
  simulation?: Record<string, unknown>;
  groups?: Record<string, unknown>[];
  /** Add a second control at the left end, so the layer can be turned and scaled. */
  twoControls?: boolean;
}

export const STRIP_Y = 100;
export const STRIP_X = 300;

export function stripScene(o: StripOptions = {}): PreparedCharacter {
  const n = o.n ?? 10;
  const sp = o.spacing ?? 30;
  const L = n * sp;
  const x0 = STRIP_X - L;
  const tags = [...(o.follow ? ['trailing'] : []), ...(o.rest ? ['rest'] : [])];
  const handles: Record<string, unknown>[] = [{ id: 'c', kind: 'control', layer: 'strip', x: STRIP_X, y: STRIP_Y }];
  if (o.twoControls) handles.push({ id: 'c2', kind: 'control', layer: 'strip', x: x0, y: STRIP_Y });
  const ids: string[] = [];
  for (let k = 1; k <= n; k++) {
    ids.push(`r${k}`);
    handles.push({ id: `r${k}`, kind: 'response', layer: 'strip', x: STRIP_X - k * sp, y: STRIP_Y, tags });
  }
  const rigs: Record<string, unknown>[] = [];
  if (o.follow) rigs.push({ id: 'follow', type: 'follow', origin: 'c', handles: ids, params: o.follow });
  if (o.rest) {
    const { structure, ...params } = o.rest;
    rigs.push({ id: 'rest', type: 'rest', structure: structure ?? 'rope', origins: ['c'], handles: ids, params });
  }
  return buildScene({
    layers: [{ id: 'strip', x: x0, y: STRIP_Y - 10, w: L, h: 20, cols: Math.round(L / 10), rows: 2 }],
    handles,
    rigs,
    forces: o.forces,
    simulation: o.simulation,
    groups: o.groups,
  });
}

/**
 * A 120 x 120 px square hanging from its top edge: the control at the top middle, origins at the
 * top corners, a 3 x 3 lattice of responses below (spacing 40 px).
 */
export function squareScene(params: RigParams, extra: Partial<SceneSpec> = {}): PreparedCharacter {
  const handles: Record<string, unknown>[] = [
    { id: 'c', kind: 'control', layer: 'sq', x: 160, y: 100 },
    { id: 'o1', kind: 'origin', layer: 'sq', x: 100, y: 100 },
    { id: 'o2', kind: 'origin', layer: 'sq', x: 220, y: 100 },
  ];
  const ids: string[] = [];
  for (let j = 1; j <= 3; j++)
    for (let i = 0; i < 3; i++) {
      const id = `q${i}${j}`;
      ids.push(id);
      handles.push({ id, kind: 'response', layer: 'sq', x: 100 + 60 * i, y: 100 + 40 * j, tags: ['rest'] });
    }
  return buildScene({
    layers: [{ id: 'sq', x: 100, y: 100, w: 120, h: 120, cols: 12, rows: 12 }],
    handles,
    rigs: [{ id: 'lattice', type: 'rest', structure: 'lattice', origins: ['o1', 'o2'], handles: ids, params }],
    ...extra,
  });
}

/** Points on a circle. */
export function ring(cx: number, cy: number, r: number, n: number, a0 = 0): [number, number][] {
  return Array.from({ length: n }, (_, k) => {
    const a = a0 + (2 * Math.PI * k) / n;
    return [Math.round((cx + r * Math.cos(a)) * 1e6) / 1e6, Math.round((cy + r * Math.sin(a)) * 1e6) / 1e6] as [number, number];
  });
}

// ------------------------------------------------------------------ measurements

/** Point-in-polygon (even-odd). */
export function inside(poly: [number, number][], x: number, y: number): boolean {
  let c = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i], [xj, yj] = poly[j];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) c = !c;
  }
  return c;
}

/** Area of the intersection of two simple polygons, by sampling a grid of `step` px. */
export function overlapArea(a: [number, number][], b: [number, number][], step = 0.5): number {
  const bx0 = Math.max(Math.min(...a.map((p) => p[0])), Math.min(...b.map((p) => p[0])));
  const bx1 = Math.min(Math.max(...a.map((p) => p[0])), Math.max(...b.map((p) => p[0])));
  const by0 = Math.max(Math.min(...a.map((p) => p[1])), Math.min(...b.map((p) => p[1])));
  const by1 = Math.min(Math.max(...a.map((p) => p[1])), Math.max(...b.map((p) => p[1])));
  let n = 0;
  for (let y = by0 + step / 2; y < by1; y += step) for (let x = bx0 + step / 2; x < bx1; x += step) if (inside(a, x, y) && inside(b, x, y)) n++;
  return n * step * step;
}

export function polygonArea(p: [number, number][]): number {
  let s = 0;
  for (let i = 0, j = p.length - 1; i < p.length; j = i++) s += p[j][0] * p[i][1] - p[i][0] * p[j][1];
  return Math.abs(s) / 2;
}

export { crossings, period } from '../physics/helpers';

export const dist = (a: readonly [number, number] | number[], b: readonly [number, number] | number[]) => Math.hypot(a[0] - b[0], a[1] - b[1]);

// ------------------------------------------------------------------ robustness scenes (issue 10)

/**
 * An umbrella in the rain: an open collision rig of `n` handles along a shallow arc (a canopy
 * `width` px wide and `rise` px high) carried by one control at the handle; a rain emitter
 * across the top of the stage. Built from numbers, not from any example.
 */
export interface UmbrellaOptions {
  n?: number;
  width?: number;
  rise?: number;
  restStrength?: number;
  stretchiness?: number;
  /** Rain speed px/s (straight down) and drops per second. */
  rainSpeed?: number;
  rate?: number;
  radius?: number;
  fps?: number;
}

export const UMBRELLA_HOLD: [number, number] = [450, 420];

export function umbrellaScene(o: UmbrellaOptions = {}): PreparedCharacter {
  const n = o.n ?? 10, width = o.width ?? 260, rise = o.rise ?? 70;
  const [hx, hy] = UMBRELLA_HOLD;
  const top = hy - 150;
  const ids: string[] = [];
  const handles: Record<string, unknown>[] = [{ id: 'hold', kind: 'control', layer: 'umbrella', x: hx, y: hy }];
  for (let k = 0; k < n; k++) {
    const u = k / (n - 1) - 0.5; // -0.5 .. 0.5 across
    const x = hx + u * width;
    const y = top + rise * 4 * u * u; // a parabola: highest in the middle
    ids.push(`c${k}`);
    handles.push({ id: `c${k}`, kind: 'response', layer: 'umbrella', x: Math.round(x * 1e6) / 1e6, y: Math.round(y * 1e6) / 1e6, tags: ['collision'] });
  }
  return buildScene({
    size: [900, 700],
    layers: [{ id: 'umbrella', x: hx - width / 2 - 10, y: top - 10, w: width + 20, h: hy - top + 20, cols: 14, rows: 8 }],
    handles,
    rigs: [{ id: 'canopy', type: 'collision', closed: false, origins: ['hold'], handles: ids, params: { restStrength: o.restStrength ?? 20, stretchiness: o.stretchiness ?? 50 } }],
    forces: { gravity: { magnitude: 980, direction: Math.PI / 2 } },
    emitters: [{ id: 'rain', a: [0, -40], b: [900, -40], direction: Math.PI / 2, speed: o.rainSpeed ?? 400, rate: o.rate ?? 120, lifetime: 2.5, radius: o.radius ?? 3, bounce: 0.2, friction: 0.1 }],
    simulation: { fps: o.fps ?? 24 },
  });
}

/**
 * Counts particles passing through a collision boundary (handles `c0..c{n-1}`), following each
 * particle by id: over a segment (its projection within the segment) more than 0.5 px on one
 * side of it in one frame, and over the same segment more than 0.5 px on the other side in the
 * next. `hits` counts particle-frames within 10 px above the boundary.
 */
export class ThroughCounter {
  through = 0;
  hits = 0;
  private last = new Map<number, Float64Array>();
  constructor(private readonly run: Run, private readonly n: number) {}
  frame(): void {
    const ps = this.run.sim.particles(), ids = this.run.sim.particleIds();
    const segs: [number, number, number, number][] = [];
    for (let k = 0; k + 1 < this.n; k++) {
      const [ax, ay] = pos(this.run, `c${k}`), [bx, by] = pos(this.run, `c${k + 1}`);
      segs.push([ax, ay, bx, by]);
    }
    const now = new Map<number, Float64Array>();
    ps.forEach(([x, y], i) => {
      // Per segment: signed distance (NaN when not over the segment).
      const sides = new Float64Array(segs.length);
      segs.forEach(([ax, ay, bx, by], k) => {
        const ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
        const u = ((x - ax) * ex + (y - ay) * ey) / l2;
        sides[k] = u >= 0 && u <= 1 ? (ex * (y - ay) - ey * (x - ax)) / Math.sqrt(l2) : NaN;
        if (sides[k] < 0 && sides[k] > -10) this.hits++;
      });
      const before = this.last.get(ids[i]);
      if (before && sides.some((d, k) => Math.abs(d) > 0.5 && Math.abs(before[k]) > 0.5 && Math.sign(d) !== Math.sign(before[k]))) this.through++;
      now.set(ids[i], sides);
    });
    this.last = now;
  }
}

/** Largest per-frame displacement of any response handle, and of any primary handle. */
export function frameMotion(run: Run, last: Float64Array): { response: number; primary: number } {
  const doc = run.prepared.doc;
  let response = 0, primary = 0;
  for (let i = 0; i < doc.handles.length; i++) {
    const d = Math.hypot(run.sim.final[3 * i] - last[3 * i], run.sim.final[3 * i + 1] - last[3 * i + 1]);
    if (doc.handles[i].kind === 'response') response = Math.max(response, d);
    const p = Math.hypot(run.sim.primary[3 * i] - last[3 * doc.handles.length + 3 * i], run.sim.primary[3 * i + 1] - last[3 * doc.handles.length + 3 * i + 1]);
    primary = Math.max(primary, p);
  }
  return { response, primary };
}

/** Copies the final and primary poses (for frameMotion). */
export function snapshot(run: Run, into?: Float64Array): Float64Array {
  const n = run.sim.final.length;
  const out = into ?? new Float64Array(2 * n);
  out.set(run.sim.final, 0);
  out.set(run.sim.primary, n);
  return out;
}

/**
 * A rest lattice plate hanging below two origins: `cols` x `rows` responses (spacing 35 px) under
 * a control between two origins. Built from numbers.
 */
export function plateScene(restStrength: number, stretchiness = 40, cols = 4, rows = 3, fps = 24, extra: Partial<SceneSpec> = {}): PreparedCharacter {
  const sp = 35, x0 = 300, y0 = 200;
  const w = sp * (cols - 1);
  const handles: Record<string, unknown>[] = [
    { id: 'c', kind: 'control', layer: 'plate', x: x0 + w / 2, y: y0 },
    { id: 'o1', kind: 'origin', layer: 'plate', x: x0, y: y0 },
    { id: 'o2', kind: 'origin', layer: 'plate', x: x0 + w, y: y0 },
  ];
  const ids: string[] = [];
  for (let j = 1; j <= rows; j++)
    for (let i = 0; i < cols; i++) {
      ids.push(`p${i}_${j}`);
      handles.push({ id: `p${i}_${j}`, kind: 'response', layer: 'plate', x: x0 + sp * i, y: y0 + sp * j, tags: ['rest'] });
    }
  return buildScene({
    size: [1600, 900],
    layers: [{ id: 'plate', x: x0, y: y0, w, h: sp * rows, cols: 3 * (cols - 1), rows: 3 * rows }],
    handles,
    rigs: [{ id: 'plate', type: 'rest', structure: 'lattice', origins: ['o1', 'o2'], handles: ids, params: { restStrength, stretchiness } }],
    forces: { gravity: { magnitude: 980, direction: Math.PI / 2 } },
    simulation: { fps },
    ...extra,
  });
}

/**
 * A rope drawn horizontal: a control (the origin) at its left end (200, 200), `n` responses every
 * `spacing` px to the right, a rest rope rig with the given gravity mode, gravity 980 px/s² down.
 */
export function horizontalRope(restStrength: number, gravity: 'drawn' | 'sag' | undefined, n = 8, spacing = 30, fps = 24): PreparedCharacter {
  const L = n * spacing;
  const handles: Record<string, unknown>[] = [{ id: 'c', kind: 'control', layer: 'rope', x: 200, y: 200 }];
  const ids: string[] = [];
  for (let k = 1; k <= n; k++) {
    ids.push(`r${k}`);
    handles.push({ id: `r${k}`, kind: 'response', layer: 'rope', x: 200 + k * spacing, y: 200, tags: ['rest'] });
  }
  return buildScene({
    layers: [{ id: 'rope', x: 200, y: 192, w: L, h: 16, cols: Math.round(L / 10), rows: 2 }],
    handles,
    rigs: [{ id: 'rope', type: 'rest', structure: 'rope', origins: ['c'], handles: ids, params: { restStrength, stretchiness: 20 }, ...(gravity ? { gravity } : {}) }],
    forces: { gravity: { magnitude: 980, direction: Math.PI / 2 } },
    simulation: { fps },
  });
}
