/**
 * The gallery of built-in scenes (the paper's Figure 11 and Figure 2): a thumbnail per scene,
 * drawn by the app from the scene's own layers at rest, with a caption of its rigs and their
 * parameters. Opening one loads it ready to perform.
 */
import { useEffect, useState } from 'react';
import { parseCharacterJson } from '../../core/format/validate';
import type { CharacterDocument, RigDef } from '../../core/format/types';
import { useView, type ExampleEntry } from '../runtime';

const THUMB_W = 240;
const THUMB_H = 160;
const thumbs = new Map<string, Promise<string>>();

/** The scene at rest: every visible layer's image at its place, in draw order, scaled to fit. */
async function renderThumbnail(base: string): Promise<string> {
  const doc = parseCharacterJson(await (await fetch(new URL('character.json', base))).text());
  const canvas = document.createElement('canvas');
  canvas.width = THUMB_W;
  canvas.height = THUMB_H;
  const ctx = canvas.getContext('2d')!;
  const s = Math.min(THUMB_W / doc.size[0], THUMB_H / doc.size[1]);
  ctx.translate((THUMB_W - doc.size[0] * s) / 2, (THUMB_H - doc.size[1] * s) / 2);
  ctx.scale(s, s);
  if (doc.background) {
    ctx.fillStyle = doc.background;
    ctx.fillRect(0, 0, doc.size[0], doc.size[1]);
  }
  const layers = [...doc.layers].filter((l) => l.visible !== false).sort((a, b) => a.order - b.order || doc.layers.indexOf(a) - doc.layers.indexOf(b));
  const images = await Promise.all(layers.map(async (l) => createImageBitmap(await (await fetch(new URL(l.image, base))).blob())));
  layers.forEach((l, i) => {
    ctx.globalAlpha = l.opacity ?? 1;
    ctx.drawImage(images[i], l.x, l.y);
  });
  return canvas.toDataURL('image/png');
}

const RIG_NAMES: Record<RigDef['type'], string> = { follow: 'Follow rig', rest: 'Rest pose rig', collision: 'Collision rig' };

/** "Follow rig: Stretchiness 80, Follow strength 100" for each distinct rig setting. */
export function rigCaption(doc: CharacterDocument): string[] {
  const seen = new Set<string>();
  const out: string[] = [];
  for (const r of doc.rigs) {
    const p = r.params;
    const parts = [
      p.stretchiness !== undefined ? `Stretchiness ${p.stretchiness}` : null,
      p.followStrength !== undefined ? `Follow strength ${p.followStrength}` : null,
      p.followReturnDuration !== undefined ? `Follow return duration ${p.followReturnDuration === null ? '∞' : `${p.followReturnDuration} frames`}` : null,
      p.restStrength !== undefined ? `Rest strength ${p.restStrength}` : null,
    ].filter(Boolean);
    const kind = r.type === 'rest' ? `${RIG_NAMES.rest} (${r.structure})` : r.type === 'collision' ? `${RIG_NAMES.collision} (${r.closed ? 'closed' : 'open'})` : RIG_NAMES.follow;
    const line = `${kind}: ${parts.join(', ') || 'defaults'}`;
    if (!seen.has(line)) {
      seen.add(line);
      out.push(line);
    }
  }
  const f = doc.forces;
  if (f.wind) out.push(`Wind ${f.wind.speed} px/s${f.wind.randomness ? `, randomness ${f.wind.randomness}` : ''}`);
  if (f.gravity) out.push(`Gravity ${f.gravity.magnitude} px/s²`);
  if (doc.emitters.length) out.push(`${doc.emitters.length === 1 ? 'A particle emitter' : `${doc.emitters.length} particle emitters`}`);
  return out;
}

function GalleryCard(props: { entry: ExampleEntry; base: string; onOpen: () => void }) {
  const [src, setSrc] = useState<string | null>(null);
  const [caption, setCaption] = useState<string[]>([]);
  useEffect(() => {
    let live = true;
    const key = props.base;
    if (!thumbs.has(key)) thumbs.set(key, renderThumbnail(props.base));
    thumbs.get(key)!.then((url) => live && setSrc(url), () => live && setSrc(''));
    fetch(new URL('character.json', props.base))
      .then((r) => r.text())
      .then((t) => live && setCaption(rigCaption(parseCharacterJson(t))))
      .catch(() => live && setCaption(['(could not read the scene)']));
    return () => {
      live = false;
    };
  }, [props.base]);
  const e = props.entry;
  return (
    <li className="gallery-card">
      <button type="button" onClick={props.onOpen} aria-label={`Open ${e.title}`} data-example={e.name}>
        {src ? <img src={src} width={THUMB_W} height={THUMB_H} alt={`${e.title} at rest`} /> : <span className="thumb-placeholder" style={{ width: THUMB_W, height: THUMB_H }} />}
        <b>
          {e.figure ? `Fig. ${e.figure} · ` : ''}
          {e.title}
        </b>
      </button>
      <ul className="caption">
        {caption.map((c) => (
          <li key={c}>{c}</li>
        ))}
      </ul>
    </li>
  );
}

export function GalleryDialog(props: { examplesUrl: string; onExample: (name: string, fresh: boolean) => void }) {
  const open = useView((s) => s.gallery);
  const examples = useView((s) => s.examples);
  const [fresh, setFresh] = useState(false);
  if (!open) return null;
  const close = () => useView.getState().set({ gallery: false });
  return (
    <div className="dialog-backdrop" onClick={close}>
      <div className="dialog gallery" role="dialog" aria-modal="true" aria-label="Gallery" onClick={(e) => e.stopPropagation()} onKeyDown={(e) => e.key === 'Escape' && close()}>
        <div className="section-head">
          <h2>Gallery: the paper's scenes</h2>
          <button type="button" onClick={close} aria-label="Close gallery">
            ✕
          </button>
        </div>
        <p className="hint">A scene opens as a project of its own, ready to perform: drag the red handles, or press Play on its takes. Opening it again goes back to your copy, with your edits and takes.</p>
        <label className="toggle">
          <input type="checkbox" checked={fresh} onChange={(e) => setFresh(e.target.checked)} aria-label="Open a fresh copy" /> Open a fresh copy (a new project; your copy stays in Projects)
        </label>
        <ul className="gallery-grid" aria-label="Scenes">
          {examples.map((e) => (
            <GalleryCard
              key={e.name}
              entry={e}
              base={new URL(`${e.name}/`, props.examplesUrl).href}
              onOpen={() => {
                close();
                props.onExample(e.name, fresh);
              }}
            />
          ))}
        </ul>
      </div>
    </div>
  );
}
