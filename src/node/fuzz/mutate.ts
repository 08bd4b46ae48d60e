/**
 * Seeded mutations of the built-in examples for the fuzz suite (scripts/fuzz.ts, docs in the
 * README): a case is (seed, index) → an example, a target (its character document, its
 * performance script, a take recorded from it, or a share link of that take) and one to three
 * mutations. Everything is derived from the seed and the index, so a case is reproduced by
 * running it again (`npm run fuzz -- --seed S --case I`).
 *
 * Mutations: wrong types, missing keys, duplicated keys (in the JSON text) and duplicated entries,
 * extreme numbers (±1e308, ±1e15, 1e12 shifts, tiny and huge mesh spacings), huge counts (many
 * layers, handles, keys, a deep parent chain), cycles, broken references, and corrupt images
 * (truncated, bytes flipped, not a PNG, a header claiming a huge size, a folder, missing).
 */
import { deflateSync, strToU8 } from 'fflate';
import { Random, seedFrom } from '../../core/util/random';
import { hashString } from '../../core/util/hash';
import { parseCharacterJson } from '../../core/format/validate';
import { parsePerformance } from '../../core/sim/performance';
import { takeFromScript } from '../../core/take/record';
import { base64urlEncode, SHARE_PARAM, SHARE_VERSION } from '../../io/share';

export type Target = 'character' | 'script' | 'take' | 'link';

/**
 * A case's files: the character JSON text, the script JSON text, image bytes by name (null = a
 * folder), and for targets take and link the take's JSON text or the link.
 */
export interface CaseFiles {
  character: string;
  script: string;
  images: Map<string, Uint8Array | null>;
  take?: string;
  link?: string;
}

export interface MutatedCase {
  seed: number;
  index: number;
  example: string;
  target: Target;
  mutations: string[];
  files: CaseFiles;
}

type Json = null | boolean | number | string | Json[] | { [k: string]: Json };
type Container = Json[] | { [k: string]: Json };

const EXTREME = [1e308, -1e308, 1e15, -1e15, 1e12, -1e12, 0, -1, 1e-300, 2 ** 31, 2 ** 53, 0.5, 1e6, -1e6, 65536];
const OTHER_VALUES: Json[] = [null, true, false, 0, -1, '', 'x', [], {}, [1, 2], { a: 1 }, 'NaN', 1e308];

function pick<T>(rng: Random, list: readonly T[]): T {
  return list[rng.int(list.length)];
}

/** Every (container, key) in a JSON value, iteratively (the values can be deep). */
function slots(root: Json): { parent: Container; key: string | number; path: string }[] {
  const out: { parent: Container; key: string | number; path: string }[] = [];
  const stack: { v: Json; path: string }[] = [{ v: root, path: '' }];
  while (stack.length > 0 && out.length < 200_000) {
    const { v, path } = stack.pop()!;
    if (Array.isArray(v)) v.forEach((x, i) => { out.push({ parent: v, key: i, path: `${path}[${i}]` }); stack.push({ v: x, path: `${path}[${i}]` }); });
    else if (v && typeof v === 'object') for (const k of Object.keys(v)) { out.push({ parent: v, key: k, path: path ? `${path}.${k}` : k }); stack.push({ v: v[k], path: path ? `${path}.${k}` : k }); }
  }
  return out;
}

function get(parent: Container, key: string | number): Json {
  return (parent as Record<string | number, Json>)[key];
}
function set(parent: Container, key: string | number, v: Json): void {
  (parent as Record<string | number, Json>)[key] = v;
}

