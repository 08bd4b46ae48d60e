/**
 * Share links: a take (and, when it fits, its character) in the URL fragment, never sent to a
 * server. Format (docs/takes.md, "Share links"):
 *   #take=1.<checksum>.<payload>
 * payload = base64url(deflate(JSON)), checksum = FNV-1a 64 of the JSON text (catches truncated
 * or altered links before anything is parsed). Opening a link only inflates (with an output cap),
 * parses JSON and validates it: nothing in it is ever run, and an embedded character may carry
 * its images only as data:image/png;base64 URLs (nothing is fetched on its behalf).
 */
import { Inflate, deflateSync, strFromU8, strToU8 } from 'fflate';
import { hashString } from '../core/util/hash';
import { Base64Error, decodeBase64, encodeBase64 } from '../core/util/base64';
import { pngDataUrl } from './images';
import { ValidationError } from '../core/format/check';
import { parseTake } from '../core/take/validate';
import type { Take } from '../core/take/types';
import type { CharacterDocument } from '../core/format/types';

export const SHARE_PARAM = 'take';
export const SHARE_VERSION = 1;
/** Longest link fragment written or read (characters): browsers and chat apps keep links this long. */
export const MAX_LINK_CHARS = 1_500_000;
/** A link whose character would push it past this many characters carries the take alone. */
export const EMBED_BUDGET_CHARS = 400_000;
/** Most bytes a link may inflate to (a compression bomb stops here). */
export const MAX_INFLATED_BYTES = 16 * 1024 * 1024;

export class ShareLinkError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'ShareLinkError';
  }
}

export const base64urlEncode = (bytes: Uint8Array): string => encodeBase64(bytes, { url: true });

export function base64urlDecode(text: string): Uint8Array {
  try {
    return decodeBase64(text, { url: true });
  } catch (e) {
    if (!(e instanceof Base64Error)) throw e;
    throw new ShareLinkError(e.index === null ? 'the link is damaged (its data has an impossible length; was it cut off?)' : `the link is damaged (${e.message})`);
  }
}

/** Inflates with a cap on the output size. */
function inflateCapped(data: Uint8Array, cap: number): Uint8Array {
  const chunks: Uint8Array[] = [];
  let total = 0;
  let done = false;
  const inf = new Inflate((chunk, final) => {
    total += chunk.length;
    if (total > cap) throw new ShareLinkError(`the link unpacks to more than ${cap / (1024 * 1024)} MB; refused`);
    chunks.push(chunk);
    if (final) done = true;
  });
  try {
    // Small input slices: one slice inflates to at most ~1,032 × its size, so no more than the
    // cap plus one slice's output is ever held (a bomb stops at the cap, not after inflating).
    const SLICE = 4096;
    for (let i = 0; i < data.length || i === 0; i += SLICE) inf.push(data.subarray(i, i + SLICE), i + SLICE >= data.length);
  } catch (e) {
    if (e instanceof ShareLinkError) throw e;
    throw new ShareLinkError('the link is damaged (its data does not unpack)');
  }
  if (!done) throw new ShareLinkError('the link is damaged (its data ends early; was it cut off?)');
  const out = new Uint8Array(total);
  let o = 0;
  for (const c of chunks) {
    out.set(c, o);
    o += c.length;
  }
  return out;
}

function encodePayload(value: unknown): string {
  const json = JSON.stringify(value);
  return `${SHARE_VERSION}.${hashString(json)}.${base64urlEncode(deflateSync(strToU8(json), { level: 9 }))}`;
}

export interface EncodedShare {
  /** `take=…` (to put after `#`). */
  fragment: string;
  /** Whether the character is in the link. */
  embedded: boolean;
}

/**
 * The fragment for a take; `document` (its images as data URLs) goes in when the link stays
 * within EMBED_BUDGET_CHARS. Throws ShareLinkError when even the take alone is too long.
 */
export function encodeShare(take: Take, document?: CharacterDocument): EncodedShare {
  const bare: Take = { ...take };
  delete bare.document;
  if (document) {
    const withDoc = `${SHARE_PARAM}=${encodePayload({ ...bare, document })}`;
    if (withDoc.length <= EMBED_BUDGET_CHARS) return { fragment: withDoc, embedded: true };
  }
  const fragment = `${SHARE_PARAM}=${encodePayload(bare)}`;
  if (fragment.length > MAX_LINK_CHARS) throw new ShareLinkError(`the take is too long for a link (${fragment.length} characters; at most ${MAX_LINK_CHARS}); save it as a file instead`);
  return { fragment, embedded: false };
}

