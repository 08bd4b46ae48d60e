/**
 * Rest pose rig (paper, METHOD, "Rest Pose Rig"; Figures 6b and 6c). Swaying and jiggling: parts
 * show inertia from the primary motion and return to their rest pose.
 *
 * The reference of each response handle is where it would be under the primary deformation
 * alone, this frame (the Simulation's primary pose). Two structures:
 *
 * - Lattice (6b): each response is pulled to its reference by a zero-length linear spring
 *   (Rest strength), and joined to its five nearest neighbours among the rig's origins and
 *   responses by springs at their reference spacing (Stretchiness).
 * - Rope (6c): origin, then responses in sequence. Each segment is a light link pivoted at its
 *   front node, holding the next node on a sprung slider along the segment (Stretchiness: the
 *   rope's stretch). Angular springs between consecutive links (and between the origin and the
 *   first link) keep the relative angles of the reference pose (Rest strength), so a curled rest
 *   shape curls back like a pendulum.
 */
import type { RestRigDef } from '../format/types';
import type { BodyId, JointId } from '../physics/types';
import type { PrimaryFrame } from '../sim/simulation';
import { RestReferences } from './restReferences';
import { readPositionsLenient, type RigContext, type RigRuntime } from './context';
import { HANDLE_MASS, chainSegmentDamping, chainSegmentHz, handlePairHz, restSpring, rigParams, stretchModeHz, stretchSpring } from './params';
import { hypot } from '../math/hypot';

const LATTICE_NEIGHBOURS = 5;
/**
 * Unfolding (docs/rigs.md, "Recovery"): a lattice stuck with a neighbourhood turned inside out
 * (inverted and hardly moving relative to its references, slower than FOLD_SPEED px/s) for
 * longer than FOLD_GRACE seconds lets go of its neighbour springs over FOLD_FADE seconds, so the
 * reference springs alone bring every handle home; once nothing is inverted the neighbour springs
 * come back at the same pace. A triangle counts as inverted when its signed area has the other
 * sign from the primary pose's and is more than INVERTED of it. A loose lattice swinging through
 * an inverted shape is moving, so it is left alone, unless it stays inverted for FOLD_PERSIST
 * seconds (a fold jiggling in place: measured, a Rest 50 blob thrown 1000 px stayed folded 2.5 s
 * on box2d3 at 120 FPS); once letting go has begun, it goes on while anything is inverted (the
 * handles move as they unfold).
 */
const FOLD_GRACE = 0.2;
const FOLD_FADE = 0.3;
const INVERTED = 0.05;
const FOLD_SPEED = 40;
/** Inverted this long (s) counts as folded even while moving (a fold jiggling in place). */
const FOLD_PERSIST = 0.5;

interface Edge {
  a: number;
  b: number;
  spring: JointId;
  /** Frequency and damping from the parameters (before any unfolding slack). */
  hz: number;
  zeta: number;
}

/** A triangle of lattice neighbours: document handle indices, and slots into the rig's positions (-1: an origin). */
interface Triangle {
  h: [number, number, number];
  slot: [number, number, number];
}

export class LatticeRestRig implements RigRuntime {
  readonly responses: number[];
  private readonly origins: number[];
  private readonly refs: RestReferences;
  private readonly edges: Edge[] = [];
  private readonly triangles: Triangle[] = [];
  private readonly bodies: BodyId[];
  private readonly positions: Float64Array;
  /** Offsets of the handles from their references at the end of the previous frame (x, y). */
  private readonly lastOffset: Float64Array;
  /** Seconds some neighbourhood has been inverted (decays when none is), capped. */
  private foldSeconds = 0;
  /** Seconds some neighbourhood has been inverted without a break. */
  private invertedSeconds = 0;
  /** Factor on the neighbour springs' frequencies now (1: as the parameters say). */
  private slack = 1;
  /** The edges' springs and this frame's rest lengths, for one batched update per frame. */
  private readonly edgeSprings: JointId[];
  private readonly edgeLengths: Float64Array;

