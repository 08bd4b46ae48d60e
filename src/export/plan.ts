/**
 * What an export draws and how it splits into pieces that encode independently: the frame
 * schedule (which take frame each output frame shows), the ranges one worker each renders and
 * encodes (each starts on a key frame, so the pieces join into one stream in order), and where
 * key frames fall. Pure: no DOM, no WebCodecs; the same plan on the page and in the workers.
 */
import { takeDuration, type Take } from '../core/take/types';

/** How many frames an export of `take` at `fps` has, and which take frame each shows. */
export function exportSchedule(take: Take, fps: number): number[] {
  const n = Math.max(1, Math.round(takeDuration(take) * fps));
  const [start, end] = take.trim;
  return Array.from({ length: n }, (_, k) => Math.min(end - 1, start + Math.floor((k * take.fps) / fps + 1e-9)));
}

/** Output frames `from` (inclusive) to `to` (exclusive). */
export interface FrameRange {
  from: number;
  to: number;
}

/** A key frame every two seconds of video (and at the start of every range). */
export function keyFrameInterval(fps: number): number {
  return Math.max(1, Math.round(fps * 2));
}

/** Whether output frame `k` of a range that starts at `from` is a key frame. */
export function isKeyFrame(k: number, from: number, every: number): boolean {
  return (k - from) % every === 0;
}

/**
 * Splits `count` frames into at most `parts` consecutive ranges of nearly equal length, none
 * shorter than `minFrames` (a range is a key frame plus the frames that depend on it, so very
 * short ones would waste bits on key frames). Always at least one range; ranges cover 0..count.
 */
export function splitFrames(count: number, parts: number, minFrames: number): FrameRange[] {
  if (!Number.isInteger(count) || count < 1) throw new Error(`an export needs at least one frame, got ${count}`);
  const n = Math.max(1, Math.min(Math.floor(parts), Math.floor(count / Math.max(1, minFrames))));
  return Array.from({ length: n }, (_, i) => ({ from: Math.round((i * count) / n), to: Math.round(((i + 1) * count) / n) }));
}

/** The shortest range worth its own worker: half a second of video, at least 8 frames. */
export function minRangeFrames(fps: number): number {
  return Math.max(8, Math.round(fps / 2));
}
