// Writes every review scene as review/scenes/NAME/{character.json,performance.json} for `npm run simulate`.
//   npx tsx review/write-scenes.ts   then e.g.
//   npm run simulate --silent -- review/scenes/pole-flag --script review/scenes/pole-flag/performance.json --frames 97 --fps 24 --backend box2d3 > t.json
import { mkdirSync, writeFileSync } from 'node:fs';
import { SCENES } from '../tests/unseen/scenes';
for (const make of SCENES) {
  const s = make();
  mkdirSync(`review/scenes/${s.name}`, { recursive: true });
  writeFileSync(`review/scenes/${s.name}/character.json`, JSON.stringify(s.doc, null, 1));
  writeFileSync(`review/scenes/${s.name}/performance.json`, JSON.stringify(s.script));
  console.log(s.name, 'frames at 24/30/60/120:', [24, 30, 60, 120].map((f) => Math.round(s.seconds * f) + 1).join('/'));
}
