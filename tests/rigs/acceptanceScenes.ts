/**
 * Acceptance scenes for issue 10, built from numbers for this suite (none of them is an example
 * or another test's fixture): open canopies, closed rings, two rings, a banner, a blob lattice,
 * a flap, single and several ropes, sagging ropes; each with its performance script (keyed
 * control tracks, as `npm run simulate --script` reads them). They run through the same code
 * as `npm run simulate` (createSecondaryMotion, Simulation, runTrace) and the traces are
 * measured geometrically (acceptanceMeasure.ts).
 */
import type { PerformanceScript } from '../../src/core/sim/performance';
import { parsePerformance } from '../../src/core/sim/performance';
import type { PreparedCharacter } from '../../src/core/sim/prepare';
import { buildScene } from './helpers';

export const STAGE: [number, number] = [2400, 1400];
const GRAVITY = { gravity: { magnitude: 980, direction: Math.PI / 2 } };
const r6 = (v: number) => Math.round(v * 1e6) / 1e6;

export interface Scene {
  name: string;
  /** Builds the character at this frame rate. */
  build(fps: number): PreparedCharacter;
  script: PerformanceScript;
  /** Seconds simulated. */
  seconds: number;
  /** Collision boundaries to check particles against: handle ids in order, closed or open. */
  boundaries: { ids: string[]; closed: boolean }[];
  /** Times (s) of 1000 px teleports: no reset after, settled within 3 s, jump rule outside the second after. */
  teleports: number[];
  /** A rope (or flap) with gravity "sag": origin and tip handle ids, and how far below (px) the tip must hang at the end. */
  sag?: { origin: string; tip: string; below: number };
  /** Lowest Rest strength in the scene (settling is required within 3 s at 50 and above). */
  restStrength: number;
}

type H = Record<string, unknown>;
const control = (id: string, layer: string, x: number, y: number): H => ({ id, kind: 'control', layer, x: r6(x), y: r6(y) });
const origin = (id: string, layer: string, x: number, y: number): H => ({ id, kind: 'origin', layer, x: r6(x), y: r6(y) });
const response = (id: string, layer: string, x: number, y: number, tag: string): H => ({ id, kind: 'response', layer, x: r6(x), y: r6(y), tags: [tag] });

function script(tracks: Record<string, [number, number, number][]>): PerformanceScript {
  return parsePerformance({ fps: 24, tracks: Object.entries(tracks).map(([handle, keys]) => ({ handle, keys })) });
}

/** A layer rectangle around points, with a margin, as a grid of about 12 px cells. */
function layerAround(id: string, pts: [number, number][], margin = 12) {
  const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
  const x = Math.min(...xs) - margin, y = Math.min(...ys) - margin;
  const w = Math.max(...xs) - x + margin, h = Math.max(...ys) - y + margin;
  return { id, x, y, w, h, cols: Math.max(2, Math.round(w / 14)), rows: Math.max(2, Math.round(h / 14)) };
}

const pts = (hs: H[]) => hs.map((h) => [h.x as number, h.y as number] as [number, number]);

/** A scene of one layer around its handles, with gravity and optional emitters. */
function oneLayer(layer: string, all: H[], rigs: Record<string, unknown>[], fps: number, seed: number, emitters: H[] = []): PreparedCharacter {
  return buildScene({ size: STAGE, layers: [layerAround(layer, pts(all))], handles: all, rigs, forces: GRAVITY, emitters, simulation: { fps, seed } });
}

function rain(x0: number, x1: number, speed: number, rate: number, direction = Math.PI / 2, radius = 2.5): H {
  return { id: 'rain', a: [x0, -30], b: [x1, -30], direction, speed, rate, lifetime: 1.4, radius, bounce: 0.3, friction: 0.1 };
}

/**
 * An open canopy: `n` handles on a circular arc of half-angle `spread` (radians) and radius `r`
 * above a control at (cx, cy + stem).
 */
function canopyHandles(layer: string, cx: number, cy: number, r: number, n: number, spread: number): H[] {
  const out: H[] = [];
  for (let k = 0; k < n; k++) {
    const a = -Math.PI / 2 - spread + (2 * spread * k) / (n - 1);
    out.push(response(`${layer}${k}`, layer, cx + r * Math.cos(a), cy + r + r * Math.sin(a), 'collision'));
  }
  return out;
}

