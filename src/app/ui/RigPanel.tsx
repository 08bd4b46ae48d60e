/**
 * Rigs, their parameters (the paper's names and ranges, Figure 6), and handle groups with
 * per-group overrides (the study's most wanted feature). Parameter edits are live: the running
 * rig system takes them on the next frame.
 */
import type { RigDef, RigParams } from '../../core/format/types';
import { rigHandleIds, rigOrigins } from '../../core/format/rigHandles';
import { DEFAULTS } from '../../core/rigs/params';
import { decodeAlphaMask } from '../../core/geometry/png';
import { meshSpacing } from '../../core/sim/prepare';
import { poissonDiskInMask } from '../../core/geometry/poisson';
import * as C from '../../editor/commands';
import { ALL_RIGS, EDIT } from '../../editor/changes';
import { useEditor } from '../../editor/store';
import { editorWarnings, rigLabel } from '../../editor/warnings';
import { getImage } from '../../host/projects';
import { ParamSlider, Section } from './controls';

type Key = keyof RigParams;

export const PARAMS: Record<Key, { label: string; min: number; max: number; ends: [string, string]; help: string; rigs: RigDef['type'][] }> = {
  stretchiness: { label: 'Stretchiness', min: 0, max: 100, ends: ['0 tight', '100 loose'], help: 'How much the part may stretch and squash between neighbouring handles.', rigs: ['follow', 'rest', 'collision'] },
  followStrength: { label: 'Follow strength', min: 1, max: 100, ends: ['1 loose', '100 tight'], help: 'Strength of the springs tying each trailing handle to its reference point on the path the origin travelled: tight keeps to the path, loose drifts from it.', rigs: ['follow'] },
  followReturnDuration: { label: 'Follow return duration', min: 0, max: 240, ends: ['0 frames', '∞ never'], help: 'Frames for the follow springs to fade to zero once the origin stops. Nothing pulls the part back by itself: the fading lets other rigs (a rest pose rig) and forces (gravity, wind) act on it; ∞ keeps it held to the path.', rigs: ['follow'] },
  restStrength: { label: 'Rest strength', min: 1, max: 100, ends: ['1 loose', '100 tight'], help: 'How strongly handles spring back to their rest pose: loose sways slowly, tight jiggles.', rigs: ['rest', 'collision'] },
};

const KIND_LABEL: Record<C.RigKind, string> = {
  follow: 'Follow',
  'rest-lattice': 'Rest pose (lattice)',
  'rest-rope': 'Rest pose (rope)',
  'collision-open': 'Collision (open)',
  'collision-closed': 'Collision (closed)',
};

function defaultOf(k: Key): number {
  return k === 'followReturnDuration' ? Infinity : (DEFAULTS[k] as number);
}

function ParamControls(props: { rig: RigDef; params: RigParams; onSet: (k: Key, v: number | null | undefined) => void; override?: boolean; prefix: string }) {
  const end = () => useEditor.getState().endGesture();
  return (
    <>
      {(Object.keys(PARAMS) as Key[])
        .filter((k) => PARAMS[k].rigs.includes(props.rig.type) || props.rig.id === '*')
        .map((k) => {
          const spec = PARAMS[k];
          const set = props.params[k] !== undefined;
          const raw = props.params[k];
          const value = raw === null ? Infinity : (raw ?? defaultOf(k));
          const badge = props.override ? (
            <label className="badge" title="Override this parameter for the group">
              <input type="checkbox" checked={set} aria-label={`Override ${spec.label}`} onChange={(e) => props.onSet(k, e.target.checked ? (value === Infinity ? null : value) : undefined)} />
              override
            </label>
          ) : !set ? (
            <span className="badge muted" title="Not set: the default">default</span>
          ) : null;
          if (k === 'followReturnDuration') {
            const infinite = value === Infinity;
            return (
              <div key={k}>
                <ParamSlider label={spec.label} min={0} max={240} value={infinite ? 240 : value} ends={spec.ends} help={spec.help} unit="frames" badge={badge} disabled={infinite || (props.override && !set)} onChange={(v) => props.onSet(k, v)} onCommit={end} />
                <label className="infinity">
                  <input type="checkbox" checked={infinite} disabled={props.override && !set} aria-label={`${spec.label} infinite (never fades)`} onChange={(e) => props.onSet(k, e.target.checked ? null : 24)} /> ∞ (never fades)
                </label>
              </div>
            );
          }
          return <ParamSlider key={k} label={spec.label} min={spec.min} max={spec.max} value={value} ends={spec.ends} help={spec.help} badge={badge} disabled={props.override && !set} onChange={(v) => props.onSet(k, v)} onCommit={end} />;
        })}
    </>
  );
}