/** Generic JSON mutations; returns a description. */
function mutateJson(root: Json, rng: Random): string {
  const all = slots(root);
  if (all.length === 0) return 'nothing to mutate';
  const numbers = all.filter((s) => typeof get(s.parent, s.key) === 'number');
  const kind = rng.int(6);
  if (kind === 0) {
    const s = pick(rng, all);
    const v = pick(rng, OTHER_VALUES);
    set(s.parent, s.key, structuredClone(v));
    return `${s.path} = ${JSON.stringify(v)}`;
  }
  if (kind === 1) {
    const s = pick(rng, all);
    if (Array.isArray(s.parent)) s.parent.splice(s.key as number, 1);
    else delete s.parent[s.key as string];
    return `delete ${s.path}`;
  }
  if (kind <= 3 && numbers.length > 0) {
    const s = pick(rng, numbers);
    const old = get(s.parent, s.key) as number;
    const v = rng.next() < 0.5 ? pick(rng, EXTREME) : old + pick(rng, EXTREME);
    set(s.parent, s.key, v);
    return `${s.path} = ${v}`;
  }
  if (kind === 4) {
    const arrays = all.filter((s) => Array.isArray(get(s.parent, s.key)) && (get(s.parent, s.key) as Json[]).length > 0);
    if (arrays.length > 0) {
      const s = pick(rng, arrays);
      const arr = get(s.parent, s.key) as Json[];
      const i = rng.int(arr.length);
      arr.splice(i, 0, structuredClone(arr[i]));
      return `duplicate ${s.path}[${i}]`;
    }
  }
  const strings = all.filter((s) => typeof get(s.parent, s.key) === 'string');
  if (strings.length === 0) return 'nothing to mutate';
  const s = pick(rng, strings);
  const v = pick(rng, ['', 'missing-id', 'x'.repeat(100_000), '../', '..', 'data:image/png;base64,AAAA', 'a b', '\u0000']);
  set(s.parent, s.key, v);
  return `${s.path} = ${v.length > 40 ? `a string of ${v.length} characters` : JSON.stringify(v)}`;
}

