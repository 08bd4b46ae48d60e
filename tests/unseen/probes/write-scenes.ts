// Writes every review scene as unseen-out/scenes/NAME/{character.json,performance.json} for `npm run simulate`.
//   npx tsx tests/unseen/probes/write-scenes.ts   then e.g.
//   npm run simulate --silent -- unseen-out/scenes/pole-flag --script unseen-out/scenes/pole-flag/performance.json --frames 97 --fps 24 --backend box2d3 > t.json
import { mkdirSync, writeFileSync } from 'node:fs';
import { SCENES } from '../scenes';
for (const make of SCENES) {
  const s = make();
  mkdirSync(`unseen-out/scenes/${s.name}`, { recursive: true });
  writeFileSync(`unseen-out/scenes/${s.name}/character.json`, JSON.stringify(s.doc, null, 1));
  writeFileSync(`unseen-out/scenes/${s.name}/performance.json`, JSON.stringify(s.script));
  console.log(s.name, 'frames at 24/30/60/120:', [24, 30, 60, 120].map((f) => Math.round(s.seconds * f) + 1).join('/'));
}
