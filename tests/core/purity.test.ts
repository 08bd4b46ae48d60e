/**
 * src/core is the engine: it must run in Node, in a worker and in tests, so it imports no DOM,
 * Pixi or React (tsconfig.core.json also type-checks it without the DOM library).
 */
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join, relative } from 'node:path';
import { describe, expect, it } from 'vitest';

const CORE = join(__dirname, '..', '..', 'src', 'core');
const FORBIDDEN_IMPORTS = [/^pixi\.js/, /^react/, /^react-dom/, /^zustand/, /^comlink/, /^node:/, /^fs$/, /^path$/];
// A DOM global used as a global (not a property named like one: `take.document` is fine).
const FORBIDDEN_GLOBALS = /(?<![.\w$])(window|document|navigator|localStorage|requestAnimationFrame)\s*[.[(]|\b(HTMLElement|HTMLCanvasElement|OffscreenCanvas)\b/;

function files(dir: string): string[] {
  return readdirSync(dir).flatMap((f) => {
    const p = join(dir, f);
    return statSync(p).isDirectory() ? files(p) : /\.tsx?$/.test(f) ? [p] : [];
  });
}

describe('src/core purity', () => {
  const all = files(CORE);
  it('has source files to check', () => {
    expect(all.length).toBeGreaterThan(5);
  });
  it.each(all.map((f) => [relative(CORE, f), f]))('%s imports no DOM, Pixi, React or Node modules', (_name, file) => {
    const src = readFileSync(file, 'utf8');
    const imports = [...src.matchAll(/(?:import|export)[^'"]*?from\s+['"]([^'"]+)['"]/g), ...src.matchAll(/import\(\s*['"]([^'"]+)['"]\s*\)/g)].map((m) => m[1]);
    for (const spec of imports) {
      expect(FORBIDDEN_IMPORTS.some((r) => r.test(spec)), `${spec}`).toBe(false);
    }
    const code = src.replace(/\/\*[\s\S]*?\*\//g, '').replace(/\/\/.*$/gm, '').replace(/'[^'\n]*'|"[^"\n]*"|`[^`]*`/g, "''");
    expect(FORBIDDEN_GLOBALS.exec(code)?.[0] ?? null).toBeNull();
  });
});
