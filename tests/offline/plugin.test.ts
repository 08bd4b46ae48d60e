import { describe, expect, it } from 'vitest';
import { iconPng, precacheList, serviceWorkerSource } from '../../scripts/vite-plugin-offline';
import { decode } from 'fast-png';

describe('offline build plugin', () => {
  it('precaches the app files and leaves out the worker, maps, dot files, READMEs and SVG sources', () => {
    const files = ['index.html', 'sw.js', 'assets/main-abc.js', 'assets/main-abc.js.map', 'examples/airplane/plane.png', 'examples/airplane/art/plane.svg', 'examples/.DS_Store', 'face-models/README.md', 'face-models/tiny.bin', 'icon.svg'];
    expect(precacheList(files)).toEqual(['index.html', 'assets/main-abc.js', 'examples/airplane/plane.png', 'face-models/tiny.bin', 'icon.svg']);
  });
  it('puts the file list and version in front of the worker source', () => {
    const text = serviceWorkerSource('self.x = PRECACHE.length + VERSION;', ['a.js', 'b"c.png'], '1.0.0+abc');
    const got: { x?: string } = {};
    new Function('self', text)(got);
    expect(got.x).toBe('21.0.0+abc');
  });
  it('rasterises the icon at the manifest sizes', () => {
    const png = decode(iconPng('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><rect width="10" height="10" fill="#ff0000"/></svg>', 192));
    expect([png.width, png.height]).toEqual([192, 192]);
    expect([...png.data.slice(0, 3)]).toEqual([255, 0, 0]);
  });
});
