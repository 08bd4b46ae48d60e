/**
 * The per-frame pipeline, one way (DEVELOPERS.md, "Architecture"):
 *   input -> primary pose -> origins and reference points -> physics step -> response poses
 *   -> mesh deformation -> (render, outside the core).
 *
 * Primary pose (paper, WORKFLOW "Handle deformations"): control handles are placed by the
 * performer; an attachment handle on a child layer is carried by the parent's deformed mesh at
 * the attachment point (a weld also takes the parent's local rotation there, a hinge lets the
 * child swivel: it turns only as its own control handles pull it). A control handle nobody is
 * moving rides along with its layer's attachment, so moving a parent moves its children.
 *
 * Secondary motion runs in the frame of the primary motion. When a parent layer itself has
 * secondary motion, each child is moved afterwards by the rigid difference between where the
 * parent's final and primary deformations put its attachment, so children stay attached.
 */
import type { HandleGroupDef, RigDef } from '../format/types';
import type { PreparedCharacter, PreparedLayer } from './prepare';
import type { MotionDescription } from './description';
import { aKind } from '../format/check';
import { Skinner } from '../deform/lbs';
import { boundAngle, boundPosition } from '../deform/binding';
import { applyRigid, fitRotation, invertRigidApply, type Rigid } from '../math/pose';

const now = (): number => (typeof performance !== 'undefined' ? performance.now() : Date.now());

/**
 * What the secondary-motion rigs see of a frame. The Simulation hands the same object to every
 * call, updated in place (nothing allocated per frame): read it during the call, do not keep it.
 */
export interface PrimaryFrame {
  character: PreparedCharacter;
  frame: number;
  /** Seconds per animation frame. */
  dt: number;
  /** Primary pose of every document handle, (x, y, angle) interleaved, document order. */
  primary: Float64Array;
}

/**
 * What a parameter change could do to the running rigs: `applied` rigs take the new parameters
 * on the next frame; `rebuild` rigs do not run as those definitions say (new, or of another
 * type), so the secondary motion must be built again for them. A rig that is switched off, or
 * left out for a warning, is in neither: its parameters change nothing until it runs.
 */
export interface ParameterChange {
  applied: string[];
  rebuild: string[];
}

/** The rigs (issue: secondary-motion rigs) plug in here. */
export interface SecondaryMotion {
  /** Advances one animation frame; writes the pose of each response handle it drives into `out`. */
  step(frame: PrimaryFrame, out: Float64Array): void;
  /** Back to rest at the given primary frame. */
  reset(frame: PrimaryFrame): void;
  /** Reference point of each driven response handle, for traces and overlays. */
  references(): Record<string, [number, number]>;
  particles(): [number, number][];
  /** What it simulates, read-only (springs, references, collision geometry, emitters, particles, guard). */
  describe?(): MotionDescription;
  /**
   * New parameters for the given rigs (and, when given, every handle group with its overrides),
   * in place from the next frame; says which rigs it could not change without a rebuild.
   */
  setParameters(rigs: readonly RigDef[], groups?: readonly HandleGroupDef[]): ParameterChange;
  /** Each particle's id, parallel to particles(), stable for the particle's life. */
  particleIds?(): number[];
  /** Ids of the rigs the guard put back at rest in the last step (empty on most frames). */
  resets?(): string[];
  destroy(): void;
}

interface LayerState {
  prep: PreparedLayer;
  primarySkinner: Skinner | null;
  fullSkinner: Skinner | null;
  primaryPoses: Float64Array;
  fullPoses: Float64Array;
  primaryVerts: Float64Array;
  finalVerts: Float64Array;
  carrier: Rigid;
  delta: Rigid;
  /** Document indices of the layer's control handles. */
  controls: number[];
  /** Scratch for the controls' rest and primary positions (x, y interleaved), for fitRotation. */
  controlRest: Float64Array;
  controlCur: Float64Array;
  /** fitRotation's options for a hinged layer, the pivot updated in place each frame. */
  hingeFit: { about: { rest: [number, number]; cur: [number, number] } };
  /** Primary angle given to the layer's primary deformers this frame. */
  angle: number;
}

export interface SimulationOptions {
  secondary?: SecondaryMotion | null;
}