/** Mutations that know the character format. */
function mutateCharacter(doc: Record<string, Json>, rng: Random, images: Map<string, Uint8Array | null>): string {
  const layers = (Array.isArray(doc.layers) ? doc.layers : []) as Record<string, Json>[];
  const handles = (Array.isArray(doc.handles) ? doc.handles : []) as Record<string, Json>[];
  const rigs = (Array.isArray(doc.rigs) ? doc.rigs : []) as Record<string, Json>[];
  const kind = rng.int(14);
  const layer = layers.length ? pick(rng, layers) : null;
  const handle = handles.length ? pick(rng, handles) : null;
  switch (kind) {
    case 0: { // a coordinate far away
      const v = pick(rng, [1e308, -1e308, 1e15, -1e15, 1e12, -1e12, 1e7, -1e5]);
      if (handle && rng.next() < 0.6) { handle[rng.next() < 0.5 ? 'x' : 'y'] = v; return `handle ${handle.id} at ${v}`; }
      if (layer) { layer.x = (typeof layer.x === 'number' ? layer.x : 0) + v; return `layer ${layer.id} shifted by ${v}`; }
      return 'no layer';
    }
    case 1: { // a mesh option at its extremes
      if (!layer) return 'no layer';
      const field = pick(rng, ['spacing', 'dilate', 'alphaThreshold']);
      const v = field === 'spacing' ? pick(rng, [2, 2.5, 1000, 0.5, 3]) : field === 'dilate' ? pick(rng, [0, 64, 65]) : pick(rng, [0, 254, 255]);
      layer.mesh = { ...(layer.mesh && typeof layer.mesh === 'object' && !Array.isArray(layer.mesh) ? layer.mesh : {}), [field]: v };
      return `layer ${layer.id} mesh.${field} = ${v}`;
    }
    case 2: { // many layers
      if (!layer) return 'no layer';
      const n = pick(rng, [300, 2000, 20000]);
      for (let i = 0; i < n; i++) layers.push({ ...structuredClone(layer), id: `fuzz-layer-${i}`, parent: null });
      return `${n} copies of layer ${layer.id}`;
    }
    case 3: { // a deep parent chain
      if (!layer) return 'no layer';
      const n = pick(rng, [100, 12000]);
      let parent = layer.id as Json;
      for (let i = 0; i < n; i++) {
        layers.push({ ...structuredClone(layer), id: `chain-${i}`, parent });
        parent = `chain-${i}`;
      }
      return `a chain of ${n} layers under ${layer.id}`;
    }
    case 4: { // many handles, on one layer or in one rig
      if (!handle) return 'no handle';
      const n = pick(rng, [600, 5000, 100000]);
      const rig = rigs.length && rng.next() < 0.5 ? pick(rng, rigs) : null;
      for (let i = 0; i < n; i++) handles.push({ ...structuredClone(handle), id: `fuzz-handle-${i}`, x: (handle.x as number) + (i % 50), y: (handle.y as number) + Math.floor(i / 50) });
      if (rig && Array.isArray(rig.handles)) for (let i = 0; i < n; i++) rig.handles.push(`fuzz-handle-${i}`);
      return `${n} copies of handle ${handle.id}${rig ? ` listed in rig ${rig.id}` : ''}`;
    }
    case 5: { // a parent cycle
      if (layers.length < 2) return 'one layer';
      const a = pick(rng, layers), b = pick(rng, layers);
      a.parent = b.id;
      b.parent = a.id;
      return `cycle: ${a.id} ↔ ${b.id}`;
    }
    case 6: { // a broken reference
      const r = rigs.length ? pick(rng, rigs) : null;
      if (r && Array.isArray(r.handles) && r.handles.length > 0) { r.handles[rng.int(r.handles.length)] = 'no-such-handle'; return `rig ${r.id} lists no-such-handle`; }
      if (handle) { handle.layer = 'no-such-layer'; return `handle ${handle.id} on no-such-layer`; }
      return 'nothing to break';
    }
    case 7: { // corrupt an image
      if (!layer || typeof layer.image !== 'string') return 'no image';
      const name = layer.image;
      const bytes = images.get(name);
      const how = rng.int(6);
      if (how === 0 && bytes) { images.set(name, bytes.subarray(0, rng.int(bytes.length))); return `${name} truncated`; }
      if (how === 1 && bytes) {
        const b = bytes.slice();
        for (let i = 0; i < 8; i++) b[8 + rng.int(b.length - 8)] ^= 1 + rng.int(255);
        images.set(name, b);
        return `${name} bytes flipped`;
      }
      if (how === 2) { images.set(name, new TextEncoder().encode('<svg xmlns="http://www.w3.org/2000/svg"/>')); return `${name} is not a PNG`; }
      if (how === 3 && bytes) {
        const b = bytes.slice();
        const dv = new DataView(b.buffer);
        dv.setUint32(16, pick(rng, [65535, 40000, 4000, 1]));
        dv.setUint32(20, pick(rng, [65535, 40000, 2, 1]));
        images.set(name, b);
        return `${name} header claims ${dv.getUint32(16)}×${dv.getUint32(20)}`;
      }
      if (how === 4) { images.set(name, null); return `${name} is a folder`; }
      layer.image = `missing-${name}`;
      return `layer ${layer.id} image missing`;
    }
    case 8: { // two handles on one spot
      if (!handle) return 'no handle';
      const same = handles.filter((h) => h.layer === handle.layer && h !== handle);
      if (same.length === 0) return 'no second handle';
      const other = pick(rng, same);
      other.x = handle.x;
      other.y = handle.y;
      return `handle ${other.id} moved onto ${handle.id}`;
    }
    case 9: { // a rig parameter at or past its slider's end
      const r = rigs.length ? pick(rng, rigs) : null;
      if (!r) return 'no rig';
      const key = pick(rng, ['stretchiness', 'followStrength', 'restStrength', 'followReturnDuration']);
      const v = pick(rng, [0, 1, 100, 101, -1, 1e308, null]);
      r.params = { ...(r.params && typeof r.params === 'object' && !Array.isArray(r.params) ? r.params : {}), [key]: v };
      return `rig ${r.id} params.${key} = ${v}`;
    }
    case 10: { // forces and emitters at their limits
      if (rng.next() < 0.5) {
        doc.forces = { gravity: { magnitude: pick(rng, [0, 100000, 1e6]), direction: pick(rng, [0, 1.57, 1e300]) }, wind: { speed: pick(rng, [0, 100000]), direction: 0, randomness: pick(rng, [0, 1]) } };
        return `forces ${JSON.stringify(doc.forces)}`;
      }
      const e = { id: 'fuzz-emitter', a: [pick(rng, [0, -1e15, 1e5]), 0], b: [100, 0], direction: 1.57, speed: pick(rng, [0, 100000]), rate: pick(rng, [0, 2000]), lifetime: pick(rng, [0, 600]), radius: pick(rng, [0.5, 500]) };
      doc.emitters = [...(Array.isArray(doc.emitters) ? doc.emitters : []), ...Array.from({ length: pick(rng, [1, 40]) }, (_, i) => ({ ...e, id: `fuzz-emitter-${i}` }))];
      return `emitters like ${JSON.stringify(e)}`;
    }
    case 11: { // the stage size
      const v = pick(rng, [0, 1, 16384, 16385, 1e308]);
      doc.size = [v, pick(rng, [1, 600, v])];
      return `size ${JSON.stringify(doc.size)}`;
    }
    case 12: { // simulation settings
      doc.simulation = { fps: pick(rng, [24, 60, 25]), substeps: pick(rng, [1, 32, 33, 0]), seed: pick(rng, [0, 2 ** 32 - 1, 2 ** 32, -1]), backend: pick(rng, ['planck', 'box2d3', 'x']) };
      return `simulation ${JSON.stringify(doc.simulation)}`;
    }
    default:
      return mutateJson(doc, rng);
  }
}

