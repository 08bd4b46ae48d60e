/**
 * Review scenes for issue 10, written without looking at tests/rigs/acceptanceScenes.ts or the
 * examples' rigs: characters built from small synthetic PNGs (fast-png, the project's own PNG
 * library) and scripted performances. Each scene says which of the issue's criteria apply to it.
 */
import { encode } from 'fast-png';
import { encodeBase64 } from '../../src/core/util/base64';

type Json = Record<string, unknown>;
type Key = [number, number, number];

export interface SceneChecks {
  /** Collision rigs whose boundary no particle may cross (ids). */
  barriers?: string[];
  /** Rigs that must settle within `settleSeconds` after every teleport (drawn gravity, Rest >= 50). */
  settle?: string[];
  settleSeconds?: number;
  /** Rigs that may swing longer: only "no reset" and the jump rule. */
  loose?: string[];
  /** "sag" ropes: [origin handle, tip handle, minimum drop of the tip below the origin in px] at the end. */
  sag?: [string, string, number][];
  /** 120 FPS against 24 FPS on the same performance (smooth scripts only). */
  compare?: boolean;
}

export interface Scene {
  name: string;
  doc: Json;
  script: { fps: number; tracks: { handle: string; keys: Key[] }[] };
  seconds: number;
  /** Script times of the teleports (primary jumps of 1000 px). */
  teleports: number[];
  checks: SceneChecks;
}

/** An RGBA PNG of w x h, opaque where inside(x, y) (pixel centres, layer-local), as a data URL. */
export function shapePng(w: number, h: number, inside: (x: number, y: number) => boolean, rgb: [number, number, number] = [90, 120, 200]): string {
  const data = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      if (!inside(x + 0.5, y + 0.5)) continue;
      const o = 4 * (y * w + x);
      data[o] = rgb[0];
      data[o + 1] = rgb[1];
      data[o + 2] = rgb[2];
      data[o + 3] = 255;
    }
  }
  return `data:image/png;base64,${encodeBase64(encode({ width: w, height: h, data, channels: 4, depth: 8 }))}`;
}

const DROP = shapePng(6, 6, (x, y) => (x - 3) ** 2 + (y - 3) ** 2 <= 9, [40, 80, 220]);
const GRAVITY = { gravity: { magnitude: 980, direction: Math.PI / 2 } };

function doc(name: string, size: [number, number], layers: Json[], handles: Json[], rigs: Json[], extra: Json = {}): Json {
  return { format: 'secondary-motion/character', version: 1, name, size, layers, handles, rigs, forces: GRAVITY, ...extra };
}
/** A scene of one document driven by tracks. */
function scene(name: string, size: [number, number], parts: { layers: Json[]; handles: Json[]; rigs: Json[]; extra?: Json }, tracks: { handle: string; keys: Key[] }[], seconds: number, teleports: number[], checks: SceneChecks): Scene {
  return { name, doc: doc(name, size, parts.layers, parts.handles, parts.rigs, parts.extra), script: { fps: 24, tracks }, seconds, teleports, checks };
}
const control = (id: string, layer: string, x: number, y: number): Json => ({ id, kind: 'control', layer, x, y });
const origin = (id: string, layer: string, x: number, y: number): Json => ({ id, kind: 'origin', layer, x, y });
const response = (id: string, layer: string, x: number, y: number, tag: string): Json => ({ id, kind: 'response', layer, x, y, tags: [tag] });
const weld = (id: string, layer: string, x: number, y: number): Json => ({ id, kind: 'attachment', layer, x, y, attach: 'weld' });
const round1 = (v: number) => Math.round(v * 10) / 10;

/** Key times are whole 24 FPS frames, so every rate samples the same corners (and teleports). */
const snap = (t: number) => Math.round(t * 24) / 24;

/** Keys of a path through `points` at about `speed` px/s from time t0 (times snapped to 1/24 s). */
function path(t0: number, points: [number, number][], speed: number): Key[] {
  const keys: Key[] = [[snap(t0), points[0][0], points[0][1]]];
  let t = snap(t0);
  for (let i = 1; i < points.length; i++) {
    t += Math.hypot(points[i][0] - points[i - 1][0], points[i][1] - points[i - 1][1]) / speed;
    keys.push([snap(t), points[i][0], points[i][1]]);
  }
  return keys;
}
const lastT = (keys: Key[]) => keys[keys.length - 1][0];
/**
 * `turns` circles of radius r (one a second: 2 pi r px/s) starting at (x, y), the circle's rightmost
 * point, clockwise on screen; 24 keys a turn, one per 24 FPS frame.
 */