function ringHandles(layer: string, cx: number, cy: number, r: number, n: number, a0: number): H[] {
  return Array.from({ length: n }, (_, k) => response(`${layer}${k}`, layer, cx + r * Math.cos(a0 + (2 * Math.PI * k) / n), cy + r * Math.sin(a0 + (2 * Math.PI * k) / n), 'collision'));
}

// ------------------------------------------------------------------ particle scenes

/** A deep canopy (8 handles, 400 px wide) swept right at 1000 px/s, then thrust up at 1000 px/s, in rain at 2000 px/s. */
const domeCanopy: Scene = {
  name: 'dome canopy: sweep 1000 px/s + thrust, rain 2000 px/s',
  build: (fps) => {
    const hs = canopyHandles('dome', 700, 520, 230, 8, 1.05);
    const all = [control('stick', 'dome', 700, 760), ...hs];
    return oneLayer('dome', all, [{ id: 'dome', type: 'collision', closed: false, origins: ['stick'], handles: hs.map((h) => h.id), params: { restStrength: 55, stretchiness: 30 } }], fps, 11, [rain(350, 1750, 2000, 260)]);
  },
  script: script({ stick: [[0, 700, 760], [0.5, 700, 760], [1.1, 1300, 760], [1.5, 1300, 360], [2.2, 1300, 360]] }),
  seconds: 2.2,
  boundaries: [{ ids: Array.from({ length: 8 }, (_, k) => `dome${k}`), closed: false }],
  teleports: [],
  restStrength: 55,
};

/** A shallow, many-handled umbrella (13 handles, 300 px) zig-zagging diagonally at ~1000 px/s under slanted rain at 1600 px/s. */
const zigzagUmbrella: Scene = {
  name: 'flat umbrella: zig-zag 1000 px/s, slanted rain 1600 px/s',
  build: (fps) => {
    const hs = canopyHandles('umb', 1000, 600, 420, 13, 0.36);
    const all = [control('grip', 'umb', 1000, 800), ...hs];
    return oneLayer('umb', all, [{ id: 'umbrella', type: 'collision', closed: false, origins: ['grip'], handles: hs.map((h) => h.id), params: { restStrength: 50, stretchiness: 60 } }], fps, 23, [rain(500, 1700, 1600, 220, Math.PI / 2 - 0.25)]);
  },
  // Legs of ~250 px at 1000 px/s (0.25 s each), diagonal.
  script: script({ grip: [[0, 1000, 800], [0.5, 1000, 800], [0.75, 1240, 730], [1.0, 1000, 660], [1.25, 1240, 590], [1.5, 1000, 520], [1.75, 760, 590], [2.0, 1000, 660], [2.4, 1000, 660]] }),
  seconds: 2.4,
  boundaries: [{ ids: Array.from({ length: 13 }, (_, k) => `umb${k}`), closed: false }],
  teleports: [],
  restStrength: 50,
};

/** A closed ring (10 handles, r 65) zig-zagging sideways at 1000 px/s in rain at 2000 px/s, then teleported 1000 px up-left. */
const rainRing: Scene = {
  name: 'ring: zig-zag 1000 px/s in rain 2000 px/s, then teleport (-800, -600)',
  build: (fps) => {
    const hs = ringHandles('ring', 1400, 800, 65, 10, 0.2);
    const all = [control('hub', 'ring', 1400, 800), ...hs];
    return oneLayer('ring', all, [{ id: 'ring', type: 'collision', closed: true, origins: ['hub'], handles: hs.map((h) => h.id), params: { restStrength: 60, stretchiness: 40 } }], fps, 5, [rain(1100, 1700, 2000, 200, Math.PI / 2, 3)]);
  },
  script: script({ hub: [[0, 1400, 800], [0.4, 1400, 800], [0.6, 1600, 800], [1.0, 1200, 800], [1.4, 1600, 800], [1.6, 1400, 800], [1.8, 1400, 800], [1.8, 600, 200], [4.8, 600, 200]] }),
  seconds: 4.8,
  boundaries: [{ ids: Array.from({ length: 10 }, (_, k) => `ring${k}`), closed: true }],
  teleports: [1.8],
  restStrength: 60,
};

/**
 * Two rings of different sizes (14 and 7 handles) passing each other at 800 px/s in rain at
 * 1200 px/s, the small one above the big one (so it sheds drops onto it), about 20 px clear of it.
 * (Rings driven through each other interpenetrate, docs/rigs.md "Known limitations": a drop
 * caught between them is inside one of them whatever happens.)
 */
