/**
 * The editor: projects, layers, rigging with clicks, parameters, forces and emitters, and a
 * perform mode with a large live preview (paper, SYSTEM UI: a rigging interface with mode
 * buttons per rig type, and an animation interface with the live preview and the parameter panel).
 */
import { useEffect, useRef, useState, useSyncExternalStore } from 'react';
import type { TakesController } from './takes/controller';
import { Stage, type OverlayFlags } from '../render/stage';
import { Session } from './session';
import { isRigTool } from '../editor/tools';
import { dispatchKey, editorActions, toolKey, type ActionHandler } from '../editor/keymap';
import { bindStageTools } from './stageInput';
import { useEditor, type Tool } from '../editor/store';
import { editorWarnings } from '../editor/warnings';
import * as C from '../editor/commands';
import { EDIT } from '../editor/changes';
import { createProject, exportCharacter, flushSaves, getImage, importCharacter, loadProject, projectFromUrl, saveProject, listProjects } from '../host/projects';
import { characterFromPngs, ArtworkError } from '../io/images';
import { characterFromPsd, isPsd } from '../io/psd';
import { installDebugHook } from './debug';
import { createRuntime, useView, type AppRuntime, type ExampleEntry } from './runtime';
import { LayersPanel } from './ui/LayersPanel';
import { SwapSetPanel, TriggerButtons, triggerKey } from './ui/TriggersPanel';
import { RigPanel } from './ui/RigPanel';
import { ForcesPanel } from './ui/ForcesPanel';
import { HelpDialog, ProjectsDialog } from './ui/ProjectsDialog';
import { GalleryDialog } from './ui/GalleryDialog';
import { TakesPanel } from './takes/TakesPanel';
import { openSharedTake } from './sharedTake';
import { confirmLargeArtwork } from './largeArtwork';
import { ChoiceDialog, dismissQuestion } from './ui/ChoiceDialog';
import { addTake } from '../host/takes';
import type { Take } from '../core/take/types';
import type { CharacterDocument } from '../core/format/types';
import { LiveSender } from '../live/sender';
import { LiveButton } from '../live/LiveButton';
import { registerServiceWorker } from '../offline/register';
import { UpdateNotice } from '../offline/UpdateNotice';
import { FacePanel, faceHud } from '../face/FacePanel';

const EXAMPLES_URL = new URL('examples/', document.baseURI).href;
const LAST_PROJECT = 'secondary-motion:last-project';

const TOOLS: { tool: Tool; label: string; title: string }[] = [
  { tool: 'select', label: 'Select', title: 'Select and drag handles; drag a box to select several' },
  { tool: 'control', label: 'Control', title: 'Click the artwork to add a control handle (what you drag when performing)' },
  { tool: 'hinge', label: 'Hinge', title: 'Click where a child layer pivots on its parent' },
  { tool: 'weld', label: 'Weld', title: 'Click where a child layer is fixed to its parent (keeps its orientation)' },
  { tool: 'follow', label: 'Follow', title: 'Follow rig: shift-click the origin, then click along the part from the origin outwards' },
  { tool: 'rest-lattice', label: 'Rest lattice', title: 'Rest pose rig (lattice): shift-click the origin, click handles over the part (or auto-fill)' },
  { tool: 'rest-rope', label: 'Rest rope', title: 'Rest pose rig (rope): shift-click the origin, click along the part in order' },
  { tool: 'collision-open', label: 'Collision open', title: 'Collision rig (open): click along the edge in order' },
  { tool: 'collision-closed', label: 'Collision closed', title: 'Collision rig (closed): click around the outline in order' },
  { tool: 'wind', label: 'Wind', title: 'Drag the direction the wind blows; longer is stronger' },
  { tool: 'gravity', label: 'Gravity', title: 'Drag the direction of gravity (a click sets normal gravity, down)' },
  { tool: 'emitter', label: 'Emitter', title: 'Drag the line particles spawn along' },
];

