/** Forces (gravity, wind) and particle emitters, with what each setting does. */
import { DEFAULT_GRAVITY, DEFAULT_WIND, EMITTER_OMITTED } from '../../core/format/defaults';
import * as C from '../../editor/commands';
import { EDIT } from '../../editor/changes';
import { useEditor } from '../../editor/store';
import { putImage } from '../../host/projects';
import { isPng } from '../../io/images';
import { ParamSlider, Section, deg, rad } from './controls';

export function ForcesPanel() {
  const doc = useEditor((s) => s.doc);
  const sel = useEditor((s) => s.selection);
  const store = useEditor((s) => s.apply);
  // Every edit here is to forces or emitters: the rig system is rebuilt (changes.ts).
  const apply: typeof store = (label, command, options) => store(label, command, { ...options, change: EDIT.rigs() });
  if (!doc) return null;
  const end = () => useEditor.getState().endGesture();
  const g = doc.forces.gravity;
  const w = doc.forces.wind;
  const em = doc.emitters.find((e) => e.id === sel.emitter) ?? doc.emitters[0] ?? null;
  return (
    <>
      <Section title="Forces">
        <label className="toggle">
          <input type="checkbox" checked={!!g} aria-label="Gravity on" onChange={(e) => apply(e.target.checked ? 'gravity on' : 'gravity off', (d) => C.setGravity(d, e.target.checked ? { ...DEFAULT_GRAVITY } : null))} /> Gravity
        </label>
        {g && (
          <>
            <ParamSlider label="Gravity magnitude" min={0} max={3000} step={10} unit="px/s²" value={g.magnitude} ends={['0 none', '3000 heavy']} help="Pull on response handles and particles; 980 is about Earth's at 100 px per metre." onChange={(v) => apply('gravity', (d) => C.setGravity(d, { ...g, magnitude: v }), { coalesce: 'g.m' })} onCommit={end} />
            <ParamSlider label="Gravity direction" min={-180} max={180} unit="°" value={deg(g.direction)} ends={['−180°', '180°']} help="0° pulls right, 90° down the screen, −90° up." onChange={(v) => apply('gravity', (d) => C.setGravity(d, { ...g, direction: rad(v) }), { coalesce: 'g.d' })} onCommit={end} />
          </>
        )}
        <label className="toggle">
          <input type="checkbox" checked={!!w} aria-label="Wind on" onChange={(e) => apply(e.target.checked ? 'wind on' : 'wind off', (d) => C.setWind(d, e.target.checked ? { ...DEFAULT_WIND } : null))} /> Wind
        </label>
        {w && (
          <>
            <ParamSlider label="Wind speed" min={0} max={1000} step={5} unit="px/s" value={w.speed} ends={['0 calm', '1000 gale']} help="Air speed that drags response handles and particles along." onChange={(v) => apply('wind', (d) => C.setWind(d, { ...w, speed: v }), { coalesce: 'w.s' })} onCommit={end} />
            <ParamSlider label="Wind direction" min={-180} max={180} unit="°" value={deg(w.direction)} ends={['−180°', '180°']} help="Where the wind blows to: 0° right, 90° down, 180° left." onChange={(v) => apply('wind', (d) => C.setWind(d, { ...w, direction: rad(v) }), { coalesce: 'w.d' })} onCommit={end} />
            <ParamSlider label="Wind randomness" min={0} max={1} step={0.01} value={w.randomness} ends={['0 steady', '1 gusty']} help="How much the wind gusts and swirls." onChange={(v) => apply('wind', (d) => C.setWind(d, { ...w, randomness: v }), { coalesce: 'w.r' })} onCommit={end} />
          </>
        )}
        <p className="hint">Or use the Wind and Gravity tools: drag on the stage in the direction it should blow; the longer the drag, the stronger.</p>
      </Section>
      <Section title="Emitters">
        {doc.emitters.length === 0 && <p className="hint">Use the Emitter tool and drag a line on the stage: particles spawn along it.</p>}
        <div className="row wrap">
          {doc.emitters.map((e) => (
            <button key={e.id} type="button" aria-pressed={em?.id === e.id} onClick={() => useEditor.getState().select({ emitter: e.id })}>
              {e.name ?? e.id}
            </button>
          ))}
        </div>
        {em && (
          <div className="emitter" aria-label={`Emitter ${em.name ?? em.id}`}>
            <div className="row">
              <label>
                <input type="checkbox" checked={em.enabled !== false} aria-label="Emitter on" onChange={(e) => apply('emitter on/off', (d) => C.updateEmitter(d, em.id, { enabled: e.target.checked ? undefined : false }))} /> on
              </label>
              <button type="button" onClick={() => apply('delete emitter', (d) => C.deleteEmitter(d, em.id))} aria-label="Delete emitter">
                Delete
              </button>
            </div>
            {(
              [
                ['rate', 'Rate', 0, 200, 1, '/s', ['0 none', '200 a downpour'], 'Particles spawned per second along the segment.'],
                ['speed', 'Speed', 0, 1500, 5, 'px/s', ['0 still', '1500 fast'], 'Launch speed of each particle.'],
                ['lifetime', 'Lifetime', 0.1, 30, 0.1, 's', ['short', 'long'], 'Seconds before a particle disappears.'],
                ['radius', 'Radius', 0.5, 60, 0.5, 'px', ['small', 'large'], 'Size of each particle (its image is scaled to it).'],
                ['bounce', 'Bounce', 0, 1, 0.01, '', ['0 dead', '1 rubber'], 'How much speed a particle keeps when it hits a collision rig.'],
                ['friction', 'Friction', 0, 1, 0.01, '', ['0 slippery', '1 grippy'], 'How much a particle slows sliding along a collision rig.'],
              ] as const
            ).map(([k, label, min, max, step, unit, ends, help]) => (
              <ParamSlider key={k} label={label} min={min} max={max} step={step} unit={unit} value={(em[k] as number | undefined) ?? (k === 'bounce' || k === 'friction' ? EMITTER_OMITTED[k] : 0)} ends={[...ends]} help={help} onChange={(v) => apply(`emitter ${label}`, (d) => C.updateEmitter(d, em.id, { [k]: v }), { coalesce: `${em.id}.${k}` })} onCommit={end} />
            ))}
            <ParamSlider label="Direction" min={-180} max={180} unit="°" value={deg(em.direction)} ends={['−180°', '180°']} help="Launch direction: 0° right, 90° down." onChange={(v) => apply('emitter direction', (d) => C.updateEmitter(d, em.id, { direction: rad(v) }), { coalesce: `${em.id}.dir` })} onCommit={end} />
            <label className="field">
              Particle image
              <input
                type="file"
                accept="image/png"
                aria-label="Particle image (PNG)"
                onChange={async (e) => {
                  const f = e.target.files?.[0];
                  if (!f) return;
                  const bytes = new Uint8Array(await f.arrayBuffer());
                  if (!isPng(bytes)) return useEditor.getState().say(`${f.name} is not a PNG image`, 'error');
                  const ref = await putImage(bytes);
                  apply('particle image', (d) => C.updateEmitter(d, em.id, { image: ref }));
                }}
              />
            </label>
            {em.image && (
              <button type="button" onClick={() => apply('particle dots', (d) => C.updateEmitter(d, em.id, { image: undefined }))}>
                Use dots
              </button>
            )}
          </div>
        )}
      </Section>
    </>
  );
}
