/**
 * Swap sets and triggers: validation with JSON paths, the trigger state machine, trigger edges in
 * takes (validation, recording, replay), and that a swap leaves the rigs' motion untouched.
 */
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCharacter, loadPerformance, REPO_ROOT, type LoadedCharacter } from '../../src/node/load';
import { problems } from '../helpers/problems';
import { parseCharacter } from '../../src/core/format/validate';
import { LIMITS } from '../../src/core/format/limits';
import { Simulation } from '../../src/core/sim/simulation';
import { SwapState, type LayerSwap } from '../../src/core/sim/swaps';
import { createSecondaryMotion } from '../../src/core/rigs/index';
import { TakeRecorder, TakeReplay, frameHash, parseTake, parseTakeJson, shapeHash, takeDocument, takeFromScript, type Take } from '../../src/core/take/index';


const base = () => ({
  format: 'secondary-motion/character',
  version: 1,
  size: [200, 200],
  layers: [
    { id: 'face', image: 'face.png', x: 0, y: 0, parent: null, order: 0 },
    { id: 'eyes', image: 'eyes.png', x: 10, y: 10, parent: 'face', order: 1, alternatives: [{ id: 'closed', image: 'closed.png' }, { id: 'wide', image: 'wide.png' }] },
  ],
  handles: [],
  triggers: [
    { id: 'blink', key: 'b', mode: 'momentary', action: 'swap', layer: 'eyes', alternative: 'closed' },
    { id: 'stare', key: 'w', mode: 'latched', action: 'swap', layer: 'eyes', alternative: 'wide' },
    { id: 'hide', key: 'h', mode: 'latched', action: 'toggle', layer: 'eyes' },
  ],
});

