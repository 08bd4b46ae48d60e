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

/**
 * Joins video ranges into a file as they come, in order: each range's packets are muxed when it
 * arrives (while later ranges still encode), the file is written by `finish`. A range whose
 * decoder configuration differs from the first's is refused (`add` returns false; the muxer
 * is then of no use: `cancel` it).
 */
export class VideoMuxer {
  private readonly output: Output<WebMOutputFormat | Mp4OutputFormat, BufferTarget>;
  private readonly source: EncodedVideoPacketSource;
  private first: EncodedRange | null = null;
  /** The packets added so far, in order (a chain of adds). */
  private queue: Promise<void>;
  private failed = false;

  constructor(
    private readonly format: 'webm' | 'mp4',
    choice: CodecChoice,
    fps: number,
  ) {
    this.output = new Output({ format: format === 'webm' ? new WebMOutputFormat() : new Mp4OutputFormat({ fastStart: 'in-memory' }), target: new BufferTarget() });
    this.source = new EncodedVideoPacketSource(choice.muxCodec);
    this.output.addVideoTrack(this.source, { frameRate: fps });
    this.queue = this.output.start();
    this.queue.catch(() => {});
  }

  /** Appends the next range; false (nothing added) when it cannot be joined to the first. */
  add(range: EncodedRange): boolean {
    if (this.failed) return false;
    if (this.first && !rangesJoinable([this.first, range])) {
      this.failed = true;
      return false;
    }
    const isFirst = !this.first;
    this.first ??= range;
    const config = range.decoder;
    this.queue = this.queue.then(async () => {
      let first = isFirst;
      for (const p of range.packets) {
        const packet = new EncodedPacket(p.data, p.key ? 'key' : 'delta', p.timestamp / 1e6, p.duration / 1e6);
        await this.source.add(packet, first && config ? { decoderConfig: config } : undefined);
        first = false;
      }
    });
    // A failure surfaces in finish(), not as an unhandled rejection meanwhile.
    this.queue.catch(() => {});
    return true;
  }

  /** The file of the ranges added. */
  async finish(): Promise<Blob> {
    if (this.failed) throw new Error('the export pieces were encoded with different decoder configurations and cannot be joined');
    try {
      await this.queue;
      await this.output.finalize();
    } catch (e) {
      await this.cancel();
      throw e;
    }
    return new Blob([this.output.target.buffer!], { type: this.format === 'webm' ? 'video/webm' : 'video/mp4' });
  }

  async cancel(): Promise<void> {
    this.failed = true;
    await this.queue.catch(() => {});
    if (this.output.state !== 'finalized' && this.output.state !== 'canceled') await this.output.cancel().catch(() => {});
  }
}

/** The GIF ranges joined, with the trailer. */
export function joinGif(ranges: EncodedRange[]): Blob {
  const parts = ranges.map((r) => r.gif!);
  return new Blob([...parts, new Uint8Array([0x3b])], { type: 'image/gif' });
}