function circle(t0: number, x: number, y: number, r: number, turns: number): Key[] {
  const keys: Key[] = [];
  for (let i = 0; i <= 24 * turns; i++) {
    const a = (2 * Math.PI * i) / 24;
    keys.push([snap(t0) + i / 24, round1(x - r + r * Math.cos(a)), round1(y + r * Math.sin(a))]);
  }
  return keys;
}
/** Appends `more` (a path starting where `keys` ends) to `keys`. */
function then(keys: Key[], more: Key[]): Key[] {
  return [...keys, ...more.slice(1)];
}

/** Rain along the top of the stage: drops reach about 2000 px/s near the bottom. */
function rain(id: string, x0: number, x1: number, rate: number, speed = 1500): Json {
  return { id, a: [x0, -20], b: [x1, -20], direction: Math.PI / 2, speed, rate, lifetime: 1.4, radius: 3, bounce: 0.2, friction: 0.1, image: DROP };
}

/**
 * Umbrella canopy: an open collision rig of `n` handles along a dome (chord 260 px, 70 px high) on
 * a 12 px band, its handle (control) below the middle; origins at the canopy's top.
 */
function canopyCharacter(name: string, n: number, rest: number, stretch: number, moves: (cx: number, cy: number) => Key[], seconds: number): Scene {
  const W = 1400, H = 900, cx = 700, top = 380, half = 130, rise = 70;
  const lx = cx - half - 10, ly = top - 10;
  const dome = (x: number) => top + rise - rise * Math.sqrt(Math.max(0, 1 - ((x - cx) / half) ** 2));
  const img = shapePng(2 * half + 20, rise + 130, (x, y) => {
    const gx = x + lx, gy = y + ly;
    const edge = dome(Math.min(cx + half, Math.max(cx - half, gx)));
    const onBand = Math.abs(gx - cx) <= half && gy >= edge - 2 && gy <= edge + 12;
    const onShaft = Math.abs(gx - cx) <= 5 && gy >= top && gy <= top + rise + 120;
    return onBand || onShaft;
  });
  const handles: Json[] = [control('grip', 'canopy', cx, top + rise + 110), origin('o1', 'canopy', cx - 30, dome(cx - 30) + 5), origin('o2', 'canopy', cx + 30, dome(cx + 30) + 5)];
  const edge: string[] = [];
  for (let i = 0; i < n; i++) {
    const x = round1(cx - half + (2 * half * i) / (n - 1));
    const id = `e${i}`;
    edge.push(id);
    handles.push(response(id, 'canopy', x, round1(dome(x) + 1), 'collision'));
  }
  const rigs = [{ id: 'canopy', type: 'collision', closed: false, origins: ['o1', 'o2'], handles: edge, params: { stretchiness: stretch, restStrength: rest } }];
  const layers = [{ id: 'canopy', image: img, x: lx, y: ly, parent: null, order: 0, mesh: { spacing: 10 } }];
  return {
    name,
    doc: doc(name, [W, H], layers, handles, rigs, { emitters: [rain('rain', 0, W, 70)] }),
    script: { fps: 24, tracks: [{ handle: 'grip', keys: moves(cx, top + rise + 110) }] },
    seconds,
    teleports: [],
    checks: { barriers: ['canopy'] },
  };
}

/** Canopy moved sideways at 1000 px/s, then thrust up at 800 px/s and back down, in rain. */
export function canopySweep(): Scene {
  return canopyCharacter('canopy-sweep', 11, 60, 30, (x, y) => {
    let k = path(0.6, [[x, y], [x + 450, y], [x - 450, y], [x, y]], 1000);
    k = then(k, path(lastT(k), [[x, y], [x, y - 300], [x, y + 150], [x, y]], 800));
    return [[0, x, y], ...k];
  }, 4);
}

