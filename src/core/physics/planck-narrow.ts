/**
 * planck's narrow phase (Contact.update → the shape pair's collide function, run for every
 * contact by World.updateContacts and by the TOI solver) redone in scalars for the shape pairs
 * the rigs use: circle–circle, polygon–circle and polygon–polygon. The algorithms are Box2D's
 * (Erin Catto: b2CollideCircles, b2CollidePolygonAndCircle, b2CollidePolygons with its
 * separating-axis search, incident edge and Sutherland–Hodgman clipping against the reference
 * face's side planes) as planck.js (MIT) ports them; this is our own code doing the same float operations in planck's order, so the
 * manifolds (type, local normal and point, points with their feature ids) are the same to the
 * last bit, and so is everything that follows (tests/physics/planck-narrow.test.ts compares the
 * manifolds, impulses and poses against planck's own update on busy worlds and on every example).
 *
 * Also as planck does per contact: the new points take the old points' accumulated impulses by
 * feature id (warm starting), a contact whose touching changes wakes both bodies, and
 * beginContact / endContact go to the world (planck-island.ts listens to them). Sensors, edge
 * and chain shapes, and worlds with pre-solve listeners (planck hands those its own module's
 * copy of the old manifold) keep planck's Contact.update.
 *
 * What it saves: planck copies the old manifold into a module Manifold and recycles the
 * contact's (two points, two ids, nested calls), and builds every intermediate through Vec2
 * helpers and ClipVertex objects; here the old ids and impulses are held in locals and the
 * clipping works in a Float64Array. No allocation per contact.
 *
 * Every double passed to, returned from or stored by a function V8 does not inline gets boxed
 * (a new heap number): so the helpers below take objects and small integers and leave their
 * results in the scratch arrays.
 */
import { Contact, Settings, World } from 'planck';
import type { ShapeState, V, XF } from './planck-internals';

interface BodyState {
  m_xf: XF;
  setAwake(flag: boolean): void;
}
interface FixtureState {
  m_isSensor: boolean;
  m_body: BodyState;
  m_shape: ShapeState;
}
/** planck's ContactID: two features (index, vertex 0 / face 1) and the key made of them. */
interface IdState {
  key: number;
  indexA: number;
  indexB: number;
  typeA: number;
  typeB: number;
}
interface PointState {
  localPoint: V;
  normalImpulse: number;
  tangentImpulse: number;
  id: IdState;
}
export interface ManifoldState {
  type: number;
  localNormal: V;
  localPoint: V;
  points: PointState[];
  pointCount: number;
}
interface ContactState {
  m_fixtureA: FixtureState | null;
  m_fixtureB: FixtureState | null;
  m_manifold: ManifoldState;
  m_enabledFlag: boolean;
  m_touchingFlag: boolean;
}
interface WorldState {
  _listeners?: Record<string, unknown[] | undefined>;
  beginContact(c: unknown): void;
  endContact(c: unknown): void;
  preSolve(c: unknown, old: unknown): void;
}

/** Switch for the tests (planck's Contact.update is the reference). */
export const narrowPhase = { enabled: true };

/** planck's ManifoldType and ContactFeatureType. */
const M_UNSET = -1, M_CIRCLES = 0, M_FACE_A = 1, M_FACE_B = 2;
const F_UNSET = -1, F_VERTEX = 0, F_FACE = 1;
/** planck's EPSILON. */
const EPSILON = 1e-9;

/** Which collide function a contact's (ordered) shape pair gets: planck's Contact.create registry. */
const P_NONE = 0, P_CIRCLES = 1, P_POLY_CIRCLE = 2, P_POLYGONS = 3;
function pairOf(a: ShapeState, b: ShapeState): number {
  if (b.m_type === 'circle') return a.m_type === 'circle' ? P_CIRCLES : a.m_type === 'polygon' ? P_POLY_CIRCLE : P_NONE;
  return a.m_type === 'polygon' && b.m_type === 'polygon' ? P_POLYGONS : P_NONE;
}

