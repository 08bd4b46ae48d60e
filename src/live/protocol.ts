/**
 * Live output (docs/live-output.md): the editor window sends what its stage shows to output pages
 * (live.html) in the same browser over a BroadcastChannel. Once per character: the document, each
 * layer's triangles, UVs and image bytes. Then once per displayed frame: every layer's deformed
 * vertices in one Float32Array (layers in `character.layers` order) and the particles, stamped with
 * the sender's clock so the output page can measure the latency.
 */
import type { CharacterDocument } from '../core/format/types';

export const LIVE_CHANNEL = 'secondary-motion:live';

export interface LiveLayer {
  id: string;
  /** Rest vertices, x,y interleaved (their count gives the layer's slice of each frame). */
  rest: Float32Array;
  uv: Float32Array;
  triangles: Uint32Array;
  /** PNG bytes of the layer's image; null draws it white. */
  image: Uint8Array | null;
}

export interface LiveCharacter {
  type: 'character';
  /** Bumped on every new character or geometry; frames of another version are ignored. */
  version: number;
  doc: CharacterDocument;
  layers: LiveLayer[];
}

export interface LiveFrame {
  type: 'frame';
  version: number;
  frame: number;
  /** performance.timeOrigin + performance.now() in the editor when the frame was drawn there (ms). */
  sent: number;
  vertices: Float32Array;
  /** Particles, x,y interleaved. */
  particles: Float32Array;
}

/** An output page is listening (sent on opening and every second); `needCharacter` when it has none of the current version. */
export interface LiveHello {
  type: 'hello';
  needCharacter: boolean;
}

/** The editor is closing: the output page keeps the last frame and says so. */
export interface LiveBye {
  type: 'bye';
}

export type LiveMessage = LiveCharacter | LiveFrame | LiveHello | LiveBye;

/** Wall-clock milliseconds comparable between windows of one browser (both share the clock). */
export const wallNow = (): number => performance.timeOrigin + performance.now();

/** Where each layer's vertices sit in a frame's Float32Array. */
export function layerOffsets(layers: { rest: Float32Array }[]): { offsets: number[]; total: number } {
  const offsets: number[] = [];
  let total = 0;
  for (const l of layers) {
    offsets.push(total);
    total += l.rest.length;
  }
  return { offsets, total };
}

/** Output page options from its query: ?size=WxH&bg=transparent|green|blue|magenta|#rrggbb. */
export interface LiveOptions {
  size: [number, number] | null;
  background: string | null;
  hud: boolean;
}

const NAMED: Record<string, string> = { green: '#00ff00', blue: '#0000ff', magenta: '#ff00ff' };

export function parseLiveOptions(search: string): LiveOptions {
  const q = new URLSearchParams(search);
  const size = q.get('size');
  let parsed: [number, number] | null = null;
  if (size) {
    const m = /^(\d{2,5})x(\d{2,5})$/.exec(size);
    if (!m) throw new Error(`?size=${size}: expected WIDTHxHEIGHT in pixels, like 1280x720`);
    parsed = [Number(m[1]), Number(m[2])];
  }
  const bg = (q.get('bg') ?? 'transparent').toLowerCase();
  let background: string | null = null;
  if (bg !== 'transparent') {
    background = NAMED[bg] ?? bg;
    if (!/^#[0-9a-f]{6}$/.test(background)) throw new Error(`?bg=${bg}: expected transparent, green, blue, magenta or #rrggbb`);
  }
  return { size: parsed, background, hud: q.has('hud') };
}
