/**
 * The export's incremental drawing (RasterStage.incremental, the raster's DirtyRegion clip): a
 * frame redrawn only where something changed is the frame redrawn whole, bit for bit, over the
 * examples' performances (meshes moving and resting, particles, swapped and toggled images),
 * skipping frames; the clip confines every primitive to its tiles and leaves what they draw
 * there unchanged.
 */
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCharacter, resolveCharacterPath } from '../../src/node/load';
import { TakeReplay } from '../../src/core/take/replay';
import { takeFromScript } from '../../src/core/take/record';
import type { Take } from '../../src/core/take/types';
import { RasterStage } from '../../src/export/rasterStage';
import { DirtyRegion, Raster, premultiply } from '../../src/export/raster';
import { documentTextures } from '../../src/node/textures';

async function stages(name: string, frames: number, w: number, h: number, edit?: (t: Take) => Take) {
  const c = loadCharacter(name);
  const base = dirname(resolveCharacterPath(name));
  const textures = documentTextures(c.doc, base);
  const script = JSON.parse(readFileSync(join(base, 'performance.json'), 'utf8'));
  const take0 = takeFromScript(c.doc, script, frames);
  const take = edit ? edit(take0) : take0;
  const replay = await TakeReplay.create(c.prepared, take, {});
  const inc = new RasterStage(replay.sim, textures, w, h, { kind: 'document' });
  const full = new RasterStage(replay.sim, textures, w, h, { kind: 'document' });
  inc.swaps = full.swaps = replay.swaps;
  full.incremental = false;
  return { replay, inc, full };
}

describe('RasterStage incremental drawing', () => {
  const cases: { name: string; frames: number; size: [number, number]; every?: number; edit?: (t: Take) => Take }[] = [
    { name: 'airplane', frames: 48, size: [320, 240] },
    { name: 'airplane', frames: 48, size: [643, 357], every: 3 },
    { name: 'rain', frames: 48, size: [320, 240] },
    { name: 'dancer', frames: 48, size: [400, 300] },
    // The blink bunny with its triggers: an alternative image and a layer toggled on and off.
    { name: 'blink', frames: 30, size: [320, 240], edit: (t) => ({ ...t, triggers: [[6, 'blink', 'down'], [11, 'blink', 'up'], [15, 'sweat', 'down'], [16, 'sweat', 'up']] }) },
  ];
  for (const c of cases) {
    it(`${c.name} at ${c.size.join('x')}${c.every ? `, every ${c.every}th frame` : ''}: the same pixels as a whole redraw, fewer drawn`, async () => {
      const { replay, inc, full } = await stages(c.name, c.frames, ...c.size, c.edit);
      const [w, h] = c.size;
      let redrawn = 0, drawn = 0, changed = 0;
      let last: Uint8ClampedArray | null = null;
      try {
        for (let f = 0; f < c.frames; f += c.every ?? 1) {
          replay.seek(f);
          const a = inc.draw().data;
          redrawn += inc.redrawnPixels;
          const b = full.draw().data;
          expect(full.redrawnPixels).toBe(w * h);
          drawn += w * h;
          let diff = 0;
          for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) diff++;
          expect(diff, `frame ${f}: bytes differing`).toBe(0);
          if (last && last.some((v, i) => v !== b[i])) changed++;
          last = b.slice();
        }
      } finally {
        replay.destroy();
      }
      // The comparison sees moving pictures, and the incremental stage skipped most pixels.
      expect(changed).toBeGreaterThan(3);
      expect(redrawn).toBeLessThan(0.6 * drawn);
    });
  }

  it('redraws nothing when nothing moved, and everything after a failed draw', async () => {
    const { replay, inc } = await stages('airplane', 4, 160, 120);
    try {
      replay.seek(2);
      inc.draw();
      expect(inc.redrawnPixels).toBe(160 * 120);
      inc.draw();
      expect(inc.redrawnPixels).toBe(0);
      const sim = replay.sim as unknown as { layerVertices(id: string): Float64Array };
      const v = sim.layerVertices('plane');
      const keep = v[0];
      v[0] = NaN;
      expect(() => inc.draw()).toThrow(/not finite/);
      v[0] = keep;
      inc.draw();
      expect(inc.redrawnPixels).toBe(160 * 120);
    } finally {
      replay.destroy();
    }
  });
});