const OVERLAYS: { key: keyof OverlayFlags; label: string }[] = [
  { key: 'handles', label: 'handles' },
  { key: 'springs', label: 'springs' },
  { key: 'references', label: 'references' },
  { key: 'collision', label: 'collision' },
  { key: 'particles', label: 'particles' },
  { key: 'mesh', label: 'mesh' },
];

const readImage = (ref: string) => getImage(ref).catch(() => null);

function setUrl(projectId: string) {
  const preserve = new URLSearchParams(location.search).has('preserve');
  history.replaceState(null, '', `?project=${encodeURIComponent(projectId)}${preserve ? '&preserve' : ''}`);
}

async function openProject(runtime: AppRuntime, id: string): Promise<void> {
  const rec = await loadProject(id);
  if (!rec) throw new Error('That project is not in this browser any more');
  await flushSaves();
  runtime.session?.reset();
  useEditor.getState().open(id, rec.doc);
  localStorage.setItem(LAST_PROJECT, id);
  setUrl(id);
}

/** An example as a project: the copy made before (the newest one), unless `fresh` asks for a new copy. */
async function openExample(runtime: AppRuntime, name: string, fresh = true): Promise<void> {
  useView.getState().set({ notes: [] });
  if (!fresh) {
    const copy = (await listProjects()).find((p) => p.source === name);
    if (copy) {
      await openProject(runtime, copy.id);
      useEditor.getState().say(`Opened your copy "${copy.name}" (your edits and takes are kept); tick "Open a fresh copy" in the Gallery for a new one`);
      return;
    }
  }
  useEditor.getState().say(`Opening the ${name} example as a new project…`);
  const id = await projectFromUrl(new URL(`${name}/character.json`, EXAMPLES_URL).href, name);
  await openProject(runtime, id);
}

/** Artwork or character files: PNG layers, a PSD, or an exported character (.json / .zip). Nothing changes if any file is unusable. */
export async function openFiles(runtime: AppRuntime, files: File[]): Promise<void> {
  const s = useEditor.getState();
  try {
    const read = await Promise.all(files.map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })));
    const psds = read.filter((f) => /\.psd$/i.test(f.name) || isPsd(f.bytes));
    const chars = read.filter((f) => /\.(json|zip)$/i.test(f.name));
    let art;
    if (psds.length) {
      if (read.length > 1) throw new ArtworkError('open one PSD at a time (its layers become the character)');
      art = characterFromPsd(psds[0].bytes, psds[0].name);
    } else if (chars.length) {
      if (read.length > 1) throw new ArtworkError('open one character file at a time');
      const c = importCharacter(chars[0].bytes, chars[0].name);
      art = { doc: c.doc, images: c.images, notes: [] as string[] };
    } else art = characterFromPngs(read, read.length === 1 ? read[0].name.replace(/\.png$/i, '') : 'New character');
    const label = files.length === 1 ? files[0].name : `${files.length} files`;
    const chosen = await confirmLargeArtwork(art, label);
    if (!chosen) return s.say(`Did not open ${label}: nothing changed`);
    art = chosen;
    const id = await createProject(art.doc, art.images);
    await openProject(runtime, id);
    useView.getState().set({ notes: art.notes });
    s.say(`Opened ${files.length === 1 ? files[0].name : `${files.length} files`} as a new project: ${art.doc.layers.length} layer${art.doc.layers.length > 1 ? 's' : ''}${art.notes.length ? ` (${art.notes.length} notes)` : ''}`);
  } catch (e) {
    s.say(`Could not open ${files.map((f) => f.name).join(', ')}: ${(e as Error).message}`, 'error');
  }
}

