/** The editor's "Live output" control: opens live.html at a chosen size and background. */
import { useState } from 'react';

const SIZES = ['window', '1920x1080', '1280x720', '960x640', '720x720'];
const BACKGROUNDS = ['transparent', 'green', 'blue', 'magenta'];

export function liveUrl(size: string, bg: string): string {
  const q = new URLSearchParams();
  if (size !== 'window') q.set('size', size);
  q.set('bg', bg);
  return new URL(`live.html?${q}`, document.baseURI).href;
}

export function LiveButton() {
  const [size, setSize] = useState('1280x720');
  const [bg, setBg] = useState('transparent');
  const [open, setOpen] = useState(false);
  const launch = () => {
    const [w, h] = size === 'window' ? [960, 640] : size.split('x').map(Number);
    window.open(liveUrl(size, bg), 'secondary-motion-live', `popup,width=${Math.min(w, screen.availWidth)},height=${Math.min(h, screen.availHeight)}`);
    setOpen(false);
  };
  // The header keeps one small button; size and background sit in a popover beside it.
  return (
    <div className="live-output" onKeyDown={(e) => e.key === 'Escape' && setOpen(false)}>
      <button type="button" onClick={() => setOpen(!open)} aria-expanded={open} aria-label="Live window settings" title="Live output: the stage alone in a window, driven live from here (add it to streaming software with window capture)">
        ◉<span className="wide"> Live</span>
      </button>
      {open && (
        <div className="popover" role="group" aria-label="Live window">
          <label>
            Size{' '}
            <select aria-label="Live output size" value={size} onChange={(e) => setSize(e.target.value)} title="Live output size (pixels)">
              {SIZES.map((s) => (
                <option key={s} value={s}>
                  {s === 'window' ? 'fit window' : s.replace('x', '×')}
                </option>
              ))}
            </select>
          </label>
          <label>
            Background{' '}
            <select aria-label="Live output background" value={bg} onChange={(e) => setBg(e.target.value)} title="Live output background (transparent, or a chroma key)">
              {BACKGROUNDS.map((b) => (
                <option key={b} value={b}>
                  {b}
                </option>
              ))}
            </select>
          </label>
          <button type="button" onClick={launch} aria-label="Live output" title="Open the live output window">
            Open
          </button>
        </div>
      )}
    </div>
  );
}