  constructor(
    public def: RestRigDef,
    private readonly ctx: RigContext,
    frame: PrimaryFrame,
  ) {
    this.responses = def.handles.map((id) => ctx.index(id));
    this.origins = def.origins.map((id) => ctx.index(id));
    this.refs = new RestReferences(ctx, this.responses, frame);
    // Each response to its five nearest neighbours among origins and responses (rest positions).
    const nodes = [...this.origins, ...this.responses];
    const seen = new Set<string>();
    for (const r of this.responses) {
      const [rx, ry] = ctx.rest(r);
      const near = nodes
        .filter((n) => n !== r)
        .map((n) => {
          const [x, y] = ctx.rest(n);
          return { n, d: Math.hypot(x - rx, y - ry) };
        })
        .sort((p, q) => p.d - q.d || p.n - q.n)
        .slice(0, LATTICE_NEIGHBOURS);
      for (const { n, d } of near) {
        const key = r < n ? `${r}:${n}` : `${n}:${r}`;
        if (seen.has(key)) continue;
        seen.add(key);
        const bodyN = this.origins.includes(n) ? ctx.origin(n, frame) : ctx.response(n, frame);
        this.edges.push({ a: r, b: n, spring: ctx.world.createSpring({ bodyA: ctx.response(r, frame), bodyB: bodyN, restLength: Math.max(1e-3, d), ...stretchSpring(50) }), hz: 0, zeta: 0 });
        ctx.link(r, n);
        ctx.join(r, n);
      }
    }
    this.edgeSprings = this.edges.map((e) => e.spring);
    this.edgeLengths = new Float64Array(this.edges.length);
    this.bodies = this.responses.map((r) => ctx.response(r, frame));
    this.positions = new Float64Array(2 * this.responses.length);
    this.lastOffset = new Float64Array(2 * this.responses.length);
    this.findTriangles(seen);
    this.updateParams(def);
    this.reset(frame);
  }

  updateParams(def: RestRigDef): void {
    this.def = def;
    this.refs.setParams(def);
    for (const e of this.edges) {
      const sp = stretchSpring(this.ctx.params(def, [e.a, e.b]).stretchiness);
      const bothDynamic = !this.origins.includes(e.b);
      e.hz = this.ctx.capHz(handlePairHz(sp.frequencyHz, bothDynamic));
      e.zeta = sp.dampingRatio;
      this.ctx.world.setSpringParams(e.spring, { frequencyHz: e.hz * this.slack, dampingRatio: e.zeta });
    }
  }

  softestHz(): number {
    return Math.min(...this.responses.map((r) => restSpring(this.ctx.params(this.def, [r]).restStrength).frequencyHz));
  }

  private place(frame: PrimaryFrame, teleport: boolean): void {
    this.refs.place(frame, teleport);
    // Neighbour springs keep the spacing of the references, so a primary stretch or squash of
    // the layer is the new rest shape rather than a strain.
    const p = frame.primary, len = this.edgeLengths;
    for (let i = 0; i < this.edges.length; i++) {
      const e = this.edges[i];
      len[i] = Math.max(1e-3, hypot(p[3 * e.a] - p[3 * e.b], p[3 * e.a + 1] - p[3 * e.b + 1]));
    }
    this.ctx.world.setSpringRestLengths(this.edgeSprings, len);
  }

  reset(frame: PrimaryFrame): void {
    this.place(frame, true);
    this.lastOffset.fill(0);
    this.foldSeconds = 0;
    this.invertedSeconds = 0;
    this.setSlack(1);
  }

  beforeStep(frame: PrimaryFrame): void {
    this.place(frame, false);
  }