/** ContactID.setFeatures / set: the fields and planck's key. */
function setId(id: IdState, indexA: number, typeA: number, indexB: number, typeB: number): void {
  id.indexA = indexA;
  id.indexB = indexB;
  id.typeA = typeA;
  id.typeB = typeB;
  id.key = indexA + indexB * 4 + typeA * 16 + typeB * 64;
}

/** Manifold.recycle: what planck leaves in the contact's manifold before evaluating. */
function recycle(m: ManifoldState): void {
  m.type = M_UNSET;
  m.localNormal.x = 0;
  m.localNormal.y = 0;
  m.localPoint.x = 0;
  m.localPoint.y = 0;
  m.pointCount = 0;
  for (let i = 0; i < 2; i++) {
    const p = m.points[i];
    p.localPoint.x = 0;
    p.localPoint.y = 0;
    p.normalImpulse = 0;
    p.tangentImpulse = 0;
    const id = p.id;
    id.indexA = 0;
    id.indexB = 0;
    id.typeA = F_UNSET;
    id.typeB = F_UNSET;
    id.key = -1;
  }
}

/** The one-point manifold every circle-B pair ends with: the circle's centre, features (0, vertex, 0, vertex). */
function circlePoint(m: ManifoldState, circleB: ShapeState): void {
  m.pointCount = 1;
  const p = m.points[0];
  p.localPoint.x = circleB.m_p.x;
  p.localPoint.y = circleB.m_p.y;
  setId(p.id, 0, F_VERTEX, 0, F_VERTEX);
}

/** b2CollideCircles (planck's CollideCircles). */
function collideCircles(m: ManifoldState, circleA: ShapeState, xfA: XF, circleB: ShapeState, xfB: XF): void {
  const a = circleA.m_p, b = circleB.m_p;
  const pAx = xfA.q.c * a.x - xfA.q.s * a.y + xfA.p.x;
  const pAy = xfA.q.s * a.x + xfA.q.c * a.y + xfA.p.y;
  const pBx = xfB.q.c * b.x - xfB.q.s * b.y + xfB.p.x;
  const pBy = xfB.q.s * b.x + xfB.q.c * b.y + xfB.p.y;
  const dx = pBx - pAx, dy = pBy - pAy;
  const distSqr = dx * dx + dy * dy;
  const radius = circleA.m_radius + circleB.m_radius;
  if (distSqr > radius * radius) return;
  m.type = M_CIRCLES;
  m.localPoint.x = a.x;
  m.localPoint.y = a.y;
  m.localNormal.x = 0;
  m.localNormal.y = 0;
  circlePoint(m, circleB);
}

/**
 * b2CollidePolygonAndCircle (planck's CollidePolygonCircle): the circle's centre in the
 * polygon's frame, the face of largest separation, then the face itself or one of its two
 * vertices (Voronoi regions) as the manifold's reference.
 */
