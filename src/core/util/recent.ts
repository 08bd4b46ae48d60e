/**
 * The last `window` numbers pushed, oldest first: a ring over one Float64Array, so pushing
 * allocates nothing (an array with push and shift drops and regrows its storage). Changing the
 * window keeps the newest values that fit.
 */
export class Recent {
  private values = new Float64Array(0);
  private head = 0;
  /** How many values are held (at most the window). */
  count = 0;

  /** The window now (0 before the first push). */
  get window(): number {
    return this.values.length;
  }

  /** Adds `value`, dropping the oldest beyond `window` (an integer >= 1). */
  push(value: number, window: number): void {
    if (!Number.isInteger(window) || window < 1) throw new Error(`Recent: window must be an integer >= 1, got ${window}`);
    if (this.values.length !== window) this.resize(window);
    const v = this.values;
    if (this.count < window) v[(this.head + this.count++) % window] = value;
    else {
      v[this.head] = value;
      this.head = (this.head + 1) % window;
    }
  }

  /** The oldest value held (NaN when empty). */
  oldest(): number {
    return this.count > 0 ? this.values[this.head] : NaN;
  }

  /** True when it holds a whole window. */
  full(): boolean {
    return this.count > 0 && this.count === this.values.length;
  }

  clear(): void {
    this.head = 0;
    this.count = 0;
  }

  private resize(window: number): void {
    const old = this.values, next = new Float64Array(window);
    const keep = Math.min(this.count, window);
    for (let k = 0; k < keep; k++) next[k] = old[(this.head + this.count - keep + k) % old.length];
    this.values = next;
    this.head = 0;
    this.count = keep;
  }
}
