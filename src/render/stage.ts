/**
 * The PixiJS v8 WebGL stage: every layer as a textured triangle mesh, drawn in draw order with
 * transparency, plus overlays (handles colour-coded by kind, reference points, particles).
 * A thin layer: it reads a Simulation's vertices and poses and draws them; it owns no state
 * of the character.
 */
import { Application, Container, Graphics, MeshSimple, Texture, type Renderer } from 'pixi.js';
import type { Simulation } from '../core/sim/simulation';
import type { HandleKind } from '../core/format/types';

export const HANDLE_COLOURS: Record<HandleKind, number> = {
  control: 0xe8403a,
  attachment: 0xf2b632,
  origin: 0x6b3fa0,
  response: 0x3a8fe8,
};

export interface OverlayFlags {
  handles: boolean;
  references: boolean;
  particles: boolean;
  mesh: boolean;
}

export interface StageLayer {
  id: string;
  mesh: MeshSimple;
  positions: Float32Array;
}

export class Stage {
  readonly app: Application;
  readonly world = new Container();
  private readonly backdrop = new Graphics();
  private readonly layerRoot = new Container();
  private readonly overlay = new Graphics();
  private layers: StageLayer[] = [];
  private sim: Simulation | null = null;
  overlays: OverlayFlags = { handles: true, references: false, particles: true, mesh: false };
  /** Character-space size being shown. */
  private size: [number, number] = [960, 640];

  private constructor(app: Application) {
    this.app = app;
    this.world.addChild(this.backdrop, this.layerRoot, this.overlay);
    app.stage.addChild(this.world);
  }

  static async create(canvasParent: HTMLElement, options: { preserveDrawingBuffer?: boolean } = {}): Promise<Stage> {
    const app = new Application();
    await app.init({
      preference: 'webgl',
      antialias: true,
      backgroundAlpha: 0,
      resizeTo: canvasParent,
      autoDensity: true,
      resolution: Math.min(2, globalThis.devicePixelRatio || 1),
      preserveDrawingBuffer: options.preserveDrawingBuffer ?? false,
      autoStart: false,
    });
    canvasParent.appendChild(app.canvas);
    app.canvas.style.touchAction = 'none';
    app.canvas.setAttribute('aria-label', 'Stage: drag the red control handles to perform');
    return new Stage(app);
  }

  get renderer(): Renderer {
    return this.app.renderer;
  }

  /** Builds the meshes for a prepared character; textures are given per layer id. */
  setCharacter(sim: Simulation, textures: Map<string, Texture>): void {
    for (const l of this.layers) l.mesh.destroy();
    this.layers = [];
    this.sim = sim;
    const doc = sim.character.doc;
    this.size = [doc.size[0], doc.size[1]];
    this.backdrop.clear();
    if (doc.background) this.backdrop.rect(0, 0, doc.size[0], doc.size[1]).fill({ color: doc.background });
    const ordered = [...sim.character.layers].sort((a, b) => a.def.order - b.def.order || doc.layers.indexOf(a.def) - doc.layers.indexOf(b.def));
    for (const l of ordered) {
      const g = l.geometry;
      const positions = new Float32Array(g.mesh.vertices.length);
      positions.set(sim.layerVertices(l.def.id));
      const mesh = new MeshSimple({
        texture: textures.get(l.def.id) ?? Texture.WHITE,
        vertices: positions,
        uvs: g.uv,
        indices: new Uint32Array(g.mesh.triangles),
      });
      mesh.autoUpdate = true;
      mesh.visible = l.def.visible !== false;
      mesh.alpha = l.def.opacity ?? 1;
      if (l.def.blend && l.def.blend !== 'normal') mesh.blendMode = l.def.blend;
      mesh.label = l.def.id;
      this.layerRoot.addChild(mesh);
      this.layers.push({ id: l.def.id, mesh, positions: mesh.vertices as Float32Array });
    }
    this.fit();
  }

  setLayerVisible(id: string, visible: boolean): void {
    const l = this.layers.find((x) => x.id === id);
    if (l) l.mesh.visible = visible;
  }

  /** Scale and centre the character to fit the canvas. */
  fit(): void {
    const w = this.app.renderer.width / this.app.renderer.resolution;
    const h = this.app.renderer.height / this.app.renderer.resolution;
    const s = Math.min(w / this.size[0], h / this.size[1]);
    this.world.scale.set(s);
    this.world.position.set((w - this.size[0] * s) / 2, (h - this.size[1] * s) / 2);
  }

  /** Character space -> CSS pixels relative to the canvas. */
  toCanvas(x: number, y: number): [number, number] {
    return [this.world.position.x + x * this.world.scale.x, this.world.position.y + y * this.world.scale.y];
  }

  /** CSS pixels relative to the canvas -> character space. */
  toCharacter(x: number, y: number): [number, number] {
    return [(x - this.world.position.x) / this.world.scale.x, (y - this.world.position.y) / this.world.scale.y];
  }

  get scale(): number {
    return this.world.scale.x;
  }

  /** Copies the simulation's current vertices into the meshes and redraws overlays. */
  sync(): void {
    const sim = this.sim;
    if (!sim) return;
    for (const l of this.layers) {
      const v = sim.layerVertices(l.id);
      const p = l.positions;
      for (let i = 0; i < p.length; i++) p[i] = v[i];
    }
    this.drawOverlay();
  }

  render(): void {
    this.sync();
    this.app.render();
  }

  private drawOverlay(): void {
    const g = this.overlay;
    g.clear();
    const sim = this.sim;
    if (!sim) return;
    const s = 1 / this.world.scale.x;
    if (this.overlays.mesh) {
      g.beginPath();
      for (const l of sim.character.layers) {
        const v = sim.layerVertices(l.def.id);
        const T = l.geometry.mesh.triangles;
        for (let t = 0; t < T.length; t += 3) {
          g.moveTo(v[2 * T[t]], v[2 * T[t] + 1]).lineTo(v[2 * T[t + 1]], v[2 * T[t + 1] + 1]).lineTo(v[2 * T[t + 2]], v[2 * T[t + 2] + 1]).closePath();
        }
      }
      g.stroke({ width: 0.75 * s, color: 0x000000, alpha: 0.25 });
    }
    if (this.overlays.references) {
      const refs = Object.values(sim.references());
      if (refs.length > 0) {
        g.beginPath();
        for (const [x, y] of refs) g.circle(x, y, 3 * s);
        g.fill({ color: 0x888888, alpha: 0.8 });
      }
    }
    if (this.overlays.particles) {
      const ps = sim.particles();
      if (ps.length > 0) {
        g.beginPath();
        for (const [x, y] of ps) g.circle(x, y, 2 * s);
        g.fill({ color: 0x2266cc, alpha: 0.6 });
      }
    }
    if (this.overlays.handles) {
      const hs = sim.character.doc.handles;
      g.beginPath();
      for (let i = 0; i < hs.length; i++) {
        const r = (hs[i].kind === 'control' ? 9 : 6) * s;
        g.circle(sim.final[3 * i], sim.final[3 * i + 1], r).fill({ color: HANDLE_COLOURS[hs[i].kind], alpha: 0.85 }).stroke({ width: 1.5 * s, color: 0xffffff });
      }
    }
  }

  destroy(): void {
    this.app.destroy(true, { children: true, texture: false });
  }
}