function collidePolygonCircle(m: ManifoldState, polygonA: ShapeState, xfA: XF, circleB: ShapeState, xfB: XF): void {
  // planck's retransformVec2: B's local centre to world, then into A's frame.
  const pb = circleB.m_p;
  const wx = xfB.q.c * pb.x - xfB.q.s * pb.y + xfB.p.x;
  const wy = xfB.q.s * pb.x + xfB.q.c * pb.y + xfB.p.y;
  const ex = wx - xfA.p.x, ey = wy - xfA.p.y;
  const cx = xfA.q.c * ex + xfA.q.s * ey;
  const cy = -xfA.q.s * ex + xfA.q.c * ey;
  let normalIndex = 0;
  let separation = -Infinity;
  const radius = polygonA.m_radius + circleB.m_radius;
  const count = polygonA.m_count;
  const vertices = polygonA.m_vertices, normals = polygonA.m_normals;
  for (let i = 0; i < count; ++i) {
    const n = normals[i], v = vertices[i];
    const s = n.x * cx + n.y * cy - (n.x * v.x + n.y * v.y);
    if (s > radius) return;
    if (s > separation) {
      separation = s;
      normalIndex = i;
    }
  }
  const i1 = normalIndex;
  const i2 = i1 + 1 < count ? i1 + 1 : 0;
  const v1 = vertices[i1], v2 = vertices[i2];
  const ln = m.localNormal, lp = m.localPoint;
  if (separation < EPSILON) {
    // The centre is inside the polygon: the face of least penetration.
    m.type = M_FACE_A;
    const n = normals[normalIndex];
    ln.x = n.x;
    ln.y = n.y;
    lp.x = 0.5 * v1.x + 0.5 * v2.x;
    lp.y = 0.5 * v1.y + 0.5 * v2.y;
    circlePoint(m, circleB);
    return;
  }
  const c_v2 = cx * v2.x + cy * v2.y, c_v1 = cx * v1.x + cy * v1.y, v1_v2 = v1.x * v2.x + v1.y * v2.y;
  const u1 = c_v2 - c_v1 - v1_v2 + (v1.x * v1.x + v1.y * v1.y);
  const u2 = c_v1 - c_v2 - (v2.x * v1.x + v2.y * v1.y) + (v2.x * v2.x + v2.y * v2.y);
  if (u1 <= 0 || u2 <= 0) {
    // Nearest to vertex v1 (u1 <= 0) or v2: the normal from the vertex to the centre.
    const v = u1 <= 0 ? v1 : v2;
    const dx = cx - v.x, dy = cy - v.y;
    if (dx * dx + dy * dy > radius * radius) return;
    m.type = M_FACE_A;
    let nx = cx - v.x, ny = cy - v.y;
    const length = Math.sqrt(nx * nx + ny * ny);
    if (length > 0) {
      const inv = 1 / length;
      nx *= inv;
      ny *= inv;
    }
    ln.x = nx;
    ln.y = ny;
    lp.x = v.x;
    lp.y = v.y;
    circlePoint(m, circleB);
    return;
  }
  // Between the two: the face.
  const fx = 0.5 * v1.x + 0.5 * v2.x, fy = 0.5 * v1.y + 0.5 * v2.y;
  const n = normals[i1];
  const s1 = cx * n.x + cy * n.y - (fx * n.x + fy * n.y);
  if (s1 > radius) return;
  m.type = M_FACE_A;
  ln.x = n.x;
  ln.y = n.y;
  lp.x = fx;
  lp.y = fy;
  circlePoint(m, circleB);
}

/**
 * Scratch for collidePolygons. Clip vertices: incident edge at CV_IN, after the first side
 * plane at CV_1, after the second at CV_2; each two vertices of (x, y) in CV and their features
 * (indexA, typeA, indexB, typeB) in CI at the same vertex number. SEP: findMaxSeparation's result.
 */
const CV = new Float64Array(12);
const CI = new Int32Array(24);
const CV_IN = 0, CV_1 = 2, CV_2 = 4;
const SEP = new Float64Array(1);
const SEP_INDEX = new Int32Array(1);

function copyClip(to: number, from: number): void {
  CV[2 * to] = CV[2 * from];
  CV[2 * to + 1] = CV[2 * from + 1];
  for (let k = 0; k < 4; k++) CI[4 * to + k] = CI[4 * from + k];
}

/**
 * planck's findMaxSeparation: over poly1's faces (in poly2's frame, through planck's
 * detransformTransform), the largest of each face's smallest vertex separation; into SEP / SEP_INDEX.
 */
