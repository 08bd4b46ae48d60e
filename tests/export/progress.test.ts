/**
 * The export's progress as its caller sees it (src/export/progress.ts): reports at most every
 * REPORT_MS, the first REPORT_MS after the start, always the end, with a time estimate, and
 * nothing after the end or after a stop.
 */
import { afterEach, describe, expect, it, vi } from 'vitest';
import { REPORT_MS, progressCounter } from '../../src/export/progress';

let clock = 0;
afterEach(() => vi.restoreAllMocks());
const at = (ms: number) => {
  clock = ms;
};

describe('progressCounter', () => {
  it('reports nothing before REPORT_MS, then at most every REPORT_MS, and the last frame at once', () => {
    vi.spyOn(performance, 'now').mockImplementation(() => clock);
    const reports: [number, number, number | undefined][] = [];
    at(1000);
    const tick = progressCounter(48, 1000, (d, t, eta) => reports.push([d, t, eta]));
    // A frame every REPORT_MS / 25 ms.
    const step = REPORT_MS / 25;
    for (let k = 1; k <= 48; k++) {
      at(1000 + step * k);
      tick();
    }
    tick.finish();
    // The first report at REPORT_MS (frame 25), none in the next REPORT_MS, then the end (frame 48).
    expect(reports.map((r) => r[0])).toEqual([25, 48]);
    expect(reports[0][1]).toBe(48);
    // 25 frames in REPORT_MS: the 23 left take 23 steps.
    expect(reports[0][2]).toBeCloseTo((23 * step) / 1000, 9);
    expect(reports[1][2]).toBe(0);
  });

  it('an export shorter than REPORT_MS reports only its end; finish reports the total once', () => {
    vi.spyOn(performance, 'now').mockImplementation(() => clock);
    const reports: number[] = [];
    at(0);
    const tick = progressCounter(10, 0, (d) => reports.push(d));
    at(REPORT_MS - 1);
    tick(9);
    tick.finish();
    tick.finish();
    tick(1);
    expect(reports).toEqual([10]);
  });

  it('a long export reports about once per REPORT_MS, counts batched ticks, and nothing after stop()', () => {
    vi.spyOn(performance, 'now').mockImplementation(() => clock);
    const reports: number[] = [];
    at(0);
    const tick = progressCounter(1000, 0, (d) => reports.push(d));
    // 3 frames every REPORT_MS / 25 ms, for 8 REPORT_MS: a report every REPORT_MS.
    const step = REPORT_MS / 25;
    for (let k = 1; k <= 200; k++) {
      at(step * k);
      tick(3);
    }
    expect(reports.length).toBe(8);
    expect(reports[0]).toBe(75);
    expect(reports.at(-1)).toBe(600);
    tick.stop();
    at(10_000);
    tick(400);
    tick.finish();
    expect(reports.at(-1)).toBe(600);
  });
});