  /** Triangles of mutual neighbours that are not degenerate in the rest pose. */
  private findTriangles(joined: Set<string>): void {
    const key = (a: number, b: number) => (a < b ? `${a}:${b}` : `${b}:${a}`);
    const nodes = [...new Set([...this.origins, ...this.responses])].sort((a, b) => a - b);
    const slot = (h: number) => this.responses.indexOf(h);
    for (let x = 0; x < nodes.length; x++)
      for (let y = x + 1; y < nodes.length; y++) {
        if (!joined.has(key(nodes[x], nodes[y]))) continue;
        for (let z = y + 1; z < nodes.length; z++) {
          const [i, j, k] = [nodes[x], nodes[y], nodes[z]];
          if (!joined.has(key(i, k)) || !joined.has(key(j, k))) continue;
          const [ax, ay] = this.ctx.rest(i), [bx, by] = this.ctx.rest(j), [cx, cy] = this.ctx.rest(k);
          const area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
          const longest = Math.max(Math.hypot(bx - ax, by - ay), Math.hypot(cx - ax, cy - ay), Math.hypot(cx - bx, cy - by));
          if (Math.abs(area) < 0.1 * longest * longest) continue;
          this.triangles.push({ h: [i, j, k], slot: [slot(i), slot(j), slot(k)] });
        }
      }
  }

  /** Stuck folded: some neighbourhood inside out relative to the primary pose, and hardly moving? */
  private folded(frame: PrimaryFrame): boolean {
    if (this.triangles.length === 0) return false;
    this.ctx.world.readPositions(this.bodies, this.positions);
    const p = frame.primary, q = this.positions, o = this.lastOffset;
    let speed = 0;
    for (let i = 0; i < this.responses.length; i++) {
      const r = this.responses[i];
      const ox = q[2 * i] - p[3 * r], oy = q[2 * i + 1] - p[3 * r + 1];
      speed = Math.max(speed, hypot(ox - o[2 * i], oy - o[2 * i + 1]) / frame.dt);
      o[2 * i] = ox;
      o[2 * i + 1] = oy;
    }
    let inverted = false;
    for (let n = 0; n < this.triangles.length && !inverted; n++) {
      const { h, slot } = this.triangles[n];
      const i = h[0], j = h[1], k = h[2], si = slot[0], sj = slot[1], sk = slot[2];
      const a0 = (p[3 * j] - p[3 * i]) * (p[3 * k + 1] - p[3 * i + 1]) - (p[3 * j + 1] - p[3 * i + 1]) * (p[3 * k] - p[3 * i]);
      const ax = si < 0 ? p[3 * i] : q[2 * si], ay = si < 0 ? p[3 * i + 1] : q[2 * si + 1];
      const bx = sj < 0 ? p[3 * j] : q[2 * sj], by = sj < 0 ? p[3 * j + 1] : q[2 * sj + 1];
      const cx = sk < 0 ? p[3 * k] : q[2 * sk], cy = sk < 0 ? p[3 * k + 1] : q[2 * sk + 1];
      const a1 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
      inverted = a0 * a1 < 0 && Math.abs(a1) > INVERTED * Math.abs(a0);
    }
    this.invertedSeconds = inverted ? this.invertedSeconds + frame.dt : 0;
    if (!inverted) return false;
    // Moving, and not yet letting go: a swing, not a jam, unless it has stayed inverted longer
    // than a swing through takes (a fold jiggling in place). Once letting go, it keeps going
    // (the handles move as they unfold) until nothing is inverted.
    return speed <= FOLD_SPEED || this.slack < 1 || this.invertedSeconds > FOLD_PERSIST;
  }

  afterStep(frame: PrimaryFrame): void {
    const folded = this.folded(frame);
    this.foldSeconds = Math.min(FOLD_GRACE + FOLD_FADE, Math.max(0, this.foldSeconds + (folded ? frame.dt : -frame.dt)));
    this.setSlack(1 - Math.min(1, Math.max(0, (this.foldSeconds - FOLD_GRACE) / FOLD_FADE)));
  }

  private setSlack(slack: number): void {
    if (slack === this.slack) return;
    this.slack = slack;
    for (const e of this.edges) this.ctx.world.setSpringParams(e.spring, { frequencyHz: e.hz * slack, dampingRatio: e.zeta });
  }