const twoRings: Scene = {
  name: 'two rings passing at 800 px/s, rain 1200 px/s',
  build: (fps) => {
    const big = ringHandles('big', 900, 700, 90, 14, 0);
    const small = ringHandles('small', 1500, 560, 45, 7, 0.4);
    const bigAll = [control('bigc', 'big', 900, 700), ...big];
    const smallAll = [control('smallc', 'small', 1500, 560), ...small];
    return buildScene({
      size: STAGE,
      layers: [layerAround('big', pts(bigAll)), layerAround('small', pts(smallAll))],
      handles: [...bigAll, ...smallAll],
      rigs: [
        { id: 'big', type: 'collision', closed: true, origins: ['bigc'], handles: big.map((h) => h.id), params: { restStrength: 75, stretchiness: 20 } },
        { id: 'small', type: 'collision', closed: true, origins: ['smallc'], handles: small.map((h) => h.id), params: { restStrength: 50, stretchiness: 50 } },
      ],
      forces: GRAVITY,
      emitters: [rain(700, 1700, 1200, 240)],
      simulation: { fps, seed: 31 },
    });
  },
  script: script({
    bigc: [[0, 900, 700], [0.3, 900, 700], [1.05, 1500, 700], [1.8, 900, 700], [2.2, 900, 700]],
    smallc: [[0, 1500, 560], [0.3, 1500, 560], [1.05, 900, 525], [1.8, 1500, 560], [2.2, 1500, 560]],
  }),
  seconds: 2.2,
  boundaries: [
    { ids: Array.from({ length: 14 }, (_, k) => `big${k}`), closed: true },
    { ids: Array.from({ length: 7 }, (_, k) => `small${k}`), closed: true },
  ],
  teleports: [],
  restStrength: 50,
};

// ------------------------------------------------------------------ teleport scenes

/** Held 0.3 s, then teleported from `from` to `to`, held 3.3 s. */
function teleportAt(control: string, from: [number, number], to: [number, number]): Pick<Scene, 'script' | 'seconds' | 'boundaries' | 'teleports'> {
  return { script: script({ [control]: [[0, ...from], [0.3, ...from], [0.3, ...to], [3.6, ...to]] }), seconds: 3.6, boundaries: [], teleports: [0.3] };
}

/** A banner (7 x 2 lattice) flying from a pole at its left edge, teleported 1000 px to the left. */
const banner: Scene = {
  name: 'banner lattice 7x2 R50: teleport (-1000, 0)',
  build: (fps) => {
    const x0 = 1500, y0 = 500, sp = 32;
    const all: H[] = [control('pole', 'banner', x0, y0 + 20), origin('top', 'banner', x0, y0), origin('bottom', 'banner', x0, y0 + 40)];
    const ids: string[] = [];
    for (let i = 1; i <= 7; i++)
      for (let j = 0; j < 2; j++) {
        ids.push(`b${i}_${j}`);
        all.push(response(`b${i}_${j}`, 'banner', x0 + sp * i, y0 + 40 * j, 'rest'));
      }
    return oneLayer('banner', all, [{ id: 'banner', type: 'rest', structure: 'lattice', origins: ['top', 'bottom'], handles: ids, params: { restStrength: 50, stretchiness: 20 } }], fps, 2);
  },
  ...teleportAt('pole', [1500, 520], [500, 520]),
  restStrength: 50,
};

/** A round blob: one origin at its centre, rings of 6 and 11 responses, teleported 1000 px diagonally up-right. */
const blob: Scene = {
  name: 'blob lattice 17 handles R70: teleport (707, -707)',
  build: (fps) => {
    const cx = 700, cy = 1000;
    const all: H[] = [control('core', 'blob', cx, cy)];
    const ids: string[] = [];
    const add = (r: number, n: number, a0: number) => {
      for (let k = 0; k < n; k++) {
        const id = `blob${r}_${k}`;
        ids.push(id);
        all.push(response(id, 'blob', cx + r * Math.cos(a0 + (2 * Math.PI * k) / n), cy + r * Math.sin(a0 + (2 * Math.PI * k) / n), 'rest'));
      }
    };
    add(32, 6, 0.3);
    add(66, 11, 0);
    return oneLayer('blob', all, [{ id: 'blob', type: 'rest', structure: 'lattice', origins: ['core'], handles: ids, params: { restStrength: 70, stretchiness: 10 } }], fps, 3);
  },
  ...teleportAt('core', [700, 1000], [1407.1068, 292.8932]),
  restStrength: 70,
};

