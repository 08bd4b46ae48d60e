/**
 * The PixiJS v8 WebGL stage: every layer as a textured triangle mesh, drawn in draw order with
 * transparency, plus overlays, each toggled on its own: handles (colour-coded by kind), springs
 * (the rigs' connections), reference points, collision geometry, particles (drawn with their
 * emitter's image where it has one) and the mesh. In the editor it also draws the selection,
 * rigs that cannot run yet (a marker with what to do), and tool previews.
 * A thin layer: it reads a Simulation's vertices and poses and the editor's document and draws
 * them; it owns no state of the character.
 */
import { Application, Container, Graphics, MeshSimple, Sprite, Text, Texture, type Renderer } from 'pixi.js';
import { PoseInterpolator, type FrameSource } from './interpolate';
import type { SecondaryMotion } from '../core/sim/simulation';
import type { TriMesh } from '../core/geometry/types';
import type { CharacterDocument, HandleKind, LayerDef } from '../core/format/types';
import type { MotionDescription } from '../core/sim/description';
import { overlaySprings } from './springOverlay';
import { DescriptionCache } from './describeCache';
import { rigHandleIds } from '../core/format/rigHandles';
import { alternativeKey, type SwapState } from '../core/sim/swaps';

export const HANDLE_COLOURS: Record<HandleKind, number> = {
  control: 0xe8403a,
  attachment: 0xf2b632,
  origin: 0x6b3fa0,
  response: 0x3a8fe8,
};

export const RIG_COLOURS = { follow: 0x2e9e5b, rest: 0x3a8fe8, collision: 0xd9622b } as const;

export interface OverlayFlags {
  handles: boolean;
  /** Rig connections (optional so older callers that list four flags keep working; off when absent). */
  springs?: boolean;
  references: boolean;
  collision?: boolean;
  particles: boolean;
  mesh: boolean;
}

export const DEFAULT_OVERLAYS: OverlayFlags = { handles: true, springs: true, references: false, collision: true, particles: true, mesh: false };

/** What the editor wants drawn on top of the character. */
export interface EditorOverlay {
  doc: CharacterDocument | null;
  /** Draw handles at their rest positions from `doc` (rigging at rest) rather than the simulated pose. */
  atRest: boolean;
  selected: ReadonlySet<string>;
  currentRig: string | null;
  warnings: { rig: string; message: string; at: [number, number] | null }[];
  /** A handle being dragged: its id and where it is now. */
  dragging: { id: string; x: number; y: number } | null;
  marquee: [number, number, number, number] | null;
  /** A tool's drag preview (wind or gravity direction, an emitter's segment), character space. */
  arrow: { from: [number, number]; to: [number, number]; kind: 'wind' | 'gravity' | 'emitter' } | null;
  /** Emitter segments to show while rigging. */
  showEmitters: boolean;
}

export interface StageLayer {
  id: string;
  mesh: MeshSimple;
  positions: Float32Array;
}

/**
 * What the stage reads of a running character: a Simulation satisfies it, and so does the live
 * output page's mirror of one (src/live/main.ts), which is fed poses instead of simulating.
 */
export interface StageSource extends FrameSource {
  readonly character: {
    readonly doc: CharacterDocument;
    readonly layers: readonly { readonly def: LayerDef; readonly geometry: { readonly mesh: TriMesh; readonly uv: Float32Array } }[];
    readonly handleIndex: ReadonlyMap<string, number>;
  };
  /** Final handle poses, x, y, angle per handle in `character.handleIndex` order. */
  readonly final: Float64Array;
  readonly secondaryMotion: SecondaryMotion | null;
  /** Bumped on every step, reset and secondary-motion change (the overlays' description cache). */
  readonly revision: number;
  references(): Record<string, [number, number]>;
}

export class Stage {
  readonly app: Application;
  readonly world = new Container();
  private readonly backdrop = new Graphics();
  private readonly layerRoot = new Container();
  private readonly particleRoot = new Container();
  private readonly overlay = new Graphics();
  private readonly labels = new Container();
  private layers: StageLayer[] = [];
  private sim: StageSource | null = null;
  overlays: OverlayFlags = { ...DEFAULT_OVERLAYS };
  editor: EditorOverlay = { doc: null, atRest: false, selected: new Set(), currentRig: null, warnings: [], dragging: null, marquee: null, arrow: null, showEmitters: false };
  /** Particle image per emitter index (document order); emitters without one draw dots. */
  emitterTextures: (Texture | null)[] = [];
  /** Trigger state whose swaps and toggles are drawn (the player's live one, or a replay's). */
  swaps: SwapState | null = null;
  private textures = new Map<string, Texture>();
  private sprites: Sprite[] = [];
  private labelPool: Text[] = [];
  /** Character-space size being shown. */
  private size: [number, number] = [960, 640];
  /** Display-rate interpolation between the last two simulation frames (the live loop). */
  private readonly interp = new PoseInterpolator();
  /** Layer ids in mesh order (one array per setCharacter, so the interpolator sees a rebuild). */
  private layerIds: readonly string[] = [];

