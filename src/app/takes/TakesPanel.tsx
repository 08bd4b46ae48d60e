/**
 * The takes panel: Record in perform mode, the project's takes (play, rename, trim, delete),
 * frame-exact export with progress and cancel, and sharing (file, link, Web Share). Opening a
 * take (file picker, drop, or a #take= link) validates everything first and says what is wrong.
 */
import { useEffect, useMemo, useRef, useState, useSyncExternalStore, type DragEvent } from 'react';
import type { Texture } from 'pixi.js';
import type { Player } from '../player';
import type { PreparedCharacter } from '../../core/sim/prepare';
import type { CharacterDocument } from '../../core/format/types';
import { parseTakeJson } from '../../core/take/validate';
import { takeDuration, type Take } from '../../core/take/types';
import { activePasses, passesOf } from '../../core/take/passes';
import { ValidationError } from '../../core/format/check';
import { decodeShare, embedImages, encodeShare, shareFragment, shareUrl, EMBED_BUDGET_CHARS, MAX_LINK_CHARS } from '../../io/share';
import type { StoredTake } from '../../host/takes';
import type { ExportFormat, ExportResult } from '../../export/export';
import type { Background } from '../../export/offscreen';
import { TakesController, type TakesHost } from './controller';

export interface TakesPanelProps {
  player?: Player | null;
  prepared?: PreparedCharacter | null;
  textures?: Map<string, Texture> | null;
  /** Project key (project id, example name or document hash). */
  project?: string | null;
  baseUrl?: string;
  readImage?: (ref: string) => Promise<Uint8Array | null>;
  /** Asked to open the character a take carries (a shared take on another character). */
  onOpenCharacter?: (doc: CharacterDocument, take: Take) => void;
  /** Whether the panel opens a #take= link in the page's address itself (the editor does it before opening a project). */
  openLinks?: boolean;
  /** Receives the controller (automation, tests). */
  onController?: (c: TakesController) => void;
}

const SIZES: [string, number, number][] = [
  ['640×480', 640, 480],
  ['1280×720', 1280, 720],
  ['1920×1080', 1920, 1080],
  ['480×480', 480, 480],
];

const safeName = (name: string) => name.replace(/[^\w.-]+/g, '_') || 'take';

/** Starts a download of `blob` as `name`. */
function downloadBlob(blob: Blob, name: string): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