/** Script mutations: keys far away, many keys, times out of order. */
function mutateScript(script: Record<string, Json>, rng: Random): string {
  const tracks = (Array.isArray(script.tracks) ? script.tracks : []) as Record<string, Json>[];
  const track = tracks.length ? pick(rng, tracks) : null;
  const keys = track && Array.isArray(track.keys) ? (track.keys as Json[][]) : null;
  const kind = rng.int(5);
  if (kind === 0 && keys && keys.length) {
    const k = pick(rng, keys);
    const v = pick(rng, [1e308, -1e15, 1e12, 1e7, -5000]);
    k[1 + rng.int(2)] = v;
    return `a key of ${track!.handle} at ${v}`;
  }
  if (kind === 1 && keys) {
    const n = pick(rng, [1000, 200000]);
    for (let i = 0; i < n; i++) keys.push([10 + i * 0.001, 100 + (i % 7), 100]);
    return `${n} more keys on ${track!.handle}`;
  }
  if (kind === 2 && keys && keys.length) {
    const k = pick(rng, keys);
    k[0] = pick(rng, [1e308, 1e9, -1, 0]);
    return `a key of ${track!.handle} at time ${k[0]}`;
  }
  if (kind === 3) {
    script.fps = pick(rng, [0, 1, 240, 241, 1e308]);
    return `fps ${script.fps}`;
  }
  return mutateJson(script, rng);
}

/** Mutations of a take's JSON: frames, releases, controls, trim, physics inputs. */
export function mutateTake(take: Record<string, Json>, rng: Random): string {
  const frames = Array.isArray(take.frames) ? (take.frames as Json[][][]) : [];
  const kind = rng.int(6);
  if (kind === 0 && frames.length) {
    const f = pick(rng, frames);
    if (f.length) {
      const v = pick(rng, [1e308, -1e15, 1e6, 2e5, -1e12, 5000, -3000, 0, 15000]);
      f[0][1 + rng.int(2)] = v;
      return `a held position at ${v}`;
    }
  }
  if (kind === 1) {
    const n = pick(rng, [36001, 5000]);
    const last = frames[frames.length - 1] ?? [];
    for (let i = frames.length; i < n; i++) frames.push(structuredClone(last));
    take.trim = [0, frames.length];
    return `${n} frames`;
  }
  if (kind === 2) {
    take.releases = [[1, 0, pick(rng, [1e308, 10, -1e9, 300]), 5], [pick(rng, [0, 1, 2, 1e9]), 0, 1, 1]];
    return `releases ${JSON.stringify(take.releases)}`;
  }
  if (kind === 3) {
    take.trim = pick(rng, [[0, 0], [5, 2], [0, 1e9], [0.5, 3], [0, 1], [3, 10]]);
    return `trim ${JSON.stringify(take.trim)}`;
  }
  if (kind === 4 && Array.isArray(take.rigs) && take.rigs.length > 0) {
    // A re-simulation: other rig parameters, as the app's sliders set them.
    const r = pick(rng, take.rigs) as Record<string, Json>;
    r.params = { stretchiness: pick(rng, [0, 100, 50]), restStrength: pick(rng, [1, 100]), followStrength: pick(rng, [1, 100]) };
    return `rig ${r.id} params ${JSON.stringify(r.params)}`;
  }
  return mutateJson(take, rng);
}

/** Duplicates one key in JSON text (the later copy wins in JSON.parse): `"k": v, "k": other`. */
function duplicateKeyInText(text: string, rng: Random): { text: string; note: string } {
  const re = /"([A-Za-z]+)":\s*/g;
  const hits: RegExpExecArray[] = [];
  let m: RegExpExecArray | null;
  while ((m = re.exec(text)) && hits.length < 5000) hits.push(m);
  if (hits.length === 0) return { text, note: 'no key' };
  const h = pick(rng, hits);
  const v = JSON.stringify(pick(rng, OTHER_VALUES));
  return { text: `${text.slice(0, h.index)}"${h[1]}": ${v}, ${text.slice(h.index)}`, note: `key "${h[1]}" duplicated (first copy ${v})` };
}

