/**
 * The last `size` numbers pushed, oldest first: a ring over one Float64Array, so pushing
 * allocates nothing (an array with push and shift drops and regrows its storage). Changing the
 * size keeps the newest values that fit.
 */
export class Recent {
  private values = new Float64Array(0);
  private head = 0;
  /** How many values are held (at most `size`). */
  count = 0;

  /** How many values it holds at most now (0 before the first push). */
  get size(): number {
    return this.values.length;
  }

  /** Adds `value`, dropping the oldest beyond the last `size` (an integer >= 1). */
  push(value: number, size: number): void {
    if (!Number.isInteger(size) || size < 1) throw new Error(`Recent: size must be an integer >= 1, got ${size}`);
    if (this.values.length !== size) this.resize(size);
    const v = this.values;
    if (this.count < size) v[(this.head + this.count++) % size] = value;
    else {
      v[this.head] = value;
      this.head = (this.head + 1) % size;
    }
  }

  /** The oldest value held (NaN when empty). */
  oldest(): number {
    return this.count > 0 ? this.values[this.head] : NaN;
  }

  /** True when it holds `size` values. */
  full(): boolean {
    return this.count > 0 && this.count === this.values.length;
  }

  clear(): void {
    this.head = 0;
    this.count = 0;
  }

  private resize(size: number): void {
    const old = this.values, next = new Float64Array(size);
    const keep = Math.min(this.count, size);
    for (let k = 0; k < keep; k++) next[k] = old[(this.head + this.count - keep + k) % old.length];
    this.values = next;
    this.head = 0;
    this.count = keep;
  }
}
