/**
 * The editor's side of live output: while an output page is listening (it says hello on opening
 * and every second after), every frame the player draws is posted on the channel — whatever the
 * stage shows, the live character or a take playing back.
 */
import type { Stage } from '../render/stage';

/** What the sender needs of the live player (src/app/player.ts's Player is one). */
export interface LivePlayer {
  readonly stage: Stage;
  /** Called after every frame the player draws. */
  readonly frameListeners: {
    add(listener: (p: LivePlayer) => void): unknown;
    delete(listener: (p: LivePlayer) => void): unknown;
  };
}
import type { StageSource } from '../render/stage';
import { LIVE_CHANNEL, layerOffsets, wallNow, type LiveCharacter, type LiveLayer, type LiveMessage } from './protocol';

/** An output page that has said nothing for this long is taken to be closed. */
const LISTENER_TIMEOUT_MS = 4000;

export class LiveSender {
  private readonly channel = new BroadcastChannel(LIVE_CHANNEL);
  private player: LivePlayer | null = null;
  private lastHello = -Infinity;
  private character: StageSource['character'] | null = null;
  private version = 0;
  /** The character message being prepared (image bytes are read asynchronously). */
  private pending: Promise<void> | null = null;
  private ready = false;
  private offsets: number[] = [];
  private total = 0;
  private readonly poll: number;
  /** Frames posted so far (tests, the editor's indicator). */
  sent = 0;

  constructor(
    private readonly currentPlayer: () => LivePlayer | null,
    private readonly readImage: (ref: string) => Promise<Uint8Array | null>,
  ) {
    this.channel.onmessage = (e: MessageEvent<LiveMessage>) => {
      if (e.data?.type !== 'hello') return;
      this.lastHello = performance.now();
      // A page that (re)opened needs the character even if it has not changed here.
      if (e.data.needCharacter) this.character = null;
    };
    this.poll = window.setInterval(() => this.attach(), 250);
    this.attach();
    addEventListener('pagehide', this.bye);
  }

  get listening(): boolean {
    return performance.now() - this.lastHello < LISTENER_TIMEOUT_MS;
  }

  private attach(): void {
    const p = this.currentPlayer();
    if (p === this.player) return;
    this.player?.frameListeners.delete(this.onFrame);
    this.player = p;
    p?.frameListeners.add(this.onFrame);
  }

  private onFrame = (p: LivePlayer): void => {
    if (!this.listening) return;
    const sim = p.stage.simulation;
    if (!sim) return;
    if (sim.character !== this.character) {
      this.character = sim.character;
      this.ready = false;
      const version = ++this.version;
      this.pending = this.sendCharacter(sim, version).catch(() => {
        if (this.version === version) this.character = null;
      });
      return;
    }
    if (!this.ready) return;
    const vertices = new Float32Array(this.total);
    sim.character.layers.forEach((l, i) => vertices.set(sim.layerVertices(l.def.id), this.offsets[i]));
    const ps = sim.particles();
    const particles = new Float32Array(2 * ps.length);
    ps.forEach((q, i) => {
      particles[2 * i] = q[0];
      particles[2 * i + 1] = q[1];
    });
    this.post({ type: 'frame', version: this.version, frame: sim.frame, sent: wallNow(), vertices, particles });
    this.sent++;
  };

  private async sendCharacter(sim: StageSource, version: number): Promise<void> {
    const ch = sim.character;
    const layers: LiveLayer[] = await Promise.all(
      ch.layers.map(async (l) => ({
        id: l.def.id,
        rest: Float32Array.from(l.geometry.mesh.vertices),
        uv: l.geometry.uv.slice(),
        triangles: l.geometry.mesh.triangles.slice(),
        image: await this.readImage(l.def.image).catch(() => null),
      })),
    );
    if (version !== this.version) return;
    const msg: LiveCharacter = { type: 'character', version, doc: ch.doc, layers };
    this.post(msg);
    ({ offsets: this.offsets, total: this.total } = layerOffsets(layers));
    this.ready = true;
  }

  private post(m: LiveMessage): void {
    this.channel.postMessage(m);
  }

  private bye = (): void => {
    if (this.listening) this.post({ type: 'bye' });
  };

  destroy(): void {
    this.bye();
    clearInterval(this.poll);
    this.player?.frameListeners.delete(this.onFrame);
    removeEventListener('pagehide', this.bye);
    this.channel.close();
    void this.pending;
  }
}