function maxSeparation(poly1: ShapeState, xf1: XF, poly2: ShapeState, xf2: XF): void {
  const a = xf2.q, b = xf1.q;
  const qc = a.c * b.c + a.s * b.s;
  const qs = a.c * b.s - a.s * b.c;
  const px = a.c * (xf1.p.x - xf2.p.x) + a.s * (xf1.p.y - xf2.p.y);
  const py = -a.s * (xf1.p.x - xf2.p.x) + a.c * (xf1.p.y - xf2.p.y);
  const n1s = poly1.m_normals, v1s = poly1.m_vertices, v2s = poly2.m_vertices;
  const count2 = poly2.m_count;
  let bestIndex = 0;
  let best = -Infinity;
  for (let i = 0; i < poly1.m_count; ++i) {
    const n = n1s[i], v = v1s[i];
    const nx = qc * n.x - qs * n.y, ny = qs * n.x + qc * n.y;
    const vx = qc * v.x - qs * v.y + px, vy = qs * v.x + qc * v.y + py;
    let si = Infinity;
    for (let j = 0; j < count2; ++j) {
      const w = v2s[j];
      const sij = nx * w.x + ny * w.y - (nx * vx + ny * vy);
      if (sij < si) si = sij;
    }
    if (si > best) {
      best = si;
      bestIndex = i;
    }
  }
  SEP[0] = best;
  SEP_INDEX[0] = bestIndex;
}

/**
 * planck's clipSegmentToLine (Sutherland–Hodgman against one plane: normal (T[0], T[1]), offset
 * T[2]): the two vertices at `from` clipped into `to`; returns how many.
 * A vertex made on the plane gets features (vertexIndexA, vertex, the first input's indexB, face).
 */
const T = new Float64Array(3);
function clip(to: number, from: number, vertexIndexA: number): number {
  const nx = T[0], ny = T[1], offset = T[2];
  const i0 = 2 * from, i1 = 2 * from + 2;
  const d0 = nx * CV[i0] + ny * CV[i0 + 1] - offset;
  const d1 = nx * CV[i1] + ny * CV[i1 + 1] - offset;
  let n = 0;
  if (d0 <= 0) copyClip(to + n++, from);
  if (d1 <= 0) copyClip(to + n++, from + 1);
  if (d0 * d1 < 0) {
    const interp = d0 / (d0 - d1);
    const o = 2 * (to + n);
    CV[o] = (1 - interp) * CV[i0] + interp * CV[i1];
    CV[o + 1] = (1 - interp) * CV[i0 + 1] + interp * CV[i1 + 1];
    const q = 4 * (to + n);
    CI[q] = vertexIndexA;
    CI[q + 1] = F_VERTEX;
    CI[q + 2] = CI[4 * from + 2];
    CI[q + 3] = F_FACE;
    ++n;
  }
  return n;
}

/**
 * b2CollidePolygons (planck's CollidePolygons): the separating axis of largest separation over
 * both polygons' faces (B's wins only beyond a tolerance), the incident edge of the other
 * polygon (its face most anti-parallel to the reference normal), clipped against the reference
 * face's two side planes; the clipped points within reach of the face make the manifold.
 */