/** The take fragment in a URL or hash (`#take=…`), or null when there is none. */
export function shareFragment(hashOrUrl: string): string | null {
  const i = hashOrUrl.indexOf('#');
  const hash = i >= 0 ? hashOrUrl.slice(i + 1) : hashOrUrl;
  for (const part of hash.split('&')) if (part.startsWith(`${SHARE_PARAM}=`)) return part.slice(SHARE_PARAM.length + 1);
  return null;
}

/**
 * Opens a share fragment (`take=…` or what follows it, or a whole URL): checks size, checksum,
 * unpacks with a cap, parses and validates. Throws ShareLinkError with a message for people.
 */
export function decodeShare(input: string): Take {
  const value = shareFragment(input) ?? input;
  if (value.length > MAX_LINK_CHARS) throw new ShareLinkError(`the link is too long (${value.length} characters; at most ${MAX_LINK_CHARS} are read)`);
  const m = /^(\d+)\.([0-9a-f]{16})\.([A-Za-z0-9_-]*)$/.exec(value);
  if (!m) throw new ShareLinkError('this is not a take link (expected take=<version>.<checksum>.<data>)');
  if (Number(m[1]) !== SHARE_VERSION) throw new ShareLinkError(`this take link is version ${m[1]}; this app reads version ${SHARE_VERSION}`);
  const bytes = inflateCapped(base64urlDecode(m[3]), MAX_INFLATED_BYTES);
  let json: string;
  try {
    json = strFromU8(bytes);
  } catch {
    throw new ShareLinkError('the link is damaged (its data is not text)');
  }
  if (hashString(json) !== m[2]) throw new ShareLinkError('the link is damaged (checksum mismatch: it was cut off or altered)');
  let parsed: unknown;
  try {
    parsed = JSON.parse(json);
  } catch {
    throw new ShareLinkError('the link is damaged (its data is not JSON)');
  }
  let take: Take;
  try {
    take = parseTake(parsed);
  } catch (e) {
    if (e instanceof ValidationError) throw new ShareLinkError(`the take in the link is invalid: ${e.problems.slice(0, 5).map((p) => `${p.path}: ${p.message}`).join('; ')}`);
    throw e;
  }
  if (take.document) {
    const bad = [...take.document.layers.flatMap((l) => [l.image, ...(l.alternatives ?? []).map((a) => a.image)]), ...take.document.emitters.map((e) => e.image ?? 'data:image/png;base64,')].find((u) => !/^data:image\/png;base64,[A-Za-z0-9+/=]*$/.test(u));
    if (bad !== undefined) throw new ShareLinkError('the character in the link refers to outside images; only embedded PNG images are accepted');
  }
  return take;
}

/** A whole link: `base` (the app's address) with the fragment. */
export function shareUrl(base: string, fragment: string): string {
  const u = base.split('#')[0];
  return `${u}#${fragment}`;
}

/**
 * A copy of a document with every image inlined as a data URL. Images are fetched relative to
 * `baseUrl` unless `read` supplies their bytes (e.g. project assets).
 */
export async function embedImages(doc: CharacterDocument, baseUrl: string, read?: (ref: string) => Promise<Uint8Array | null>): Promise<CharacterDocument> {
  const inline = async (ref: string): Promise<string> => {
    if (ref.startsWith('data:')) return ref;
    let bytes = read ? await read(ref) : null;
    if (!bytes) {
      const res = await fetch(new URL(ref, baseUrl).href);
      if (!res.ok) throw new Error(`${ref}: HTTP ${res.status}`);
      bytes = new Uint8Array(await res.arrayBuffer());
    }
    return pngDataUrl(bytes);
  };
  const copy = JSON.parse(JSON.stringify(doc)) as CharacterDocument;
  for (const l of copy.layers) {
    l.image = await inline(l.image);
    for (const a of l.alternatives ?? []) a.image = await inline(a.image);
  }
  for (const e of copy.emitters) if (e.image) e.image = await inline(e.image);
  return copy;
}
