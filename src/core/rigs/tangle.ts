/**
 * Untangling collision rigs (docs/rigs.md, "Recovery"). Two collision rigs drawn apart can lock
 * into each other after violent input: a teleport drags one boundary through the other, a small
 * ring ends up inside a large one. From then on each boundary blocks the other's way home while
 * their rest springs pull, for good (measured: two rings drawn 14 px apart, teleported 1000 px,
 * one stayed 94 px off its rest pose, still, for as long as we looked). The guard's reset would
 * be a visible jump; instead, while a pair stays tangled, both rigs stop colliding with other
 * rigs' boundaries (particles still collide with them), their rest springs bring them home
 * through each other, and each collides again as soon as it is tangled with nothing.
 *
 * Tangled: the two centre lines (handle to handle) cross, or one rig lies inside the other (a
 * closed rig). Only pairs that are apart in the drawn pose are watched; a pair drawn overlapping
 * is left as drawn. Nothing is allocated per frame.
 */

/** A pair tangled this long (s) is let through each other. */
export const TANGLE_SECONDS = 0.25;

/** One collision rig as the watch sees it. */
export interface TangleRig {
  /** Response slots of its handles in boundary order (positions are x, y interleaved by slot). */
  slots: readonly number[];
  closed: boolean;
  /** Lets other rigs' boundaries through (true) or collides with them again (false). */
  setPassThrough(on: boolean): void;
}

export class TangleWatch {
  /** Watched pairs (indices into rigs), flattened: pairA[k], pairB[k]. */
  private readonly pairA: Int32Array;
  private readonly pairB: Int32Array;
  /** Seconds each pair has been tangled without a break. */
  private readonly tangledFor: Float64Array;
  /** Whether each rig is passing through other rigs now. */
  private readonly through: Uint8Array;
  /** Per rig: whether some pair of it is tangled this frame (scratch). */
  private readonly tangledNow: Uint8Array;
  /** Per rig bounding box this frame: minX, minY, maxX, maxY. */
  private readonly box: Float64Array;
  /** How many times a rig was let through (tests, HUD). */
  untangles = 0;

  /**
   * @param rest positions of the response slots in the drawn pose (x, y interleaved)
   */
  constructor(private readonly rigs: readonly TangleRig[], rest: Float64Array) {
    const a: number[] = [], b: number[] = [];
    this.box = new Float64Array(4 * rigs.length);
    this.bounds(rest);
    for (let i = 0; i < rigs.length; i++)
      for (let j = i + 1; j < rigs.length; j++)
        if (!this.tangled(i, j, rest)) {
          a.push(i);
          b.push(j);
        }
    this.pairA = Int32Array.from(a);
    this.pairB = Int32Array.from(b);
    this.tangledFor = new Float64Array(a.length);
    this.through = new Uint8Array(rigs.length);
    this.tangledNow = new Uint8Array(rigs.length);
  }

  /**
   * After a step: positions of the response slots now; `now`: let tangled pairs through at once
   * (the second after a teleport, when rigs fly across the stage and waiting only tears them).
   */
  check(positions: Float64Array, dt: number, now = false): void {
    if (this.pairA.length === 0) return;
    this.bounds(positions);
    this.tangledNow.fill(0);
    for (let k = 0; k < this.pairA.length; k++) {
      const i = this.pairA[k], j = this.pairB[k];
      if (!this.tangled(i, j, positions)) {
        this.tangledFor[k] = 0;
        continue;
      }
      this.tangledFor[k] += dt;
      // Already passing through: stay so while tangled. Otherwise only once it has lasted.
      if (now || this.through[i] || this.through[j] || this.tangledFor[k] >= TANGLE_SECONDS - 1e-9) {
        this.tangledNow[i] = 1;
        this.tangledNow[j] = 1;
      }
    }
    for (let i = 0; i < this.rigs.length; i++) {
      const want = this.tangledNow[i];
      if (want === this.through[i]) continue;
      this.through[i] = want;
      if (want) this.untangles++;
      this.rigs[i].setPassThrough(want === 1);
    }
  }

  /** Whether rig i passes through other rigs now. */
  passingThrough(i: number): boolean {
    return this.through[i] === 1;
  }

  /** Back at rest: everything collides again. */
  reset(): void {
    this.tangledFor.fill(0);
    for (let i = 0; i < this.rigs.length; i++) {
      if (this.through[i]) this.rigs[i].setPassThrough(false);
      this.through[i] = 0;
    }
  }

  private bounds(p: Float64Array): void {
    for (let i = 0; i < this.rigs.length; i++) {
      let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
      for (const s of this.rigs[i].slots) {
        const x = p[2 * s], y = p[2 * s + 1];
        if (x < x0) x0 = x;
        if (x > x1) x1 = x;
        if (y < y0) y0 = y;
        if (y > y1) y1 = y;
      }
      this.box[4 * i] = x0;
      this.box[4 * i + 1] = y0;
      this.box[4 * i + 2] = x1;
      this.box[4 * i + 3] = y1;
    }
  }

  /** Rigs i and j tangled at positions p (bounds(p) already taken)? */
  private tangled(i: number, j: number, p: Float64Array): boolean {
    const B = this.box;
    if (B[4 * i] > B[4 * j + 2] || B[4 * j] > B[4 * i + 2] || B[4 * i + 1] > B[4 * j + 3] || B[4 * j + 1] > B[4 * i + 3]) return false;
    const ri = this.rigs[i], rj = this.rigs[j];
    if (linesCross(ri, rj, p)) return true;
    // No crossing: one inside the other means all of it inside, so one handle tells.
    return (rj.closed && inside(p, ri.slots[0], rj)) || (ri.closed && inside(p, rj.slots[0], ri));
  }
}

function segmentCount(r: TangleRig): number {
  return r.closed ? r.slots.length : r.slots.length - 1;
}

/** Do any two centre-line segments of r and q properly cross? */
function linesCross(r: TangleRig, q: TangleRig, p: Float64Array): boolean {
  const nr = segmentCount(r), nq = segmentCount(q);
  for (let a = 0; a < nr; a++) {
    const s0 = r.slots[a], s1 = r.slots[(a + 1) % r.slots.length];
    const ax = p[2 * s0], ay = p[2 * s0 + 1], bx = p[2 * s1], by = p[2 * s1 + 1];
    for (let b = 0; b < nq; b++) {
      const t0 = q.slots[b], t1 = q.slots[(b + 1) % q.slots.length];
      const cx = p[2 * t0], cy = p[2 * t0 + 1], dx = p[2 * t1], dy = p[2 * t1 + 1];
      const d1 = orient(ax, ay, bx, by, cx, cy), d2 = orient(ax, ay, bx, by, dx, dy);
      if ((d1 > 0 && d2 > 0) || (d1 < 0 && d2 < 0) || d1 === d2) continue;
      const d3 = orient(cx, cy, dx, dy, ax, ay), d4 = orient(cx, cy, dx, dy, bx, by);
      if ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)) return true;
    }
  }
  return false;
}

function orient(ax: number, ay: number, bx: number, by: number, cx: number, cy: number): number {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/** Is slot s's point inside closed rig q (even-odd rule)? */
function inside(p: Float64Array, s: number, q: TangleRig): boolean {
  const x = p[2 * s], y = p[2 * s + 1];
  let odd = false;
  const n = q.slots.length;
  for (let k = 0, m = n - 1; k < n; m = k++) {
    const xi = p[2 * q.slots[k]], yi = p[2 * q.slots[k] + 1];
    const xj = p[2 * q.slots[m]], yj = p[2 * q.slots[m] + 1];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) odd = !odd;
  }
  return odd;
}
