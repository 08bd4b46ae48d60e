/**
 * Reads an exported video in Node, with nothing installed beyond the project's dependencies:
 * codec, size and frame count of its video stream. WebM and MP4 go through mediabunny's demuxer
 * (one encoded packet per frame: the exporter writes no hidden or dropped frames); GIF is walked
 * block by block here (one image descriptor per frame). Codec names follow ffprobe's (`vp9`,
 * `vp8`, `h264`, `gif`) so the assertions read the same.
 */
import { readFileSync } from 'node:fs';
import { ALL_FORMATS, BufferSource, EncodedPacketSink, Input } from 'mediabunny';

export interface Probed {
  codec: string;
  width: number;
  height: number;
  frames: number;
}

const CODEC_NAMES: Record<string, string> = { avc: 'h264', hevc: 'hevc', vp8: 'vp8', vp9: 'vp9', av1: 'av1' };

export async function probeMedia(path: string): Promise<Probed> {
  const bytes = readFileSync(path);
  if (bytes.subarray(0, 3).toString('latin1') === 'GIF') return { codec: 'gif', ...readGif(bytes, path) };
  const input = new Input({ source: new BufferSource(bytes), formats: ALL_FORMATS });
  try {
    const track = await input.getPrimaryVideoTrack();
    if (!track) throw new Error(`${path}: no video track`);
    const codec = await track.getCodec();
    let frames = 0;
    for await (const packet of new EncodedPacketSink(track).packets()) if (packet.byteLength > 0) frames++;
    return { codec: codec ? (CODEC_NAMES[codec] ?? codec) : 'unknown', width: await track.getCodedWidth(), height: await track.getCodedHeight(), frames };
  } finally {
    input.dispose();
  }
}

/** Logical screen size and the number of images of a GIF (GIF89a block structure). */
export function readGif(b: Uint8Array, path = 'GIF'): { width: number; height: number; frames: number } {
  const fail = (what: string): never => {
    throw new Error(`${path}: not a well-formed GIF (${what})`);
  };
  if (b.length < 13) fail('shorter than its header');
  const width = b[6] | (b[7] << 8);
  const height = b[8] | (b[9] << 8);
  const colorTable = (flags: number) => ((flags & 0x80) !== 0 ? 3 * (1 << ((flags & 7) + 1)) : 0);
  let i = 13 + colorTable(b[10]);
  /** Skips a chain of data sub-blocks starting at `i`; returns the index after the terminator. */
  const skipSubBlocks = (at: number): number => {
    let j = at;
    while (j < b.length && b[j] !== 0) j += b[j] + 1;
    if (j >= b.length) fail('data runs past the end');
    return j + 1;
  };
  let frames = 0;
  for (;;) {
    if (i >= b.length) fail('no trailer');
    const block = b[i];
    if (block === 0x3b) break; // trailer
    if (block === 0x21) i = skipSubBlocks(i + 2); // extension: introducer, label, sub-blocks
    else if (block === 0x2c) {
      if (i + 10 > b.length) fail('image descriptor cut off');
      i += 10 + colorTable(b[i + 9]);
      i = skipSubBlocks(i + 1); // LZW minimum code size, then the image data
      frames++;
    } else fail(`unexpected block 0x${block.toString(16)} at byte ${i}`);
  }
  return { width, height, frames };
}