describe('DirtyRegion and the raster clip', () => {
  it('marks whole tiles clamped to the frame and joins neighbours into runs', () => {
    const d = new DirtyRegion(100, 70);
    expect([d.cols, d.rows]).toEqual([4, 3]);
    d.mark(5, 5, 40, 10); // tiles (0..1, 0)
    d.mark(-1e12, 65, -3, 1e12); // left of the frame: nothing
    d.mark(99.5, 69.5, 1e12, 1e12); // the last tile
    d.seal();
    expect(Array.from(d.runs[0].subarray(0, d.counts[0]))).toEqual([0, 64]);
    expect(d.counts[1]).toBe(0);
    expect(Array.from(d.runs[2].subarray(0, d.counts[2]))).toEqual([96, 100]);
    expect([d.x0, d.y0, d.x1, d.y1]).toEqual([0, 0, 100, 70]);
    expect(d.area()).toBe(64 * 32 + 4 * 6);
    expect(d.whole).toBe(false);
    d.reset();
    d.mark(-1e12, -1e12, 1e12, 10);
    d.seal();
    expect(d.area()).toBe(100 * 32);
    d.reset();
    d.mark(NaN, 0, 1, 1);
    d.seal();
    expect(d.whole).toBe(true);
  });

  it('every primitive drawn through a clip changes only the clip’s pixels, and there exactly what it draws unclipped', () => {
    let s = 7;
    const rnd = () => ((s = (s * 1664525 + 1013904223) >>> 0) / 2 ** 32);
    const tex = premultiply(Array.from({ length: 16 * 16 * 4 }, (_, i) => (i % 4 === 3 ? (i * 7) % 256 : (i * 31) % 256)), 16, 16);
    const paint = (r: Raster) => {
      r.fillRect(3.3, 2.6, 150.2, 90.7, [0.2, 0.5, 0.9]);
      r.fillRect(10.5, 20.25, 60.75, 80.5, [1, 0.2, 0.1], 0.6);
      for (let k = 0; k < 12; k++) {
        const x = rnd() * 160, y = rnd() * 100;
        r.drawMesh([x, y, x + 40 * rnd(), y + 5, x + 10, y + 40 * rnd()], [0, 0, 1, 0, 0, 1], [0, 1, 2], tex, { scale: 1, x: 0, y: 0 }, 0.3 + 0.7 * rnd(), (['normal', 'add', 'multiply', 'screen'] as const)[k % 4]);
      }
      r.fillCircle(80, 50, 6.5, [0, 1, 0], 0.65);
      r.fillCircle(33.3, 70.1, 2.5, [0, 0, 1], 0.65);
    };
    const base = new Raster(160, 100);
    s = 7;
    base.fillRect(0, 0, 160, 100, [0.5, 0.5, 0.5]);
    const before = base.data.slice();
    const clipped = new Raster(160, 100);
    clipped.data.set(before);
    const region = new DirtyRegion(160, 100);
    region.mark(40, 40, 70, 45);
    region.mark(130, 0, 135, 5);
    region.seal();
    const whole = new Raster(160, 100);
    whole.data.set(before);
    s = 7;
    paint(whole);
    s = 7;
    clipped.clip = region;
    // Cleared inside the clip only, the background put back there, then painted through it.
    clipped.clear();
    expect(clipped.data[(40 * 160 + 40) * 4 + 3]).toBe(0);
    expect(clipped.data[(10 * 160 + 10) * 4 + 3]).toBe(255);
    clipped.fillRect(0, 0, 160, 100, [0.5, 0.5, 0.5]);
    paint(clipped);
    clipped.clip = null;
    let inside = 0, changedInside = 0;
    for (let y = 0; y < 100; y++) {
      for (let x = 0; x < 160; x++) {
        const inClip = (x < 96 && x >= 32 && y >= 32 && y < 64) || (x >= 128 && y < 32);
        const i = (y * 160 + x) * 4;
        for (let ch = 0; ch < 4; ch++) {
          const want = inClip ? whole.data[i + ch] : before[i + ch];
          expect(clipped.data[i + ch], `${x},${y} channel ${ch}`).toBe(want);
        }
        if (inClip) {
          inside++;
          if (whole.data[i] !== before[i]) changedInside++;
        }
      }
    }
    expect(inside).toBe(64 * 32 + 32 * 32);
    expect(changedInside).toBeGreaterThan(200);
  });
});
