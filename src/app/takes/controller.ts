/**
 * What the takes panel does, without React: record (the performance per frame through
 * Player.stepListeners, and the live canvas to WebM with MediaRecorder at the same time), play a
 * take back on the stage, export it frame-exactly, share it. The render page's automation API
 * (src/render-page) drives the same object.
 */
import type { Texture } from 'pixi.js';
import type { Player } from '../player';
import type { PreparedCharacter } from '../../core/sim/prepare';
import type { CharacterDocument } from '../../core/format/types';
import { TakeRecorder } from '../../core/take/record';
import { TakeReplay, replayHashes } from '../../core/take/replay';
import { matchTake } from '../../core/take/validate';
import type { Take } from '../../core/take/types';
import { addTake, deleteTake, listTakes, renameTake, trimTake, type StoredTake } from '../../io/takes';
import { exportTake, type ExportOptions, type ExportResult } from '../../export/export';

export interface TakesHost {
  player: Player | null;
  prepared: PreparedCharacter | null;
  textures: Map<string, Texture> | null;
  /** Project key: the project id, else the example name, else the document hash. */
  project: string | null;
  /** Where the character's relative image paths resolve (for embedding it in links). */
  baseUrl: string;
  readImage?: (ref: string) => Promise<Uint8Array | null>;
}

export type TakesState = {
  recording: boolean;
  recordedFrames: number;
  playing: string | null;
  playFrame: number;
  /** Frames done of the total, and the estimated seconds left (once known). */
  exporting: { done: number; total: number; eta?: number } | null;
  takes: StoredTake[];
  message: { kind: 'error' | 'info'; text: string } | null;
};