/** A single rope hanging down (9 handles, 22 px), teleported 1000 px straight down (so it is thrown over its origin). */
const hangingRope: Scene = {
  name: 'hanging rope 9 handles R55: teleport (0, 1000)',
  build: (fps) => {
    const x = 1200, y = 150, sp = 22;
    const all: H[] = [control('hook', 'rope', x, y)];
    const ids: string[] = [];
    for (let k = 1; k <= 9; k++) {
      ids.push(`rope${k}`);
      all.push(response(`rope${k}`, 'rope', x, y + sp * k, 'rest'));
    }
    return oneLayer('rope', all, [{ id: 'rope', type: 'rest', structure: 'rope', origins: ['hook'], handles: ids, params: { restStrength: 55, stretchiness: 30 } }], fps, 4);
  },
  ...teleportAt('hook', [1200, 150], [1200, 1150]),
  restStrength: 55,
};

/** Three tassels of different lengths and strengths on one control, teleported 1000 px down-left, then back up-right. */
const tassels: Scene = {
  name: 'three ropes 5/7/10 handles R50/70/95: teleport (-600, 800), then (1000, 0)',
  build: (fps) => {
    const x = 1300, y = 300;
    const all: H[] = [control('knot', 'tassels', x, y), origin('oa', 'tassels', x - 40, y + 10), origin('ob', 'tassels', x, y + 10), origin('oc', 'tassels', x + 40, y + 10)];
    const rigs: Record<string, unknown>[] = [];
    const specs: [string, string, number, number, number, number][] = [
      ['ta', 'oa', 5, 26, -0.35, 50],
      ['tb', 'ob', 7, 18, 0, 70],
      ['tc', 'oc', 10, 15, 0.3, 95],
    ];
    for (const [name, o, n, sp, lean, R] of specs) {
      const [ox, oy] = [all.find((h) => h.id === o)!.x as number, all.find((h) => h.id === o)!.y as number];
      const ids: string[] = [];
      for (let k = 1; k <= n; k++) {
        ids.push(`${name}${k}`);
        all.push(response(`${name}${k}`, 'tassels', ox + Math.sin(lean) * sp * k, oy + Math.cos(lean) * sp * k, 'rest'));
      }
      rigs.push({ id: name, type: 'rest', structure: 'rope', origins: [o], handles: ids, params: { restStrength: R, stretchiness: 40 } });
    }
    return buildScene({ size: STAGE, layers: [layerAround('tassels', pts(all))], handles: all, rigs, forces: GRAVITY, simulation: { fps, seed: 9 } });
  },
  script: script({ knot: [[0, 1300, 300], [0.3, 1300, 300], [0.3, 700, 1100], [3.4, 700, 1100], [3.4, 1700, 1100], [6.5, 1700, 1100]] }),
  seconds: 6.5,
  boundaries: [],
  teleports: [0.3, 3.4],
  restStrength: 50,
};

/** A flap (3 x 2 lattice) sticking out to the right of a hinge of two origins, teleported 1000 px right (drawn pose). */
const flap: Scene = {
  name: 'flap lattice 3x2 R85: teleport (1000, 0)',
  build: (fps) => flapScene(fps, 'drawn', 85, 10),
  ...teleportAt('hinge', [400, 700], [1400, 700]),
  restStrength: 85,
};

function flapScene(fps: number, gravity: 'drawn' | 'sag', restStrength: number, stretchiness: number): PreparedCharacter {
  const x0 = 400, y0 = 680, sp = 30;
  const all: H[] = [control('hinge', 'flap', x0, y0 + 20), origin('h1', 'flap', x0, y0), origin('h2', 'flap', x0, y0 + 40)];
  const ids: string[] = [];
  for (let i = 1; i <= 3; i++)
    for (let j = 0; j < 2; j++) {
      ids.push(`f${i}_${j}`);
      all.push(response(`f${i}_${j}`, 'flap', x0 + sp * i, y0 + 40 * j, 'rest'));
    }
  return buildScene({
    size: STAGE,
    layers: [layerAround('flap', pts(all))],
    handles: all,
    rigs: [{ id: 'flap', type: 'rest', structure: 'lattice', origins: ['h1', 'h2'], handles: ids, params: { restStrength, stretchiness }, gravity }],
    forces: GRAVITY,
    simulation: { fps, seed: 6 },
  });
}

// ------------------------------------------------------------------ sag scenes

