/**
 * Imports run only downward. Every file under src/ belongs to the layer named by its first folder;
 * a layer imports only the layers listed for it (and npm packages). Bottom to top:
 *
 *   layer        may import                         what it is
 *   core         (nothing outside core)             the engine: formats, geometry, weights, rigs, physics, simulation
 *   editor       core                               the headless editor: document store, commands, tools, keymap, warnings
 *   io           core, editor                       file formats, pure code: PNG and PSD import, share links. Above
 *                                                   the editor: importing artwork makes a document with its commands.
 *   host         core, editor, io                   the browser's services: IndexedDB (projects, takes, cache), the
 *                                                   prepare worker's client and protocol, loading a character file
 *   render       core                               the Pixi stage and its overlays (reads a simulation and a document)
 *   export       core, render                       frame-exact export of takes (draws with the stage)
 *   node         core, editor, io, export           Node-side loading of characters (CLI, benchmarks, tests), their
 *                                                   images as export's raster textures (node/textures.ts), and the
 *                                                   fuzz suite (which builds share links with io/share, pure code)
 *   worker       core, host, render, export         the workers' entries (prepare; export draws with the stage and
 *                                                   encodes with export's encoders; started by URL, not imported)
 *   face         core, editor                       the webcam face tracker and its panel (drives a player it is given)
 *   live         core, host, render                 live output: the editor's sender and live.html's page
 *   offline      core, host                         the service worker's registration and update notice
 *   app          core, editor, io, host, render,    the React editor and its composition root (session.ts, stageInput.ts)
 *                export, face, live, offline
 *   render-page  core, editor, io, host, render, export, app   the render page (render.html): stage, player, takes panel
 *   automation   core, export, render-page (types)  driving the render page from Node (Playwright): shared by the CLI,
 *                                                   the benchmarks and the browser tests
 *   cli          core, node, export, automation     the command-line tools
 *   (src root)   app                                main.tsx, the page's entry
 *
 * Nothing under src imports e2e/, tests/, bench/ or scripts/ (the root's playwright.config is
 * read by the CLI for its browser settings). src/core's purity (no DOM, Pixi, React) is
 * tests/core/purity.test.ts.
 */
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve, sep } from 'node:path';
import { describe, expect, it } from 'vitest';

const ROOT = join(__dirname, '..', '..');
const SRC = join(ROOT, 'src');

const LAYERS: Record<string, readonly string[]> = {
  core: [],
  editor: ['core'],
  io: ['core', 'editor'],
  host: ['core', 'editor', 'io'],
  render: ['core'],
  export: ['core', 'render'],
  node: ['core', 'editor', 'io', 'export'],
  worker: ['core', 'host', 'render', 'export'],
  face: ['core', 'editor'],
  live: ['core', 'host', 'render'],
  offline: ['core', 'host'],
  app: ['core', 'editor', 'io', 'host', 'render', 'export', 'face', 'live', 'offline'],
  'render-page': ['core', 'editor', 'io', 'host', 'render', 'export', 'app'],
  automation: ['core', 'export', 'render-page'],
  cli: ['core', 'node', 'export', 'automation'],
  '': ['app'],
};
/** Files outside src that src may import. */
const OUTSIDE_ALLOWED = new Set(['playwright.config']);

function files(dir: string): string[] {
  return readdirSync(dir).flatMap((f) => {
    const p = join(dir, f);
    return statSync(p).isDirectory() ? files(p) : /\.tsx?$/.test(f) ? [p] : [];
  });
}

/** Relative specifiers a file imports: static imports and re-exports (type-only ones too) and dynamic imports. */
export function importsOf(src: string): string[] {
  const code = src.replace(/\/\*[\s\S]*?\*\//g, '').replace(/^\s*\/\/.*$/gm, '');
  const specs = [...code.matchAll(/(?:^|[;\s])(?:import|export)\s[^'";]*?from\s*['"]([^'"]+)['"]/g), ...code.matchAll(/(?:^|[;\s])import\s*['"]([^'"]+)['"]/g), ...code.matchAll(/import\(\s*['"]([^'"]+)['"]\s*\)/g)].map((m) => m[1]);
  return specs.filter((s) => s.startsWith('.'));
}

/** The layer of a path under src ('' for files at src's root), or null outside src. */
function layerOf(path: string): string | null {
  const rel = relative(SRC, path);
  if (rel.startsWith('..')) return null;
  const parts = rel.split(sep);
  return parts.length === 1 ? '' : parts[0];
}

describe('import layers', () => {
  const all = files(SRC);

  it('the import parser finds every kind of import', () => {
    const src = `import a from './a';\nimport type { B } from "../b";\nexport { c } from './c';\nexport * from './d';\nimport './e.css';\nconst f = await import('./f');\n// import g from './g';\nimport { h } from 'pkg';\n`;
    expect(importsOf(src)).toEqual(['./a', '../b', './c', './d', './e.css', './f']);
  });

  it('every folder under src is a layer in the table', () => {
    const folders = [...new Set(all.map(layerOf))];
    expect(folders.filter((f) => f === null || !(f in LAYERS))).toEqual([]);
    expect(folders.length).toBeGreaterThan(8);
  });

  it.each(all.map((f) => [relative(SRC, f), f]))('src/%s imports only downward', (_name, file) => {
    const from = layerOf(file)!;
    const bad: string[] = [];
    for (const spec of importsOf(readFileSync(file, 'utf8'))) {
      const target = resolve(dirname(file), spec);
      const to = layerOf(target);
      if (to === null) {
        const rel = relative(ROOT, target).split(sep).join('/');
        if (!OUTSIDE_ALLOWED.has(rel)) bad.push(`${spec} (outside src: ${rel})`);
        continue;
      }
      if (to !== from && !LAYERS[from].includes(to)) bad.push(`${spec} (${from || 'src root'} -> ${to || 'src root'})`);
    }
    expect(bad).toEqual([]);
  });
});