export function TakesPanel(props: TakesPanelProps) {
  const hostRef = useRef<TakesHost>({ player: null, prepared: null, textures: null, project: null, baseUrl: document.baseURI });
  hostRef.current = {
    player: props.player ?? null,
    prepared: props.prepared ?? null,
    textures: props.textures ?? null,
    project: props.project ?? null,
    baseUrl: props.baseUrl ?? document.baseURI,
    readImage: props.readImage,
  };
  const ctl = useMemo(() => new TakesController(() => hostRef.current), []);
  const state = useSyncExternalStore(
    (fn) => ctl.subscribe(fn),
    () => ctl.state,
  );
  const [format, setFormat] = useState<ExportFormat>('webm');
  const [size, setSize] = useState('640×480');
  const [fps, setFps] = useState(24);
  const [bgKind, setBgKind] = useState<Background['kind']>('document');
  const [bgColour, setBgColour] = useState('#ffffff');
  const [download, setDownload] = useState<{ url: string; name: string; result: ExportResult } | null>(null);
  const [link, setLink] = useState<string | null>(null);
  /** The take whose character did not fit in its link (the panel offers the file instead). */
  const [tooBig, setTooBig] = useState<StoredTake | null>(null);
  const fileInput = useRef<HTMLInputElement>(null);

  useEffect(() => {
    props.onController?.(ctl);
    return () => ctl.destroy();
  }, [ctl]);

  useEffect(() => {
    void ctl.refresh();
  }, [ctl, props.project]);

  // A take in the page's link (#take=…), once a character is loaded.
  const opened = useRef(false);
  useEffect(() => {
    if (opened.current || !props.prepared || !props.project || props.openLinks === false) return;
    const frag = shareFragment(location.hash);
    if (frag === null) return;
    opened.current = true;
    try {
      void receive(decodeShare(frag), 'link');
    } catch (e) {
      ctl.say('error', `Could not open the shared take: ${(e as Error).message}`);
    }
  }, [props.prepared, props.project]);

  const receive = async (take: Take, from: string) => {
    const doc = props.prepared?.doc;
    if (doc && ctl.checkCharacter(take, doc)) {
      if (take.document && props.onOpenCharacter) return props.onOpenCharacter(take.document, take);
      return ctl.say('error', ctl.checkCharacter(take, doc)!);
    }
    await ctl.add(take);
    ctl.say('info', `Opened "${take.name}" from ${from}: ${take.frames.length} frames`);
  };

  const openFile = async (file: File) => {
    if (file.size > 64 * 1024 * 1024) return ctl.say('error', `${file.name} is ${(file.size / 1048576).toFixed(0)} MB; take files up to 64 MB are read`);
    try {
      await receive(parseTakeJson(await file.text()), file.name);
    } catch (e) {
      const msg = e instanceof ValidationError ? e.message : (e as Error).message;
      ctl.say('error', `Could not open ${file.name}: ${msg}`);
    }
  };

  const onDrop = (e: DragEvent) => {
    const f = e.dataTransfer.files[0];
    if (!f) return;
    e.preventDefault();
    void openFile(f);
  };

  const doExport = async (t: StoredTake) => {
    const [, w, h] = SIZES.find((s) => s[0] === size) ?? SIZES[0];
    const background: Background = bgKind === 'colour' ? { kind: 'colour', colour: bgColour } : { kind: bgKind } as Background;
    const r = await ctl.export(t.take, { format, width: w, height: h, fps, background });
    if (!r) return;
    if (download) URL.revokeObjectURL(download.url);
    const name = `${safeName(t.take.name)}.${format}`;
    setDownload({ url: URL.createObjectURL(r.blob), name, result: r });
    // The file downloads as soon as it is ready; the link stays for another copy.
    downloadBlob(r.blob, name);
  };

  /** Web Share with the file itself, where the browser can share files (phones). */
  const shareVideo = async () => {
    if (!download) return;
    const file = new File([download.result.blob], download.name, { type: download.result.blob.type });
    try {
      await navigator.share({ files: [file], title: download.name });
    } catch (e) {
      if ((e as Error).name !== 'AbortError') ctl.say('error', `Share failed: ${(e as Error).message}`);
    }
  };
  const canShareFiles = (): boolean => {
    if (!download || typeof navigator.canShare !== 'function') return false;
    try {
      return navigator.canShare({ files: [new File([download.result.blob], download.name, { type: download.result.blob.type })] });
    } catch {
      return false;
    }
  };

  /** The take with the open character embedded (images inlined), when it is the take's character. */
  const withCharacter = async (take: Take): Promise<{ take: Take; document?: CharacterDocument }> => {
    const doc = props.prepared?.doc;
    if (take.document || !doc || ctl.checkCharacter(take, doc)) return { take, document: take.document };
    const document = await embedImages(doc, hostRef.current.baseUrl, props.readImage).catch(() => undefined);
    return { take: document ? { ...take, document } : take, document };
  };

  const makeLink = async (t: StoredTake): Promise<string | null> => {
    try {
      const { document } = await withCharacter(t.take);
      const s = encodeShare(t.take, document);
      const url = shareUrl(location.href, s.fragment);
      setLink(url);
      setTooBig(document && !s.embedded ? t : null);
      return url;
    } catch (e) {
      ctl.say('error', `No link: ${(e as Error).message}`);
      setTooBig(t);
      return null;
    }
  };

  const copyLink = async (t: StoredTake) => {
    const url = await makeLink(t);
    if (!url) return;
    let copied = true;
    try {
      await navigator.clipboard.writeText(url);
    } catch {
      copied = false;
    }
    const where = copied ? `Link copied (${url.length.toLocaleString('en')} characters)` : 'Copy the link from the box below';
    ctl.say('info', where);
  };

  const webShare = async (t: StoredTake) => {
    const url = await makeLink(t);
    if (!url) return;
    try {
      await navigator.share({ title: t.take.name, url });
    } catch (e) {
      if ((e as Error).name !== 'AbortError') ctl.say('error', `Share failed: ${(e as Error).message}`);
    }
  };

  /** The .take.json file, with the character (and its artwork) inside, so it opens anywhere. */
  const saveFile = async (t: StoredTake) => {
    const { take } = await withCharacter(t.take);
    downloadBlob(new Blob([JSON.stringify(take)], { type: 'application/json' }), `${safeName(t.take.name)}.take.json`);
  };

  const canRecord = !!props.player && !!props.project;
  const canShare = typeof navigator !== 'undefined' && typeof navigator.share === 'function';

  return (
    <section className="takes" aria-label="Takes" onDragOver={(e) => e.preventDefault()} onDrop={onDrop} data-testid="takes-panel">
      <h2>Takes</h2>
      <div className="takes-record">
        {state.recording ? (
          <button type="button" onClick={() => void ctl.stopRecording()} aria-label="Stop recording">
            ■ Stop
          </button>
        ) : (
          <button type="button" onClick={() => ctl.startRecording()} disabled={!canRecord || !!state.exporting} aria-label="Record" title="Record a take: perform, then stop">
            ● Record
          </button>
        )}
        <span role="status" aria-label="Recording status">
          {state.recording ? `Recording${state.pass ? ` ${state.pass.replacing === null ? 'a new pass' : `pass ${state.pass.replacing + 1} again`} over the other passes` : ''}… ${state.recordedFrames} frames` : ''}
        </span>
        <button type="button" onClick={() => void ctl.undo().catch(() => {})} disabled={!state.undo || state.recording} aria-label="Revert pass edit" title={state.undo ? `Undo the last pass edit: ${state.undo}` : 'No pass edit to undo'}>
          ↶ Revert
        </button>
        <button type="button" onClick={() => void ctl.undo(true).catch(() => {})} disabled={!state.redo || state.recording} aria-label="Reapply pass edit" title={state.redo ? `Redo: ${state.redo}` : 'No pass edit to redo'}>
          ↷ Reapply
        </button>
      </div>

      <fieldset className="takes-export">
        <legend>Export video: settings for ▶ Export video on each take</legend>
        <label>
          Format{' '}
          <select aria-label="Export format" value={format} onChange={(e) => setFormat(e.target.value as ExportFormat)}>
            <option value="webm">WebM (VP9)</option>
            <option value="mp4">MP4 (H.264)</option>
            <option value="gif">GIF</option>
          </select>
        </label>
        <label>
          Size{' '}
          <select aria-label="Export size" value={size} onChange={(e) => setSize(e.target.value)}>
            {SIZES.map(([n]) => (
              <option key={n} value={n}>
                {n}
              </option>
            ))}
          </select>
        </label>
        <label>
          FPS <input aria-label="Export FPS" type="number" min={1} max={120} value={fps} onChange={(e) => setFps(Math.max(1, Math.min(120, Number(e.target.value) || 24)))} />
        </label>
        <label>
          Background{' '}
          <select aria-label="Export background" value={bgKind} onChange={(e) => setBgKind(e.target.value as Background['kind'])}>
            <option value="document">Character's</option>
            <option value="colour">Colour</option>
            <option value="transparent" disabled={format === 'mp4'}>
              Transparent
            </option>
          </select>
        </label>
        {bgKind === 'colour' && <input aria-label="Export background colour" type="color" value={bgColour} onChange={(e) => setBgColour(e.target.value)} />}
        {state.exporting && (
          <div className="takes-progress">
            <progress aria-label="Export progress" max={state.exporting.total} value={state.exporting.done} />
            <span>
              {state.exporting.done}/{state.exporting.total}
              {state.exporting.eta !== undefined && ` · ${Math.ceil(state.exporting.eta)} s left`}
              {' · stage paused'}
            </span>
            <button type="button" onClick={() => ctl.cancelExport()} aria-label="Cancel export">
              Cancel
            </button>
          </div>
        )}
        {download && (
          <a href={download.url} download={download.name} aria-label="Download export" data-frames={download.result.frames} data-codec={download.result.codec}>
            Download {download.name} again ({(download.result.blob.size / 1024).toFixed(0)} KB, {download.result.frames} frames)
          </a>
        )}
        {download && canShareFiles() && (
          <button type="button" onClick={() => void shareVideo()} aria-label="Share video">
            Share video…
          </button>
        )}
      </fieldset>

      <ul className="takes-list" aria-label="Takes list">
        {state.takes.map((t) => (
          <TakeRow
            key={t.id}
            t={t}
            playing={state.playing === t.id}
            playFrame={state.playFrame}
            busy={!!state.exporting || state.recording}
            canShare={canShare}
            onPlay={() => (state.playing === t.id ? ctl.stopPlayback() : void ctl.play(t.take, t.id))}
            onRename={(name) => void ctl.rename(t.id, name).catch(() => {})}
            onTrim={(trim) => void ctl.trim(t.id, trim).catch(() => {})}
            onDelete={() => void ctl.remove(t.id).catch(() => {})}
            onExport={() => void doExport(t)}
            onCopyLink={() => void copyLink(t)}
            onShare={() => void webShare(t)}
            onSave={() => void saveFile(t)}
            canRecord={canRecord && !state.recording && !state.exporting}
            onRecordPass={(replacing) => ctl.startRecording({ pass: { take: t.id, ...(replacing !== undefined ? { replacing } : {}) } })}
            onMutePass={(i, v) => void ctl.mutePass(t.id, i, v).catch(() => {})}
            onSoloPass={(i, v) => void ctl.soloPass(t.id, i, v).catch(() => {})}
            onDeletePass={(i) => void ctl.deletePass(t.id, i).catch(() => {})}
          />
        ))}
        {state.takes.length === 0 && <li className="takes-empty">No takes yet{canRecord ? ': press Record and perform' : ''}.</li>}
      </ul>


      <div className="takes-open">
        <button type="button" onClick={() => fileInput.current?.click()} aria-label="Open take file">
          Open take…
        </button>
        <input ref={fileInput} type="file" accept=".json,.take.json,application/json" hidden aria-label="Take file" onChange={(e) => e.target.files?.[0] && void openFile(e.target.files[0])} />
        <span className="hint">or drop a .take.json here · links hold up to {(MAX_LINK_CHARS / 1e6).toFixed(1)} M characters</span>
      </div>
      {link && <input className="takes-link" aria-label="Share link" readOnly value={link} onFocus={(e) => e.target.select()} />}
      {tooBig && (
        <div className="takes-toobig" role="status" aria-label="Link size">
          <p>
            The character's artwork is too large for a link (links carry the character up to {EMBED_BUDGET_CHARS.toLocaleString('en')} characters{link ? '' : ` and the take up to ${MAX_LINK_CHARS.toLocaleString('en')}`}).{' '}
            {link ? 'This link holds only the take: it opens only where the character already is.' : ''} To share everything, send the take file: it carries the character.
          </p>
          <button type="button" onClick={() => void saveFile(tooBig)} aria-label="Save take file with its character">
            Save {tooBig.take.name}.take.json
          </button>
        </div>
      )}
      {state.message && (
        <p className={`takes-message ${state.message.kind}`} role={state.message.kind === 'error' ? 'alert' : 'status'} aria-label="Takes message">
          {state.message.text}
        </p>
      )}
    </section>
  );
}

