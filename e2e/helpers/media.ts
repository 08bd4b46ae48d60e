/** ffprobe in Node: codec, size and the decoded frame count (-count_frames) of a file's video stream. */
import { execFileSync } from 'node:child_process';

export interface Probed {
  codec: string;
  width: number;
  height: number;
  frames: number;
}

export function ffprobe(path: string): Probed {
  const out = execFileSync('ffprobe', ['-v', 'error', '-count_frames', '-select_streams', 'v:0', '-show_entries', 'stream=codec_name,width,height,nb_read_frames', '-of', 'json', path], { encoding: 'utf8' });
  const s = (JSON.parse(out) as { streams: { codec_name: string; width: number; height: number; nb_read_frames: string }[] }).streams[0];
  if (!s) throw new Error(`${path}: ffprobe found no video stream`);
  return { codec: s.codec_name, width: s.width, height: s.height, frames: Number(s.nb_read_frames) };
}
