/** The built-in examples as fuzz sources: character and script text, and their layer images' bytes. */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { EXAMPLES_DIR } from '../load';
import type { ExampleSource } from './mutate';

export function loadExamples(): ExampleSource[] {
  const index = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'index.json'), 'utf8')) as { name: string }[];
  return index.map(({ name }) => {
    const dir = join(EXAMPLES_DIR, name);
    const character = readFileSync(join(dir, 'character.json'), 'utf8');
    const doc = JSON.parse(character) as { layers: { image: string }[]; emitters?: { image?: string }[] };
    const images = new Map<string, Uint8Array>();
    for (const ref of [...doc.layers.map((l) => l.image), ...(doc.emitters ?? []).map((e) => e.image)]) {
      if (ref && !ref.startsWith('data:') && !images.has(ref)) images.set(ref, new Uint8Array(readFileSync(join(dir, ref))));
    }
    return { name, character, script: readFileSync(join(dir, 'performance.json'), 'utf8'), images };
  });
}