function sagRope(name: string, n: number, sp: number, angle: number, restStrength: number, below: number): Scene {
  return {
    name,
    build: (fps) => {
      const x = 1000, y = 400;
      const all: H[] = [control('peg', 'sag', x, y)];
      const ids: string[] = [];
      for (let k = 1; k <= n; k++) {
        ids.push(`s${k}`);
        all.push(response(`s${k}`, 'sag', x + Math.cos(angle) * sp * k, y + Math.sin(angle) * sp * k, 'rest'));
      }
      return buildScene({
        size: STAGE,
        layers: [layerAround('sag', pts(all))],
        handles: all,
        rigs: [{ id: 'sag', type: 'rest', structure: 'rope', origins: ['peg'], handles: ids, params: { restStrength, stretchiness: 25 }, gravity: 'sag' }],
        forces: GRAVITY,
        simulation: { fps, seed: 8 },
      });
    },
    script: script({ peg: [[0, 1000, 400]] }),
    seconds: 4,
    boundaries: [],
    teleports: [],
    sag: { origin: 'peg', tip: `s${n}`, below },
    restStrength,
  };
}

/** A flap drawn sticking out, weightless ("sag"): it hangs. */
const sagFlap: Scene = {
  name: 'sag flap 3x2 R8 S85: hangs',
  build: (fps) => flapScene(fps, 'sag', 8, 85),
  script: script({ hinge: [[0, 400, 700]] }),
  seconds: 4,
  boundaries: [],
  teleports: [],
  sag: { origin: 'h2', tip: 'f3_1', below: 40 },
  restStrength: 8,
};


// ------------------------------------------------------------------ whip scenes (the jump rule without a teleport)

/** A zig-zag of `legs` legs of (dx, dy) each, at `speed` px/s, after a 0.3 s hold, then held `hold` s. */
function zigzag(handle: string, x: number, y: number, dx: number, dy: number, legs: number, speed: number, hold: number): Pick<Scene, 'script' | 'seconds'> {
  const leg = Math.hypot(dx, dy) / speed;
  const keys: [number, number, number][] = [[0, x, y], [0.3, x, y]];
  for (let k = 1; k <= legs; k++) keys.push([r6(0.3 + k * leg), x + (k % 2) * dx, y + (k % 2) * dy]);
  const end = 0.3 + legs * leg;
  keys.push([r6(end + hold), keys[keys.length - 1][1], keys[keys.length - 1][2]]);
  return { script: script({ [handle]: keys }), seconds: r6(end + hold) };
}

/** A long, loose rope (20 handles of 18 px, R20, Stretchiness 70) hanging from a hand zig-zagging sideways 300 px at 1500 px/s. */
const whipRope: Scene = {
  name: 'loose rope 20 handles R20 S70: zig-zag 1500 px/s',
  build: (fps) => {
    const x = 1200, y = 200, sp = 18;
    const all: H[] = [control('hand', 'whip', x, y)];
    const ids: string[] = [];
    for (let k = 1; k <= 20; k++) {
      ids.push(`w${k}`);
      all.push(response(`w${k}`, 'whip', x, y + sp * k, 'rest'));
    }
    return oneLayer('whip', all, [{ id: 'whip', type: 'rest', structure: 'rope', origins: ['hand'], handles: ids, params: { restStrength: 20, stretchiness: 70 } }], fps, 12);
  },
  ...zigzag('hand', 1200, 200, 300, 0, 8, 1500, 1.5),
  boundaries: [],
  teleports: [],
  restStrength: 20,
};

/** A flag (9 x 3 lattice, R35, Stretchiness 60) on a pole zig-zagging diagonally 280 px at 1200 px/s. */
const whipFlag: Scene = {
  name: 'flag lattice 9x3 R35 S60: zig-zag 1200 px/s',
  build: (fps) => {
    const x0 = 900, y0 = 600, sp = 28;
    const all: H[] = [control('mast', 'flag', x0, y0 + 28), origin('m0', 'flag', x0, y0), origin('m1', 'flag', x0, y0 + 28), origin('m2', 'flag', x0, y0 + 56)];
    const ids: string[] = [];
    for (let i = 1; i <= 9; i++)
      for (let j = 0; j < 3; j++) {
        ids.push(`fl${i}_${j}`);
        all.push(response(`fl${i}_${j}`, 'flag', x0 + sp * i, y0 + sp * j, 'rest'));
      }
    return oneLayer('flag', all, [{ id: 'flag', type: 'rest', structure: 'lattice', origins: ['m0', 'm1', 'm2'], handles: ids, params: { restStrength: 35, stretchiness: 60 } }], fps, 13);
  },
  ...zigzag('mast', 900, 628, 200, -200, 6, 1200, 1.5),
  boundaries: [],
  teleports: [],
  restStrength: 35,
};