async function exportFile(): Promise<void> {
  const doc = useEditor.getState().doc;
  if (!doc) return;
  try {
    const text = await exportCharacter(doc);
    const url = URL.createObjectURL(new Blob([text], { type: 'application/json' }));
    const a = document.createElement('a');
    a.href = url;
    a.download = `${doc.name.replace(/[^\w.-]+/g, '_') || 'character'}.character.json`;
    a.click();
    setTimeout(() => URL.revokeObjectURL(url), 10_000);
  } catch (e) {
    useEditor.getState().say(`Export failed: ${(e as Error).message}`, 'error');
  }
}

/** A `#take=…` link (or anything else after `#`): opens the take as a project, or says why not; the hash is then dropped. */
async function openLink(runtime: AppRuntime, atStart: boolean): Promise<boolean> {
  const s = useEditor.getState();
  const result = await openSharedTake(location.hash, s.projectId);
  if (result.kind === 'none') return false;
  if (result.kind === 'project') {
    await openProject(runtime, result.id);
    useEditor.getState().say(result.message);
    return true;
  }
  if (!atStart && s.projectId) setUrl(s.projectId);
  // At start the message waits until a project is open (opening one says other things).
  if (atStart) pendingLinkError = result.message;
  else useEditor.getState().say(result.message, 'error');
  return false;
}
let pendingLinkError: string | null = null;

/** A take file or link for another character, carrying its character: a new project named after the take, with the take in it. */
async function openTakeCharacter(runtime: AppRuntime, doc: CharacterDocument, take: Take): Promise<void> {
  const id = await createProject({ ...doc, name: `${doc.name}: ${take.name}` }, new Map());
  await addTake(id, take);
  await openProject(runtime, id);
  useEditor.getState().say(`Opened "${take.name}" with its character as a new project "${doc.name}: ${take.name}"`);
}

function toggleOverlay(runtime: AppRuntime, k: keyof OverlayFlags) {
  const v = useView.getState();
  const overlays = { ...v.overlays, [k]: !v.overlays[k] };
  v.set({ overlays });
  if (runtime.stage) runtime.stage.overlays = overlays;
}

function setMode(mode: 'rig' | 'perform') {
  useEditor.getState().setMode(mode);
}

function togglePause(runtime: AppRuntime) {
  const p = runtime.session?.player;
  if (!p) return;
  p.paused = !p.paused;
  useView.getState().set({ paused: p.paused });
}

function resetToRest(runtime: AppRuntime) {
  runtime.session?.player?.reset();
}

function stepFrame(runtime: AppRuntime) {
  const p = runtime.session?.player;
  if (!p) return;
  if (!p.paused) togglePause(runtime);
  p.stepFrame();
}

/** The app's side of the keymap (src/editor/keymap.ts): the player, the view and the dialogs. */
function appActions(runtime: AppRuntime): Record<string, ActionHandler> {
  return {
    'dismiss-question': () => dismissQuestion(),
    'close-dialogs': () => {
      const v = useView.getState();
      if (!(v.help || v.projects || v.gallery)) return false;
      // Escape closes every dialog, wherever the focus is.
      v.set({ help: false, projects: false, gallery: false });
    },
    help: () => useView.getState().set({ help: !useView.getState().help }),
    pause: () => togglePause(runtime),
    step: () => stepFrame(runtime),
    rest: () => resetToRest(runtime),
    hud: () => useView.getState().set({ hud: !useView.getState().hud }),
    ...Object.fromEntries(OVERLAYS.map((o, i) => [`overlay:${i}`, () => toggleOverlay(runtime, o.key)])),
  };
}

function onKey(e: KeyboardEvent, keyActions: Record<string, ActionHandler>, runtime: AppRuntime) {
  const t = e.target as HTMLElement | null;
  const typing = !!t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT' || t.isContentEditable) && (t as HTMLInputElement).type !== 'range' && (t as HTMLInputElement).type !== 'checkbox';
  // Perform mode: a trigger's key (no modifiers) fires it before the editor's one-letter shortcuts.
  if (!typing && !e.ctrlKey && !e.metaKey && !e.altKey && useEditor.getState().mode === 'perform' && triggerKey(runtime.session?.player, e, 'down')) return;
  const ran = dispatchKey({ key: e.key, shift: e.shiftKey, ctrl: e.ctrlKey, meta: e.metaKey, alt: e.altKey, typing }, keyActions);
  if (ran?.preventDefault) e.preventDefault();
}