  private constructor(app: Application) {
    this.app = app;
    this.world.addChild(this.backdrop, this.layerRoot, this.particleRoot, this.overlay, this.labels);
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
    app.canvas.setAttribute('role', 'application');
    return new Stage(app);
  }

  /** A stage drawing into an OffscreenCanvas of a fixed size, at resolution 1 (export workers: set Pixi's WebWorkerAdapter first). */
  static async createOffscreen(canvas: OffscreenCanvas, options: { preserveDrawingBuffer?: boolean } = {}): Promise<Stage> {
    const app = new Application();
    await app.init({ preference: 'webgl', canvas, width: canvas.width, height: canvas.height, antialias: true, backgroundAlpha: 0, resolution: 1, preserveDrawingBuffer: options.preserveDrawingBuffer ?? false, autoStart: false });
    return new Stage(app);
  }

  get renderer(): Renderer {
    return this.app.renderer;
  }

  get simulation(): StageSource | null {
    return this.sim;
  }

  /** Builds the meshes for a prepared character; textures are given per layer id. */
  setCharacter(sim: StageSource, textures: Map<string, Texture>): void {
    for (const l of this.layers) l.mesh.destroy();
    this.layers = [];
    this.sim = sim;
    this.descriptions.clear();
    this.textures = textures;
    const doc = sim.character.doc;
    const resized = this.size[0] !== doc.size[0] || this.size[1] !== doc.size[1];
    this.size = [doc.size[0], doc.size[1]];
    for (const l of sim.character.layers) {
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
      mesh.label = l.def.id;
      this.layerRoot.addChild(mesh);
      this.layers.push({ id: l.def.id, mesh, positions: mesh.vertices as Float32Array });
    }
    this.layerIds = this.layers.map((l) => l.id);
    this.applyDisplay(doc);
    if (resized || !this.fitted) this.fit();
  }

  private fitted = false;

  /** Visibility, opacity, blend, draw order and background from a document, without rebuilding meshes. */
  applyDisplay(doc: CharacterDocument): void {
    this.backdrop.clear();
    if (doc.background) this.backdrop.rect(0, 0, doc.size[0], doc.size[1]).fill({ color: doc.background });
    const byId = new Map(doc.layers.map((l, i) => [l.id, { l, i }]));
    for (const s of this.layers) {
      const d = byId.get(s.id);
      if (!d) continue;
      s.mesh.visible = d.l.visible !== false;
      s.mesh.alpha = d.l.opacity ?? 1;
      s.mesh.blendMode = d.l.blend && d.l.blend !== 'normal' ? d.l.blend : 'normal';
    }
    const rank = (id: string) => {
      const d = byId.get(id);
      return d ? d.l.order * 1e6 + d.i : 0;
    };
    this.layerRoot.children.sort((a, b) => rank(a.label) - rank(b.label));
  }

  /** Whether the stage draws the document background itself (exporters may clear to it instead). */
  set backdropVisible(visible: boolean) {
    this.backdrop.visible = visible;
  }

  setLayerVisible(id: string, visible: boolean): void {
    const l = this.layers.find((x) => x.id === id);
    if (l) l.mesh.visible = visible;
  }

