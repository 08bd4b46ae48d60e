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
 * Splits `count` frames into at most `parts` consecutive ranges, none shorter than `minFrames`
 * (a range is a key frame plus the frames that depend on it, so very short ones would waste bits
 * on key frames). Always at least one range; ranges cover 0..count. `seekCost`: what simulating
 * a frame costs a worker beside drawing and encoding one (a range starting at frame a first
 * simulates frames 0..a-1); the ranges then have equal costs a·seekCost + length, later ones
 * shorter. 0: equal lengths.
 */
export function splitFrames(count: number, parts: number, minFrames: number, seekCost = 0): FrameRange[] {
  if (!Number.isInteger(count) || count < 1) throw new Error(`an export needs at least one frame, got ${count}`);
  const n = Math.max(1, Math.min(Math.floor(parts), Math.floor(count / Math.max(1, minFrames))));
  const r = Math.min(0.5, Math.max(0, seekCost));
  // Range i starts at a_i with a_{i+1} = T + (1 - r)·a_i: the same cost T for every range.
  const starts = [0];
  const T = (count * r) / (1 - (1 - r) ** n);
  for (let i = 1; i < n; i++) starts.push(r > 0 ? T + (1 - r) * starts[i - 1] : (i * count) / n);
  const cut = starts.map((a) => Math.round(a));
  cut.push(count);
  // Every range at least minFrames long (n·minFrames ≤ count; the first range is the longest).
  for (let i = n - 1; i >= 1; i--) cut[i] = Math.min(cut[i], cut[i + 1] - minFrames);
  return Array.from({ length: n }, (_, i) => ({ from: cut[i], to: cut[i + 1] }));
}

/**
 * What simulating a frame costs an export worker beside drawing and encoding one: a rough
 * figure (the characters' simulation takes about a tenth of a frame's time here), used to give
 * later ranges, which first simulate up to their start, a little less to encode.
 */
export const SEEK_COST = 0.1;

/** The shortest range worth its own worker: half a second of video, at least 8 frames. */
export function minRangeFrames(fps: number): number {
  return Math.max(8, Math.round(fps / 2));
}

/**
 * How many export workers to run at once on a machine with `cores` logical cores: one per two
 * cores, 1 to 8. A software encoder (libvpx, OpenH264) runs threads of its own at these sizes
 * and each worker draws on one more, so one worker per core oversubscribes: on 2 cores one
 * worker beat two, and one bare encoder beat two bare encoders on the same frames
 * (docs/takes.md, Export). Measured on 2 cores only.
 */
export function defaultWorkers(cores: number): number {
  return Number.isFinite(cores) && cores >= 1 ? Math.max(1, Math.min(8, Math.floor(cores / 2))) : 1;
}