/** Phones (either orientation) and tablets in portrait: the panels fold into a sheet beside or below the stage. */
const COMPACT_QUERY = '(max-width: 900px), (max-height: 560px)';
function useMedia(query: string): boolean {
  const [m, setM] = useState(() => window.matchMedia(query).matches);
  useEffect(() => {
    const mq = window.matchMedia(query);
    const on = () => setM(mq.matches);
    mq.addEventListener('change', on);
    on();
    return () => mq.removeEventListener('change', on);
  }, [query]);
  return m;
}

/** Every control, named, for the header, the overlay bar and the sheet. */
function OverlayToggles({ runtime }: { runtime: AppRuntime }) {
  const view = useView();
  return (
    <div className="overlay-bar" role="group" aria-label="Overlays">
      {OVERLAYS.map((o, i) => (
        <label key={o.key} className="toggle" title={`Toggle (${i + 1})`}>
          <input type="checkbox" checked={!!view.overlays[o.key]} onChange={() => toggleOverlay(runtime, o.key)} aria-label={`Show ${o.label}`} /> {o.label}
        </label>
      ))}
      <label className="toggle" title="Frame timing (U)">
        <input type="checkbox" checked={view.hud} onChange={() => view.set({ hud: !view.hud })} aria-label="Show timing HUD" /> HUD
      </label>
    </div>
  );
}

/** Record and stop from the header (phones: the takes panel is folded away while performing). */
function RecordButton({ ctl }: { ctl: TakesController }) {
  const state = useSyncExternalStore(
    (fn) => ctl.subscribe(fn),
    () => ctl.state,
  );
  return state.recording ? (
    <button type="button" className="record on" onClick={() => void ctl.stopRecording()} aria-label="Stop recording the take" title="Stop recording">
      ■ {state.recordedFrames}
    </button>
  ) : (
    <button type="button" className="record" onClick={() => ctl.startRecording()} disabled={!!state.exporting} aria-label="Record a take" title="Record a take: perform, then stop">
      ● Rec
    </button>
  );
}

