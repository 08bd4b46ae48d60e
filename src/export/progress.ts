/** Progress of an export as its caller sees it: frames done over all ranges, with an estimate of the time left. */

/**
 * The shortest time between two progress reports to the exporter's caller, and from the start
 * to the first, ms. Each report repaints the page's progress row, and where the page is
 * composited in software (SwiftShader, as in the benchmarks here) a page frame costs 35–60 ms
 * of CPU at a 1400×900 viewport, on the cores the export uses, whatever changes and however the
 * row is layered (docs/takes.md, Measurements, fourth and fifth pass): reported every 100 ms, the
 * repaints took a fifth to a third of a short export's CPU; every 250 ms, the 1–3 s export of a
 * 10-second take still repainted 4–12 times. Once a second matches what the panel shows: the time left in whole seconds
 * and the frames done. An export done sooner than this reports only its end.
 */
export const REPORT_MS = 1000;

/**
 * Counts frames done over all ranges; reports progress with an estimate of the time left (at
 * most every REPORT_MS, the first REPORT_MS after the start). The
 * workers' per-frame calls come over their own message ports, so some may arrive after a range's
 * result, or after a cancel: `finish()` reports the whole count once the ranges are in, `stop()`
 * ends an export that failed, and later calls are ignored either way (a late report would show
 * an export in progress that has ended).
 */
export function progressCounter(total: number, t0: number, report?: (done: number, total: number, etaSeconds?: number) => void): ((frames?: number) => void) & { finish(): void; stop(): void } {
  let done = 0;
  let finished = false;
  // The first report REPORT_MS after the start: an export done sooner shows only its end.
  let reportedAt = t0;
  const tick = (frames = 1) => {
    if (finished || done >= total) return;
    done = Math.min(total, done + frames);
    const now = performance.now();
    // At most every REPORT_MS (and the last frame): each report may redraw the page's UI, on the CPU the export uses.
    if (done < total && now - reportedAt < REPORT_MS) return;
    reportedAt = now;
    const elapsed = (now - t0) / 1000;
    report?.(done, total, (elapsed / done) * (total - done));
  };
  return Object.assign(tick, {
    finish() {
      if (finished) return;
      finished = true;
      if (done < total) report?.(total, total, 0);
    },
    /** Reports nothing more (the export failed or was cancelled: ticks still in flight from its workers are dropped). */
    stop() {
      finished = true;
    },
  });
}