/** Canopy swung round circles of 110 px at 690 px/s (about 1.0 s a turn), in rain. */
export function canopyCircle(): Scene {
  return canopyCharacter('canopy-circle', 11, 60, 30, (x, y) => [[0, x, y], ...circle(0.625, x, y, 110, 3)], 4.5);
}

/** The same canopy round circles of 160 px at 1000 px/s. */
export function canopyCircleFast(): Scene {
  return canopyCharacter('canopy-circle-fast', 11, 60, 30, (x, y) => [[0, x, y], ...circle(0.625, x, y, 160, 3)], 4.5);
}

/** A looser canopy of 15 handles (Rest 40, Stretchiness 50) round the same 1000 px/s circles. */
export function canopyCircleLoose(): Scene {
  return canopyCharacter('canopy-circle-loose', 15, 40, 50, (x, y) => [[0, x, y], ...circle(0.625, x, y, 160, 3)], 4.5);
}

/**
 * A cup: an open collision rig of 9 handles along a U (walls 120 px, 140 px wide), filled by a
 * narrow stream of drops, then shaken sideways and up and down at up to 900 px/s.
 */
export function cupShake(): Scene {
  const W = 1200, H = 900, cx = 600, rim = 400, half = 70, depth = 120;
  const lx = cx - half - 10, ly = rim - 10;
  const img = shapePng(2 * half + 20, depth + 80, (x, y) => {
    const gx = x + lx, gy = y + ly;
    const wall = Math.abs(Math.abs(gx - cx) - half) <= 6 && gy >= rim && gy <= rim + depth;
    const floor = Math.abs(gx - cx) <= half + 6 && gy >= rim + depth - 6 && gy <= rim + depth + 6;
    const stem = Math.abs(gx - cx) <= 6 && gy >= rim + depth && gy <= rim + depth + 60;
    return wall || floor || stem;
  }, [200, 140, 60]);
  const u: [number, number][] = [[cx - half, rim + 2], [cx - half, rim + 60], [cx - half, rim + depth - 2], [cx - 35, rim + depth], [cx, rim + depth], [cx + 35, rim + depth], [cx + half, rim + depth - 2], [cx + half, rim + 60], [cx + half, rim + 2]];
  const handles: Json[] = [control('stem', 'cup', cx, rim + depth + 50), origin('o1', 'cup', cx - 20, rim + depth + 3), origin('o2', 'cup', cx + 20, rim + depth + 3)];
  const wall = u.map(([x, y], i) => {
    handles.push(response(`w${i}`, 'cup', x, y, 'collision'));
    return `w${i}`;
  });
  const rigs = [{ id: 'cup', type: 'collision', closed: false, origins: ['o1', 'o2'], handles: wall, params: { stretchiness: 20, restStrength: 80 } }];
  const fill = { id: 'fill', a: [cx - 40, rim - 60], b: [cx + 40, rim - 60], direction: Math.PI / 2, speed: 200, rate: 40, lifetime: 4, radius: 4, bounce: 0.1, friction: 0.3, image: DROP };
  const sx = cx, sy = rim + depth + 50;
  let k: Key[] = [[0, sx, sy], [1.2, sx, sy]];
  k = then(k, path(1.2, [[sx, sy], [sx + 60, sy], [sx - 60, sy], [sx + 60, sy], [sx - 60, sy], [sx, sy]], 900));
  k = then(k, path(lastT(k), [[sx, sy], [sx, sy - 40], [sx, sy + 40], [sx, sy - 40], [sx, sy]], 700));
  return scene('cup-shake', [W, H], { layers: [{ id: 'cup', image: img, x: lx, y: ly, parent: null, order: 0, mesh: { spacing: 10 } }], handles, rigs, extra: { emitters: [fill] } }, [{ handle: 'stem', keys: k }], 3.5, [], { barriers: ['cup'] });
}

/** n handles on a circle of radius r about (cx, cy), clockwise on screen from the top. */
function ringPoints(cx: number, cy: number, r: number, n: number): [number, number][] {
  return Array.from({ length: n }, (_, i) => [round1(cx + r * Math.sin((2 * Math.PI * i) / n)), round1(cy - r * Math.cos((2 * Math.PI * i) / n))] as [number, number]);
}

/**
 * Two linked rings (closed collision rigs of 12 and 8 handles) on one hoop layer, 14 px apart, in
 * rain, carried round a circle at 700 px/s and zig-zagged sideways at 900 px/s, then teleported.
 */
