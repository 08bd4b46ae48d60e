/**
 * The fuzz suite in `npm test`: 200 seeded cases over the examples (src/node/fuzz), each in a
 * child process with a time budget. Every case must end in a refusal that names a JSON path, or
 * a run whose frames are all finite; the full run is `npm run fuzz -- --cases 10000` (README).
 */
import { describe, expect, it } from 'vitest';
import { formatReport, runFuzz } from '../../src/node/fuzz/runner';

describe('fuzz suite (200 seeded cases)', () => {
  it('has no crash, hang, non-finite trace or refusal without a path', async () => {
    const report = await runFuzz({ cases: 200, seed: 2026, jobs: 2, budgetSeconds: 30, frames: 12 });
    const table = formatReport(report);
    console.log(table);
    expect(report.counts['refused-with-path'] + report.counts['ran-finite'] + report.counts['stopped-at-budget']).toBe(200);
    expect(report.failures, table).toEqual([]);
    // The mutations reach both ends: some documents are refused, some run.
    expect(report.counts['refused-with-path']).toBeGreaterThan(20);
    expect(report.counts['ran-finite']).toBeGreaterThan(10);
  }, 600_000);
});
