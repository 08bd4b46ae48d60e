/**
 * render.html: a stage of a fixed size, the live player and the takes panel, for automated
 * performances (npm run perform), the takes tests and the export benchmark. Query:
 *   ?example=<name> | ?character=<url of character.json>   &stage=<w>x<h> (default 960x640)
 * A #take=… fragment opens a shared take. `window.__sm` (src/app/debug.ts) tells where handles
 * are on screen; `window.__takes` (TakesAutomation below) records, replays, exports and probes.
 */
import { createRoot } from 'react-dom/client';
import { useEffect, useState } from 'react';
import { Input, ALL_FORMATS, BufferSource } from 'mediabunny';
import { Stage } from '../render/stage';
import { startCharacter } from '../core/sim/start';
import { parsePerformance } from '../core/sim/performance';
import { fetchDocument, loadCharacter, type LoadedCharacter } from '../host/loadCharacter';
import { Player } from '../app/player';
import { installDebugHook } from '../app/debug';
import { TakesPanel } from '../app/takes/TakesPanel';
import type { TakesController } from '../app/takes/controller';
import { takeFromScript, resimulate, type Resimulation } from '../core/take/record';
import { TakeReplay, replayHashes } from '../core/take/replay';
import { captureFrame, type Trace } from '../core/sim/trace';
import { parseTake } from '../core/take/validate';
import type { Take } from '../core/take/types';
import { bareEncoderMs, exportTake, rasterAgainstStage, type BareEncoderResult, type ExportOptions, type ExportResult, type FrameComparison } from '../export/export';
import { decodeShare, embedImages, encodeShare, shareUrl } from '../io/share';
import { decodeBase64, encodeBase64 } from '../core/util/base64';
import type { CharacterDocument } from '../core/format/types';
import './render-page.css';

/** An export handed to Playwright: the file as base64 and what the exporter says of it. */
export type ExportedFile = Omit<ExportResult, 'blob'> & { base64: string; bytes: number };

export interface TakesAutomation {
  ready(): boolean;
  error(): string | null;
  doc(): CharacterDocument | null;
  controller(): TakesController | null;
  /** The controls the live simulation holds now (where the pointers put them). */
  held(): { id: string; x: number; y: number }[];
  /** Starts recording: a new take, or with `pass` a pass of a stored take (docs/takes.md, "Layered takes"). */
  record(pass?: { take: string; replacing?: number }): void;
  /** Stops recording; the stored take. */
  stop(): Promise<Take | null>;
  takeFromScript(script: unknown, frames: number): Take;
  replayHashes(take: Take): Promise<{ frames: string[]; primary: string[] }>;
  /** The take's replay as a trace (src/core/sim/trace.ts), every frame from 0. */
  trace(take: Take): Promise<Trace>;
  resimulate(take: Take, changes: Resimulation): Take;
  export(take: Take, options: Omit<ExportOptions, 'onProgress' | 'signal'>): Promise<ExportedFile>;
  /**
   * The exporter alone, without the takes panel (no progress shown, nothing on the page
   * changes; the live stage stopped meanwhile as the panel's export does): the benchmark's
   * BENCH_UI=0, to tell the exporter's cost from the page's repaints.
   */
  exportWithoutUi(take: Take, options: Omit<ExportOptions, 'onProgress' | 'signal'>): Promise<Omit<ExportResult, 'blob'> & { bytes: number }>;
  /** Stops the live stage until the next export or bare encoder run restarts it (the benchmark starts each export on a quiet machine). */
  pauseLive(): void;
  /** The benchmark's yardstick: ms one bare encoder takes for the export's frames (src/export/export.ts). */
  bareEncoder(take: Take, options: Omit<ExportOptions, 'onProgress' | 'signal'>): Promise<BareEncoderResult>;
  /** Export frames `ks` drawn by the CPU rasteriser against the Pixi stage's (src/export/export.ts). */
  rasterAgainstStage(take: Take, options: Omit<ExportOptions, 'onProgress' | 'signal'>, ks: number[]): Promise<FrameComparison>;
  /** Demuxes a file with mediabunny: codec, size and packet (frame) count of its video track. */
  probe(base64: string): Promise<{ codec: string | null; width: number; height: number; frames: number; duration: number }>;
  shareLink(take: Take, embed: boolean): Promise<string>;
  decodeLink(url: string): Take;
}

declare global {
  interface Window {
    __takes?: TakesAutomation;
  }
}

const params = new URLSearchParams(location.search);
const [stageW, stageH] = (params.get('stage') ?? '960x640').split('x').map(Number);