function collidePolygons(m: ManifoldState, polyA: ShapeState, xfA: XF, polyB: ShapeState, xfB: XF): void {
  const totalRadius = polyA.m_radius + polyB.m_radius;
  maxSeparation(polyA, xfA, polyB, xfB);
  const edgeA = SEP_INDEX[0], separationA = SEP[0];
  if (separationA > totalRadius) return;
  maxSeparation(polyB, xfB, polyA, xfA);
  const edgeB = SEP_INDEX[0], separationB = SEP[0];
  if (separationB > totalRadius) return;
  const kTol = 0.1 * (Settings.linearSlop * Settings.lengthUnitsPerMeter);
  const flip = separationB > separationA + kTol;
  const poly1 = flip ? polyB : polyA, poly2 = flip ? polyA : polyB;
  const xf1 = flip ? xfB : xfA, xf2 = flip ? xfA : xfB;
  const edge1 = flip ? edgeB : edgeA;
  m.type = flip ? M_FACE_B : M_FACE_A;

  // Incident edge (planck's findIncidentEdge): the reference normal derotated by xf2 and
  // rotated by xf1 (planck's rerotVec2 order), then poly2's face with the smallest dot.
  const rn = poly1.m_normals[edge1];
  const x0 = xf2.q.c * rn.x + xf2.q.s * rn.y;
  const y0 = -xf2.q.s * rn.x + xf2.q.c * rn.y;
  const n1x = xf1.q.c * x0 - xf1.q.s * y0;
  const n1y = xf1.q.s * x0 + xf1.q.c * y0;
  const count2 = poly2.m_count;
  const normals2 = poly2.m_normals, vertices2 = poly2.m_vertices;
  let index = 0;
  let minDot = Infinity;
  for (let i = 0; i < count2; ++i) {
    const dot = n1x * normals2[i].x + n1y * normals2[i].y;
    if (dot < minDot) {
      minDot = dot;
      index = i;
    }
  }
  const j1 = index;
  const j2 = j1 + 1 < count2 ? j1 + 1 : 0;
  const q2 = xf2.q, p2 = xf2.p;
  const w1 = vertices2[j1], w2 = vertices2[j2];
  CV[0] = q2.c * w1.x - q2.s * w1.y + p2.x;
  CV[1] = q2.s * w1.x + q2.c * w1.y + p2.y;
  CV[2] = q2.c * w2.x - q2.s * w2.y + p2.x;
  CV[3] = q2.s * w2.x + q2.c * w2.y + p2.y;
  CI[0] = edge1;
  CI[1] = F_FACE;
  CI[2] = j1;
  CI[3] = F_VERTEX;
  CI[4] = edge1;
  CI[5] = F_FACE;
  CI[6] = j2;
  CI[7] = F_VERTEX;

  // The reference face: its tangent, normal, plane point (local), and the side planes (world).
  const vertices1 = poly1.m_vertices;
  const iv1 = edge1;
  const iv2 = edge1 + 1 < poly1.m_count ? edge1 + 1 : 0;
  const u1 = vertices1[iv1], u2 = vertices1[iv2];
  let ltx = u2.x - u1.x, lty = u2.y - u1.y;
  const length = Math.sqrt(ltx * ltx + lty * lty);
  if (length > 0) {
    const inv = 1 / length;
    ltx *= inv;
    lty *= inv;
  }
  const lnx = 1 * lty, lny = -1 * ltx;
  const ppx = 0.5 * u1.x + 0.5 * u2.x, ppy = 0.5 * u1.y + 0.5 * u2.y;
  const q1 = xf1.q, p1 = xf1.p;
  const tx = q1.c * ltx - q1.s * lty, ty = q1.s * ltx + q1.c * lty;
  const nx = 1 * ty, ny = -1 * tx;
  const a1x = q1.c * u1.x - q1.s * u1.y + p1.x, a1y = q1.s * u1.x + q1.c * u1.y + p1.y;
  const a2x = q1.c * u2.x - q1.s * u2.y + p1.x, a2y = q1.s * u2.x + q1.c * u2.y + p1.y;
  const frontOffset = nx * a1x + ny * a1y;
  const sideOffset1 = -(tx * a1x + ty * a1y) + totalRadius;
  const sideOffset2 = tx * a2x + ty * a2y + totalRadius;

  T[0] = -tx;
  T[1] = -ty;
  T[2] = sideOffset1;
  if (clip(CV_1, CV_IN, iv1) < 2) return;
  T[0] = tx;
  T[1] = ty;
  T[2] = sideOffset2;
  if (clip(CV_2, CV_1, iv2) < 2) return;

  m.localNormal.x = lnx;
  m.localNormal.y = lny;
  m.localPoint.x = ppx;
  m.localPoint.y = ppy;
  let pointCount = 0;
  for (let i = 0; i < 2; ++i) {
    const o = 2 * (CV_2 + i);
    const vx = CV[o], vy = CV[o + 1];
    const separation = nx * vx + ny * vy - frontOffset;
    if (separation <= totalRadius) {
      const cp = m.points[pointCount];
      // planck's detransformVec2 into poly2's frame.
      const dx = vx - p2.x, dy = vy - p2.y;
      cp.localPoint.x = q2.c * dx + q2.s * dy;
      cp.localPoint.y = -q2.s * dx + q2.c * dy;
      const q = 4 * (CV_2 + i);
      // ContactID.set, then swapFeatures when B holds the reference face.
      if (flip) setId(cp.id, CI[q + 2], CI[q + 3], CI[q], CI[q + 1]);
      else setId(cp.id, CI[q], CI[q + 1], CI[q + 2], CI[q + 3]);
      ++pointCount;
    }
  }
  m.pointCount = pointCount;
}