  references(out: Record<string, [number, number]>): void {
    this.refs.write(out);
  }
}

/**
 * Mass of a rope link (mass units), centred on its pivot. Not much lighter than the handles:
 * Box2D's iterative solvers converge badly through light bodies between heavy ones.
 */
const LINK_MASS = 0.5;
/** A link's own rotational inertia, as a fraction of the rest inertia of the rope beyond it. */
const LINK_INERTIA_FRACTION = 0.2;
/**
 * Fastest a rope's origin is followed (px/s). A cut in the performance (a teleport) moves the
 * origin farther in one frame than any rope can follow: its joints would drag the rope across at
 * tens of thousands of px/s, tear Box2D v3's soft joints apart and leave the rope tumbling for
 * seconds. The part of an origin's step beyond this speed carries the whole rope along (links and
 * nodes moved, velocities kept), so the rope feels a yank at this speed, the same at every frame
 * rate. Performed motion (the issue's fastest is 1000 px/s) is far below it.
 */
const ROPE_FOLLOW_SPEED = 3000;

/**
 * The damper between each rope node and a kinematic reference at its primary pose: the damping a
 * lattice handle's rest spring of the same strength gives (c = 2 zeta omega per unit mass), with
 * almost no stiffness (ratio ROPE_DAMPER_RATIO, so omega_d = c / (2 ROPE_DAMPER_RATIO), a pull
 * of < 2 % of gravity at 150 px for Rest strength 55). The bends damp only the rope's sway,
 * relative to its slowest mode, and nothing damped a bounce along the rope: a R55 rope yanked
 * by a teleport was still 30 px off 3 s later. A joint, so it acts in every substep and the
 * motion stays the same at every frame rate.
 */
const ROPE_DAMPER_RATIO = 8;
function ropeDamper(restStrength: number): { frequencyHz: number; dampingRatio: number } {
  const s = restSpring(restStrength);
  const c = 2 * s.dampingRatio * 2 * Math.PI * s.frequencyHz;
  return { frequencyHz: c / (2 * ROPE_DAMPER_RATIO) / (2 * Math.PI), dampingRatio: ROPE_DAMPER_RATIO };
}

/**
 * Stiffness of each rope joint for a rest-strength frequency `omega`, and the frequency of the
 * rope's slowest sway that results. Each joint holds the rope beyond it as firmly as if that part
 * were rigid and swinging about the joint at `omega`: K_k = I_k omega^2 with I_k its rest inertia
 * about joint k. So a rope and a lattice or follow rig of equal strength resist a turn of the part
 * about its origin equally, which keeps the strengths of composed rigs comparable. A flexible rope
 * sways slower than its rigid parts would: its slowest mode comes from the small-angle model whose
 * coordinates are the joints' relative angles, with mass matrix M[k][l] summing, over the masses
 * beyond both joints, the dot product of their offsets from the two joints (plus the links' own
 * inertias); the lowest eigenvalue of K x = w^2 M x is found by power iteration on K^-1 M.
 */
export function ropeJointStiffness(M: number[][], omega: number): { stiffness: number[]; slowestOmega: number } {
  const n = M.length;
  const kappa = M.map((row, k) => Math.max(row[k], 1e-9));
  let v = new Array(n).fill(1);
  let mu = 1;
  for (let it = 0; it < 200; it++) {
    const w = v.map((_, k) => M[k].reduce((s, mkl, l) => s + mkl * v[l], 0) / kappa[k]);
    const norm = Math.hypot(...w);
    if (!(norm > 0)) break;
    const prevMu = mu;
    mu = norm / Math.hypot(...v);
    v = w.map((x) => x / norm);
    if (it > 5 && Math.abs(mu - prevMu) <= 1e-10 * mu) break;
  }
  // mu is the largest eigenvalue of diag(kappa)^-1 M, so the slowest mode is omega / sqrt(mu).
  return { stiffness: kappa.map((k) => k * omega * omega), slowestOmega: omega / Math.sqrt(Math.max(mu, 1e-12)) };
}