async function autoFill(rigId: string, layerId: string, density: 'low' | 'medium' | 'high') {
  const s = useEditor.getState();
  const doc = s.doc!;
  const layer = doc.layers.find((l) => l.id === layerId)!;
  try {
    const mask = decodeAlphaMask(await getImage(layer.image));
    const pts = poissonDiskInMask(mask, layer.x, layer.y, density, doc.simulation.seed + doc.handles.length, layer.mesh?.alphaThreshold ?? 8);
    // Keep clear of handles already on the layer (two handles on one mesh vertex are refused).
    const clear = meshSpacing(doc, layer) * 0.75;
    const others = doc.handles.filter((h) => h.layer === layerId);
    const keep = pts.filter(([x, y]) => others.every((h) => Math.hypot(h.x - x, h.y - y) > clear));
    if (keep.length === 0) return s.say(`No room for more handles on ${layer.name ?? layer.id}`, 'error');
    s.apply(`auto-fill ${density}`, (d) => C.fillRig(d, rigId, layerId, keep), { change: EDIT.layers([layerId]) });
    s.say(`Placed ${keep.length} response handles on ${layer.name ?? layer.id} (${density} density)`);
  } catch (e) {
    s.say(`Auto-fill failed: ${(e as Error).message}`, 'error');
  }
}

