/** The layer tree: order, visibility, parent, attachment (hinge or weld, set by a click with the tools). */
import { meshSpacing, treeOrder } from '../../core/sim/prepare';
import * as C from '../../editor/commands';
import { EDIT } from '../../editor/changes';
import { useEditor } from '../../editor/store';
import { useView } from '../runtime';
import type { Session } from '../session';
import { Section } from './controls';

export function LayersPanel(props: { session: Session | null }) {
  const doc = useEditor((s) => s.doc);
  const sel = useEditor((s) => s.selection);
  const apply = useEditor((s) => s.apply);
  useView((s) => s.session.version);
  if (!doc) return null;
  const rows = treeOrder(doc);
  const top = C.drawOrder(doc).reverse();
  const layer = doc.layers.find((l) => l.id === sel.layer) ?? null;
  const attachment = layer ? doc.handles.find((h) => h.layer === layer.id && h.kind === 'attachment') : undefined;
  const timings = props.session?.timings ?? {};
  return (
    <Section title="Layers">
      <ul className="layers" role="tree" aria-label="Layer tree">
        {rows.map(({ layer: l, depth }) => {
          const att = doc.handles.find((h) => h.layer === l.id && h.kind === 'attachment');
          const name = l.name ?? l.id;
          return (
            <li key={l.id} role="treeitem" aria-selected={sel.layer === l.id} aria-level={depth + 1} className={sel.layer === l.id ? 'selected' : ''} style={{ paddingLeft: 4 + depth * 14 }}>
              <input type="checkbox" checked={l.visible !== false} onChange={(e) => apply(e.target.checked ? 'show layer' : 'hide layer', (d) => C.setLayer(d, l.id, { visible: e.target.checked }), { change: EDIT.display() })} aria-label={`Show layer ${name}`} title="Visible" />
              <button type="button" className="layer-name" onClick={() => useEditor.getState().select({ layer: l.id })} aria-label={`Select layer ${name}`}>
                {depth > 0 ? '└ ' : ''}
                {name}
              </button>
              <span className="meta" title={l.parent === null ? 'Top-level: hangs from the stage' : att ? `${att.attach} attachment` : 'Welded at its centre (no attachment set)'}>
                {l.parent === null ? 'stage' : att ? att.attach : 'weld*'}
              </span>
              <span className="meta">{timings[l.id]?.vertices ?? '…'} v</span>
            </li>
          );
        })}
      </ul>
      {layer && (
        <div className="layer-detail" aria-label={`Layer ${layer.name ?? layer.id}`}>
          <div className="row">
            <button type="button" onClick={() => apply('raise layer', (d) => C.moveLayer(d, layer.id, 'up'), { change: EDIT.display() })} disabled={top[0]?.id === layer.id} aria-label="Move layer up (draw on top)" title="Draw above the layer over it">
              ▲ Up
            </button>
            <button type="button" onClick={() => apply('lower layer', (d) => C.moveLayer(d, layer.id, 'down'), { change: EDIT.display() })} disabled={top[top.length - 1]?.id === layer.id} aria-label="Move layer down" title="Draw below the layer under it">
              ▼ Down
            </button>
          </div>
          <label className="field">
            Name
            <input aria-label="Layer name" value={layer.name ?? ''} placeholder={layer.id} onChange={(e) => apply('rename layer', (d) => C.setLayer(d, layer.id, { name: e.target.value }), { coalesce: `lname-${layer.id}`, change: EDIT.display() })} onBlur={() => useEditor.getState().endGesture()} />
          </label>
          <label className="field">
            Parent
            <select
              aria-label="Parent layer"
              value={layer.parent ?? ''}
              onChange={(e) => apply('set parent', (d) => C.setParent(d, layer.id, e.target.value === '' ? null : e.target.value))}
              title="The layer this one hangs from; top-level layers hang from the stage"
            >
              <option value="">Stage (top-level)</option>
              {doc.layers
                .filter((l) => l.id !== layer.id && !C.wouldCycle(doc, layer.id, l.id))
                .map((l) => (
                  <option key={l.id} value={l.id}>
                    {l.name ?? l.id}
                  </option>
                ))}
            </select>
          </label>
          {layer.parent === null && doc.layers.length > 1 && (
            <p className="hint" aria-label="How to attach a part">
              A separate part (a tail on a body)? 1. pick the body as its <b>Parent</b> here; 2. with the <b>Hinge</b> tool (swivels) or <b>Weld</b> tool (keeps its angle), click where the two join; 3. rig it, e.g. the <b>Follow</b> tool: shift-click the origin, then click along the part.
            </p>
          )}
          {layer.parent !== null && (
            <div className="field">
              Attachment
              {attachment ? (
                <span className="row">
                  <label>
                    <input type="radio" name="attach" checked={attachment.attach === 'hinge'} onChange={() => apply('hinge', (d) => C.setAttachType(d, attachment.id, 'hinge'), { change: EDIT.structure() })} aria-label="Hinge: the layer swivels at the point" /> hinge
                  </label>
                  <label>
                    <input type="radio" name="attach" checked={attachment.attach === 'weld'} onChange={() => apply('weld', (d) => C.setAttachType(d, attachment.id, 'weld'), { change: EDIT.structure() })} aria-label="Weld: the layer keeps the parent's orientation" /> weld
                  </label>
                </span>
              ) : (
                <span className="hint">none: welded at its centre. Use the Hinge or Weld tool and click the point.</span>
              )}
            </div>
          )}
          <label className="field">
            Opacity
            <input type="range" min={0} max={1} step={0.01} value={layer.opacity ?? 1} aria-label="Layer opacity" onChange={(e) => apply('opacity', (d) => C.setLayer(d, layer.id, { opacity: Number(e.target.value) }), { coalesce: `op-${layer.id}`, change: EDIT.display() })} onPointerUp={() => useEditor.getState().endGesture()} />
          </label>
          <label className="field">
            Blend
            <select aria-label="Blend mode" value={layer.blend ?? 'normal'} onChange={(e) => apply('blend', (d) => C.setLayer(d, layer.id, { blend: e.target.value as 'normal' }), { change: EDIT.display() })}>
              {['normal', 'add', 'multiply', 'screen'].map((b) => (
                <option key={b}>{b}</option>
              ))}
            </select>
          </label>
          <label className="field" title="Target triangle edge length in px: smaller is a denser, smoother but slower mesh">
            Mesh spacing
            <input
              type="number"
              min={4}
              max={200}
              aria-label="Mesh spacing in pixels (smaller is denser)"
              value={meshSpacing(doc, layer)}
              onChange={(e) => {
                const v = Number(e.target.value);
                if (v >= 4 && v <= 200) apply('mesh spacing', (d) => C.setLayer(d, layer.id, { mesh: { ...layer.mesh, spacing: v } }), { coalesce: `mesh-${layer.id}`, change: EDIT.layers([layer.id]) });
              }}
            />
          </label>
        </div>
      )}
    </Section>
  );
}