export class Simulation {
  readonly character: PreparedCharacter;
  readonly fps: number;
  readonly dt: number;
  frame = 0;
  /** Primary and final pose of every handle, (x, y, angle), document order. */
  readonly primary: Float64Array;
  readonly final: Float64Array;
  private readonly response: Float64Array;
  private readonly layers: LayerState[];
  private readonly driven: Uint8Array;
  private readonly drivenPos: Float64Array;
  /** A control's position in its layer's carrier frame (rest frame coordinates). */
  private readonly controlLocal: Float64Array;
  private secondary: SecondaryMotion | null;
  private readonly tmp: [number, number] = [0, 0];
  private frameView: PrimaryFrame | undefined;
  /** Counts steps, resets and changes of the secondary motion (see `revision`). */
  private rev = 0;
  /** The last step fell back to the primary pose (a non-finite response). */
  private guardReset = false;
  /** Wall time of the last step, ms: secondary motion (rigs and physics) and deformation (the rest). */
  readonly timing = { simulationMs: 0, deformationMs: 0 };

  constructor(character: PreparedCharacter, options: SimulationOptions = {}) {
    this.character = character;
    this.fps = character.doc.simulation.fps;
    this.dt = 1 / this.fps;
    const H = character.doc.handles.length;
    this.primary = new Float64Array(3 * H);
    this.final = new Float64Array(3 * H);
    this.response = new Float64Array(3 * H);
    this.driven = new Uint8Array(H);
    this.drivenPos = new Float64Array(2 * H);
    this.controlLocal = new Float64Array(2 * H);
    character.doc.handles.forEach((h, i) => {
      this.controlLocal[2 * i] = h.x;
      this.controlLocal[2 * i + 1] = h.y;
    });
    this.layers = character.layers.map((prep) => {
      const g = prep.geometry;
      const n = g.mesh.vertices.length / 2;
      const P = g.primaryCount;
      const D = prep.deformerHandles.length;
      const controls = Array.from(prep.handleIndices).filter((hi) => character.doc.handles[hi].kind === 'control');
      return {
        prep,
        primarySkinner: g.primary ? new Skinner(g.primary) : null,
        fullSkinner: g.full ? (g.full === g.primary ? null : new Skinner(g.full)) : null,
        primaryPoses: new Float64Array(3 * Math.max(P, 1)),
        fullPoses: new Float64Array(3 * Math.max(D, 1)),
        primaryVerts: new Float64Array(2 * n),
        finalVerts: new Float64Array(2 * n),
        carrier: { fromX: 0, fromY: 0, toX: 0, toY: 0, angle: 0 },
        delta: { fromX: 0, fromY: 0, toX: 0, toY: 0, angle: 0 },
        controls,
        controlRest: new Float64Array(2 * controls.length),
        controlCur: new Float64Array(2 * controls.length),
        hingeFit: { about: { rest: [0, 0], cur: [0, 0] } },
        angle: 0,
      };
    });
    this.secondary = options.secondary ?? null;
    this.computePrimary();
    this.secondary?.reset(this.primaryFrame());
    this.computeFinal(false);
  }

  /**
   * Changes with every step, reset and setSecondary: anything derived from the state (such as
   * the stage's cached description) at another revision is stale.
   */
  get revision(): number {
    return this.rev;
  }

  setSecondary(secondary: SecondaryMotion | null): void {
    this.rev++;
    this.secondary?.destroy();
    this.secondary = secondary;
    this.secondary?.reset(this.primaryFrame());
  }

  /** The performer holds control handle `id` at (x, y) (character space). */
  setControl(id: string, x: number, y: number): void {
    const i = this.controlIndex(id);
    if (!Number.isFinite(x) || !Number.isFinite(y)) throw new Error(`setControl("${id}"): position must be finite, got (${x}, ${y})`);
    this.driven[i] = 1;
    this.drivenPos[2 * i] = x;
    this.drivenPos[2 * i + 1] = y;
  }

  /** The performer lets go: from here on the handle rides with its layer from where it was left. */
  releaseControl(id: string): void {
    const i = this.controlIndex(id);
    if (!this.driven[i]) return;
    this.driven[i] = 0;
    const layer = this.layers[this.character.handleLayer[i]];
    invertRigidApply(layer.carrier, this.drivenPos[2 * i], this.drivenPos[2 * i + 1], this.tmp);
    this.controlLocal[2 * i] = this.tmp[0];
    this.controlLocal[2 * i + 1] = this.tmp[1];
  }