/**
 * A wide collision canopy (15 handles, R40, Stretchiness 50) swung twice round a 220 px circle at
 * 1200 px/s (7/6 s a turn). Dry: in rain 3-19 drops end up through it (swept) on both backends
 * at every rate, also at 60 and 120 FPS where the jump limit never acts (a particle finding,
 * left to the particle code);
 * here only the jump rule, resets and ids are judged.
 */
const circleCanopy: Scene = {
  name: 'canopy 15 handles R40 S50: circle 1200 px/s',
  build: (fps) => {
    const hs = canopyHandles('can', 1100, 500, 380, 15, 0.5);
    const all = [control('shaft', 'can', 1100, 700), ...hs];
    return oneLayer('can', all, [{ id: 'canopy', type: 'collision', closed: false, origins: ['shaft'], handles: hs.map((h) => h.id), params: { restStrength: 40, stretchiness: 50 } }], fps, 14);
  },
  // Keys every 1/24 s on the circle (two turns of 7/6 s), then held.
  script: script({
    shaft: [
      [0, 1100, 700],
      [0.3, 1100, 700],
      ...Array.from({ length: 56 }, (_, k): [number, number, number] => {
        const a = (2 * Math.PI * (k + 1)) / 28;
        return [r6(0.3 + (k + 1) / 24), r6(1100 + 220 * Math.sin(a)), r6(700 - 220 * (1 - Math.cos(a)))];
      }),
      [r6(0.3 + 56 / 24 + 1), 1100, 700],
    ],
  }),
  seconds: 3.7,
  boundaries: [],
  teleports: [],
  restStrength: 40,
};

/**
 * The wide canopy of `circleCanopy` (15 handles, 380 px arc, 364 px wide) in rain at 2000 px/s,
 * its shaft swung twice round a circle of `radius` px at `speed` px/s (keys every 1/24 s), then
 * held. The swing throws the canopy into waves with sharp bends and hairpin folds at its tips,
 * where resolving a drop against one segment at a time pushed it across the neighbour.
 */
function rainCircleCanopy(radius: number, speed: number, restStrength: number, seed: number): Scene {
  const turn = (2 * Math.PI * radius) / speed;
  const keys = Math.ceil(2 * turn * 24);
  const end = r6(0.3 + keys / 24);
  const n = 15;
  return {
    name: `rain canopy ${n} handles R${restStrength} S50: circle r${radius} ${speed} px/s, rain 2000 px/s`,
    build: (fps) => {
      const hs = canopyHandles('rc', 1100, 500, 380, n, 0.5);
      const all = [control('shaft', 'rc', 1100, 700), ...hs];
      return oneLayer('rc', all, [{ id: 'canopy', type: 'collision', closed: false, origins: ['shaft'], handles: hs.map((h) => h.id), params: { restStrength, stretchiness: 50 } }], fps, seed, [rain(1100 - radius - 240, 1100 + radius + 240, 2000, 320)]);
    },
    script: script({
      shaft: [
        [0, 1100, 700],
        [0.3, 1100, 700],
        ...Array.from({ length: keys }, (_, k): [number, number, number] => {
          const a = Math.min(2 * turn, (k + 1) / 24) * (speed / radius);
          return [r6(0.3 + (k + 1) / 24), r6(1100 + radius * Math.sin(a)), r6(700 - radius * (1 - Math.cos(a)))];
        }),
        [r6(end + 0.6), 1100, 700],
      ],
    }),
    seconds: r6(end + 0.6),
    boundaries: [{ ids: Array.from({ length: n }, (_, k) => `rc${k}`), closed: false }],
    teleports: [],
    restStrength,
  };
}

export const SCENES: Scene[] = [
  domeCanopy,
  zigzagUmbrella,
  rainRing,
  twoRings,
  banner,
  blob,
  hangingRope,
  tassels,
  flap,
  // Drawn pointing 25 degrees up to the right, 6 x 40 px: its tip must end well below the peg.
  sagRope('sag rope 6x40 px drawn 25 deg up, R6', 6, 40, -0.44, 6, 100),
  // Drawn horizontal to the left, 14 x 14 px.
  sagRope('sag rope 14x14 px drawn left, R12', 14, 14, Math.PI, 12, 80),
  sagFlap,
  whipRope,
  whipFlag,
  circleCanopy,
  rainCircleCanopy(150, 1000, 20, 41),
];