describe('swap sets and triggers in the character document', () => {
  it('a valid document keeps its alternatives and triggers', () => {
    const doc = parseCharacter(base());
    expect(doc.layers[1].alternatives?.map((a) => a.id)).toEqual(['closed', 'wide']);
    expect(doc.triggers?.map((t) => [t.id, t.mode, t.action])).toEqual([['blink', 'momentary', 'swap'], ['stare', 'latched', 'swap'], ['hide', 'latched', 'toggle']]);
    expect(parseCharacter({ ...base(), triggers: undefined }).triggers).toBeUndefined();
  });

  it('reports each problem with its JSON path', () => {
    const d = base() as any;
    d.layers[1].alternatives.push({ id: 'closed', image: 'x.png' }, { id: 'noimage' }, { id: 'odd', image: 'o.png', colour: 1 });
    d.triggers.push(
      { id: 'blink', mode: 'momentary', action: 'toggle', layer: 'eyes' },
      { id: 't5', key: 'B', mode: 'latched', action: 'toggle', layer: 'eyes' },
      { id: 't6', mode: 'sometimes', action: 'swap', layer: 'eyes', alternative: 'squint' },
      { id: 't7', mode: 'momentary', action: 'swap', layer: 'nose', alternative: 'closed' },
      { id: 't8', mode: 'momentary', action: 'swap', layer: 'face', alternative: 'closed' },
      { id: 't9', mode: 'momentary', action: 'toggle', layer: 'eyes', alternative: 'closed' },
      { id: 't10', mode: 'momentary', action: 'swap', layer: 'eyes' },
    );
    const got = problems(() => parseCharacter(d));
    const at = (path: string) => got.filter((p) => p.path === path).map((p) => p.message).join(' | ');
    expect(at('layers[1].alternatives[2].id')).toMatch(/duplicate alternative id "closed".*alternatives\[0\]/);
    expect(at('layers[1].alternatives[3].image')).toMatch(/got nothing/);
    expect(at('layers[1].alternatives[4].colour')).toMatch(/unknown field/);
    expect(at('triggers[3].id')).toMatch(/duplicate trigger id "blink"/);
    expect(at('triggers[4].key')).toMatch(/key "B" already fires triggers\[0\]/);
    expect(at('triggers[5].mode')).toMatch(/"momentary", "latched", got "sometimes"/);
    expect(at('triggers[5].alternative')).toMatch(/no alternative "squint" \(it has "closed", "wide"/);
    expect(at('triggers[6].layer')).toMatch(/no layer "nose"/);
    expect(at('triggers[7].alternative')).toMatch(/layer "face" has no alternative "closed" \(it has no swap set\)/);
    expect(at('triggers[8].alternative')).toMatch(/only swap triggers/);
    expect(at('triggers[9].alternative')).toMatch(/got nothing/);
  });

  it('refuses more alternatives or triggers than the limits, once', () => {
    const d = base() as any;
    d.layers[1].alternatives = Array.from({ length: LIMITS.alternativesPerLayer + 1 }, (_, i) => ({ id: `a${i}`, image: 'a.png' }));
    d.triggers = Array.from({ length: LIMITS.triggers + 1 }, (_, i) => ({ id: `t${i}`, mode: 'latched', action: 'toggle', layer: 'eyes' }));
    const got = problems(() => parseCharacter(d));
    expect(got.map((p) => p.path).sort()).toEqual(['layers[1].alternatives', 'triggers']);
    expect(got.find((p) => p.path === 'triggers')!.message).toMatch(new RegExp(`at most ${LIMITS.triggers}`));
  });

  it('the shape hash leaves alternative image references out, like the layer images', () => {
    const a = parseCharacter(base());
    const b = parseCharacter(base());
    b.layers[1].alternatives![0].image = 'data:image/png;base64,AAAA';
    expect(shapeHash(b)).toBe(shapeHash(a));
    b.layers[1].alternatives![0].id = 'shut';
    expect(shapeHash(b)).not.toBe(shapeHash(a));
  });
});

describe('trigger state', () => {
  const show = (s: SwapState): LayerSwap => s.layer('eyes');

  it('momentary while held, latched per press, the latest swap wins, toggles invert', () => {
    const s = new SwapState(parseCharacter(base()).triggers!);
    const edges: string[] = [];
    s.listeners.add((id, e) => edges.push(`${id}:${e}`));
    expect(show(s)).toEqual({ alternative: null, toggled: false });
    s.edge('stare', 'down');
    s.edge('stare', 'up');
    expect(show(s).alternative).toBe('wide');
    expect(s.edge('blink', 'down')).toBe(true);
    expect(s.edge('blink', 'down')).toBe(false); // key repeat: no edge
    expect(show(s).alternative).toBe('closed');
    s.edge('blink', 'up');
    expect(show(s).alternative).toBe('wide'); // back to the latched one
    s.edge('stare', 'down');
    expect(show(s).alternative).toBeNull(); // second press unlatches
    s.edge('stare', 'up');
    expect(s.edge('stare', 'up')).toBe(false); // not held: no edge
    s.edge('hide', 'down');
    expect(show(s)).toEqual({ alternative: null, toggled: true });
    s.edge('hide', 'up');
    expect(show(s).toggled).toBe(true);
    s.edge('hide', 'down');
    expect(show(s).toggled).toBe(false);
    expect(s.edge('nobody', 'down')).toBe(false);
    expect(edges).toEqual(['stare:down', 'stare:up', 'blink:down', 'blink:up', 'stare:down', 'stare:up', 'hide:down', 'hide:up', 'hide:down']);
    expect(s.forKey('B')?.id).toBe('blink');
    s.reset();
    expect(show(s)).toEqual({ alternative: null, toggled: false });
  });
});

describe('triggers in takes', () => {
  let blink: LoadedCharacter;
  let plain: Take;
  beforeAll(() => {
    blink = loadCharacter('blink');
    plain = takeFromScript(blink.doc, loadPerformance(join(REPO_ROOT, 'public/examples/blink/performance.json'), blink.doc), 60);
  });
  const withTriggers = (): Take => ({ ...plain, triggers: [[0, 'sweat', 'down'], [2, 'sweat', 'up'], [10, 'blink', 'down'], [14, 'blink', 'up'], [20, 'oh', 'down'], [30, 'sweat', 'down'], [35, 'oh', 'up']] });

  it('the blink example has its swap sets and triggers', () => {
    expect(blink.doc.layers.find((l) => l.id === 'eyes')?.alternatives?.map((a) => a.id)).toEqual(['closed']);
    expect(blink.doc.triggers?.map((t) => `${t.key}:${t.id}`)).toEqual(['b:blink', 'o:oh', 's:sweat']);
  });

  it('round-trip, and refusals with paths', () => {
    const t = withTriggers();
    expect(parseTakeJson(JSON.stringify(t))).toEqual(t);
    const bad = JSON.parse(JSON.stringify(t));
    bad.triggers.push([5, 'blink', 'down'], [60, 'blink', 'up'], [61, '', 'sideways'], 'x');
    const got = problems(() => parseTake(bad));
    expect(got.map((p) => p.path)).toEqual(['triggers[7][0]', 'triggers[8][0]', 'triggers[9][0]', 'triggers[9][1]', 'triggers[9][2]', 'triggers[10]']);
    expect(got[0].message).toMatch(/frame order \(5 after 35\)/);
    expect(got[1].message).toMatch(/at most 59/);
    const unknown = { ...t, triggers: [[3, 'sneeze', 'down']] as Take['triggers'] };
    expect(problems(() => takeDocument(unknown!, blink.doc))).toEqual([{ path: 'triggers[0][1]', message: 'no trigger "sneeze" in character "Bunny with expressions"' }]);
  });

  async function run(take: Take): Promise<{ hashes: string[]; eyes: LayerSwap[]; muzzle: LayerSwap[]; sweat: LayerSwap[]; ear: number[] }> {
    const r = await TakeReplay.create(blink.prepared, take);
    const out = { hashes: [] as string[], eyes: [] as LayerSwap[], muzzle: [] as LayerSwap[], sweat: [] as LayerSwap[], ear: [] as number[] };
    const tip = r.sim.character.handleIndex.get('ear-left-04')!;
    try {
      while (r.next()) {
        out.hashes.push(frameHash(r.sim));
        out.eyes.push(r.swaps.layer('eyes'));
        out.muzzle.push(r.swaps.layer('muzzle'));
        out.sweat.push(r.swaps.layer('sweat'));
        out.ear.push(r.sim.final[3 * tip], r.sim.final[3 * tip + 1]);
      }
    } finally {
      r.destroy();
    }
    return out;
  }

  it('replay shows each layer\'s artwork per frame, the same every time, and the rigs move exactly as without swaps', async () => {
    const a = await run(withTriggers());
    const b = await run(parseTakeJson(JSON.stringify(withTriggers())));
    const none = await run(plain);
    expect(b).toEqual(a);
    // Swaps change only the texture: the simulation (handles, vertices, particles) is identical.
    expect(a.hashes).toEqual(none.hashes);
    const closed = a.eyes.flatMap((e, f) => (e.alternative === 'closed' ? [f] : []));
    expect(closed).toEqual([10, 11, 12, 13]);
    const open = a.muzzle.flatMap((e, f) => (e.alternative === 'open' ? [f] : []));
    expect(open).toEqual(Array.from({ length: 15 }, (_, i) => 20 + i));
    const toggled = a.sweat.flatMap((e, f) => (e.toggled ? [f] : []));
    expect(toggled).toEqual([...Array.from({ length: 30 }, (_, i) => i)]);
    expect(none.eyes.every((e) => e.alternative === null)).toBe(true);
    // The ear tip swings (secondary motion runs) and continues smoothly across the blink at frame 10.
    const step = (f: number) => Math.hypot(a.ear[2 * f] - a.ear[2 * f - 2], a.ear[2 * f + 1] - a.ear[2 * f - 1]);
    const steps = Array.from({ length: 58 }, (_, i) => step(i + 1));
    expect(Math.max(...steps)).toBeGreaterThan(1);
    expect(step(10)).toBeLessThan(3 * Math.max(step(9), step(11), 0.5));
    expect(a.ear.every(Number.isFinite)).toBe(true);
  });

  it('a live recording stores each edge at the frame it first shows, and replays to the same artwork', async () => {
    const sim = new Simulation(blink.prepared, { secondary: await createSecondaryMotion(blink.prepared) });
    const swaps = new SwapState(blink.doc.triggers!);
    swaps.edge('sweat', 'down'); // latched before recording: recording starts with everything off
    const rec = new TakeRecorder(sim, 'live');
    rec.start();
    rec.recordTriggers(swaps);
    const live: LayerSwap[][] = [[swaps.layer('eyes'), swaps.layer('sweat')]];
    for (let f = 1; f < 30; f++) {
      if (f === 5) swaps.edge('blink', 'down');
      if (f === 9) swaps.edge('blink', 'up');
      if (f === 12) {
        swaps.edge('sweat', 'down');
        swaps.edge('sweat', 'up');
      }
      sim.setControl('head', 480 + f * 4, 330);
      sim.step();
      rec.onStep();
      live.push([swaps.layer('eyes'), swaps.layer('sweat')]);
    }
    const t = rec.stop();
    swaps.edge('blink', 'down'); // after stop: not recorded
    sim.destroy();
    expect(t.triggers).toEqual([[5, 'blink', 'down'], [9, 'blink', 'up'], [12, 'sweat', 'down'], [12, 'sweat', 'up']]);
    const r = await TakeReplay.create(blink.prepared, parseTakeJson(JSON.stringify(t)));
    const replayed: LayerSwap[][] = [];
    while (r.next()) replayed.push([r.swaps.layer('eyes'), r.swaps.layer('sweat')]);
    r.destroy();
    expect(replayed).toEqual(live);
  });
});
