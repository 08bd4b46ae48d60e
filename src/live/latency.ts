/** A rolling window of latency samples (ms) with its median, 95th percentile and maximum. */
export class LatencyStats {
  private readonly samples: number[] = [];
  constructor(private readonly window: number) {}

  add(ms: number): void {
    if (!Number.isFinite(ms)) return;
    this.samples.push(ms);
    if (this.samples.length > this.window) this.samples.shift();
  }

  clear(): void {
    this.samples.length = 0;
  }

  summary(): { median: number; p95: number; max: number; n: number } {
    const s = [...this.samples].sort((a, b) => a - b);
    const n = s.length;
    if (!n) return { median: NaN, p95: NaN, max: NaN, n: 0 };
    const at = (q: number) => s[Math.min(n - 1, Math.floor(q * (n - 1) + 0.5))];
    return { median: at(0.5), p95: at(0.95), max: s[n - 1], n };
  }
}