export function RigPanel() {
  const doc = useEditor((s) => s.doc);
  const sel = useEditor((s) => s.selection);
  const apply = useEditor((s) => s.apply);
  if (!doc) return null;
  const warnings = editorWarnings(doc);
  const rig = doc.rigs.find((r) => r.id === sel.rig) ?? null;
  const name = (id: string) => doc.handles.find((h) => h.id === id)?.name ?? id;
  const rigLayer = rig ? (doc.handles.find((h) => h.id === rig.handles[0])?.layer ?? sel.layer) : null;
  const selectedResponses = sel.handles.filter((id) => doc.handles.find((h) => h.id === id)?.kind === 'response' && rig && !rig.handles.includes(id));
  const selectedOrigins = sel.handles.filter((id) => doc.handles.find((h) => h.id === id)?.kind !== 'response');
  return (
    <>
      <Section title="Rigs">
        {doc.rigs.length === 0 && <p className="hint">No rigs yet. Pick a rig tool (Follow, Rest pose, Collision), shift-click where the part is held (the origin), then click along the part.</p>}
        <ul className="rigs" aria-label="Rigs">
          {doc.rigs.map((r) => {
            const ws = warnings.filter((w) => w.rig === r.id);
            return (
              <li key={r.id} className={r.id === sel.rig ? 'selected' : ''}>
                <button type="button" className="rig-name" onClick={() => useEditor.getState().select({ rig: r.id, handles: [] })} aria-label={`Select rig ${rigLabel(r)}`} aria-pressed={r.id === sel.rig}>
                  <span className={`swatch ${r.type}`} /> {rigLabel(r)} <span className="meta">{KIND_LABEL[C.rigKindOf(r)]} · {r.handles.length}</span>
                </button>
                <input type="checkbox" checked={r.enabled !== false} aria-label={`Enable rig ${rigLabel(r)}`} title="Enabled" onChange={(e) => apply(e.target.checked ? 'enable rig' : 'disable rig', (d) => C.setRigEnabled(d, r.id, e.target.checked), { change: EDIT.rigs() })} />
                {ws.map((w, i) => (
                  <p key={i} className="warning" role="alert">
                    ⚠ {rigLabel(r)} {w.message}
                  </p>
                ))}
              </li>
            );
          })}
        </ul>
      </Section>
      {rig && (
        <Section
          title={`Rig: ${rigLabel(rig)}`}
          actions={
            <span className="row">
              <button type="button" onClick={() => apply('delete rig', (d) => C.deleteRig(d, rig.id, true), { change: EDIT.handles(doc!, rigHandleIds(rig)) })} aria-label="Delete rig and its handles" title="Delete the rig and the response and origin handles only it uses">
                Delete
              </button>
            </span>
          }
        >
          <label className="field">
            Name
            <input aria-label="Rig name" value={rig.name ?? ''} placeholder={rig.id} onChange={(e) => apply('rename rig', (d) => C.renameRig(d, rig.id, e.target.value), { coalesce: `rname-${rig.id}`, change: EDIT.rigs() })} onBlur={() => useEditor.getState().endGesture()} />
          </label>
          {rig.type !== 'follow' && (
            <label className="field">
              Structure
              <select aria-label="Rig structure" value={C.rigKindOf(rig)} onChange={(e) => apply('rig structure', (d) => C.setRigKind(d, rig.id, e.target.value as C.RigKind), { change: EDIT.rigs() })}>
                {(rig.type === 'rest' ? (['rest-lattice', 'rest-rope'] as const) : (['collision-open', 'collision-closed'] as const)).map((k) => (
                  <option key={k} value={k}>
                    {KIND_LABEL[k]}
                  </option>
                ))}
              </select>
            </label>
          )}
          {rig.type !== 'follow' && (
            <label className="field" title="As drawn: the drawn pose is how the part hangs under gravity. Sags: the part is drawn weightless and gravity pulls it down (a rope drawn straight droops).">
              Gravity
              <select aria-label="Rig gravity" value={rig.gravity ?? 'drawn'} onChange={(e) => apply('rig gravity', (d) => ({ ...d, rigs: d.rigs.map((r) => (r.id !== rig.id ? r : withGravity(r, e.target.value === 'sag'))) }), { change: EDIT.rigs() })}>
                <option value="drawn">Drawn as it hangs</option>
                <option value="sag">Sags (drawn weightless)</option>
              </select>
            </label>
          )}
          <ParamControls rig={rig} params={rig.params} prefix={rig.id} onSet={(k, v) => apply(PARAMS[k].label, (d) => C.setRigParams(d, rig.id, { [k]: v }), { coalesce: `${rig.id}.${k}`, change: EDIT.params([rig.id]) })} />
          <div className="chain" aria-label="Rig handles">
            <div>
              <b>Origin{rig.type === 'follow' ? '' : 's'}:</b>{' '}
              {rigOrigins(rig).map((id) => (
                <span key={id} className="chip origin">
                  {name(id)}
                  <button type="button" aria-label={`Remove origin ${name(id)}`} onClick={() => apply('remove origin', (d) => C.removeFromRig(d, rig.id, id), { change: EDIT.rigs() })}>
                    ×
                  </button>
                </span>
              ))}
              {(rig.type === 'follow' ? !rig.origin : rig.origins.length === 0) && rig.type !== 'collision' && <span className="warning-inline">none — shift-click to add</span>}
            </div>
            <div>
              <b>{rig.type === 'rest' && rig.structure === 'lattice' ? 'Responses' : 'Chain (click order)'}:</b> {rig.handles.length === 0 && <span className="hint">click on the artwork</span>}
              {rig.handles.map((id, i) => (
                <span key={id} className="chip">
                  {rig.type !== 'rest' || rig.structure === 'rope' ? `${i + 1}. ` : ''}
                  {name(id)}
                  <button type="button" aria-label={`Remove ${name(id)} from the rig`} onClick={() => apply('remove from rig', (d) => C.removeFromRig(d, rig.id, id), { change: EDIT.rigs() })}>
                    ×
                  </button>
                </span>
              ))}
            </div>
          </div>
          <div className="row wrap">
            {selectedResponses.length > 0 && (
              <button type="button" onClick={() => apply('add to rig', (d) => selectedResponses.reduce((x, id) => C.addToRig(x, rig.id, id, false), d), { change: EDIT.rigs() })}>
                Add {selectedResponses.length} selected to rig
              </button>
            )}
            {selectedOrigins.length === 1 && (
              <button type="button" onClick={() => apply('set origin', (d) => C.addToRig(d, rig.id, selectedOrigins[0], true), { change: EDIT.rigs() })}>
                Use selected as origin
              </button>
            )}
          </div>
          {rig.type === 'rest' && rigLayer && (
            <div className="autofill" role="group" aria-label="Auto-fill rest rig">
              <span>Auto-fill {doc.layers.find((l) => l.id === rigLayer)?.name ?? rigLayer}:</span>
              {(['low', 'medium', 'high'] as const).map((d) => (
                <button key={d} type="button" onClick={() => void autoFill(rig.id, rigLayer, d)} aria-label={`Auto-fill ${d} density`} title="Place response handles uniformly (Poisson disk) over the layer">
                  {d}
                </button>
              ))}
            </div>
          )}
        </Section>
      )}
      <GroupsPanel />
    </>
  );
}