export function App() {
  const host = useRef<HTMLDivElement>(null);
  // The app's long-lived objects (stage, session, tools), made by the app, handed to what needs them.
  const [runtime] = useState(createRuntime);
  const doc = useEditor((s) => s.doc);
  const mode = useEditor((s) => s.mode);
  const tool = useEditor((s) => s.tool);
  const message = useEditor((s) => s.message);
  const past = useEditor((s) => s.past);
  const future = useEditor((s) => s.future);
  const view = useView();
  const [hud, setHud] = useState('');
  const [dragOver, setDragOver] = useState(false);
  const compact = useMedia(COMPACT_QUERY);
  const landscape = useMedia('(orientation: landscape)');
  // The sheet starts open for rigging (the panels are the work) and folded for performing (the stage is).
  const [sheet, setSheet] = useState<{ rig: boolean; perform: boolean }>({ rig: true, perform: false });
  const sheetOpen = sheet[mode];
  const [takesCtl, setTakesCtl] = useState<TakesController | null>(null);
  const [facePanel, setFacePanel] = useState(false);
  // Live output and face performance: in the header on wide screens, in the sheet on phones (the header stays one row).
  const performTools = (
    <div className="group perform-tools">
      <LiveButton />
      <button type="button" onClick={() => setFacePanel(!facePanel)} aria-pressed={facePanel} aria-label="Face performance" title="Perform with your face through the webcam (stays on this machine)">
        ☺<span className="wide"> Face</span>
      </button>
    </div>
  );

  // Stage, session, tools, examples and the first project, once.
  useEffect(() => {
    let cancelled = false;
    (async () => {
      const params = new URLSearchParams(location.search);
      const stage = await Stage.create(host.current!, { preserveDrawingBuffer: params.has('preserve') });
      if (cancelled) return stage.destroy();
      stage.overlays = { ...useView.getState().overlays };
      const session = new Session(stage);
      runtime.stage = stage;
      runtime.session = session;
      runtime.tools = bindStageTools(stage, session, useEditor);
      session.onStatus = (st) => useView.getState().set({ session: st });
      session.onRebuilt = (kind) => {
        if (kind === 'character') syncMode(runtime);
      };
      installDebugHook(undefined, runtime);
      const examples = (await (await fetch(new URL('index.json', EXAMPLES_URL))).json()) as ExampleEntry[];
      useView.getState().set({ examples });
      const project = params.get('project');
      const example = params.get('example');
      if (await openLink(runtime, true)) {
        // opened the shared take
      } else if (project && (await loadProject(project))) await openProject(runtime, project);
      else if (example && examples.some((e) => e.name === example)) await openExample(runtime, example);
      else {
        const last = localStorage.getItem(LAST_PROJECT);
        const list = await listProjects();
        const pick = list.find((p) => p.id === last) ?? list[0];
        if (pick) await openProject(runtime, pick.id);
        else await openExample(runtime, examples[0].name);
      }
      if (pendingLinkError) useEditor.getState().say(pendingLinkError, 'error');
      pendingLinkError = null;
    })().catch((e: Error) => useEditor.getState().say(`Could not start: ${e.message}`, 'error'));
    const onResize = () => {
      runtime.stage?.app.resize();
      runtime.stage?.fit();
    };
    // The stage's box changes with the mode and panels, not only with the window.
    const observer = new ResizeObserver(onResize);
    observer.observe(host.current!);
    window.addEventListener('resize', onResize);
    const keyActions = { ...editorActions(useEditor), ...appActions(runtime) };
    const onKeyDown = (e: KeyboardEvent) => onKey(e, keyActions, runtime);
    window.addEventListener('keydown', onKeyDown);
    // A trigger's key let go (in any mode, so nothing stays held); leaving the window lets every trigger go.
    const onKeyUp = (e: KeyboardEvent) => void triggerKey(runtime.session?.player, e, 'up');
    const onBlur = () => runtime.session?.player?.releaseTriggers();
    window.addEventListener('keyup', onKeyUp);
    window.addEventListener('blur', onBlur);
    const onHash = () => void openLink(runtime, false).catch((e: Error) => useEditor.getState().say(`Could not open the link: ${e.message}`, 'error'));
    window.addEventListener('hashchange', onHash);
    const live = new LiveSender(() => runtime.session?.player ?? null, readImage);
    registerServiceWorker().catch((e: Error) => useEditor.getState().say(`Offline use is not available: ${e.message}`, 'error'));
    return () => {
      window.removeEventListener('hashchange', onHash);
      cancelled = true;
      live.destroy();
      observer.disconnect();
      window.removeEventListener('resize', onResize);
      window.removeEventListener('keydown', onKeyDown);
      window.removeEventListener('keyup', onKeyUp);
      window.removeEventListener('blur', onBlur);
      runtime.tools?.unbind();
      runtime.session?.destroy();
      runtime.stage?.destroy();
    };
  }, []);

  // The document drives the running character and is saved on every change.
  useEffect(
    () =>
      useEditor.subscribe((s, prev) => {
        if (s.doc && s.doc !== prev.doc) {
          void runtime.session?.update(s.doc, s.lastEdit);
          if (s.projectId && s.projectId === prev.projectId) {
            useView.getState().set({ saved: 'saving' });
            saveProject(s.projectId, s.doc).then(
              () => useView.getState().set({ saved: 'saved', saveError: null }),
              (e: Error) => useView.getState().set({ saved: 'error', saveError: e.message }),
            );
          }
        }
        if (s.mode !== prev.mode) syncMode(runtime);
        syncOverlay(runtime);
      }),
    [],
  );

  // HUD: frame time split into simulation, deformation and render.
  useEffect(() => {
    if (!view.hud) return;
    const id = setInterval(() => {
      const p = runtime.session?.player;
      if (!p) return;
      const t = p.timing;
      setHud(`frame ${p.sim.frame} · simulation ${t.simulationMs.toFixed(2)} ms · deformation ${t.deformationMs.toFixed(2)} ms · render ${t.renderMs.toFixed(2)} ms · total ${(t.simulationMs + t.deformationMs + t.renderMs).toFixed(2)} ms${faceHud()}`);
    }, 250);
    return () => clearInterval(id);
  }, [view.hud]);

  const warnings = doc ? editorWarnings(doc) : [];
  const projectId = useEditor((s) => s.projectId);

  return (
    <div
      className={`app mode-${mode} ${view.panels ? '' : 'no-panels'} ${compact ? `compact ${landscape ? 'landscape' : 'portrait'} ${sheetOpen ? 'sheet-open' : 'sheet-closed'}` : ''}`}
      onDragOver={(e) => {
        if (e.dataTransfer.types.includes('Files')) {
          e.preventDefault();
          setDragOver(true);
        }
      }}
      onDragLeave={(e) => e.currentTarget === e.target && setDragOver(false)}
      onDrop={(e) => {
        e.preventDefault();
        setDragOver(false);
        const files = [...e.dataTransfer.files];
        if (files.length) void openFiles(runtime, files);
      }}
    >
      <header className="bar">
        <h1>Secondary Motion</h1>
        {compact && (
          <button type="button" className="sheet-toggle" onClick={() => setSheet({ ...sheet, [mode]: !sheetOpen })} aria-expanded={sheetOpen} aria-controls="panels-sheet" aria-label={sheetOpen ? 'Hide panels' : 'Show panels'} title="Layers, rig parameters, forces, takes and overlays">
            {sheetOpen ? '✕ Panels' : '☰ Panels'}
          </button>
        )}
        <button type="button" onClick={() => view.set({ projects: true })} aria-label="Projects" title="Open, duplicate, rename, delete projects; new from an example or artwork">
          Projects
        </button>
        <button type="button" onClick={() => view.set({ gallery: true })} aria-label="Gallery" title="The paper's example scenes, ready to perform">
          Gallery
        </button>
        {doc && (
          <input className="doc-name" aria-label="Character name" value={doc.name} onChange={(e) => useEditor.getState().apply('rename', (d) => C.setName(d, e.target.value), { coalesce: 'name', change: EDIT.none() })} onBlur={() => useEditor.getState().endGesture()} />
        )}
        <span className={`saved ${view.saved}`} role="status" aria-label="Save status" title={view.saveError ?? 'Every edit is saved in this browser'}>
          {view.saved === 'saved' ? 'Saved' : view.saved === 'saving' ? 'Saving…' : 'Not saved!'}
        </span>
        <div className="group">
          <button type="button" onClick={() => useEditor.getState().undo()} disabled={past.length === 0} aria-label="Undo" title={past.length ? `Undo ${past[past.length - 1].label} (Ctrl/⌘ Z)` : 'Nothing to undo'}>
            ↶<span className="wide"> Undo</span>
          </button>
          <button type="button" onClick={() => useEditor.getState().redo()} disabled={future.length === 0} aria-label="Redo" title={future.length ? `Redo ${future[0].label} (Shift Ctrl/⌘ Z)` : 'Nothing to redo'}>
            ↷<span className="wide"> Redo</span>
          </button>
        </div>
        <div className="group modes" role="radiogroup" aria-label="Mode">
          <button type="button" role="radio" aria-checked={mode === 'rig'} onClick={() => setMode('rig')} title="Rig: add handles and rigs at the rest pose (M)">
            Rig
          </button>
          <button type="button" role="radio" aria-checked={mode === 'perform'} onClick={() => setMode('perform')} title="Perform: drag the control handles, live (M)">
            Perform
          </button>
        </div>
        {compact && mode === 'perform' && takesCtl && <RecordButton ctl={takesCtl} />}
        <div className="group transport">
          <button type="button" onClick={() => togglePause(runtime)} aria-label={view.paused ? 'Play' : 'Pause'} title="Pause or play (Space)" disabled={mode === 'rig'}>
            {view.paused ? '▶' : '❚❚'}
            <span className="wide">{view.paused ? ' Play' : ' Pause'}</span>
          </button>
          <button type="button" onClick={() => stepFrame(runtime)} aria-label="Step one frame" title="Step one frame (.)" disabled={mode === 'rig'}>
            ⇥<span className="wide"> Step</span>
          </button>
          <button type="button" onClick={() => resetToRest(runtime)} aria-label="Reset to rest" title="Every handle back to its rest pose (0)">
            ⟲<span className="wide"> Reset</span>
          </button>
        </div>
        <div className="group">
          <button type="button" onClick={() => void exportFile()} aria-label="Save character file" title="Download the character (artwork, rigs, parameters) as one .character.json file with its images embedded; videos are exported from Takes">
            ⤓<span className="wide"> Save character…</span>
          </button>
          {!compact && (
            <button type="button" onClick={() => view.set({ panels: !view.panels })} aria-pressed={!view.panels} aria-label="Large preview" title="Hide the side panels for a large preview">
              ⤢
            </button>
          )}
          <button type="button" onClick={() => view.set({ help: true })} aria-label="Keyboard shortcuts" title="Keyboard shortcuts (?)">
            ?
          </button>
        </div>
        {!compact && performTools}
        <span className="status" role="status" aria-label="Preparation status">
          {view.session.busy && view.session.progress !== null && <progress max={1} value={view.session.progress} aria-label="Preparing meshes and weights" />}
          {view.session.text}
        </span>
      </header>
      {mode === 'rig' && (
        <div className="toolbar" role="toolbar" aria-label="Rigging tools">
          {TOOLS.map((t) => (
            <button key={t.tool} type="button" className={`tool tool-${t.tool}`} aria-pressed={tool === t.tool} onClick={() => useEditor.getState().setTool(t.tool)} title={`${t.title} (${toolKey(t.tool)})`} aria-label={`${t.label} tool`}>
              {t.label}
              <kbd>{toolKey(t.tool)}</kbd>
            </button>
          ))}
        </div>
      )}
      <main className="main">
        {!compact && mode === 'rig' && view.panels && (
          <aside className="panel left" aria-label="Layers">
            <LayersPanel session={runtime.session} />
            <SwapSetPanel />
          </aside>
        )}
        <div className="stage-wrap">
          <div className="stage-area">
            <div className="stage" ref={host} data-testid="stage" />
            {mode === 'perform' && <TriggerButtons player={runtime.session?.player ?? null} />}
            {facePanel && <FacePanel onClose={() => setFacePanel(false)} player={() => runtime.session?.player ?? null} />}
            {view.hud && (
              <div className="hud" aria-label="Frame timing" role="status">
                {hud}
              </div>
            )}
            {mode === 'rig' && isRigTool(tool) && <div className="tool-hint">Shift-click: origin · Click: next response handle{tool === 'follow' || tool === 'rest-rope' ? ' (from the origin outwards)' : ''}</div>}
            {mode === 'perform' && <div className="tool-hint">Drag the red control handles (several fingers at once on touch)</div>}
            <div className="toasts">
              {message && (
                <div className={`message ${message.kind}`} role={message.kind === 'error' ? 'alert' : 'status'} aria-label={message.kind === 'error' ? 'Error' : 'Message'}>
                  <span>{message.text}</span>
                  <button type="button" onClick={() => useEditor.setState({ message: null })} aria-label="Dismiss message">
                    ✕
                  </button>
                </div>
              )}
              {view.session.error && (
                <div className="message error" role="alert" aria-label="Preparation error" style={{ whiteSpace: 'pre-line' }}>
                  {view.session.error}
                </div>
              )}
              {view.notes.length > 0 && (
                <div className="message info notes" role="status" aria-label="Import notes">
                  <span>{view.notes.join('; ')}</span>
                  <button type="button" onClick={() => view.set({ notes: [] })} aria-label="Dismiss notes">
                    ✕
                  </button>
                </div>
              )}
              {warnings.length > 0 && (
                <div className="stage-warnings" role="alert" aria-label="Rig warnings">
                  {warnings.map((w, i) => (
                    <div key={i}>
                      ⚠ <b>{doc!.rigs.find((r) => r.id === w.rig)?.name ?? w.rig}</b> {w.message}
                    </div>
                  ))}
                </div>
              )}
            </div>
          </div>
          {!compact && <OverlayToggles runtime={runtime} />}
        </div>
        {(compact || view.panels) && (
          <div className={compact ? 'sheet' : 'side'} id="panels-sheet" role={compact ? 'region' : undefined} aria-label={compact ? 'Panels' : undefined}>
            {compact && <OverlayToggles runtime={runtime} />}
            {compact && performTools}
            {compact && mode === 'rig' && (
              <aside className="panel left" aria-label="Layers">
                <LayersPanel session={runtime.session} />
            <SwapSetPanel />
              </aside>
            )}
            <aside className="panel right" aria-label="Rig parameters">
              <RigPanel />
              <ForcesPanel />
              <TakesPanel
                player={runtime.session?.player ?? null}
                prepared={runtime.session?.prepared ?? null}
                textures={runtime.session?.textures ?? null}
                project={projectId}
                baseUrl={document.baseURI}
                readImage={readImage}
                openLinks={false}
              onController={setTakesCtl}
                onOpenCharacter={(d, take) => void openTakeCharacter(runtime, d, take).catch((e: Error) => useEditor.getState().say(e.message, 'error'))}
              />
            </aside>
          </div>
        )}
      </main>
      {dragOver && <div className="drop-zone">Drop PNG layers, a layered PSD, or a character file</div>}
      <GalleryDialog examplesUrl={EXAMPLES_URL} onExample={(n, fresh) => void openExample(runtime, n, fresh).catch((e: Error) => useEditor.getState().say(e.message, 'error'))} />
      <ProjectsDialog onOpen={(id) => void openProject(runtime, id).catch((e: Error) => useEditor.getState().say(e.message, 'error'))} onExample={(n) => void openExample(runtime, n).catch((e: Error) => useEditor.getState().say(e.message, 'error'))} onFiles={(f) => void openFiles(runtime, f)} />
      <HelpDialog />
      <ChoiceDialog />
      <UpdateNotice />
    </div>
  );
}

/** Rig mode shows the rest pose, still, for clicking; perform mode runs live and takes the pointer. */
function syncMode(runtime: AppRuntime) {
  const p = runtime.session?.player;
  const mode = useEditor.getState().mode;
  if (runtime.tools) runtime.tools.tools.enabled = mode === 'rig';
  if (!p) return;
  p.inputEnabled = mode === 'perform';
  if (mode === 'rig') {
    p.reset();
    p.paused = true;
  } else p.paused = useView.getState().paused;
  syncOverlay(runtime);
}

function syncOverlay(runtime: AppRuntime) {
  const stage = runtime.stage;
  if (!stage) return;
  const s = useEditor.getState();
  stage.editor = {
    ...stage.editor,
    doc: s.doc,
    atRest: s.mode === 'rig',
    selected: new Set(s.selection.handles),
    currentRig: s.selection.rig,
    warnings: s.doc ? editorWarnings(s.doc) : [],
    showEmitters: s.mode === 'rig',
  };
}