/** MediaRecorder's WebM type here, or null when it cannot record. */
function recorderMime(): string | null {
  if (typeof MediaRecorder === 'undefined') return null;
  for (const t of ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm']) if (MediaRecorder.isTypeSupported(t)) return t;
  return null;
}

export class TakesController {
  state: TakesState = { recording: false, recordedFrames: 0, playing: null, playFrame: 0, exporting: null, takes: [], message: null };
  private listeners = new Set<() => void>();
  private recorder: TakeRecorder | null = null;
  private media: { rec: MediaRecorder; chunks: Blob[]; done: Promise<Blob | null> } | null = null;
  private stepListener: ((p: Player) => void) | null = null;
  private playback: { replay: TakeReplay; timer: number; step: () => void; fps: number } | null = null;
  private exportAbort: AbortController | null = null;

  constructor(private readonly host: () => TakesHost) {}

  subscribe(fn: () => void): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  private set(patch: Partial<TakesState>): void {
    this.state = { ...this.state, ...patch };
    for (const l of this.listeners) l();
  }

  say(kind: 'error' | 'info', text: string): void {
    this.set({ message: { kind, text } });
  }

  async refresh(): Promise<void> {
    const project = this.host().project;
    if (!project) return this.set({ takes: [] });
    try {
      this.set({ takes: await listTakes(project) });
    } catch (e) {
      this.say('error', `Could not read the takes list: ${(e as Error).message}`);
    }
  }

  // ---- recording -----------------------------------------------------------------------

  startRecording(options: { video?: boolean; name?: string } = {}): void {
    const { player } = this.host();
    if (!player || this.recorder) return;
    this.stopPlayback();
    const name = options.name ?? `Take ${this.state.takes.length + 1}`;
    const rec = new TakeRecorder(player.sim, name);
    rec.start();
    rec.recordTriggers(player.swaps);
    this.recorder = rec;
    const mime = options.video === false ? null : recorderMime();
    if (mime) {
      const stream = player.stage.app.canvas.captureStream(player.sim.fps);
      const mr = new MediaRecorder(stream, { mimeType: mime, videoBitsPerSecond: 4_000_000 });
      const chunks: Blob[] = [];
      const done = new Promise<Blob | null>((resolve) => {
        mr.ondataavailable = (e) => e.data.size > 0 && chunks.push(e.data);
        mr.onstop = () => {
          stream.getTracks().forEach((t) => t.stop());
          resolve(chunks.length ? new Blob(chunks, { type: 'video/webm' }) : null);
        };
        mr.onerror = () => resolve(null);
      });
      mr.start(1000);
      this.media = { rec: mr, chunks, done };
    }
    this.stepListener = () => {
      rec.onStep();
      if (rec.broken) void this.stopRecording();
      else if (rec.frameCount % 6 === 0) this.set({ recordedFrames: rec.frameCount });
    };
    player.stepListeners.add(this.stepListener);
    this.set({ recording: true, recordedFrames: 1, message: null });
  }

  async stopRecording(): Promise<StoredTake | null> {
    const rec = this.recorder;
    if (!rec) return null;
    const { player, project } = this.host();
    if (player && this.stepListener) player.stepListeners.delete(this.stepListener);
    this.stepListener = null;
    this.recorder = null;
    const take = rec.stop();
    let video: Blob | null = null;
    if (this.media) {
      if (this.media.rec.state !== 'inactive') this.media.rec.stop();
      video = await this.media.done;
      this.media = null;
    }
    this.set({ recording: false, recordedFrames: take.frames.length });
    if (rec.broken) this.say('error', `Recording stopped: ${rec.broken}`);
    if (!project) return null;
    const stored = await addTake(project, take, video ?? undefined);
    await this.refresh();
    if (!rec.broken) this.say('info', `Recorded "${take.name}": ${take.frames.length} frames${video ? ' and a live video' : ''}`);
    return stored;
  }

  // ---- playback on the live stage -------------------------------------------------------

  async play(take: Take, id = 'take'): Promise<void> {
    const { player, prepared, textures } = this.host();
    if (!player || !prepared || !textures) return;
    this.stopPlayback();
    const problem = this.checkCharacter(take, prepared.doc);
    if (problem) return this.say('error', problem);
    const replay = await TakeReplay.create(prepared, take);
    replay.seek(take.trim[0]);
    player.paused = true;
    player.stage.setCharacter(replay.sim, textures);
    player.stage.swaps = replay.swaps;
    const step = () => {
      if (!this.playback) return;
      if (replay.frame + 1 >= take.trim[1] || !replay.next()) return this.stopPlayback();
      this.set({ playFrame: replay.frame });
    };
    this.playback = { replay, timer: window.setInterval(step, 1000 / take.fps), step, fps: take.fps };
    this.set({ playing: id, playFrame: replay.frame });
  }

  stopPlayback(): void {
    const pb = this.playback;
    if (!pb) return;
    clearInterval(pb.timer);
    this.playback = null;
    const { player, textures } = this.host();
    if (player && textures) {
      player.stage.setCharacter(player.sim, textures);
      player.stage.swaps = player.swaps;
      player.paused = false;
    }
    pb.replay.destroy();
    this.set({ playing: null });
  }

  /** Null when `take` can replay on `doc`, else why not (for people). */
  checkCharacter(take: Take, doc: CharacterDocument): string | null {
    const m = matchTake(take, doc);
    if (m.shape) return null;
    return `"${take.name}" was recorded on ${take.character.name === doc.name ? 'another version of ' : ''}the character "${take.character.name}"; this is "${doc.name}" with other layers or handles, so it cannot replay here${take.document ? ' (open the character the take carries)' : ''}`;
  }

  // ---- list editing ---------------------------------------------------------------------

  /** List edits run one after another (each reads what the previous one wrote). */
  private queue: Promise<unknown> = Promise.resolve();
  private serial<T>(fn: () => Promise<T>): Promise<T> {
    const next = this.queue.then(fn, fn);
    this.queue = next.catch(() => {});
    return next.catch((e: Error) => {
      this.say('error', e.message);
      throw e;
    });
  }

  rename(id: string, name: string): Promise<void> {
    return this.serial(async () => {
      await renameTake(id, name);
      await this.refresh();
    });
  }

  trim(id: string, trim: { start?: number; end?: number }): Promise<void> {
    return this.serial(async () => {
      await trimTake(id, trim);
      await this.refresh();
    });
  }

  remove(id: string): Promise<void> {
    return this.serial(async () => {
      if (this.state.playing === id) this.stopPlayback();
      await deleteTake(id);
      await this.refresh();
    });
  }

  add(take: Take): Promise<StoredTake | null> {
    return this.serial(async () => {
      const { project } = this.host();
      if (!project) return null;
      const stored = await addTake(project, take);
      await this.refresh();
      return stored;
    });
  }

  // ---- export -----------------------------------------------------------------------------

  async export(take: Take, options: Omit<ExportOptions, 'onProgress' | 'signal'>): Promise<ExportResult | null> {
    const { prepared, textures } = this.host();
    if (!prepared || !textures) return null;
    const problem = this.checkCharacter(take, prepared.doc);
    if (problem) {
      this.say('error', problem);
      return null;
    }
    this.exportAbort?.abort();
    const abort = new AbortController();
    this.exportAbort = abort;
    this.set({ exporting: { done: 0, total: 1 }, message: null });
    // The live stage stops drawing and a replay on it pauses meanwhile: software WebGL shares
    // the CPU with the export, and racing it made exports several times slower.
    const { player } = this.host();
    const live = player;
    live?.stop();
    const replaying = this.playback;
    if (replaying) clearInterval(replaying.timer);
    try {
      const r = await exportTake(prepared, textures, take, {
        ...options,
        signal: abort.signal,
        onProgress: (done, total, eta) => {
          if (done === total || done % 2 === 0) this.set({ exporting: { done, total, ...(eta !== undefined ? { eta } : {}) } });
        },
      });
      const lostAlpha = options.background?.kind === 'transparent' && !r.transparent;
      this.say('info', `Exported ${r.frames} frames (${r.width}×${r.height}, ${r.fps} FPS, ${r.codec}) in ${r.seconds.toFixed(1)} s${lostAlpha ? ' — this browser cannot encode transparent video, so the background is black (GIF keeps transparency)' : ''}`);
      return r;
    } catch (e) {
      if ((e as Error).name === 'AbortError') this.say('info', 'Export cancelled');
      else this.say('error', `Export failed: ${(e as Error).message}`);
      return null;
    } finally {
      if (this.exportAbort === abort) this.exportAbort = null;
      live?.start();
      if (replaying && this.playback === replaying) replaying.timer = window.setInterval(replaying.step, 1000 / replaying.fps);
      this.set({ exporting: null });
    }
  }

  cancelExport(): void {
    this.exportAbort?.abort();
  }

  /** Per-frame hashes of a replay (tests: the same take gives the same frames). */
  async hashes(take: Take): Promise<{ frames: string[]; primary: string[] }> {
    const { prepared } = this.host();
    if (!prepared) throw new Error('no character loaded');
    return replayHashes(prepared, take);
  }

  destroy(): void {
    this.stopPlayback();
    this.cancelExport();
    const { player } = this.host();
    if (player && this.stepListener) player.stepListeners.delete(this.stepListener);
    if (this.media?.rec.state === 'recording') this.media.rec.stop();
  }
}
