/**
 * The running character behind the editor: it follows the document in the store and keeps the
 * stage live while it catches up. Per edit it does the least work the edit needs (changes.ts), as
 * the command said (the store's `lastEdit`; compared documents only where nobody said):
 * parameters go to the running rigs on the next frame (`Simulation.setParameters`); rig,
 * group, force and emitter edits rebuild the rig system only; handle and layer edits recompute
 * only the affected layers' meshes and weights, in the prepare worker, with progress, while the
 * previous geometry stays on stage. Only one rebuild runs at a time; a newer document replaces a
 * waiting one, and finished layer geometry is kept by content so undo is instant.
 */
import type { Texture } from 'pixi.js';
import type { CharacterDocument } from '../core/format/types';
import { assembleCharacter, LayerPrepareError, PrepareCancelled, prepareRefusal, type LayerGeometry, type PreparedCharacter } from '../core/sim/prepare';
import type { GeometrySource } from '../core/sim/load';
import type { Simulation } from '../core/sim/simulation';
import { startCharacter } from '../core/sim/start';
import { createSecondaryMotion } from '../core/rigs/index';
import { browserPrepareWorker, PrepareClient } from '../host/prepareClient';
import { browserSource, loadWithSource, textureFromBytes } from '../host/loadCharacter';
import { getImage } from '../host/projects';
import type { Stage } from '../render/stage';
import { Player } from './player';
import { ALL_RIGS, changes, EditLog, layerKey, type Edit } from '../editor/changes';
import { engineDocument } from '../editor/warnings';

export interface SessionStatus {
  busy: boolean;
  /** 0..1 while layers are being prepared. */
  progress: number | null;
  text: string;
  error: string | null;
  /** Bumped whenever the running character was replaced or updated. */
  version: number;
}

const prepareClient = new PrepareClient(browserPrepareWorker('editor-prepare'));

const GEOMETRY_CACHE = 96;

export class Session {
  player: Player | null = null;
  prepared: PreparedCharacter | null = null;
  /** Layer textures by layer id, for the current character. */
  textures = new Map<string, Texture>();
  status: SessionStatus = { busy: false, progress: null, text: '', error: null, version: 0 };
  onStatus: ((s: SessionStatus) => void) | null = null;
  onRebuilt: ((kind: 'params' | 'display' | 'rigs' | 'character') => void) | null = null;
  /** Per layer: seconds spent preparing it (0 when cached) and vertex count, for the layer panel. */
  readonly timings: Record<string, { seconds: number; cached: boolean; vertices: number; minAngleDeg: number }> = {};

  private applied: CharacterDocument | null = null;
  /** The store's document `applied` was made from, and the edits reported since. */
  private appliedRaw: CharacterDocument | null = null;
  private readonly edits = new EditLog();
  private wanted: CharacterDocument | null = null;
  private attempted: CharacterDocument | null = null;
  private running: Promise<void> | null = null;
  private readonly geometry = new Map<string, LayerGeometry>();
  private readonly texturesByImage = new Map<string, Texture>();
  private emitterTex = new Map<string, Texture | null>();
  private destroyed = false;
  /** The layer key the worker is preparing now, or null. */
  private preparing: string | null = null;

  constructor(readonly stage: Stage) {}

  /** The document the running character reflects (after engineDocument). */
  get current(): CharacterDocument | null {
    return this.applied;
  }

  get idle(): boolean {
    return !this.running && (this.wanted === null || this.wanted === this.attempted);
  }

  private setStatus(patch: Partial<SessionStatus>): void {
    this.status = { ...this.status, ...patch };
    this.onStatus?.(this.status);
  }

  /**
   * Follow a new document (call on every store change), with the edit that made it where known
   * (the store's `lastEdit`: the document it replaced and what it changed).
   */
  update(doc: CharacterDocument, edit?: Edit | null): Promise<void> {
    this.edits.record(doc, edit);
    this.wanted = doc;
    // A preparation the newest document no longer needs is stopped: the newest document wins.
    if (this.preparing !== null) {
      const next = engineDocument(doc);
      if (!next.layers.some((l) => layerKey(next, l) === this.preparing)) prepareClient.cancel();
    }
    if (!this.running) {
      this.running = this.loop().finally(() => {
        this.running = null;
        if (!this.destroyed && this.wanted !== this.attempted) void this.update(this.wanted!);
      });
    }
    return this.running;
  }