  /**
   * What the performer's hands do right now: each held control handle and where it is held
   * (character space), in document order. A take records this once per frame.
   */
  heldControls(): { id: string; x: number; y: number }[] {
    const out: { id: string; x: number; y: number }[] = [];
    const hs = this.character.doc.handles;
    for (let i = 0; i < hs.length; i++) if (this.driven[i]) out.push({ id: hs[i].id, x: this.drivenPos[2 * i], y: this.drivenPos[2 * i + 1] });
    return out;
  }

  /** The secondary motion in use (the rig system), if any. */
  get secondaryMotion(): SecondaryMotion | null {
    return this.secondary;
  }

  /**
   * A parameters-only edit (SecondaryMotion.setParameters). With no secondary motion running,
   * every rig that would run needs one built.
   */
  setParameters(rigs: readonly RigDef[], groups?: readonly HandleGroupDef[]): ParameterChange {
    if (this.secondary) return this.secondary.setParameters(rigs, groups);
    return { applied: [], rebuild: rigs.filter((r) => r.enabled !== false).map((r) => r.id) };
  }

  isDriven(id: string): boolean {
    return this.driven[this.controlIndex(id)] === 1;
  }

  private controlIndex(id: string): number {
    const i = this.character.handleIndex.get(id);
    if (i === undefined) throw new Error(`no handle "${id}"`);
    if (this.character.doc.handles[i].kind !== 'control') throw new Error(`handle "${id}" is ${aKind(this.character.doc.handles[i].kind)} handle, not a control handle`);
    return i;
  }

  /**
   * Back to frame 0 with the secondary motion at rest. Without `keepInputs` nothing is held and
   * every handle returns to its rest pose; with it, the held control handles keep their
   * positions and the rigs come to rest around that primary pose (how a take starts).
   */
  reset(keepInputs = false): void {
    this.rev++;
    this.frame = 0;
    if (!keepInputs) {
      this.driven.fill(0);
      this.character.doc.handles.forEach((h, i) => {
        this.controlLocal[2 * i] = h.x;
        this.controlLocal[2 * i + 1] = h.y;
      });
    }
    this.computePrimary();
    this.secondary?.reset(this.primaryFrame());
    this.computeFinal(false);
  }

  /** Advances one animation frame. */
  step(): void {
    const t0 = now();
    this.rev++;
    this.frame++;
    this.computePrimary();
    this.computeFinal(true);
    this.timing.deformationMs = now() - t0 - this.timing.simulationMs;
  }

  /** The frame handed to the secondary motion: one object, its frame number updated per call. */
  private primaryFrame(): PrimaryFrame {
    const f = (this.frameView ??= { character: this.character, frame: 0, dt: this.dt, primary: this.primary });
    f.frame = this.frame;
    return f;
  }