export function linkedRings(single = false, dry = false): Scene {
  const W = 1700, H = 900, ax = 500, ay = 420, ra = 55, bx = ax + ra + 14 + 38, by = ay, rb = 38;
  const lx = ax - ra - 10, ly = ay - ra - 10;
  const img = shapePng(2 * ra + 14 + 2 * rb + 20, 2 * ra + 20, (x, y) => {
    const gx = x + lx, gy = y + ly;
    const da = Math.hypot(gx - ax, gy - ay), db = Math.hypot(gx - bx, gy - by);
    return Math.abs(da - ra) <= 7 || Math.abs(db - rb) <= 7 || (Math.abs(gy - ay) <= 4 && gx >= ax + ra && gx <= bx - rb);
  }, [220, 170, 40]);
  const handles: Json[] = [control('hoop', 'rings', ax + ra + 7, ay), origin('oa', 'rings', ax + ra - 3, ay + 20)];
  const a = ringPoints(ax, ay, ra, 12).map(([x, y], i) => (handles.push(response(`a${i}`, 'rings', x, y, 'collision')), `a${i}`));
  const rigs = [{ id: 'ring-a', type: 'collision', closed: true, origins: ['oa'], handles: a, params: { stretchiness: 40, restStrength: 70 } }];
  if (!single) {
    handles.push(origin('ob', 'rings', bx - rb + 3, by - 12));
    const b = ringPoints(bx, by, rb, 8).map(([x, y], i) => (handles.push(response(`b${i}`, 'rings', x, y, 'collision')), `b${i}`));
    rigs.push({ id: 'ring-b', type: 'collision', closed: true, origins: ['ob'], handles: b, params: { stretchiness: 40, restStrength: 55 } });
  }
  const ids = rigs.map((r) => r.id);
  const name = (single ? 'ring-teleport' : 'linked-rings') + (dry ? '-dry' : '');
  const sx = ax + ra + 7, sy = ay;
  let k: Key[] = [[0, sx, sy], ...circle(0.5, sx, sy, 120, 2)];
  k = then(k, path(lastT(k), [[sx, sy], [sx + 250, sy], [sx - 100, sy], [sx + 250, sy], [sx - 100, sy]], 900));
  const tp = snap(lastT(k) + 0.3);
  k.push([tp, sx - 100, sy], [tp, sx + 900, sy]); // a 1000 px teleport
  return {
    name,
    doc: doc(name, [W, H], [{ id: 'rings', image: img, x: lx, y: ly, parent: null, order: 0, mesh: { spacing: 10 } }], handles, rigs, dry ? {} : { emitters: [rain('rain', 0, W, 90)] }),
    script: { fps: 24, tracks: [{ handle: 'hoop', keys: k }] },
    seconds: tp + 3.2,
    teleports: [tp],
    checks: dry ? { settle: ids, settleSeconds: 3 } : { barriers: ids },
  };
}

/** One ring (the linked pair's larger one) alone, same performance, without rain (settling). */
export function ringTeleport(): Scene {
  return linkedRings(true, true);
}

/**
 * A flag on a pole: the pole (control at its foot) carries a 220 x 130 flag welded at its top,
 * held by a rest lattice of 12 responses (Rest 35, loose) and waved in fast zig-zags.
 */
