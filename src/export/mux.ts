/**
 * Joining encoded ranges into one file, in order: video packets into WebM or MP4 (mediabunny),
 * GIF ranges by concatenation. Every range starts on a key frame and all ranges were encoded
 * with one configuration, so the joined stream is what a single encoder would have written
 * with key frames at the range starts; a range whose decoder configuration differs (an H.264
 * encoder choosing other parameter sets) is refused rather than joined into a broken file.
 */
import { BufferTarget, EncodedPacket, EncodedVideoPacketSource, Mp4OutputFormat, Output, WebMOutputFormat } from 'mediabunny';
import type { CodecChoice, EncodedRange } from './encode';

function sameBytes(a: AllowSharedBufferSource | undefined, b: AllowSharedBufferSource | undefined): boolean {
  if (!a || !b) return a === b;
  const x = ArrayBuffer.isView(a) ? new Uint8Array(a.buffer, a.byteOffset, a.byteLength) : new Uint8Array(a);
  const y = ArrayBuffer.isView(b) ? new Uint8Array(b.buffer, b.byteOffset, b.byteLength) : new Uint8Array(b);
  return x.length === y.length && x.every((v, i) => v === y[i]);
}

/** Whether all ranges' decoder configurations agree (codec string and codec-specific description). */
export function rangesJoinable(ranges: EncodedRange[]): boolean {
  const first = ranges[0]?.decoder;
  return ranges.every((r) => !!r.decoder && !!first && r.decoder.codec === first.codec && sameBytes(r.decoder.description, first.description));
}

export async function muxVideo(format: 'webm' | 'mp4', choice: CodecChoice, fps: number, ranges: EncodedRange[]): Promise<Blob> {
  if (!rangesJoinable(ranges)) throw new Error('the export pieces were encoded with different decoder configurations and cannot be joined');
  const output = new Output({ format: format === 'webm' ? new WebMOutputFormat() : new Mp4OutputFormat({ fastStart: 'in-memory' }), target: new BufferTarget() });
  const source = new EncodedVideoPacketSource(choice.muxCodec);
  output.addVideoTrack(source, { frameRate: fps });
  try {
    await output.start();
    let first = true;
    for (const r of ranges) {
      for (const p of r.packets) {
        const packet = new EncodedPacket(p.data, p.key ? 'key' : 'delta', p.timestamp / 1e6, p.duration / 1e6);
        await source.add(packet, first ? { decoderConfig: ranges[0].decoder! } : undefined);
        first = false;
      }
    }
    await output.finalize();
  } catch (e) {
    if (output.state !== 'finalized') await output.cancel().catch(() => {});
    throw e;
  }
  return new Blob([output.target.buffer!], { type: format === 'webm' ? 'video/webm' : 'video/mp4' });
}

/** The GIF ranges joined, with the trailer. */
export function joinGif(ranges: EncodedRange[]): Blob {
  const parts = ranges.map((r) => r.gif!);
  return new Blob([...parts, new Uint8Array([0x3b])], { type: 'image/gif' });
}