  private computePrimary(): void {
    const doc = this.character.doc;
    const hs = doc.handles;
    for (const L of this.layers) {
      const prep = L.prep;
      const g = prep.geometry;
      // Carrier: where the parent's primary deformation puts the attachment point.
      if (prep.parentIndex >= 0 && prep.parentBinding && prep.attachRest) {
        const parent = this.layers[prep.parentIndex];
        boundPosition(parent.prep.geometry.mesh, parent.primaryVerts, prep.parentBinding, this.tmp);
        L.carrier.fromX = prep.attachRest[0];
        L.carrier.fromY = prep.attachRest[1];
        L.carrier.toX = this.tmp[0];
        L.carrier.toY = this.tmp[1];
        L.carrier.angle = prep.attachType === 'weld' ? boundAngle(parent.prep.geometry.mesh, parent.primaryVerts, prep.parentBinding) : 0;
      }
      // Controls: driven ones where the performer holds them, the others ride with the carrier.
      for (const c of L.controls) {
        if (this.driven[c]) {
          this.primary[3 * c] = this.drivenPos[2 * c];
          this.primary[3 * c + 1] = this.drivenPos[2 * c + 1];
        } else {
          applyRigid(L.carrier, this.controlLocal[2 * c], this.controlLocal[2 * c + 1], this.tmp);
          this.primary[3 * c] = this.tmp[0];
          this.primary[3 * c + 1] = this.tmp[1];
        }
      }
      L.angle = this.layerAngle(L);
      // Primary deformers: the attachment (or implicit weld) at the carrier point, then controls.
      const P = g.primaryCount;
      for (let k = 0; k < P; k++) {
        const hi = prep.deformerHandles[k];
        const isAttach = k === 0 && prep.parentIndex >= 0;
        L.primaryPoses[3 * k] = isAttach ? L.carrier.toX : this.primary[3 * hi];
        L.primaryPoses[3 * k + 1] = isAttach ? L.carrier.toY : this.primary[3 * hi + 1];
        L.primaryPoses[3 * k + 2] = L.angle;
      }
      if (L.primarySkinner) L.primarySkinner.skin(g.mesh.vertices, g.deformerRest, L.primaryPoses, L.primaryVerts);
      else L.primaryVerts.set(g.mesh.vertices);
      // Every handle on the layer: its primary pose, read off the primary deformation.
      for (let k = 0; k < prep.handleIndices.length; k++) {
        const hi = prep.handleIndices[k];
        const h = hs[hi];
        if (h.kind === 'control') {
          this.primary[3 * hi + 2] = L.angle;
          continue;
        }
        if (h.kind === 'attachment') {
          this.primary[3 * hi] = L.carrier.toX;
          this.primary[3 * hi + 1] = L.carrier.toY;
          this.primary[3 * hi + 2] = L.angle;
          continue;
        }
        // Origins and responses sit on mesh vertices: where the primary deformation takes them.
        const v = prep.handleVertices[k];
        const restV = g.mesh.vertices;
        const offX = h.x - restV[2 * v], offY = h.y - restV[2 * v + 1];
        const angle = L.primarySkinner && L.primarySkinner.handleCount > 1 ? L.primarySkinner.angleAt(v) : L.angle;
        const c = Math.cos(angle), s = Math.sin(angle);
        this.primary[3 * hi] = L.primaryVerts[2 * v] + c * offX - s * offY;
        this.primary[3 * hi + 1] = L.primaryVerts[2 * v + 1] + s * offX + c * offY;
        this.primary[3 * hi + 2] = angle;
      }
    }
  }

  /** Rotation a layer's primary deformers take this frame. */
  private layerAngle(L: LayerState): number {
    const prep = L.prep;
    if (prep.attachType === 'weld') return L.carrier.angle;
    const hs = this.character.doc.handles;
    const { controls, controlRest: rest, controlCur: cur, carrier, hingeFit } = L;
    for (let k = 0; k < controls.length; k++) {
      const c = controls[k];
      rest[2 * k] = hs[c].x; rest[2 * k + 1] = hs[c].y;
      cur[2 * k] = this.primary[3 * c]; cur[2 * k + 1] = this.primary[3 * c + 1];
    }
    if (prep.attachType === 'hinge') {
      // Swivel about the hinge towards the controls (best-fit rotation about the pivot).
      const { rest: from, cur: to } = hingeFit.about;
      from[0] = carrier.fromX; from[1] = carrier.fromY;
      to[0] = carrier.toX; to[1] = carrier.toY;
      return fitRotation(rest, cur, controls.length, hingeFit);
    }
    // Root: two or more controls turn it by their best-fit rotation.
    return controls.length < 2 ? 0 : fitRotation(rest, cur, controls.length);
  }

