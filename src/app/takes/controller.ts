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
import { addPass, basePasses, combinePasses, passesOf, removePass, setPassFlag } from '../../core/take/passes';
import { addTake, deleteTake, getTake, listTakes, renameTake, trimTake, updateTake, type StoredTake } from '../../host/takes';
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
  /** While recording a pass: the take it goes into and which pass it replaces (null: a new one). */
  pass: { take: string; replacing: number | null } | null;
  /** What Undo and Redo would do (pass edits), or null. */
  undo: string | null;
  redo: string | null;
};

/** One pass edit, undone by putting the take back as it was. */
interface PassEdit {
  id: string;
  label: string;
  take: Take;
}

/** Undo depth of the pass edits. */
const UNDO_DEPTH = 50;

/** MediaRecorder's WebM type here, or null when it cannot record. */
function recorderMime(): string | null {
  if (typeof MediaRecorder === 'undefined') return null;
  for (const t of ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm']) if (MediaRecorder.isTypeSupported(t)) return t;
  return null;
}

export class TakesController {
  state: TakesState = { recording: false, recordedFrames: 0, playing: null, playFrame: 0, exporting: null, takes: [], message: null, pass: null, undo: null, redo: null };
  private undoStack: PassEdit[] = [];
  private redoStack: PassEdit[] = [];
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

  /**
   * Records a take; with `pass`, a pass of the stored take `pass.take` (in place of pass
   * `pass.replacing`, or a new last pass) while its other passes play back on the stage.
   */
  startRecording(options: { video?: boolean; name?: string; pass?: { take: string; replacing?: number } } = {}): void {
    const { player, prepared } = this.host();
    if (!player || this.recorder) return;
    this.stopPlayback();
    let base = null;
    if (options.pass) {
      const stored = this.state.takes.find((t) => t.id === options.pass!.take);
      if (!stored) return this.say('error', 'That take is no longer in the list');
      const problem = prepared && this.checkCharacter(stored.take, prepared.doc);
      if (problem) return this.say('error', problem);
      base = combinePasses(basePasses(stored.take, options.pass.replacing));
      options = { ...options, video: false };
    }
    const name = options.name ?? `Take ${this.state.takes.length + 1}`;
    const rec = new TakeRecorder(player.sim, name, base);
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
    const pass = options.pass ? { take: options.pass.take, replacing: options.pass.replacing ?? null } : null;
    this.set({ recording: true, recordedFrames: 1, message: null, pass });
  }

  async stopRecording(): Promise<StoredTake | null> {
    const rec = this.recorder;
    if (!rec) return null;
    const { player, project } = this.host();
    if (player && this.stepListener) player.stepListeners.delete(this.stepListener);
    this.stepListener = null;
    this.recorder = null;
    const pass = this.state.pass;
    if (pass) {
      this.set({ recording: false, pass: null });
      if (rec.broken) this.say('error', `Recording stopped: ${rec.broken}`);
      const recorded = rec.stopPass('');
      if (recorded.controls.length === 0 && !rec.broken) {
        this.say('info', 'Nothing was performed in that pass; the take is unchanged');
        return this.state.takes.find((t) => t.id === pass.take) ?? null;
      }
      const replacing = pass.replacing ?? undefined;
      const label = replacing === undefined ? 'record a pass' : `re-record pass ${replacing + 1}`;
      const stored = await this.editPasses(pass.take, label, (t) => addPass(t, { ...recorded, name: `Pass ${passesOf(t).length + 1}` }, replacing)).catch(() => null);
      if (stored && !rec.broken) this.say('info', `Recorded ${replacing === undefined ? `pass ${passesOf(stored.take).length}` : `pass ${replacing + 1} again`} of "${stored.take.name}": ${recorded.controls.join(', ')}`);
      return stored;
    }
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

  // ---- passes (layered takes), undoable ---------------------------------------------------

  /** Changes a stored take's passes; the change goes on the undo stack. */
  editPasses(id: string, label: string, change: (t: Take) => Take): Promise<StoredTake> {
    return this.serial(async () => {
      const before = await getTake(id);
      if (!before) throw new Error('That take is no longer in the list');
      if (this.state.playing === id) this.stopPlayback();
      const after = await updateTake(id, change);
      this.undoStack.push({ id, label, take: before.take });
      if (this.undoStack.length > UNDO_DEPTH) this.undoStack.shift();
      this.redoStack = [];
      await this.refresh();
      this.set({ undo: label, redo: null });
      return after;
    });
  }

  mutePass(id: string, i: number, muted: boolean): Promise<StoredTake> {
    return this.editPasses(id, `${muted ? 'mute' : 'unmute'} pass ${i + 1}`, (t) => setPassFlag(t, i, 'muted', muted));
  }

  soloPass(id: string, i: number, solo: boolean): Promise<StoredTake> {
    return this.editPasses(id, `${solo ? 'solo' : 'unsolo'} pass ${i + 1}`, (t) => setPassFlag(t, i, 'solo', solo));
  }

  deletePass(id: string, i: number): Promise<StoredTake> {
    return this.editPasses(id, `delete pass ${i + 1}`, (t) => removePass(t, i));
  }

  /** Undoes (or with `redo`, redoes) the last pass edit. */
  undo(redo = false): Promise<void> {
    return this.serial(async () => {
      const from = redo ? this.redoStack : this.undoStack;
      const to = redo ? this.undoStack : this.redoStack;
      const edit = from.pop();
      if (!edit) return;
      if (this.state.playing === edit.id) this.stopPlayback();
      const now = await getTake(edit.id);
      if (!now) {
        this.set({ undo: this.undoStack.at(-1)?.label ?? null, redo: this.redoStack.at(-1)?.label ?? null });
        throw new Error('That take was deleted; its pass edits cannot be undone');
      }
      await updateTake(edit.id, () => edit.take);
      to.push({ ...edit, take: now.take });
      await this.refresh();
      this.set({ undo: this.undoStack.at(-1)?.label ?? null, redo: this.redoStack.at(-1)?.label ?? null, message: { kind: 'info', text: `${redo ? 'Redone' : 'Undone'}: ${edit.label}` } });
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
          // Every report shown: the exporter sends one at most once a second (progress.ts REPORT_MS), each a page repaint.
          this.set({ exporting: { done, total, ...(eta !== undefined ? { eta } : {}) } });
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
