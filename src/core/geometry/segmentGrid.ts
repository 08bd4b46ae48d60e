/**
 * Uniform-grid index over line segments (polygon rings): nearest-segment
 * distance, proper-intersection tests and even-odd point-in-polygon, each
 * touching only nearby cells. Used by simplification (keep rings simple),
 * Steiner lattice clipping and handle snapping.
 */

export interface NearestHit {
  dist: number;
  x: number; // closest point on the segment
  y: number;
  seg: number; // segment id
}

export class SegmentGrid {
  readonly ax: number[] = [];
  readonly ay: number[] = [];
  readonly bx: number[] = [];
  readonly by: number[] = [];
  readonly ring: number[] = [];
  readonly index: number[] = [];
  private readonly cells = new Map<number, number[]>();
  private stamp: Int32Array = new Int32Array(0);
  private epoch = 0;

  constructor(
    private readonly minX: number,
    private readonly minY: number,
    private readonly cell: number,
    private readonly cols: number,
    private readonly rows: number,
  ) {}

  static forRings(rings: ArrayLike<number>[], cell: number): SegmentGrid {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (const r of rings) for (let i = 0; i < r.length; i += 2) {
      x0 = Math.min(x0, r[i]); x1 = Math.max(x1, r[i]); y0 = Math.min(y0, r[i + 1]); y1 = Math.max(y1, r[i + 1]);
    }
    if (!Number.isFinite(x0)) { x0 = y0 = 0; x1 = y1 = 1; }
    // keep the grid at most ~1M cells
    const area = (x1 - x0 + 1) * (y1 - y0 + 1);
    const c = Math.max(cell, Math.sqrt(area / 1e6), 1e-6);
    const g = new SegmentGrid(x0 - c, y0 - c, c, Math.ceil((x1 - x0) / c) + 3, Math.ceil((y1 - y0) / c) + 3);
    rings.forEach((r, ri) => {
      const n = r.length >> 1;
      for (let i = 0; i < n; i++) {
        const j = (i + 1) % n;
        g.add(r[2 * i], r[2 * i + 1], r[2 * j], r[2 * j + 1], ri, i);
      }
    });
    return g;
  }

  get size(): number { return this.ax.length; }

  private cx(x: number): number { return Math.min(this.cols - 1, Math.max(0, Math.floor((x - this.minX) / this.cell))); }
  private cy(y: number): number { return Math.min(this.rows - 1, Math.max(0, Math.floor((y - this.minY) / this.cell))); }

  add(ax: number, ay: number, bx: number, by: number, ring: number, index: number): number {
    const id = this.ax.length;
    this.ax.push(ax); this.ay.push(ay); this.bx.push(bx); this.by.push(by); this.ring.push(ring); this.index.push(index);
    const i0 = this.cx(Math.min(ax, bx)), i1 = this.cx(Math.max(ax, bx));
    const j0 = this.cy(Math.min(ay, by)), j1 = this.cy(Math.max(ay, by));
    for (let j = j0; j <= j1; j++) for (let i = i0; i <= i1; i++) {
      const k = j * this.cols + i;
      let list = this.cells.get(k);
      if (!list) { list = []; this.cells.set(k, list); }
      list.push(id);
    }
    return id;
  }

  private begin(): number {
    if (this.stamp.length < this.ax.length) this.stamp = new Int32Array(Math.max(16, this.ax.length * 2));
    return ++this.epoch;
  }

  /** Calls fn for each segment id whose cells overlap the box (each id once). */
  forEachInBox(x0: number, y0: number, x1: number, y1: number, fn: (id: number) => boolean | void): void {
    const e = this.begin();
    const i0 = this.cx(x0), i1 = this.cx(x1), j0 = this.cy(y0), j1 = this.cy(y1);
    for (let j = j0; j <= j1; j++) for (let i = i0; i <= i1; i++) {
      const list = this.cells.get(j * this.cols + i);
      if (!list) continue;
      for (const id of list) {
        if (this.stamp[id] === e) continue;
        this.stamp[id] = e;
        if (fn(id) === true) return;
      }
    }
  }

  /** Nearest segment to (x, y) within maxDist (null if none). */
  nearest(x: number, y: number, maxDist: number): NearestHit | null {
    let best: NearestHit | null = null;
    let bd = maxDist;
    this.forEachInBox(x - maxDist, y - maxDist, x + maxDist, y + maxDist, (id) => {
      const ax = this.ax[id], ay = this.ay[id], dx = this.bx[id] - ax, dy = this.by[id] - ay;
      const l2 = dx * dx + dy * dy;
      let t = l2 > 0 ? ((x - ax) * dx + (y - ay) * dy) / l2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      const px = ax + t * dx, py = ay + t * dy;
      const d = Math.hypot(x - px, y - py);
      if (d <= bd) { bd = d; best = { dist: d, x: px, y: py, seg: id }; }
    });
    return best;
  }

  /** True if segment p→q properly crosses (or overlaps) a stored segment for which `skip(id)` is false. */
  crosses(px: number, py: number, qx: number, qy: number, skip: (id: number) => boolean): boolean {
    let hit = false;
    this.forEachInBox(Math.min(px, qx), Math.min(py, qy), Math.max(px, qx), Math.max(py, qy), (id) => {
      if (skip(id)) return;
      if (segmentsIntersect(px, py, qx, qy, this.ax[id], this.ay[id], this.bx[id], this.by[id])) { hit = true; return true; }
    });
    return hit;
  }

  /** Even-odd point-in-polygon over all stored segments (ray towards +x). */
  contains(x: number, y: number): boolean {
    const e = this.begin();
    const j = this.cy(y);
    let inside = false;
    for (let i = this.cx(x); i < this.cols; i++) {
      const list = this.cells.get(j * this.cols + i);
      if (!list) continue;
      for (const id of list) {
        if (this.stamp[id] === e) continue;
        this.stamp[id] = e;
        const ay = this.ay[id], by = this.by[id];
        if ((ay > y) !== (by > y)) {
          const xi = this.ax[id] + ((y - ay) / (by - ay)) * (this.bx[id] - this.ax[id]);
          if (xi > x) inside = !inside;
        }
      }
    }
    return inside;
  }
}

function orient(ax: number, ay: number, bx: number, by: number, cx: number, cy: number): number {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/** Segments intersect, including touching/collinear overlap. */
export function segmentsIntersect(
  ax: number, ay: number, bx: number, by: number,
  cx: number, cy: number, dx: number, dy: number,
): boolean {
  const o1 = orient(ax, ay, bx, by, cx, cy), o2 = orient(ax, ay, bx, by, dx, dy);
  const o3 = orient(cx, cy, dx, dy, ax, ay), o4 = orient(cx, cy, dx, dy, bx, by);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  const on = (px: number, py: number, qx: number, qy: number, rx: number, ry: number): boolean =>
    Math.min(px, qx) <= rx && rx <= Math.max(px, qx) && Math.min(py, qy) <= ry && ry <= Math.max(py, qy);
  if (o1 === 0 && on(ax, ay, bx, by, cx, cy)) return true;
  if (o2 === 0 && on(ax, ay, bx, by, dx, dy)) return true;
  if (o3 === 0 && on(cx, cy, dx, dy, ax, ay)) return true;
  if (o4 === 0 && on(cx, cy, dx, dy, bx, by)) return true;
  return false;
}