function RenderPage() {
  const [host, setHost] = useState<HTMLDivElement | null>(null);
  const [state, setState] = useState<{ player: Player; loaded: LoadedCharacter; project: string; baseUrl: string } | null>(null);
  const [error, setError] = useState<string | null>(null);
  const [ctl, setCtl] = useState<TakesController | null>(null);
  const [override, setOverride] = useState<{ doc: CharacterDocument; take: Take } | null>(null);

  useEffect(() => {
    if (!host) return;
    let stage: Stage | null = null;
    let player: Player | null = null;
    let cancelled = false;
    // A trigger's key (swap sets, docs/swaps.md) fires it here too.
    const key = (edge: 'down' | 'up') => (e: KeyboardEvent) => {
      const t = player?.swaps.forKey(e.key);
      if (t && player) {
        e.preventDefault();
        player.trigger(t.id, edge);
      }
    };
    const onDown = key('down'), onUp = key('up');
    window.addEventListener('keydown', onDown);
    window.addEventListener('keyup', onUp);
    (async () => {
      const example = params.get('example');
      const characterUrl = params.get('character') ?? (example ? `examples/${example}/character.json` : 'examples/airplane/character.json');
      const docUrl = new URL(characterUrl, document.baseURI).href;
      const doc = override?.doc ?? (await fetchDocument(docUrl));
      const baseUrl = new URL('.', docUrl).href;
      const loaded = await loadCharacter(doc, baseUrl);
      if (cancelled) return;
      stage = await Stage.create(host, { preserveDrawingBuffer: true });
      const sim = await startCharacter(loaded.prepared);
      stage.setCharacter(sim, loaded.textures);
      player = new Player(sim, stage);
      installDebugHook(() => ({ stage, player, loaded }));
      player.start();
      const project = override ? `shared:${override.take.character.shape}` : example ?? `doc:${loaded.prepared.doc.name}`;
      setState({ player, loaded, project, baseUrl });
    })().catch((e: Error) => !cancelled && setError(e.message));
    return () => {
      cancelled = true;
      window.removeEventListener('keydown', onDown);
      window.removeEventListener('keyup', onUp);
      player?.destroy();
      stage?.destroy();
    };
  }, [host, override]);

  useEffect(() => {
    const api: TakesAutomation = {
      ready: () => !!state && !!ctl,
      error: () => error,
      doc: () => state?.loaded.prepared.doc ?? null,
      controller: () => ctl,
      held: () => state?.player.sim.heldControls() ?? [],
      record: (pass) => ctl?.startRecording({ name: 'Performed take', ...(pass ? { pass } : {}) }),
      stop: async () => (await ctl?.stopRecording())?.take ?? null,
      takeFromScript: (script, frames) => takeFromScript(state!.loaded.prepared.doc, parsePerformance(script, state!.loaded.prepared.doc), frames),
      replayHashes: (take) => replayHashes(state!.loaded.prepared, parseTake(take)),
      trace: async (take) => {
        const r = await TakeReplay.create(state!.loaded.prepared, parseTake(take));
        const frames = [];
        while (r.next()) frames.push(captureFrame(r.sim));
        r.destroy();
        return { fps: take.fps, frames };
      },
      resimulate: (take, changes) => resimulate(take, changes),
      export: async (take, options) => {
        const r = await ctl!.export(parseTake(take), options);
        if (!r) throw new Error(ctl!.state.message?.text ?? 'export failed');
        const bytes = new Uint8Array(await r.blob.arrayBuffer());
        const { blob: _blob, ...meta } = r;
        return { ...meta, base64: encodeBase64(bytes), bytes: bytes.length };
      },
      exportWithoutUi: async (take, options) => {
        state!.player.stop();
        try {
          const { blob, ...meta } = await exportTake(state!.loaded.prepared, state!.loaded.textures, parseTake(take), options);
          return { ...meta, bytes: blob.size };
        } finally {
          state!.player.start();
        }
      },
      pauseLive: () => state!.player.stop(),
      bareEncoder: async (take, options) => {
        // As during an export (TakesController.export), the live stage does not draw meanwhile.
        state!.player.stop();
        try {
          return await bareEncoderMs(state!.loaded.prepared, state!.loaded.textures, parseTake(take), options);
        } finally {
          state!.player.start();
        }
      },
      rasterAgainstStage: (take, options, ks) => rasterAgainstStage(state!.loaded.prepared, state!.loaded.textures, parseTake(take), options, ks),
      probe: async (b64) => {
        const input = new Input({ source: new BufferSource(decodeBase64(b64)), formats: ALL_FORMATS });
        const track = await input.getPrimaryVideoTrack();
        if (!track) throw new Error('no video track');
        const stats = await track.computePacketStats();
        return { codec: track.codec, width: track.displayWidth, height: track.displayHeight, frames: stats.packetCount, duration: await input.computeDuration() };
      },
      shareLink: async (take, embed) => {
        const s = encodeShare(take, embed ? await embedImages(state!.loaded.prepared.doc, state!.baseUrl) : undefined);
        return shareUrl(location.href, s.fragment);
      },
      decodeLink: (url) => decodeShare(url),
    };
    window.__takes = api;
  }, [state, ctl, error]);

  return (
    <div className="render-page">
      <div className="render-stage" ref={setHost} style={{ width: stageW, height: stageH }} data-testid="stage" />
      <aside className="render-side">
        <TakesPanel
          player={state?.player ?? null}
          prepared={state?.loaded.prepared ?? null}
          textures={state?.loaded.textures ?? null}
          project={state?.project ?? null}
          baseUrl={state?.baseUrl}
          onController={setCtl}
          onOpenCharacter={(doc, take) => setOverride({ doc, take })}
        />
      </aside>
      {error && (
        <div className="render-error" role="alert">
          {error}
        </div>
      )}
    </div>
  );
}

createRoot(document.getElementById('root')!).render(<RenderPage />);