export class RopeRestRig implements RigRuntime {
  readonly responses: number[];
  private readonly origin: number;
  private readonly nodes: number[];
  private readonly links: BodyId[] = [];
  private readonly sliders: JointId[] = [];
  private readonly bends: JointId[] = [];
  /** Rest direction of each segment (node k -> k+1), radians. */
  private readonly restDir: number[] = [];
  /** Rotational inertia given to each link. */
  private readonly linkInertia: number[] = [];
  /** Small-angle mass matrix of the rope at rest (see ropeJointStiffness). */
  private readonly modalMass: number[][];
  /** Rest length of each segment, px. */
  private readonly spacing: number[] = [];
  private readonly refPos: Float64Array;
  /** Frequency of the rope's slowest sway (ropeJointStiffness), Hz. */
  private slowestHz = 1;
  /** The origin's primary position at the end of the last frame (ROPE_FOLLOW_SPEED). */
  private readonly lastOrigin: [number, number] = [0, 0];
  private readonly shifted: [number, number] = [0, 0];
  /** Dampers of the nodes towards their references' motion (ropeDamper). */
  private readonly dampers: RestReferences;
  /** Origin, then per segment its link and its end node (intact() reads them in one call). */
  private readonly chainBodies: BodyId[] = [];
  private readonly chainPos: Float64Array;
  /** This frame's bend angles, for one batched update of the bends per frame. */
  private readonly bendAngles: Float64Array;

  softestHz(): number {
    return this.slowestHz;
  }

  constructor(
    public def: RestRigDef,
    private readonly ctx: RigContext,
    frame: PrimaryFrame,
  ) {
    if (def.origins.length === 0) throw new Error(`rope rig "${def.id}" has no origin`);
    this.origin = ctx.index(def.origins[0]);
    this.responses = def.handles.map((id) => ctx.index(id));
    this.nodes = [this.origin, ...this.responses];
    this.refPos = new Float64Array(2 * this.responses.length);
    this.dampers = new RestReferences(ctx, this.responses, frame, ropeDamper);
    const w = ctx.world;
    const originBody = ctx.origin(this.origin, frame);
    const n = this.responses.length;
    const rest = this.nodes.map((h) => ctx.rest(h));
    // Joint k sits at node k and turns everything beyond it (nodes k+1..n).
    for (let k = 0; k < n; k++) {
      let I = 0;
      for (let i = k + 1; i <= n; i++) I += HANDLE_MASS * ((rest[i][0] - rest[k][0]) ** 2 + (rest[i][1] - rest[k][1]) ** 2);
      this.linkInertia.push(Math.max(1, LINK_INERTIA_FRACTION * I));
    }
    // Handle masses (link k > 0 also sits at node k), offsets from each joint, link inertias.
    this.modalMass = Array.from({ length: n }, (_, k) =>
      Array.from({ length: n }, (_, l) => {
        let m = 0;
        for (let i = Math.max(k, l) + 1; i <= n; i++) {
          const mi = HANDLE_MASS + (i < n ? LINK_MASS : 0);
          m += mi * ((rest[i][0] - rest[k][0]) * (rest[i][0] - rest[l][0]) + (rest[i][1] - rest[k][1]) * (rest[i][1] - rest[l][1]));
        }
        for (let j = Math.max(k, l); j < n; j++) m += this.linkInertia[j];
        return m;
      }),
    );
    let prevLink: BodyId = originBody;
    for (let k = 0; k < n; k++) {
      const [ax, ay] = rest[k];
      const [bx, by] = rest[k + 1];
      this.restDir.push(Math.atan2(by - ay, bx - ax));
      this.spacing.push(Math.max(1e-3, Math.hypot(bx - ax, by - ay)));
      // Links are created in the rest pose; at reset the system moves everything to the frame.
      const link = w.createBody({ kind: 'dynamic', position: [ax, ay], angle: 0, mass: LINK_MASS, inertia: this.linkInertia[k], gravityScale: 0 });
      this.links.push(link);
      const front = k === 0 ? originBody : ctx.response(this.nodes[k], frame);
      w.createPivot({ bodyA: front, bodyB: link, anchor: [ax, ay] });
      const back = ctx.response(this.nodes[k + 1], frame);
      // Limits keep a node from sliding through its joint (a rope folded onto itself could
      // otherwise rest inverted): it may squash to 40 % of its rest length and stretch to 250 %.
      const len = Math.hypot(bx - ax, by - ay);
      this.sliders.push(w.createPrismatic({ bodyA: link, bodyB: back, anchor: [bx, by], axis: [bx - ax, by - ay], lowerTranslation: -0.6 * len, upperTranslation: 1.5 * len, ...stretchSpring(50) }));
      this.bends.push(w.createAngularSpring({ bodyA: prevLink, bodyB: link, referenceAngle: 0, ...restSpring(30) }));
      prevLink = link;
      ctx.link(this.nodes[k], this.nodes[k + 1]);
      ctx.join(this.nodes[k], this.nodes[k + 1]);
      ctx.restHeld.add(this.nodes[k + 1]);
    }
    this.chainBodies.push(originBody);
    for (let k = 0; k < n; k++) this.chainBodies.push(this.links[k], ctx.response(this.nodes[k + 1], frame));
    this.chainPos = new Float64Array(2 * this.chainBodies.length);
    this.bendAngles = new Float64Array(n);
    this.updateParams(def);
    this.reset(frame);
  }