function GroupsPanel() {
  const doc = useEditor((s) => s.doc)!;
  const sel = useEditor((s) => s.selection);
  const apply = useEditor((s) => s.apply);
  const group = doc.groups.find((g) => g.id === sel.group) ?? null;
  const rigKeys = ['*', ...doc.rigs.map((r) => r.id)];
  return (
    <Section
      title="Handle groups"
      actions={
        <button type="button" disabled={sel.handles.length === 0} aria-label="Group selected handles" title="Make a group of the selected handles (Ctrl+G) to give them their own parameters" onClick={() => {
          const id = C.freshId(doc, 'group');
          apply('group handles', (d) => C.addGroup(d, sel.handles, `Group ${d.groups.length + 1}`, id).doc, { select: { group: id }, change: EDIT.rigs() });
        }}>
          Group {sel.handles.length || ''}
        </button>
      }
    >
      {doc.groups.length === 0 && <p className="hint">Select handles (drag a box with the Select tool, shift-click to add) and group them to give part of a rig its own stiffness, e.g. a stiff rope and a stretchy banner.</p>}
      <ul className="groups">
        {doc.groups.map((g) => (
          <li key={g.id} className={g.id === sel.group ? 'selected' : ''}>
            <button type="button" onClick={() => useEditor.getState().select({ group: g.id, handles: g.handles })} aria-label={`Select group ${g.name ?? g.id}`}>
              {g.name ?? g.id} <span className="meta">{g.handles.length} handles</span>
            </button>
          </li>
        ))}
      </ul>
      {group && (
        <div className="group-detail">
          <label className="field">
            Name
            <input aria-label="Group name" value={group.name ?? ''} placeholder={group.id} onChange={(e) => apply('rename group', (d) => C.renameGroup(d, group.id, e.target.value), { coalesce: `gname-${group.id}`, change: EDIT.rigs() })} />
          </label>
          <div className="row wrap">
            <button type="button" disabled={sel.handles.length === 0} onClick={() => apply('set group handles', (d) => C.setGroupHandles(d, group.id, sel.handles), { change: EDIT.rigs() })}>
              Use selection
            </button>
            <button type="button" onClick={() => apply('delete group', (d) => C.deleteGroup(d, group.id), { change: EDIT.rigs() })} aria-label="Delete group">
              Delete group
            </button>
          </div>
          {rigKeys.map((key) => {
            const r: RigDef = key === '*' ? { id: '*', type: 'follow', origin: null, handles: [], params: {} } : doc.rigs.find((x) => x.id === key)!;
            return (
              <details key={key} open={key in group.overrides}>
                <summary>{key === '*' ? 'Every rig' : `Rig ${rigLabel(r)}`} {key in group.overrides ? '(overridden)' : ''}</summary>
                <ParamControls rig={r} params={group.overrides[key] ?? {}} override prefix={`${group.id}.${key}`} onSet={(k, v) => apply(`group ${PARAMS[k].label}`, (d) => C.setGroupOverride(d, group.id, key, { [k]: v }), { coalesce: `${group.id}.${key}.${k}`, change: EDIT.params([key === '*' ? ALL_RIGS : key]) })} />
              </details>
            );
          })}
        </div>
      )}
    </Section>
  );
}

/** The rig with `"gravity": "sag"`, or without the field (the default, "drawn"). */
function withGravity<R extends { gravity?: 'drawn' | 'sag' }>(rig: R, sag: boolean): R {
  const out = { ...rig };
  delete out.gravity;
  if (sag) out.gravity = 'sag';
  return out;
}