  private computeFinal(advanceSecondary: boolean): void {
    const hs = this.character.doc.handles;
    // Origins keep their primary pose; responses default to theirs and the rigs overwrite the
    // ones they drive.
    this.response.set(this.primary);
    // At reset the responses start at their primary pose, which is the rest pose.
    this.timing.simulationMs = 0;
    this.guardReset = false;
    if (this.secondary && advanceSecondary) {
      const t0 = now();
      this.secondary.step(this.primaryFrame(), this.response);
      this.guardResponses();
      this.timing.simulationMs = now() - t0;
    }
    for (const L of this.layers) {
      const prep = L.prep;
      const g = prep.geometry;
      // Delta: how far the parent's secondary motion moved this layer's attachment.
      if (prep.parentIndex >= 0 && prep.parentBinding) {
        const parent = this.layers[prep.parentIndex];
        boundPosition(parent.prep.geometry.mesh, parent.finalVerts, prep.parentBinding, this.tmp);
        L.delta.fromX = L.carrier.toX;
        L.delta.fromY = L.carrier.toY;
        L.delta.toX = this.tmp[0];
        L.delta.toY = this.tmp[1];
        L.delta.angle = prep.attachType === 'weld' ? boundAngle(parent.prep.geometry.mesh, parent.finalVerts, prep.parentBinding) - L.carrier.angle : 0;
      }
      const D = prep.deformerHandles.length;
      for (let k = 0; k < D; k++) {
        const hi = prep.deformerHandles[k];
        const src = k < g.primaryCount ? L.primaryPoses : null;
        const x = src ? src[3 * k] : this.response[3 * hi];
        const y = src ? src[3 * k + 1] : this.response[3 * hi + 1];
        const a = src ? src[3 * k + 2] : this.response[3 * hi + 2];
        applyRigid(L.delta, x, y, this.tmp);
        L.fullPoses[3 * k] = this.tmp[0];
        L.fullPoses[3 * k + 1] = this.tmp[1];
        L.fullPoses[3 * k + 2] = a + L.delta.angle;
      }
      const full = L.fullSkinner ?? L.primarySkinner;
      if (full) full.skin(g.mesh.vertices, g.deformerRest, L.fullPoses, L.finalVerts);
      else L.finalVerts.set(g.mesh.vertices);
      for (let k = 0; k < prep.handleIndices.length; k++) {
        const hi = prep.handleIndices[k];
        const src = hs[hi].kind === 'response' ? this.response : this.primary;
        applyRigid(L.delta, src[3 * hi], src[3 * hi + 1], this.tmp);
        this.final[3 * hi] = this.tmp[0];
        this.final[3 * hi + 1] = this.tmp[1];
        this.final[3 * hi + 2] = src[3 * hi + 2] + L.delta.angle;
      }
    }
  }

  /** No NaN or Infinity ever reaches the deformation: a bad response pose falls back to primary. */
  private guardResponses(): void {
    const r = this.response;
    let bad = false;
    for (let i = 0; i < r.length; i++) {
      if (!Number.isFinite(r[i])) { bad = true; break; }
    }
    if (!bad) return;
    this.guardReset = true;
    this.response.set(this.primary);
    this.secondary?.reset(this.primaryFrame());
  }

  /** Final (drawn) vertices of a layer, x,y interleaved in character space. */
  layerVertices(layerId: string): Float64Array {
    const i = this.character.layerIndex.get(layerId);
    if (i === undefined) throw new Error(`no layer "${layerId}"`);
    return this.layers[i].finalVerts;
  }

  handlePose(id: string): [number, number, number] {
    const i = this.character.handleIndex.get(id);
    if (i === undefined) throw new Error(`no handle "${id}"`);
    return [this.final[3 * i], this.final[3 * i + 1], this.final[3 * i + 2]];
  }

  /**
   * Reference point of each driven response handle, where it is drawn: the rigs work in the frame
   * of the primary motion, so a reference on a child of a layer with secondary motion is carried
   * by the same rigid difference as the layer's handles (computeFinal).
   */
  references(): Record<string, [number, number]> {
    const refs = this.secondary?.references() ?? {};
    for (const [id, p] of Object.entries(refs)) {
      const hi = this.character.handleIndex.get(id);
      if (hi === undefined) continue;
      const L = this.layers[this.character.handleLayer[hi]];
      refs[id] = applyRigid(L.delta, p[0], p[1], [0, 0]);
      if (!Number.isFinite(refs[id][0]) || !Number.isFinite(refs[id][1])) delete refs[id]; // nothing non-finite is handed on
    }
    return refs;
  }

  particles(): [number, number][] {
    const ps = this.secondary?.particles() ?? [];
    return ps.every(([x, y]) => Number.isFinite(x) && Number.isFinite(y)) ? ps : ps.filter(([x, y]) => Number.isFinite(x) && Number.isFinite(y));
  }

  /** Ids parallel to particles(), stable for a particle's life. */
  particleIds(): number[] {
    const ids = this.secondary?.particleIds?.() ?? [];
    const ps = this.secondary?.particles() ?? [];
    // Parallel to particles(), which leaves out a particle that is not finite.
    return ps.every(([x, y]) => Number.isFinite(x) && Number.isFinite(y)) ? ids : ids.filter((_, i) => Number.isFinite(ps[i]?.[0]) && Number.isFinite(ps[i]?.[1]));
  }

  /** Rig ids the guard reset in the last step (empty on most frames). */
  resets(): string[] {
    const own = this.secondary?.resets?.() ?? [];
    if (!this.guardReset) return own;
    return this.character.doc.rigs.filter((r) => r.enabled !== false).map((r) => r.id);
  }

  destroy(): void {
    this.secondary?.destroy();
    this.secondary = null;
  }
}
