/**
 * The follow rig's 1D spring simulation (paper, Follow Rig; Figure 6a, left): unit masses at arc
 * lengths s_1..s_n behind the origin's arc length s_0, joined in sequence by springs whose rest
 * lengths are the rest spacing of the appendage's handles. The head s_0 is driven; each s_i
 * trails behind, squashing and stretching with the origin's speed as the springs allow.
 *
 * Integrated with implicit (backward) Euler on the whole chain each substep, a tridiagonal solve,
 * which is stable for any stiffness, so Stretchiness 0 can be very tight. Springs are given by
 * frequency and damping ratio, so the motion does not depend on the step size.
 */
export class ArcChain {
  readonly n: number;
  readonly s: Float64Array;
  readonly v: Float64Array;
  private readonly rest: Float64Array;
  private k = new Float64Array(0);
  private c = new Float64Array(0);
  /** Drag of every node towards the head's velocity, 1/s (damps the chain's slow modes). */
  private drag = 0;
  // Scratch for the tridiagonal solve.
  private readonly a: Float64Array;
  private readonly b: Float64Array;
  private readonly cc: Float64Array;
  private readonly d: Float64Array;

  /** @param spacing rest gaps: spacing[i] between node i and i+1 (node 0 is the head). */
  constructor(spacing: ArrayLike<number>) {
    this.n = spacing.length;
    this.rest = Float64Array.from(spacing);
    this.s = new Float64Array(this.n + 1);
    this.v = new Float64Array(this.n + 1);
    this.a = new Float64Array(this.n);
    this.b = new Float64Array(this.n);
    this.cc = new Float64Array(this.n);
    this.d = new Float64Array(this.n);
    this.setSprings(Array.from({ length: this.n }, () => ({ frequencyHz: 4, dampingRatio: 0.7 })));
  }

  /**
   * Segment springs (frequency of a unit mass on that spring alone, damping ratio) and the drag
   * of every node towards the head's velocity (1/s). The drag does not act at constant speed, so
   * the chain keeps its rest spacing then; it damps the slow whole-chain modes that segment
   * damping barely touches.
   */
  setSprings(springs: { frequencyHz: number; dampingRatio: number }[], drag = 0): void {
    this.k = Float64Array.from(springs, (sp) => (2 * Math.PI * sp.frequencyHz) ** 2);
    this.c = Float64Array.from(springs, (sp) => 2 * sp.dampingRatio * 2 * Math.PI * sp.frequencyHz);
    this.drag = drag;
  }

  /** Rest: node i at head - (sum of the first i gaps), at rest. */
  reset(head: number, positions?: ArrayLike<number>): void {
    this.s[0] = head;
    for (let i = 1; i <= this.n; i++) this.s[i] = positions ? positions[i - 1] : this.s[i - 1] - this.rest[i - 1];
    this.v.fill(0);
  }

  /**
   * Advances dt seconds in `substeps` substeps while the head moves linearly to `head`.
   * Nodes never pass the node in front of them.
   */
  step(head: number, dt: number, substeps: number): void {
    const n = this.n;
    const h = dt / substeps;
    const s0Start = this.s[0];
    const v0 = (head - s0Start) / dt;
    const { a, b, cc, d, k, c, s, v, rest, drag } = this;
    for (let step = 1; step <= substeps; step++) {
      // s[0] is the head at the start of this substep; it moves at v0 during it.
      s[0] = s0Start + (head - s0Start) * ((step - 1) / substeps);
      v[0] = v0;
      // Unknowns: new velocities v_1..v_n (index i-1). Spring j joins node j and j+1 (j = 0..n-1).
      // Force on node i from spring i-1 (front) and spring i (back):
      //   F_i = k_{i-1}(s_{i-1} - s_i - r_{i-1}) + c_{i-1}(v_{i-1} - v_i)
      //       - k_i(s_i - s_{i+1} - r_i)     - c_i(v_i - v_{i+1})
      // Backward Euler with s' = s + h v': (1 + h c + h² k) terms on the diagonal.
      for (let i = 1; i <= n; i++) {
        const kf = k[i - 1], cf = c[i - 1];
        const kb = i < n ? k[i] : 0, cb = i < n ? c[i] : 0;
        const front = kf * (s[i - 1] - s[i] - rest[i - 1]);
        const back = i < n ? kb * (s[i] - s[i + 1] - rest[i]) : 0;
        const r = i - 1;
        b[r] = 1 + h * (cf + cb + drag) + h * h * (kf + kb);
        a[r] = i > 1 ? -(h * cf + h * h * kf) : 0;
        cc[r] = i < n ? -(h * cb + h * h * kb) : 0;
        d[r] = v[i] + h * (front - back) + h * drag * v0;
        if (i === 1) d[r] += (h * cf + h * h * kf) * v[0];
      }
      // Thomas algorithm.
      for (let r = 1; r < n; r++) {
        const m = a[r] / b[r - 1];
        b[r] -= m * cc[r - 1];
        d[r] -= m * d[r - 1];
      }
      v[n] = d[n - 1] / b[n - 1];
      for (let r = n - 2; r >= 0; r--) v[r + 1] = (d[r] - cc[r] * v[r + 2]) / b[r];
      s[0] = s0Start + (head - s0Start) * (step / substeps);
      for (let i = 1; i <= n; i++) {
        s[i] += h * v[i];
        if (s[i] > s[i - 1]) {
          s[i] = s[i - 1];
          if (v[i] > v[i - 1]) v[i] = v[i - 1];
        }
      }
    }
  }
}
