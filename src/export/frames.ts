/** Drawing the frames of an export range in schedule order (no DOM, no Pixi). */
import type { TakeReplay } from '../core/take/replay';
import type { RangeTiming } from './encode';

/**
 * Draws output frame k: replays the take up to the frame the schedule shows there (forwards
 * only), then renders (`render` is told that take frame). Timing goes to `simulateMs` and `drawMs`.
 */
export function frameDrawer<C>(replay: TakeReplay, schedule: number[], render: (takeFrame: number) => C): (k: number, timing: RangeTiming) => Promise<C> {
  return async (k, timing) => {
    const a = performance.now();
    replay.seek(schedule[k]);
    const b = performance.now();
    const canvas = render(schedule[k]);
    timing.simulateMs += b - a;
    timing.drawMs += performance.now() - b;
    return canvas;
  };
}