  /** Scale and centre the character to fit the canvas. */
  fit(): void {
    const w = this.app.renderer.width / this.app.renderer.resolution;
    const h = this.app.renderer.height / this.app.renderer.resolution;
    if (w < 2 || h < 2) return;
    this.fitted = true;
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

  /** Where a handle is drawn now (character space): the dragged position, the rest pose while rigging, or the simulated pose. */
  handlePosition(id: string): [number, number] | null {
    const e = this.editor;
    if (e.dragging?.id === id) return [e.dragging.x, e.dragging.y];
    const h = e.doc?.handles.find((x) => x.id === id);
    const sim = this.sim;
    if (!e.atRest && sim) {
      const i = sim.character.handleIndex.get(id);
      if (i !== undefined && (!h || (sim.character.doc.handles[i].x === h.x && sim.character.doc.handles[i].y === h.y))) return [sim.final[3 * i], sim.final[3 * i + 1]];
    }
    if (h) return [h.x, h.y];
    if (sim) {
      const i = sim.character.handleIndex.get(id);
      if (i !== undefined) return [sim.final[3 * i], sim.final[3 * i + 1]];
    }
    return null;
  }

  /** The live loop calls this after each simulation step (the step before becomes the one to blend from). */
  captureStep(): void {
    if (this.sim) this.interp.capture(this.sim, this.layerIds);
  }

  /** Where between the last two captured steps to draw (0 the older, 1 the newer: as simulated). */
  setInterpolation(alpha: number): void {
    this.interp.setAlpha(alpha);
  }

  /** Copies the simulation's current vertices (or, live, the interpolated ones) into the meshes and redraws overlays. */
  sync(): void {
    const sim = this.sim;
    if (sim) {
      const lerp = this.interp.active(sim, this.layerIds);
      for (let k = 0; k < this.layers.length; k++) {
        const l = this.layers[k];
        const p = l.positions;
        if (lerp) this.interp.layerInto(k, p);
        else {
          const v = sim.layerVertices(l.id);
          for (let i = 0; i < p.length; i++) p[i] = v[i];
        }
      }
      if (this.swaps) this.showSwaps(this.swaps, sim.character.doc);
    }
    const o = this.overlays;
    this.described = sim && (o.springs || o.collision || o.particles) ? this.descriptions.get(sim, this.editor.doc) : null;
    this.drawParticles();
    this.drawOverlay();
  }

  /** Each triggered layer's texture (its image or an alternative of its swap set, all prepared at load) and visibility. */
  private showSwaps(swaps: SwapState, doc: CharacterDocument): void {
    for (const l of this.layers) {
      if (!swaps.layers.has(l.id)) continue;
      const { alternative, toggled } = swaps.layer(l.id);
      const texture = (alternative !== null ? this.textures.get(alternativeKey(l.id, alternative)) : undefined) ?? this.textures.get(l.id);
      if (texture && l.mesh.texture !== texture) l.mesh.texture = texture;
      l.mesh.visible = (doc.layers.find((d) => d.id === l.id)?.visible !== false) !== toggled;
    }
  }

  /** What the engine simulates this frame (for the overlays), from `descriptions`. */
  private described: MotionDescription | null = null;
  /** One description per simulation step and edit (describe() builds fresh arrays; frames outnumber steps). */
  private readonly descriptions = new DescriptionCache();

  render(): void {
    this.sync();
    this.app.render();
  }

  /** Particles to draw: as simulated, or live between the last two steps (matched by id). */
  private particlesToDraw(): [number, number][] {
    const sim = this.sim;
    if (!this.overlays.particles || !sim) return [];
    return this.interp.active(sim, this.layerIds) ? this.interp.particles(sim) : sim.particles();
  }

  private drawParticles(): void {
    const sim = this.sim;
    const ps = this.particlesToDraw();
    // The rig system knows which emitter each particle came from (same order as particles()).
    const from = this.described?.particles.map((p) => p.emitter) ?? [];
    const aligned = from.length === ps.length;
    let n = 0;
    const emitters = this.editor.doc?.emitters ?? sim?.character.doc.emitters ?? [];
    for (let i = 0; i < ps.length; i++) {
      const e = aligned ? from[i] : -1;
      const tex = e >= 0 ? this.emitterTextures[e] : null;
      if (!tex) continue;
      let sp = this.sprites[n];
      if (!sp) {
        sp = new Sprite();
        sp.anchor.set(0.5);
        this.particleRoot.addChild(sp);
        this.sprites.push(sp);
      }
      sp.texture = tex;
      sp.visible = true;
      sp.position.set(ps[i][0], ps[i][1]);
      const r = emitters[e]?.radius ?? 4;
      sp.width = sp.height = 2 * r;
      n++;
    }
    for (let k = n; k < this.sprites.length; k++) this.sprites[k].visible = false;
    this.pendingDots = ps.filter((_, i) => {
      const e = aligned ? from[i] : -1;
      return !(e >= 0 && this.emitterTextures[e]);
    });
  }

  private pendingDots: [number, number][] = [];

  /** Labels drawn so far this frame (the rest of the pool is hidden). */
  private labelsUsed = 0;

  private label(text: string, x: number, y: number, colour: number): void {
    const i = this.labelsUsed++;
    let t = this.labelPool[i];
    if (!t) {
      t = new Text({ text: '', style: { fontFamily: 'system-ui, sans-serif', fontSize: 13, fill: 0xffffff, fontWeight: '600' } });
      this.labels.addChild(t);
      this.labelPool.push(t);
    }
    const s = 1 / this.world.scale.x;
    t.text = text;
    t.visible = true;
    t.scale.set(s);
    t.position.set(x, y);
    t.style.fill = colour;
  }

  /** The overlays, bottom to top; `s` is one CSS pixel in character units. */
  private drawOverlay(): void {
    const g = this.overlay;
    g.clear();
    this.labelsUsed = 0;
    const sim = this.sim;
    const e = this.editor;
    const doc = e.doc ?? sim?.character.doc ?? null;
    const s = 1 / this.world.scale.x;
    if (sim && this.overlays.mesh) this.drawMeshWire(g, sim, s);
    if (sim && this.overlays.collision) this.drawCollision(g, s);
    if (sim && this.overlays.references) this.drawReferences(g, sim, s);
    this.drawDots(g, s);
    if (doc && (e.showEmitters || e.atRest)) this.drawEmitters(g, doc, s);
    if (doc && this.overlays.springs) this.drawSprings(g, doc, s);
    if (doc && this.overlays.handles) this.drawHandles(g, doc, s);
    this.drawWarnings(g, s);
    this.drawToolPreviews(g, s);
    for (let k = this.labelsUsed; k < this.labelPool.length; k++) this.labelPool[k].visible = false;
  }

  private drawMeshWire(g: Graphics, sim: StageSource, s: number): void {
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

  private drawCollision(g: Graphics, s: number): void {
    const quads = this.described?.collision ?? [];
    if (!quads.length) return;
    g.beginPath();
    for (const q of quads) g.poly(Array.from(q), true);
    g.fill({ color: RIG_COLOURS.collision, alpha: 0.35 }).stroke({ width: 1 * s, color: RIG_COLOURS.collision, alpha: 0.9 });
  }

  private drawReferences(g: Graphics, sim: StageSource, s: number): void {
    const refs = Object.values(sim.references());
    if (refs.length === 0) return;
    g.beginPath();
    for (const [x, y] of refs) g.circle(x, y, 3.5 * s);
    g.fill({ color: 0x888888, alpha: 0.8 }).stroke({ width: 1 * s, color: 0xffffff, alpha: 0.8 });
  }

  /** Particles without an image. */
  private drawDots(g: Graphics, s: number): void {
    if (this.pendingDots.length === 0) return;
    g.beginPath();
    for (const [x, y] of this.pendingDots) g.circle(x, y, 2.5 * s);
    g.fill({ color: 0x2266cc, alpha: 0.65 });
  }

  private drawEmitters(g: Graphics, doc: CharacterDocument, s: number): void {
    for (const em of doc.emitters) {
      g.moveTo(em.a[0], em.a[1]).lineTo(em.b[0], em.b[1]).stroke({ width: 3 * s, color: 0x1f6fb2, alpha: em.enabled === false ? 0.3 : 0.9 });
      const mx = (em.a[0] + em.b[0]) / 2, my = (em.a[1] + em.b[1]) / 2;
      this.arrowTo(g, mx, my, mx + Math.cos(em.direction) * 30 * s, my + Math.sin(em.direction) * 30 * s, 0x1f6fb2, s);
    }
  }

  /** Exactly the engine's springs (SecondaryMotion.describe), drawn where their handles are drawn. */
  private drawSprings(g: Graphics, doc: CharacterDocument, s: number): void {
    const current = this.editor.currentRig;
    const byRig = new Map<string, [number, number][][]>();
    for (const sp of overlaySprings(this.described)) {
      const a = this.handlePosition(sp.a), b = this.handlePosition(sp.b);
      if (a && b) byRig.set(sp.rig, [...(byRig.get(sp.rig) ?? []), [a, b]]);
    }
    for (const [id, segments] of byRig) {
      const r = doc.rigs.find((x) => x.id === id);
      if (!r) continue;
      g.beginPath();
      for (const [a, b] of segments) g.moveTo(a[0], a[1]).lineTo(b[0], b[1]);
      g.stroke({ width: (r.id === current ? 2.5 : 1.5) * s, color: RIG_COLOURS[r.type], alpha: r.enabled === false ? 0.3 : r.id === current ? 1 : 0.6 });
    }
  }

  /** Handles by kind (the current rig's outlined dark, the selection ringed), and the current rig's chain order at rest. */
  private drawHandles(g: Graphics, doc: CharacterDocument, s: number): void {
    const e = this.editor;
    const current = doc.rigs.find((r) => r.id === e.currentRig);
    const inRig = new Set(current ? rigHandleIds(current) : []);
    for (const h of doc.handles) {
      const p = this.handlePosition(h.id);
      if (!p) continue;
      const r = (h.kind === 'control' ? 9 : 6) * s;
      if (h.kind === 'attachment' && h.attach === 'weld') g.rect(p[0] - r, p[1] - r, 2 * r, 2 * r);
      else if (h.kind === 'origin') g.poly([p[0], p[1] - r * 1.25, p[0] + r * 1.25, p[1], p[0], p[1] + r * 1.25, p[0] - r * 1.25, p[1]]);
      else g.circle(p[0], p[1], r);
      g.fill({ color: HANDLE_COLOURS[h.kind], alpha: 0.9 }).stroke({ width: (inRig.has(h.id) ? 2.5 : 1.5) * s, color: inRig.has(h.id) ? 0x111111 : 0xffffff });
      if (e.selected.has(h.id)) g.circle(p[0], p[1], r + 4 * s).stroke({ width: 2 * s, color: 0x00d0ff });
    }
    // Chain order of the current rig: small numbers next to its responses.
    if (current && e.atRest && (current.type !== 'rest' || current.structure === 'rope')) {
      current.handles.forEach((id, k) => {
        const p = this.handlePosition(id);
        if (p) this.label(String(k + 1), p[0] + 6 * s, p[1] - 18 * s, 0x111111);
      });
    }
  }

  /** Rigs that cannot run: a marker where they are, and what to do. */
  private drawWarnings(g: Graphics, s: number): void {
    for (const w of this.editor.warnings) {
      const at = w.at ?? [this.size[0] / 2, 24 * s];
      g.circle(at[0], at[1], 16 * s).stroke({ width: 3 * s, color: 0xd92b2b });
      g.moveTo(at[0], at[1] - 8 * s).lineTo(at[0], at[1] + 2 * s).stroke({ width: 3 * s, color: 0xd92b2b });
      g.circle(at[0], at[1] + 7 * s, 1.8 * s).fill({ color: 0xd92b2b });
      this.label(`${w.rig}: ${w.message.split(':')[0]}`, at[0] + 20 * s, at[1] - 9 * s, 0xb01010);
    }
  }

  /** The selection marquee and a tool's drag arrow. */
  private drawToolPreviews(g: Graphics, s: number): void {
    const { marquee, arrow } = this.editor;
    if (marquee) {
      const [x0, y0, x1, y1] = marquee;
      g.rect(Math.min(x0, x1), Math.min(y0, y1), Math.abs(x1 - x0), Math.abs(y1 - y0)).fill({ color: 0x00d0ff, alpha: 0.1 }).stroke({ width: 1 * s, color: 0x00a0d0 });
    }
    if (arrow) {
      const colour = arrow.kind === 'wind' ? 0x2e9e5b : arrow.kind === 'gravity' ? 0x6b3fa0 : 0x1f6fb2;
      if (arrow.kind === 'emitter') g.moveTo(...arrow.from).lineTo(...arrow.to).stroke({ width: 3 * s, color: colour });
      else this.arrowTo(g, ...arrow.from, ...arrow.to, colour, s);
    }
  }

  private arrowTo(g: Graphics, x0: number, y0: number, x1: number, y1: number, colour: number, s: number): void {
    const a = Math.atan2(y1 - y0, x1 - x0);
    const head = 10 * s;
    g.moveTo(x0, y0).lineTo(x1, y1).stroke({ width: 2.5 * s, color: colour });
    g.poly([x1, y1, x1 - head * Math.cos(a - 0.4), y1 - head * Math.sin(a - 0.4), x1 - head * Math.cos(a + 0.4), y1 - head * Math.sin(a + 0.4)]).fill({ color: colour });
  }

  destroy(): void {
    // Not `true`: that also releases Pixi's global pools (batches), which every other Pixi app in
    // the page still uses (the live stage, when an export stage is destroyed): next frame its
    // batcher took a destroyed batch ("Cannot read properties of null (reading 'clear')").
    this.app.destroy({ removeView: true }, { children: true, texture: false });
  }
}