  updateParams(def: RestRigDef): void {
    this.def = def;
    this.dampers.setParams(def);
    // Stretch: like the follow rig, Stretchiness sets the whole rope's slowest stretch mode.
    const n = this.links.length;
    const mean = this.spacing.reduce((a, b) => a + b, 0) / n;
    // Rest strength: each joint's stiffness (ropeJointStiffness); group overrides scale a joint's
    // stiffness by its own rest-strength frequency relative to the rig's.
    const base = restSpring(rigParams(def).restStrength);
    const omega = 2 * Math.PI * base.frequencyHz;
    const { stiffness: K, slowestOmega } = ropeJointStiffness(this.modalMass, omega);
    const slowestHz = slowestOmega / (2 * Math.PI);
    this.slowestHz = slowestHz;
    for (let k = 0; k < n; k++) {
      const seg = [this.nodes[k], this.nodes[k + 1]];
      const p = this.ctx.params(def, seg);
      const mode = stretchModeHz(p.stretchiness);
      const unit = chainSegmentHz(mode, n, this.spacing[k], mean);
      this.ctx.world.setSpringParams(this.sliders[k], { frequencyHz: this.ctx.capHz(handlePairHz(unit, k > 0)), dampingRatio: chainSegmentDamping(unit, mode) });
      const own = restSpring(p.restStrength).frequencyHz / base.frequencyHz;
      const stiffness = K[k] * own * own;
      // The backends take an angular spring's frequency relative to the two bodies it joins
      // (the previous link, or the kinematic origin, and this link).
      const Ieff = k === 0 ? this.linkInertia[0] : 1 / (1 / this.linkInertia[k - 1] + 1 / this.linkInertia[k]);
      const jointHz = this.ctx.capHz(Math.sqrt(stiffness / Ieff) / (2 * Math.PI));
      // Stiffness-proportional damping C = (2 zeta / omega_1) K damps the slowest mode (omega_1)
      // with ratio zeta and faster ones more; per joint that is a ratio of zeta * jointHz / f_1.
      this.ctx.world.setSpringParams(this.bends[k], { frequencyHz: jointHz, dampingRatio: (base.dampingRatio * jointHz) / slowestHz });
    }
  }