interface RowProps {
  t: StoredTake;
  playing: boolean;
  playFrame: number;
  busy: boolean;
  canShare: boolean;
  onPlay: () => void;
  onRename: (name: string) => void;
  onTrim: (trim: { start?: number; end?: number }) => void;
  onDelete: () => void;
  onExport: () => void;
  onCopyLink: () => void;
  onShare: () => void;
  onSave: () => void;
  canRecord: boolean;
  /** Records a new pass (or pass `replacing` again) while the take's other passes play back. */
  onRecordPass: (replacing?: number) => void;
  onMutePass: (i: number, muted: boolean) => void;
  onSoloPass: (i: number, solo: boolean) => void;
  onDeletePass: (i: number) => void;
}

function TakeRow({ t, playing, playFrame, busy, canShare, canRecord, ...on }: RowProps) {
  const take = t.take;
  const passes = passesOf(take);
  const active = activePasses(passes);
  const [name, setName] = useState(take.name);
  useEffect(() => setName(take.name), [take.name]);
  const videoUrl = useMemo(() => (t.video ? URL.createObjectURL(t.video) : null), [t.video]);
  useEffect(() => () => void (videoUrl && URL.revokeObjectURL(videoUrl)), [videoUrl]);
  return (
    <li className="take" data-take-id={t.id} aria-label={`Take ${take.name}`}>
      <input aria-label="Take name" value={name} onChange={(e) => setName(e.target.value)} onBlur={() => name !== take.name && on.onRename(name)} onKeyDown={(e) => e.key === 'Enter' && (e.target as HTMLInputElement).blur()} />
      <span className="meta">
        {take.frames.length} frames · {takeDuration(take).toFixed(2)} s shown{playing ? ` · frame ${playFrame}` : ''}
      </span>
      <div className="take-actions">
        <button type="button" onClick={on.onPlay} aria-label={playing ? 'Stop playing' : 'Play take'} disabled={busy}>
          {playing ? '■' : '▶'}
        </button>
        <label>
          from <input aria-label="Trim start" type="number" min={0} max={take.frames.length - 1} defaultValue={take.trim[0]} key={`s${take.trim[0]}`} onBlur={(e) => Number(e.target.value) !== take.trim[0] && on.onTrim({ start: Number(e.target.value) })} />
        </label>
        <label>
          to <input aria-label="Trim end" type="number" min={1} max={take.frames.length} defaultValue={take.trim[1]} key={`e${take.trim[1]}`} onBlur={(e) => Number(e.target.value) !== take.trim[1] && on.onTrim({ end: Number(e.target.value) })} />
        </label>
        <button type="button" onClick={on.onExport} disabled={busy} aria-label="Export video" title="Render this take frame by frame to a video or GIF file, with the settings above; it downloads when ready">
          Export video…
        </button>
        <button type="button" onClick={on.onCopyLink} aria-label="Copy link">
          Copy link
        </button>
        {canShare && (
          <button type="button" onClick={on.onShare} aria-label="Share take">
            Share
          </button>
        )}
        <button type="button" onClick={on.onSave} aria-label="Save take file" title="Download the take as a .take.json file with its character inside (opens in any copy of this app)">
          Save .take.json
        </button>
        {videoUrl && (
          <a href={videoUrl} download={`${take.name.replace(/[^\w.-]+/g, '_')}.live.webm`} aria-label="Live recording">
            Live video
          </a>
        )}
        <button type="button" onClick={on.onDelete} aria-label="Delete take" disabled={playing}>
          Delete
        </button>
      </div>
      <ol className="take-passes" aria-label="Passes">
        {passes.map((p, i) => (
          <li key={i} aria-label={`Pass ${i + 1}`} data-active={active[i]} className={active[i] ? '' : 'inactive'}>
            <span className="pass-name">{p.name}</span> <span className="meta">{p.controls.join(', ') || 'nothing held'} · {p.frames.length} frames</span>
            <button type="button" aria-label="Mute pass" aria-pressed={!!p.muted} onClick={() => on.onMutePass(i, !p.muted)} disabled={busy} title="Leave this pass out of the take">
              M
            </button>
            <button type="button" aria-label="Solo pass" aria-pressed={!!p.solo} onClick={() => on.onSoloPass(i, !p.solo)} disabled={busy} title="Only soloed passes play">
              S
            </button>
            <button type="button" aria-label="Re-record pass" onClick={() => on.onRecordPass(i)} disabled={!canRecord || busy} title="Record this pass again while the other passes play back">
              ● again
            </button>
            <button type="button" aria-label="Delete pass" onClick={() => on.onDeletePass(i)} disabled={busy || passes.length === 1} title={passes.length === 1 ? 'A take keeps at least one pass' : 'Delete this pass'}>
              ✕
            </button>
          </li>
        ))}
      </ol>
      <button type="button" className="take-record-pass" aria-label="Record pass" onClick={() => on.onRecordPass()} disabled={!canRecord || busy} title="Record another pass on other handles while this take plays back; the passes combine into this take">
        ● Record pass
      </button>
    </li>
  );
}

export default TakesPanel;