export function poleFlag(): Scene {
  const W = 1400, H = 900, px = 300, py = 250;
  const pole = shapePng(16, 380, () => true, [120, 80, 40]);
  const flag = shapePng(224, 130, () => true, [200, 40, 40]);
  const handles: Json[] = [
    control('foot', 'pole', px + 8, py + 360),
    weld('hoist', 'flag', px + 14, py + 65),
    origin('top', 'flag', px + 14, py + 4),
    origin('bottom', 'flag', px + 14, py + 126),
  ];
  const cloth: string[] = [];
  for (const x of [70, 125, 180, 232]) for (const y of [6, 65, 124]) {
    const id = `c${x}-${y}`;
    cloth.push(id);
    handles.push(response(id, 'flag', px + x, py + y, 'rest'));
  }
  const layers = [
    { id: 'pole', image: pole, x: px, y: py, parent: null, order: 0 },
    { id: 'flag', image: flag, x: px + 12, y: py, parent: 'pole', order: 1 },
  ];
  const rigs = [{ id: 'flag', type: 'rest', structure: 'lattice', origins: ['hoist', 'top', 'bottom'], handles: cloth, params: { stretchiness: 45, restStrength: 35 } }];
  const fx = px + 8, fy = py + 360;
  let k: Key[] = [[0, fx, fy], ...path(0.375, [[fx, fy], [fx + 500, fy], [fx, fy], [fx + 500, fy], [fx + 250, fy]], 1000)];
  k = then(k, path(lastT(k), [[fx + 250, fy], [fx + 250, fy - 200], [fx + 250, fy + 100], [fx + 250, fy - 200], [fx + 250, fy]], 800));
  return scene('pole-flag', [W, H], { layers, handles, rigs }, [{ handle: 'foot', keys: k }], lastT(k) + 1.5, [], { loose: ['flag'], compare: true });
}

/** A streamer (follow chain of 7) on a stick, swung round circles at 900 px/s and stopped. */
export function streamer(): Scene {
  const W = 1200, H = 900, sx = 600, sy = 300;
  const stick = shapePng(14, 200, () => true, [90, 60, 30]);
  const ribbon = shapePng(260, 22, () => true, [40, 170, 90]);
  const handles: Json[] = [control('hand', 'stick', sx + 7, sy + 190), weld('tie', 'ribbon', sx + 10, sy + 11), origin('root', 'ribbon', sx + 14, sy + 11)];
  const chain: string[] = [];
  for (let i = 1; i <= 7; i++) {
    chain.push(`r${i}`);
    handles.push(response(`r${i}`, 'ribbon', sx + 14 + i * 35, sy + 11, 'trailing'));
  }
  const layers = [
    { id: 'stick', image: stick, x: sx, y: sy, parent: null, order: 0 },
    { id: 'ribbon', image: ribbon, x: sx + 4, y: sy, parent: 'stick', order: 1 },
  ];
  const rigs = [{ id: 'streamer', type: 'follow', origin: 'root', handles: chain, params: { stretchiness: 55, followStrength: 70, followReturnDuration: 24 } }];
  const hx = sx + 7, hy = sy + 190;
  const k: Key[] = [[0, hx, hy], ...circle(0.375, hx, hy, 140, 2)];
  return scene('streamer', [W, H], { layers, handles, rigs }, [{ handle: 'hand', keys: k }], lastT(k) + 1.2, [], { loose: ['streamer'], compare: true });
}

/**
 * Three jelly blobs (disc r 60, a rest lattice of 12 on a ring and 1 centre origin + 2 inner
 * origins) at Rest 50, 80 and 100 on one tray: thrown at 1000 px/s, then teleported 1000 px
 * sideways and 1000 px back diagonally.
 */
export function jellyTray(stretch = 30): Scene {
  const W = 1800, H = 1100, y0 = 300, xs = [260, 420, 580], strengths = [50, 80, 100];
  const layers: Json[] = [{ id: 'tray', image: shapePng(500, 16, () => true, [100, 100, 100]), x: 170, y: y0 + 70, parent: null, order: 0 }];
  const handles: Json[] = [control('tray-grip', 'tray', 420, y0 + 78)];
  const rigs: Json[] = [];
  xs.forEach((x, j) => {
    const id = `blob${strengths[j]}`;
    layers.push({ id, image: shapePng(130, 130, (u, v) => (u - 65) ** 2 + (v - 65) ** 2 <= 62 ** 2, [80, 200 - 40 * j, 120]), x: x - 65, y: y0 - 65, parent: 'tray', order: j + 1 });
    handles.push(weld(`${id}-seat`, id, x, y0 + 58), origin(`${id}-o1`, id, x - 20, y0 + 30), origin(`${id}-o2`, id, x + 20, y0 + 30));
    const resp: string[] = [];
    ringPoints(x, y0, 52, 10).forEach(([hx, hy], i) => {
      if (hy > y0 + 40) return; // the seat holds the bottom
      resp.push(`${id}-r${i}`);
      handles.push(response(`${id}-r${i}`, id, hx, hy, 'rest'));
    });
    resp.push(`${id}-c`);
    handles.push(response(`${id}-c`, id, x, y0 - 10, 'rest'));
    rigs.push({ id, type: 'rest', structure: 'lattice', origins: [`${id}-seat`, `${id}-o1`, `${id}-o2`], handles: resp, params: { stretchiness: stretch, restStrength: strengths[j] } });
  });
  const gx = 420, gy = y0 + 78;
  let k: Key[] = [[0, gx, gy], ...path(0.4, [[gx, gy], [gx + 300, gy - 150], [gx + 300, gy - 150]], 1000)];
  const t1 = snap(lastT(k) + 0.6);
  k.push([t1, gx + 300, gy - 150], [t1, gx + 1300, gy - 150]);
  const t2 = t1 + 3.2;
  k.push([t2, gx + 1300, gy - 150], [t2, gx + 700, gy + 650]);
  return scene(stretch === 30 ? 'jelly-tray' : `jelly-tray-s${stretch}`, [W, H], { layers, handles, rigs }, [{ handle: 'tray-grip', keys: k }], t2 + 3.2, [t1, t2], { settle: rigs.map((r) => r.id as string), settleSeconds: 3 });
}

