/**
 * The face performance panel: camera on/off with an indicator, the preview, which control
 * handles follow the head (position or tilt), neutral-pose calibration, gains and smoothing.
 * Closing the panel stops the camera. `window.__face` exposes the tracking log to tests.
 */
import { useEffect, useMemo, useRef } from 'react';
import { useEditor } from '../editor/store';
import { FaceController, useFace, type FacePlayer, type FaceSample, type FaceState } from './controller';
import { defaultBindings, type FaceAxis, type FaceBinding } from './mapping';
import type { FaceBackend, FaceTracker, LandmarkModel } from './tracker';
import './face.css';

declare global {
  interface Window {
    __face?: {
      samples(): FaceSample[];
      state(): FaceState;
      controller(): FaceController;
      /** A tracker of its own (speed and accuracy measurements). */
      tracker(options: { backend?: FaceBackend; landmarks?: LandmarkModel }): Promise<FaceTracker>;
    };
  }
}

const bindingsKey = (project: string) => `secondary-motion:face-bindings:${project}`;

function loadBindings(project: string | null): FaceBinding[] | null {
  if (!project) return null;
  try {
    const v = JSON.parse(localStorage.getItem(bindingsKey(project)) ?? 'null') as FaceBinding[] | null;
    return Array.isArray(v) ? v.filter((b) => typeof b?.handle === 'string' && (b.axis === 'position' || b.axis === 'tilt')) : null;
  } catch {
    return null;
  }
}

/** The HUD's part: tracking time per frame while the camera runs. */
export function faceHud(): string {
  const s = useFace.getState();
  return s.status === 'on' ? ` · face tracking ${s.trackMs.toFixed(1)} ms (median ${s.trackMedianMs.toFixed(1)})${s.face ? '' : ', no face'}` : '';
}

function Slider(props: { label: string; value: number; min: number; max: number; step: number; onChange: (v: number) => void }) {
  return (
    <label className="face-slider">
      {props.label}
      <input type="range" aria-label={props.label} min={props.min} max={props.max} step={props.step} value={props.value} onChange={(e) => props.onChange(Number(e.target.value))} />
      <output>{props.value}</output>
    </label>
  );
}

/** `player` gives the live player (or null while none is running). */
export function FacePanel({ onClose, player }: { onClose: () => void; player: () => FacePlayer | null }) {
  const ctl = useMemo(() => {
    // ?face-backend=auto|webgl|cpu&face-landmarks=tiny|full choose the tracker's configuration.
    const q = new URLSearchParams(location.search);
    const backend = q.get('face-backend');
    const landmarks = q.get('face-landmarks');
    return new FaceController(player, {
      backend: backend === 'webgl' || backend === 'cpu' ? backend : 'auto',
      landmarks: landmarks === 'full' ? 'full' : 'tiny',
    });
  }, []);
  const preview = useRef<HTMLDivElement>(null);
  const face = useFace();
  const doc = useEditor((s) => s.doc);
  const project = useEditor((s) => s.projectId);
  const controls = useMemo(() => doc?.handles.filter((h) => h.kind === 'control') ?? [], [doc]);

  useEffect(() => {
    preview.current?.appendChild(ctl.video);
    window.__face = { samples: () => ctl.log, state: () => useFace.getState(), controller: () => ctl, tracker: (o) => import('./tracker').then((m) => m.FaceTracker.create(o)) };
    return () => {
      ctl.destroy();
      ctl.video.remove();
      delete window.__face;
    };
  }, [ctl]);

  // Bindings per project: remembered, else guessed from handle names.
  useEffect(() => {
    const known = new Set(controls.map((h) => h.id));
    const b = (loadBindings(project) ?? defaultBindings(controls)).filter((x) => known.has(x.handle));
    ctl.setBindings(b);
  }, [project, controls, ctl]);

  const setAxis = (handle: string, axis: FaceAxis | '') => {
    const next = face.bindings.filter((b) => b.handle !== handle);
    if (axis) next.push({ handle, axis });
    ctl.setBindings(next);
    if (project) localStorage.setItem(bindingsKey(project), JSON.stringify(next));
  };
  const on = face.status === 'on';
  const gains = face.gains;
  const setGains = (patch: Partial<typeof gains>) => useFace.setState({ gains: { ...gains, ...patch } });

  return (
    <section className="face-panel" aria-label="Face performance">
      <header>
        <b>Face performance</b>
        {on && (
          <span className="camera-indicator" role="status" aria-label="Camera on" title="The camera is on; video stays on this machine">
            ● Camera on
          </span>
        )}
        <button type="button" onClick={onClose} aria-label="Close face panel">
          ✕
        </button>
      </header>
      <div className="face-row">
        {on || face.status === 'starting' ? (
          <button type="button" onClick={() => ctl.stop()} aria-label="Stop camera">
            Stop camera
          </button>
        ) : (
          <button type="button" onClick={() => void ctl.start()} aria-label="Start camera">
            Start camera
          </button>
        )}
        <button type="button" onClick={() => ctl.calibrate()} disabled={!face.pose} aria-label="Calibrate neutral pose" title="Sit as the character's rest pose and press: the bound handles go back to rest">
          Set neutral
        </button>
        <span role="status" aria-label="Face tracking status">
          {face.status === 'starting' ? 'Starting the camera and tracker…' : on ? `${face.face ? 'Face found' : 'No face'} · ${face.trackMs.toFixed(0)} ms · ${face.backend}` : ''}
        </span>
      </div>
      {face.error && (
        <p className="face-error" role="alert">
          {face.error}
        </p>
      )}
      <div className="face-preview" ref={preview} hidden={!on} />
      <fieldset>
        <legend>Head follows my face</legend>
        {controls.length === 0 && <p>No control handles: add one in Rig mode.</p>}
        {controls.map((h) => (
          <label key={h.id} className="face-binding">
            {h.name ?? h.id}
            <select aria-label={`Face drives ${h.id}`} value={face.bindings.find((b) => b.handle === h.id)?.axis ?? ''} onChange={(e) => setAxis(h.id, e.target.value as FaceAxis | '')}>
              <option value="">—</option>
              <option value="position">head position</option>
              <option value="tilt">head tilt</option>
            </select>
          </label>
        ))}
      </fieldset>
      <fieldset>
        <legend>Gain</legend>
        <Slider label="Gain X" value={gains.x} min={0} max={300} step={5} onChange={(x) => setGains({ x })} />
        <Slider label="Gain Y" value={gains.y} min={0} max={300} step={5} onChange={(y) => setGains({ y })} />
        <Slider label="Gain tilt" value={gains.tilt} min={0} max={3} step={0.1} onChange={(tilt) => setGains({ tilt })} />
        <label>
          <input type="checkbox" checked={gains.mirror} onChange={(e) => setGains({ mirror: e.target.checked })} aria-label="Mirror" /> mirror
        </label>
      </fieldset>
      <fieldset>
        <legend>Smoothing (One Euro)</legend>
        <Slider label="Min cutoff" value={face.smoothing.minCutoff} min={0.05} max={5} step={0.05} onChange={(minCutoff) => ctl.setSmoothing({ ...face.smoothing, minCutoff })} />
        <Slider label="Beta" value={face.smoothing.beta} min={0} max={2} step={0.01} onChange={(beta) => ctl.setSmoothing({ ...face.smoothing, beta })} />
      </fieldset>
    </section>
  );
}