/**
 * planck's Contact.update for a non-sensor contact of a supported pair: the new manifold, the
 * old points' impulses carried over by feature key, wake-ups and begin/end reporting.
 */
function updateContact(c: ContactState, world: WorldState, pair: number): void {
  const fA = c.m_fixtureA!, fB = c.m_fixtureB!;
  const bodyA = fA.m_body, bodyB = fB.m_body;
  c.m_enabledFlag = true;
  const wasTouching = c.m_touchingFlag;
  const m = c.m_manifold;
  // The old manifold's ids and impulses (planck copies the whole manifold aside).
  const oldCount = m.pointCount;
  const o0 = m.points[0], o1 = m.points[1];
  const key0 = o0.id.key, n0 = o0.normalImpulse, t0 = o0.tangentImpulse;
  const key1 = o1.id.key, n1 = o1.normalImpulse, t1 = o1.tangentImpulse;
  recycle(m);
  const xfA = bodyA.m_xf, xfB = bodyB.m_xf;
  if (pair === P_CIRCLES) collideCircles(m, fA.m_shape, xfA, fB.m_shape, xfB);
  else if (pair === P_POLY_CIRCLE) collidePolygonCircle(m, fA.m_shape, xfA, fB.m_shape, xfB);
  else collidePolygons(m, fA.m_shape, xfA, fB.m_shape, xfB);
  const count = m.pointCount;
  const touching = count > 0;
  for (let i = 0; i < count; ++i) {
    const p = m.points[i];
    p.normalImpulse = 0;
    p.tangentImpulse = 0;
    const key = p.id.key;
    if (oldCount > 0 && key0 === key) {
      p.normalImpulse = n0;
      p.tangentImpulse = t0;
    } else if (oldCount > 1 && key1 === key) {
      p.normalImpulse = n1;
      p.tangentImpulse = t1;
    }
  }
  if (touching !== wasTouching) {
    bodyA.setAwake(true);
    bodyB.setAwake(true);
  }
  c.m_touchingFlag = touching;
  if (!wasTouching && touching) world.beginContact(c);
  if (wasTouching && !touching) world.endContact(c);
}

/** Marks the worlds whose contacts take updateContact (set by installNarrowPhase). */
interface NarrowWorld extends WorldState {
  sm_narrow?: boolean;
}

/**
 * Once per module: planck's Contact.update (called by World.updateContacts every step and by
 * the TOI solver for the contacts it advances) goes to updateContact for contacts of installed
 * worlds whose pair it supports, and to planck's method for the rest.
 */
let hooked = false;
function hookContacts(): void {
  if (hooked) return;
  hooked = true;
  const proto = Contact.prototype as unknown as { update: (listener: unknown) => void };
  const planckUpdate = proto.update;
  const planckPreSolve = (World.prototype as unknown as { preSolve: unknown }).preSolve;
  proto.update = function (this: ContactState, listener: unknown): void {
    const world = listener as NarrowWorld | null;
    const fA = this.m_fixtureA, fB = this.m_fixtureB;
    if (narrowPhase.enabled && world && world.sm_narrow === true && fA && fB && !fA.m_isSensor && !fB.m_isSensor && fA.m_body && fB.m_body && fA.m_shape && fB.m_shape) {
      // planck hands pre-solve listeners its own copy of the old manifold: those worlds keep planck's update.
      const pre = world._listeners?.['pre-solve'];
      const pair = pairOf(fA.m_shape, fB.m_shape);
      if (pair !== P_NONE && !(pre && pre.length > 0) && world.preSolve === planckPreSolve) {
        updateContact(this, world, pair);
        return;
      }
    }
    planckUpdate.call(this, listener);
  };
}

/** Installs the narrow phase on one world (planck's stays on every other). */
export function installNarrowPhase(w: World): void {
  hookContacts();
  (w as unknown as NarrowWorld).sm_narrow = true;
}