/**
 * Tentacles: two rest ropes (9 handles, 280 px, drawn hanging down and at 40° down-right) on a
 * head, Rest 60 and a loose one at Rest 15, teleported 1000 px sideways, then 1000 px up-left.
 */
export function tentacles(): Scene {
  const W = 1800, H = 1200, hx = 400, hy = 300;
  const layers: Json[] = [{ id: 'head', image: shapePng(120, 80, (u, v) => ((u - 60) / 60) ** 2 + ((v - 40) / 40) ** 2 <= 1, [150, 60, 160]), x: hx - 60, y: hy - 40, parent: null, order: 5 }];
  const handles: Json[] = [control('head-c', 'head', hx, hy)];
  const rigs: Json[] = [];
  const arms: [string, number, number, number][] = [['down60', Math.PI / 2, 60, -25], ['slant60', (40 * Math.PI) / 180, 60, 25], ['loose15', (110 * Math.PI) / 180, 15, 0]];
  arms.forEach(([id, ang, rest, dx], j) => {
    const ox = hx + dx, oy = hy + 20, L = 280, n = 9;
    const ux = Math.cos(ang), uy = Math.sin(ang);
    const pad = 14;
    const xsA = [ox, ox + L * ux], ysA = [oy, oy + L * uy];
    const lx = Math.floor(Math.min(...xsA) - pad), ly = Math.floor(Math.min(...ysA) - pad);
    const w = Math.ceil(Math.max(...xsA) + pad) - lx, h = Math.ceil(Math.max(...ysA) + pad) - ly;
    const img = shapePng(w, h, (u, v) => {
      const px = u + lx - ox, py = v + ly - oy;
      const along = px * ux + py * uy, across = -px * uy + py * ux;
      return along >= -8 && along <= L + 6 && Math.abs(across) <= 9;
    }, [170, 70 + 40 * j, 190]);
    layers.push({ id, image: img, x: lx, y: ly, parent: 'head', order: j });
    handles.push(weld(`${id}-w`, id, ox, oy), origin(`${id}-o`, id, round1(ox + 4 * ux), round1(oy + 4 * uy)));
    const rope: string[] = [];
    for (let i = 1; i <= n - 1; i++) {
      rope.push(`${id}-${i}`);
      handles.push(response(`${id}-${i}`, id, round1(ox + 4 * ux + ((L - 4) * i * ux) / (n - 1)), round1(oy + 4 * uy + ((L - 4) * i * uy) / (n - 1)), 'rest'));
    }
    rigs.push({ id, type: 'rest', structure: 'rope', origins: [`${id}-o`], handles: rope, params: { stretchiness: 20, restStrength: rest } });
  });
  let k: Key[] = [[0, hx, hy], ...path(0.4, [[hx, hy], [hx + 200, hy + 100], [hx, hy]], 700)];
  const t1 = snap(lastT(k) + 0.5);
  k.push([t1, hx, hy], [t1, hx + 1000, hy]);
  const t2 = t1 + 3.3;
  k.push([t2, hx + 1000, hy], [t2, hx + 400, hy + 800]);
  return scene('tentacles', [W, H], { layers, handles, rigs }, [{ handle: 'head-c', keys: k }], t2 + 3.3, [t1, t2], { settle: ['down60', 'slant60'], loose: ['loose15'], settleSeconds: 3 });
}