  /** Forget the running character (another project is opening). */
  reset(): void {
    if (this.preparing !== null) prepareClient.cancel();
    this.applied = null;
    this.appliedRaw = null;
    this.edits.clear();
    this.attempted = null;
    this.wanted = null;
  }

  /** Resolves when the running character reflects the newest document. */
  async settle(): Promise<void> {
    while (this.running) await this.running;
  }

  private async loop(): Promise<void> {
    while (!this.destroyed && this.wanted && this.wanted !== this.attempted) {
      const doc = this.wanted;
      this.attempted = doc;
      try {
        await this.apply(doc);
        if (this.status.error) this.setStatus({ error: null });
      } catch (e) {
        // Stopped because a newer document (or another project) came: the loop goes on with it.
        if (e instanceof PrepareCancelled) continue;
        const message = e instanceof LayerPrepareError ? prepareRefusal(doc, [e]).message : (e as Error).message;
        this.setStatus({ busy: false, progress: null, error: message, text: 'The stage still shows the last working version' });
      }
    }
  }

  /** The running character now reflects `raw` (as `doc`): edits up to it are used up. */
  private reached(raw: CharacterDocument, doc: CharacterDocument, used: number): void {
    this.applied = doc;
    this.appliedRaw = raw;
    this.edits.consume(used);
  }

  private async apply(raw: CharacterDocument): Promise<void> {
    const doc = engineDocument(raw);
    // What the commands said changed since the applied document; compared only where nobody said.
    const known = this.edits.between(this.appliedRaw, raw);
    const ch = known?.change ?? changes(this.applied, doc);
    const used = known?.used ?? 0;
    const sim = this.player?.sim ?? null;
    // The slider's way to physics: a parameters-only edit goes straight to the running rigs.
    const inPlace = sim && !ch.structure && !ch.rigs && (ch.params.length === 0 || this.setParameters(sim, doc, ch.params));
    if (inPlace) {
      if (ch.display) this.stage.applyDisplay(doc);
      this.reached(raw, doc, used);
      this.bump(ch.params.length ? 'params' : 'display');
      return;
    }
    if (sim && this.prepared && !ch.structure) {
      // Rig structure, groups, forces or emitters: a new rig system on the same geometry.
      const prepared = assembleCharacter(doc, this.geometryFor(doc));
      const secondary = await createSecondaryMotion(prepared);
      await this.loadEmitterImages(doc);
      if (this.destroyed) return secondary?.destroy();
      sim.setSecondary(secondary);
      this.prepared = prepared;
      this.stage.applyDisplay(doc);
      this.reached(raw, doc, used);
      this.bump('rigs');
      return;
    }
    // Geometry: the one loader (src/core/sim/load.ts) with this session's geometry in memory,
    // else the prepare worker for the layers that changed; the stage stays live meanwhile.
    const todo = doc.layers.filter((l) => !this.geometry.has(layerKey(doc, l)));
    let done = 0;
    if (todo.length) this.setStatus({ busy: true, progress: 0, text: `Preparing ${todo.map((l) => l.name ?? l.id).join(', ')}…` });
    const geometry: GeometrySource<Uint8Array, Texture> = async (layer, job, png) => {
      const key = layerKey(doc, layer);
      const kept = this.geometry.get(key);
      if (kept) return { geometry: kept, cached: true };
      // A newer edit arrived: stop here, the loop starts over with it (finished layers are kept).
      if (done > 0 && this.wanted !== raw) throw new PrepareCancelled();
      const i = done++;
      const t0 = performance.now();
      const onProgress = (f: number) => this.status.busy && this.setStatus({ progress: (i + f) / todo.length, text: `Preparing ${layer.name ?? layer.id} (${i + 1}/${todo.length}): mesh and weights` });
      this.preparing = key;
      let result;
      try {
        result = await prepareClient.prepareLayer(job, png, onProgress);
      } catch (e) {
        // Anything else the worker throws is still about this layer: say which.
        throw e instanceof LayerPrepareError || e instanceof PrepareCancelled ? e : new LayerPrepareError(layer.id, (e as Error).message);
      } finally {
        this.preparing = null;
      }
      this.remember(key, result.geometry);
      this.timings[layer.id] = { seconds: result.cached ? 0 : (performance.now() - t0) / 1000, cached: result.cached, vertices: result.geometry.mesh.vertices.length / 2, minAngleDeg: result.geometry.stats.minAngleDeg };
      return result;
    };
    const loaded = await loadWithSource(doc, browserSource(getImage, geometry, this.texturesByImage), getImage);
    await this.loadEmitterImages(doc);
    const prepared = loaded.prepared;
    const next = await startCharacter(prepared);
    if (this.destroyed) return next.destroy();
    this.textures = loaded.textures;
    this.stage.setCharacter(next, this.textures);
    if (!this.player) {
      this.player = new Player(next, this.stage);
      this.player.start();
    } else this.player.setSimulation(next);
    this.prepared = prepared;
    this.reached(raw, doc, used);
    for (const l of doc.layers) this.timings[l.id] ??= { seconds: 0, cached: true, vertices: this.geometry.get(layerKey(doc, l))!.mesh.vertices.length / 2, minAngleDeg: 0 };
    // Also when every layer came from a cache (the status never goes blank after preparing).
    const cached = todo.filter((l) => this.timings[l.id]?.cached).length;
    const n = todo.length || doc.layers.length;
    this.setStatus({ busy: false, progress: null, text: `Prepared ${n} layer${n > 1 ? 's' : ''}${cached ? ` (${cached === todo.length ? 'all' : cached} from the cache)` : todo.length ? '' : ' (already in memory)'}` });
    this.bump('character');
  }