/** Text-level damage: cut off, a stray character. */
function damageText(text: string, rng: Random): { text: string; note: string } {
  if (rng.next() < 0.5) {
    const n = rng.int(text.length);
    return { text: text.slice(0, n), note: `cut at ${n} characters` };
  }
  const i = rng.int(text.length);
  return { text: `${text.slice(0, i)}${pick(rng, ['}', ']', ',', 'NaN', 'Infinity', '"'])}${text.slice(i)}`, note: `a stray character at ${i}` };
}

export interface ExampleSource {
  name: string;
  character: string;
  script: string;
  images: Map<string, Uint8Array>;
}

/** The case (seed, index) over `examples`. */
export function makeCase(examples: ExampleSource[], seed: number, index: number): MutatedCase {
  const rng = new Random(seedFrom(seed) ^ Math.imul(index + 1, 0x9e3779b1));
  const ex = examples[index % examples.length];
  const r = rng.next();
  const target: Target = r < 0.7 ? 'character' : r < 0.85 ? 'script' : r < 0.95 ? 'take' : 'link';
  const images = new Map<string, Uint8Array | null>(ex.images);
  const mutations: string[] = [];
  let character = ex.character;
  let script = ex.script;
  const u = rng.next();
  const count = u < 0.6 ? 1 : u < 0.9 ? 2 : 3;
  if (target === 'character' || target === 'script') {
    const value = JSON.parse(target === 'character' ? character : script) as Record<string, Json>;
    for (let i = 0; i < count; i++) mutations.push(target === 'character' ? mutateCharacter(value, rng, images) : mutateScript(value, rng));
    let text = JSON.stringify(value);
    const t = rng.next();
    if (t < 0.05) ({ text } = ((d) => (mutations.push(d.note), d))(duplicateKeyInText(text, rng)));
    else if (t < 0.08) ({ text } = ((d) => (mutations.push(d.note), d))(damageText(text, rng)));
    if (target === 'character') character = text;
    else script = text;
  }
  const files: CaseFiles = { character, script, images };
  if (target === 'take' || target === 'link') {
    // A take recorded from the example's own script (one second), then mutated.
    const doc = parseCharacterJson(ex.character);
    const take = JSON.parse(JSON.stringify(takeFromScript(doc, parsePerformance(JSON.parse(ex.script), doc), doc.simulation.fps))) as Record<string, Json>;
    if (target === 'link' && rng.next() < 0.3) take.document = JSON.parse(ex.character) as Json; // an embedded character (its images stay paths: refused)
    for (let i = 0; i < count; i++) mutations.push(mutateTake(take, rng));
    let text = JSON.stringify(take);
    if (rng.next() < 0.1) {
      const d = damageText(text, rng);
      mutations.push(d.note);
      text = d.text;
    }
    if (target === 'take') files.take = text;
    else files.link = mutateLink(text, rng, mutations);
  }
  return { seed, index, example: ex.name, target, mutations, files };
}

/** A share link of `json` (docs/takes.md), sometimes damaged on the way, or a compression bomb. */
function mutateLink(json: string, rng: Random, notes: string[]): string {
  const encode = (text: string) => `${SHARE_PARAM}=${SHARE_VERSION}.${hashString(text)}.${base64urlEncode(deflateSync(strToU8(text), { level: 9 }))}`;
  const r = rng.next();
  if (r < 0.1) {
    notes.push('a compression bomb (20 MB of spaces)');
    const bomb = ' '.repeat(20 * 1024 * 1024);
    return encode(bomb);
  }
  const link = encode(json);
  if (r < 0.25) {
    const n = rng.int(link.length);
    notes.push(`link cut at ${n} characters`);
    return link.slice(0, n);
  }
  if (r < 0.35) {
    const i = 7 + rng.int(link.length - 7);
    notes.push(`link character ${i} changed`);
    return `${link.slice(0, i)}${link[i] === 'A' ? 'B' : 'A'}${link.slice(i + 1)}`;
  }
  return link;
}
