/**
 * The React shell around the stage: example picker, layer list, overlay toggles, transport.
 * The full editor is its own piece of work; this shell is enough to open an example and perform.
 */
import { useEffect, useRef, useState } from 'react';
import { Stage } from '../render/stage';
import { Simulation } from '../core/sim/simulation';
import { createSecondaryMotion } from '../core/rigs/index';
import { fetchDocument, loadCharacter, type LoadedCharacter } from '../io/loadCharacter';
import { Player } from './player';
import { useUi, type ExampleEntry } from './store';
import { installDebugHook } from './debug';
import { treeOrder } from '../core/sim/prepare';

const EXAMPLES_URL = new URL('examples/', document.baseURI).href;

export function App() {
  const ui = useUi();
  const host = useRef<HTMLDivElement>(null);
  const stageRef = useRef<Stage | null>(null);
  const playerRef = useRef<Player | null>(null);
  const [loaded, setLoaded] = useState<LoadedCharacter | null>(null);
  const [hud, setHud] = useState('');

  // Stage and example list, once.
  useEffect(() => {
    let cancelled = false;
    (async () => {
      const preserve = new URLSearchParams(location.search).has('preserve');
      const stage = await Stage.create(host.current!, { preserveDrawingBuffer: preserve });
      if (cancelled) return stage.destroy();
      stageRef.current = stage;
      installDebugHook(() => ({ stage: stageRef.current, player: playerRef.current, loaded: loadedRef.current }));
      const res = await fetch(new URL('index.json', EXAMPLES_URL));
      const examples = (await res.json()) as ExampleEntry[];
      const wanted = new URLSearchParams(location.search).get('example');
      const first = examples.find((e) => e.name === wanted)?.name ?? examples[0]?.name ?? null;
      useUi.getState().set({ examples, current: first });
    })().catch((e: Error) => useUi.getState().set({ error: e.message, status: 'Failed to start' }));
    return () => {
      cancelled = true;
      playerRef.current?.destroy();
      stageRef.current?.destroy();
    };
  }, []);

  const loadedRef = useRef<LoadedCharacter | null>(null);

  // Load the current example.
  useEffect(() => {
    const name = ui.current;
    const stage = stageRef.current;
    if (!name || !stage) return;
    let cancelled = false;
    (async () => {
      useUi.getState().set({ status: `Loading ${name}…`, error: null, progress: 0 });
      const base = new URL(`${name}/`, EXAMPLES_URL).href;
      const doc = await fetchDocument(new URL('character.json', base).href);
      const result = await loadCharacter(doc, base, (p) => {
        useUi.getState().set({ progress: (p.index + p.fraction) / p.count, status: `Preparing layer ${p.index + 1}/${p.count} (${p.layer})${p.cached ? ' — cached' : ''}` });
      });
      if (cancelled) return;
      const secondary = await createSecondaryMotion(result.prepared);
      const sim = new Simulation(result.prepared, { secondary });
      playerRef.current?.destroy();
      stage.setCharacter(sim, result.textures);
      stage.overlays = { ...useUi.getState().overlays };
      const player = new Player(sim, stage);
      player.onFrame = (p) => {
        if (p.sim.frame % 6 === 0) setHud(`frame ${p.sim.frame} · simulation ${p.timing.simulationMs.toFixed(2)} ms · deformation ${p.timing.deformationMs.toFixed(2)} ms · render ${p.timing.renderMs.toFixed(2)} ms`);
      };
      playerRef.current = player;
      loadedRef.current = result;
      setLoaded(result);
      player.start();
      useUi.getState().set({ status: `${doc.name}: drag the red handles`, progress: null, hiddenLayers: doc.layers.filter((l) => l.visible === false).map((l) => l.id), paused: false });
      history.replaceState(null, '', `?example=${encodeURIComponent(name)}${location.search.includes('preserve') ? '&preserve' : ''}`);
    })().catch((e: Error) => {
      if (!cancelled) useUi.getState().set({ error: e.message, status: 'Could not load the example', progress: null });
    });
    return () => {
      cancelled = true;
    };
  }, [ui.current]);

  useEffect(() => {
    const onResize = () => stageRef.current?.fit();
    window.addEventListener('resize', onResize);
    return () => window.removeEventListener('resize', onResize);
  }, []);

  const toggleOverlay = (k: keyof typeof ui.overlays) => {
    const overlays = { ...ui.overlays, [k]: !ui.overlays[k] };
    ui.set({ overlays });
    if (stageRef.current) stageRef.current.overlays = overlays;
  };

  const toggleLayer = (id: string) => {
    const hidden = ui.hiddenLayers.includes(id) ? ui.hiddenLayers.filter((x) => x !== id) : [...ui.hiddenLayers, id];
    ui.set({ hiddenLayers: hidden });
    stageRef.current?.setLayerVisible(id, !hidden.includes(id));
  };

  const togglePause = () => {
    const p = playerRef.current;
    if (!p) return;
    p.paused = !p.paused;
    ui.set({ paused: p.paused });
  };

  return (
    <div className="app">
      <header className="bar">
        <h1>Secondary Motion</h1>
        <label>
          Example{' '}
          <select aria-label="Example" value={ui.current ?? ''} onChange={(e) => ui.set({ current: e.target.value })}>
            {ui.examples.map((e) => (
              <option key={e.name} value={e.name}>
                {e.title}
                {e.figure ? ` (Fig. ${e.figure})` : ''}
              </option>
            ))}
          </select>
        </label>
        <div className="transport">
          <button type="button" onClick={togglePause} aria-label={ui.paused ? 'Play' : 'Pause'} title="Pause or play (Space)">
            {ui.paused ? 'Play' : 'Pause'}
          </button>
          <button type="button" onClick={() => playerRef.current?.stepFrame()} disabled={!ui.paused} aria-label="Step one frame" title="Step one frame while paused">
            Step
          </button>
          <button type="button" onClick={() => playerRef.current?.reset()} aria-label="Reset to rest" title="Reset every handle to its rest pose">
            Reset
          </button>
        </div>
        <span className="status" role="status">
          {ui.status}
          {ui.progress !== null && <progress max={1} value={ui.progress} aria-label="Preparing meshes and weights" />}
        </span>
      </header>
      <main className="main">
        <aside className="panel" aria-label="Layers and overlays">
          <h2>Layers</h2>
          <ul className="layers">
            {loaded &&
              treeOrder(loaded.doc).map(({ layer, depth }) => (
                <li key={layer.id} style={{ paddingLeft: depth * 14 }}>
                  <label>
                    <input type="checkbox" checked={!ui.hiddenLayers.includes(layer.id)} onChange={() => toggleLayer(layer.id)} aria-label={`Show layer ${layer.name ?? layer.id}`} />
                    {layer.name ?? layer.id}
                  </label>
                  <span className="meta">{loaded.timings[layer.id]?.vertices} v</span>
                </li>
              ))}
          </ul>
          <h2>Overlays</h2>
          {(['handles', 'references', 'particles', 'mesh'] as const).map((k) => (
            <label key={k} className="toggle">
              <input type="checkbox" checked={ui.overlays[k]} onChange={() => toggleOverlay(k)} aria-label={`Show ${k}`} /> {k}
            </label>
          ))}
          <p className="legend">
            <span className="dot control" /> control <span className="dot attachment" /> attachment <span className="dot origin" /> origin <span className="dot response" /> response
          </p>
          <p className="hud" aria-label="Frame timing">
            {hud}
          </p>
        </aside>
        <div className="stage" ref={host} data-testid="stage" />
      </main>
      {ui.error && (
        <div className="error" role="alert">
          {ui.error}
        </div>
      )}
    </div>
  );
}