/**
 * "Sag" ropes: a horizontal 240 px rope (Rest 30), one drawn 25° above horizontal (Rest 20) and a
 * stiffer horizontal one (Rest 50), all `"gravity": "sag"`, on a beam that moves a little then
 * holds still. `minDrop` is the tip's drop below its origin required at the end.
 */
export function sagRopes(): Scene {
  const W = 1200, H = 900, bx = 300, by = 200;
  const layers: Json[] = [{ id: 'beam', image: shapePng(600, 20, () => true, [110, 110, 110]), x: bx - 20, y: by - 10, parent: null, order: 5 }];
  const handles: Json[] = [control('beam-c', 'beam', bx + 280, by)];
  const rigs: Json[] = [];
  const sag: [string, string, number][] = [];
  const ropes: [string, number, number, number, number][] = [['flat30', 0, 30, 0, 60], ['up20', (-25 * Math.PI) / 180, 20, 250, 30], ['flat50', 0, 50, 0, 24]];
  ropes.forEach(([id, ang, rest, dx, minDrop], j) => {
    const ox = bx + dx + (j === 2 ? 0 : 0), oy = by + (j === 2 ? 300 : 0), L = 240, n = 7;
    const ux = Math.cos(ang), uy = Math.sin(ang);
    const pad = 12;
    const lx = Math.floor(Math.min(ox, ox + L * ux) - pad), ly = Math.floor(Math.min(oy, oy + L * uy) - pad);
    const w = Math.ceil(Math.max(ox, ox + L * ux) + pad) - lx, h = Math.ceil(Math.max(oy, oy + L * uy) + pad) - ly;
    const img = shapePng(w, h, (u, v) => {
      const px = u + lx - ox, py = v + ly - oy;
      const along = px * ux + py * uy, across = -px * uy + py * ux;
      return along >= -8 && along <= L + 6 && Math.abs(across) <= 6;
    }, [60, 60 + 50 * j, 60]);
    // flat50 hangs from its own post (a second top-level layer moved by the same script).
    const parent = j === 2 ? null : 'beam';
    layers.push({ id, image: img, x: lx, y: ly, parent, order: j });
    if (j === 2) handles.push(control('post-c', id, ox - 4, oy));
    else handles.push(weld(`${id}-w`, id, ox, oy));
    handles.push(origin(`${id}-o`, id, round1(ox + 3 * ux), round1(oy + 3 * uy)));
    const rope: string[] = [];
    for (let i = 1; i < n; i++) {
      rope.push(`${id}-${i}`);
      handles.push(response(`${id}-${i}`, id, round1(ox + 3 * ux + ((L - 3) * i * ux) / (n - 1)), round1(oy + 3 * uy + ((L - 3) * i * uy) / (n - 1)), 'rest'));
    }
    rigs.push({ id, type: 'rest', structure: 'rope', origins: [`${id}-o`], handles: rope, gravity: 'sag', params: { stretchiness: 30, restStrength: rest } });
    sag.push([`${id}-o`, rope[rope.length - 1], minDrop]);
  });
  const cx = bx + 280, cy = by;
  const k: Key[] = [[0, cx, cy], ...path(0.5, [[cx, cy], [cx + 150, cy], [cx, cy]], 600)];
  const p: Key[] = [[0, bx - 4, by + 300], ...path(0.5, [[bx - 4, by + 300], [bx + 146, by + 300], [bx - 4, by + 300]], 600)];
  return scene('sag-ropes', [W, H], { layers, handles, rigs }, [{ handle: 'beam-c', keys: k }, { handle: 'post-c', keys: p }], lastT(k) + 4, [], { sag, loose: ['flat30', 'up20', 'flat50'], compare: true });
}

export const SCENES: (() => Scene)[] = [canopySweep, canopyCircle, canopyCircleFast, canopyCircleLoose, cupShake, () => linkedRings(true), ringTeleport, () => linkedRings(), () => linkedRings(false, true), poleFlag, streamer, jellyTray, () => jellyTray(80), tentacles, sagRopes];