  /** Joints torn apart (a link off its pivot) or a segment far outside its slider's range? */
  intact(): boolean {
    const w = this.ctx.world, q = this.chainPos;
    readPositionsLenient(w, this.chainBodies, q);
    // Previous node at slot 2k (the origin first), link k at 2k + 1, its end node at 2k + 2.
    for (let k = 0; k < this.links.length; k++) {
      const px = q[4 * k], py = q[4 * k + 1];
      const len = this.spacing[k];
      // Generous bounds: Box2D v3's joints are soft and drift a little under fast motion.
      if (hypot(q[4 * k + 2] - px, q[4 * k + 3] - py) > 0.75 * len) return false;
      const d = hypot(q[4 * k + 4] - px, q[4 * k + 5] - py);
      if (d > 3 * len || d < 0.15 * len) return false;
    }
    return true;
  }

  /** Direction change of each reference segment from rest, and the bend angles between them. */
  private place(frame: PrimaryFrame): void {
    const p = frame.primary, angles = this.bendAngles;
    let prevTurn = p[3 * this.origin + 2];
    for (let k = 0; k < this.links.length; k++) {
      const a = 3 * this.nodes[k], b = 3 * this.nodes[k + 1];
      const turn = Math.atan2(p[b + 1] - p[a + 1], p[b] - p[a]) - this.restDir[k];
      let rel = turn - prevTurn;
      rel = Math.atan2(Math.sin(rel), Math.cos(rel));
      angles[k] = rel;
      prevTurn = turn;
      this.refPos[2 * k] = p[b];
      this.refPos[2 * k + 1] = p[b + 1];
    }
    this.ctx.world.setSpringReferenceAngles(this.bends, angles);
  }

  reset(frame: PrimaryFrame): void {
    // Links to their reference segments.
    for (let k = 0; k < this.links.length; k++) {
      const a = this.ctx.pose(frame, this.nodes[k]);
      const b = this.ctx.pose(frame, this.nodes[k + 1]);
      const turn = Math.atan2(b[1] - a[1], b[0] - a[0]) - this.restDir[k];
      this.ctx.world.setTransform(this.links[k], [a[0], a[1]], turn);
      this.ctx.world.setVelocity(this.links[k], [0, 0]);
      this.ctx.world.setAngularVelocity(this.links[k], 0);
    }
    this.place(frame);
    this.dampers.place(frame, true);
    const o = this.ctx.pose(frame, this.origin);
    this.lastOrigin[0] = o[0];
    this.lastOrigin[1] = o[1];
  }

  beforeStep(frame: PrimaryFrame): void {
    this.carry(frame);
    this.place(frame);
    this.dampers.place(frame, false);
  }


  /** Carries the rope along the part of its origin's step beyond ROPE_FOLLOW_SPEED (a teleport). */
  private carry(frame: PrimaryFrame): void {
    const ox = frame.primary[3 * this.origin], oy = frame.primary[3 * this.origin + 1], last = this.lastOrigin;
    const dx = ox - last[0], dy = oy - last[1], d = hypot(dx, dy);
    last[0] = ox;
    last[1] = oy;
    const limit = ROPE_FOLLOW_SPEED * frame.dt;
    if (!(d > limit)) return;
    const f = 1 - limit / d, sx = dx * f, sy = dy * f;
    const w = this.ctx.world, at = this.shifted;
    const move = (body: BodyId) => {
      const q = w.getPosition(body);
      at[0] = q[0] + sx;
      at[1] = q[1] + sy;
      w.setTransform(body, at);
    };
    // The kinematic origin jumps now to where it starts its (limited) move to its target (unless
    // another rope on the same origin has moved it already).
    const origin = this.ctx.originBodies.get(this.origin)!;
    const q = w.getPosition(origin);
    if (hypot(q[0] - (ox - dx), q[1] - (oy - dy)) < 0.5 * limit) move(origin);
    for (const l of this.links) move(l);
    for (const r of this.responses) move(this.ctx.responseBodies.get(r)!);
    this.dampers.shift(sx, sy);
  }

  references(out: Record<string, [number, number]>): void {
    this.responses.forEach((r, i) => {
      out[this.ctx.doc.handles[r].id] ??= [this.refPos[2 * i], this.refPos[2 * i + 1]];
    });
  }
}