  /** New parameters for these rigs in place; false when some rig needs the rig system rebuilt. */
  private setParameters(sim: Simulation, doc: CharacterDocument, rigs: string[]): boolean {
    const ids = new Set(rigs);
    const defs = rigs.includes(ALL_RIGS) ? doc.rigs : doc.rigs.filter((r) => ids.has(r.id));
    return sim.setParameters(defs, doc.groups).rebuild.length === 0;
  }

  private bump(kind: 'params' | 'display' | 'rigs' | 'character'): void {
    this.setStatus({ version: this.status.version + 1 });
    this.onRebuilt?.(kind);
  }

  private geometryFor(doc: CharacterDocument): Map<string, LayerGeometry> {
    return new Map(doc.layers.map((l) => [l.id, this.geometry.get(layerKey(doc, l))!]));
  }

  private remember(key: string, g: LayerGeometry): void {
    this.geometry.set(key, g);
    if (this.geometry.size > GEOMETRY_CACHE) {
      const live = new Set(this.applied ? this.applied.layers.map((l) => layerKey(this.applied!, l)) : []);
      for (const k of this.geometry.keys()) {
        if (this.geometry.size <= GEOMETRY_CACHE) break;
        if (!live.has(k) && k !== key) this.geometry.delete(k);
      }
    }
  }

  private async loadEmitterImages(doc: CharacterDocument): Promise<void> {
    const out: (Texture | null)[] = [];
    for (const e of doc.emitters) {
      if (!e.image) {
        out.push(null);
        continue;
      }
      if (!this.emitterTex.has(e.image)) {
        const tex = await getImage(e.image)
          .then((b) => textureFromBytes(b, `emitter "${e.id}"`))
          .catch(() => null);
        this.emitterTex.set(e.image, tex);
      }
      out.push(this.emitterTex.get(e.image) ?? null);
    }
    this.stage.emitterTextures = out;
  }

  /** The texture of a stored image (for thumbnails of emitter images). */
  async textureFor(ref: string): Promise<Texture> {
    return this.texturesByImage.get(ref) ?? textureFromBytes(await getImage(ref), ref);
  }

  destroy(): void {
    this.destroyed = true;
    this.player?.destroy();
    this.player = null;
  }
}
