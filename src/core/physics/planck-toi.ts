/**
 * A cheap first pass for planck's continuous collision (Solver.solveWorldTOI), same results.
 *
 * Every substep planck runs TimeOfImpact (conservative advancement over GJK distances) on every
 * contact that involves a bullet or a non-dynamic body, although almost all of them end with
 * "no impact before the end of the step" (alpha = 1): on the rain scene that is ~60 TOI queries
 * per substep for ~0.1 actual impacts. TimeOfImpact reports an impact only when the GJK distance
 * between the two core shapes (polygon hull / circle centre, without radii) comes within
 * target + tolerance, target = max(slop, rA + rB - 3 slop), tolerance = slop / 4. So where a
 * lower bound on that distance at the start of the step, less how far any core point of either
 * body can travel during the step, stays above target + tolerance (with a margin for rounding),
 * the answer is known to be alpha = 1 and is stored the way planck caches it (m_toi = 1,
 * m_toiFlag = true) before planck's loop starts. planck's own loop then runs unchanged and only
 * queries the other contacts: every alpha it uses is the one it would have computed, so the
 * simulation is bit-for-bit the same.
 *
 * Lower bounds (core shapes, world frame at the sweep's start): circle–circle the centre
 * distance; polygon–circle the largest face separation of the centre; polygon–polygon the
 * largest separating-axis gap over both polygons' face normals. Travel of a core point over the
 * sweep (c0 -> c, a0 -> a) is at most |c - c0| + |a - a0| * (its distance from the centre of mass).
 * Edge and chain shapes are left to planck.
 */
import { Settings, type World } from 'planck';

interface V {
  x: number;
  y: number;
}
interface SweepState {
  localCenter: V;
  c0: V;
  c: V;
  a0: number;
  a: number;
  alpha0: number;
}
interface BodyState {
  m_type: string;
  m_bulletFlag: boolean;
  m_awakeFlag: boolean;
  m_islandFlag: boolean;
  m_sweep: SweepState;
  m_next: BodyState | null;
}
interface ShapeState {
  m_type: string;
  m_radius: number;
  /** Circle centre (local). */
  m_p: V;
  /** Polygon vertices and face normals (local). */
  m_vertices: V[];
  m_normals: V[];
  m_count: number;
}
interface FixtureState {
  m_isSensor: boolean;
  m_body: BodyState;
  m_shape: ShapeState;
}
export interface ContactState {
  m_enabledFlag: boolean;
  m_toiFlag: boolean;
  m_islandFlag: boolean;
  m_toiCount: number;
  m_toi: number;
  m_fixtureA: FixtureState;
  m_fixtureB: FixtureState;
  m_next: ContactState | null;
}
interface WorldState {
  m_stepComplete: boolean;
  m_bodyList: BodyState | null;
  m_contactList: ContactState | null;
  m_solver: { solveWorldTOI: (step: unknown) => void };
}

/** A body's pose at the start of its sweep: rotation (c, s) and origin (x, y). */
interface Pose {
  c: number;
  s: number;
  x: number;
  y: number;
}
const poseA: Pose = { c: 1, s: 0, x: 0, y: 0 };
const poseB: Pose = { c: 1, s: 0, x: 0, y: 0 };

function startPose(sw: SweepState, out: Pose): void {
  const c = Math.cos(sw.a0), s = Math.sin(sw.a0);
  out.c = c;
  out.s = s;
  out.x = sw.c0.x - (c * sw.localCenter.x - s * sw.localCenter.y);
  out.y = sw.c0.y - (s * sw.localCenter.x + c * sw.localCenter.y);
}

/** |(x, y)| (Math.hypot is several times slower; these are bounds with a margin). */
function len(x: number, y: number): number {
  return Math.sqrt(x * x + y * y);
}

/** The largest distance from the centre of mass to a core point of the shape (local frame). */
function reach(sh: ShapeState, lc: V): number {
  if (sh.m_type === 'circle') return len(sh.m_p.x - lc.x, sh.m_p.y - lc.y);
  let r = 0;
  for (let i = 0; i < sh.m_count; i++) {
    const v = sh.m_vertices[i];
    const d = len(v.x - lc.x, v.y - lc.y);
    if (d > r) r = d;
  }
  return r;
}

/** How far any core point of the shape can move over the body's sweep. */
function travel(sw: SweepState, sh: ShapeState): number {
  const dc = len(sw.c.x - sw.c0.x, sw.c.y - sw.c0.y);
  const da = Math.abs(sw.a - sw.a0);
  return da === 0 ? dc : dc + da * reach(sh, sw.localCenter);
}

/** Largest face separation of world point (px, py) from polygon `p` at pose P. */
function pointGap(p: ShapeState, P: Pose, px: number, py: number): number {
  // The point in p's local frame.
  const dx = px - P.x, dy = py - P.y;
  const lx = P.c * dx + P.s * dy, ly = -P.s * dx + P.c * dy;
  let best = -Infinity;
  for (let i = 0; i < p.m_count; i++) {
    const n = p.m_normals[i], v = p.m_vertices[i];
    const g = n.x * (lx - v.x) + n.y * (ly - v.y);
    if (g > best) best = g;
  }
  return best;
}

/** Largest gap along p's face normals between polygon p (pose P) and polygon q (pose Q). */
function faceGap(p: ShapeState, P: Pose, q: ShapeState, Q: Pose): number {
  let best = -Infinity;
  for (let i = 0; i < p.m_count; i++) {
    const n = p.m_normals[i], v = p.m_vertices[i];
    // The normal and vertex in world coordinates.
    const nx = P.c * n.x - P.s * n.y, ny = P.s * n.x + P.c * n.y;
    const vx = P.x + P.c * v.x - P.s * v.y, vy = P.y + P.s * v.x + P.c * v.y;
    let min = Infinity;
    for (let j = 0; j < q.m_count; j++) {
      const w = q.m_vertices[j];
      const wx = Q.x + Q.c * w.x - Q.s * w.y, wy = Q.y + Q.s * w.x + Q.c * w.y;
      const g = nx * (wx - vx) + ny * (wy - vy);
      if (g < min) min = g;
    }
    if (min > best) best = min;
  }
  return best;
}

/** A lower bound on the distance between the two core shapes at the start of the sweeps, or NaN. */
function coreGap(sa: ShapeState, A: Pose, sb: ShapeState, B: Pose): number {
  const ta = sa.m_type, tb = sb.m_type;
  if (ta === 'circle' && tb === 'circle') {
    const ax = A.x + A.c * sa.m_p.x - A.s * sa.m_p.y, ay = A.y + A.s * sa.m_p.x + A.c * sa.m_p.y;
    const bx = B.x + B.c * sb.m_p.x - B.s * sb.m_p.y, by = B.y + B.s * sb.m_p.x + B.c * sb.m_p.y;
    return len(bx - ax, by - ay);
  }
  if (ta === 'polygon' && tb === 'circle') {
    return pointGap(sa, A, B.x + B.c * sb.m_p.x - B.s * sb.m_p.y, B.y + B.s * sb.m_p.x + B.c * sb.m_p.y);
  }
  if (ta === 'circle' && tb === 'polygon') {
    return pointGap(sb, B, A.x + A.c * sa.m_p.x - A.s * sa.m_p.y, A.y + A.s * sa.m_p.x + A.c * sa.m_p.y);
  }
  if (ta === 'polygon' && tb === 'polygon') return Math.max(faceGap(sa, A, sb, B), faceGap(sb, B, sa, A));
  return NaN;
}

/**
 * Whether planck's TimeOfImpact is certain to find no impact for this contact over its bodies'
 * sweeps (from c0/a0 to c/a). Exported for the tests.
 */
export function surelyClear(c: ContactState, slop: number): boolean {
  const sa = c.m_fixtureA.m_shape, sb = c.m_fixtureB.m_shape;
  const swA = c.m_fixtureA.m_body.m_sweep, swB = c.m_fixtureB.m_body.m_sweep;
  startPose(swA, poseA);
  startPose(swB, poseB);
  const gap = coreGap(sa, poseA, sb, poseB);
  if (!(gap > 0)) return false;
  const target = Math.max(slop, sa.m_radius + sb.m_radius - 3 * slop);
  const tolerance = 0.25 * slop;
  // Rounding in GJK and in these bounds is far below a thousandth of the slop.
  const margin = 1e-3 * slop;
  let move = travel(swA, sa) + travel(swB, sb);
  if (sa.m_type === 'polygon' && sb.m_type === 'circle') move = Math.min(move, circleTravelOn(swA, swB, sb));
  else if (sa.m_type === 'circle' && sb.m_type === 'polygon') move = Math.min(move, circleTravelOn(swB, swA, sa));
  return gap - move > target + tolerance + margin;
}

/**
 * How far a circle's centre (shape `c` on sweep swC) can move in the frame of a polygon's body
 * (sweep swP) over the sweeps, which bounds how much the polygon–circle gap can close. With
 * u(t) the vector from the polygon body's centre of mass to the circle's centre, the centre in
 * the polygon's frame moves at most |u'| + |aP'|·|u| per unit t, where |u'| <= |Δ(cC - cP)| +
 * |ΔaC|·|rC| and |u(t)| <= |u(0)| + that. Much less than the two travels when a drop rides on a
 * moving part (both move together).
 */
function circleTravelOn(swP: SweepState, swC: SweepState, c: ShapeState): number {
  const dcx = swC.c.x - swC.c0.x - (swP.c.x - swP.c0.x), dcy = swC.c.y - swC.c0.y - (swP.c.y - swP.c0.y);
  const rx = c.m_p.x - swC.localCenter.x, ry = c.m_p.y - swC.localCenter.y;
  const du = len(dcx, dcy) + Math.abs(swC.a - swC.a0) * len(rx, ry);
  // u(0): the circle's centre at the sweep's start less the polygon body's centre of mass.
  const ca = Math.cos(swC.a0), sa = Math.sin(swC.a0);
  const ux = swC.c0.x + ca * rx - sa * ry - swP.c0.x, uy = swC.c0.y + sa * rx + ca * ry - swP.c0.y;
  return du + Math.abs(swP.a - swP.a0) * (len(ux, uy) + du);
}

/**
 * The contacts planck would query, in its own terms (enabled, no sensor, one body active, one
 * body a bullet or not dynamic), that surelyClear settles: marked as planck marks a computed
 * "no impact". Run only at the start of a step's TOI phase, when every sweep starts at alpha 0.
 */
function settleClearContacts(world: WorldState): void {
  const slop = Settings.linearSlop * Settings.lengthUnitsPerMeter;
  for (let c = world.m_contactList; c; c = c.m_next) {
    if (!c.m_enabledFlag || c.m_toiFlag) continue;
    const fA = c.m_fixtureA, fB = c.m_fixtureB;
    if (fA.m_isSensor || fB.m_isSensor) continue;
    const bA = fA.m_body, bB = fB.m_body;
    const activeA = bA.m_awakeFlag && bA.m_type !== 'static';
    const activeB = bB.m_awakeFlag && bB.m_type !== 'static';
    if (!activeA && !activeB) continue;
    const collideA = bA.m_bulletFlag || bA.m_type !== 'dynamic';
    const collideB = bB.m_bulletFlag || bB.m_type !== 'dynamic';
    if (!collideA && !collideB) continue;
    if (surelyClear(c, slop)) {
      c.m_toi = 1;
      c.m_toiFlag = true;
    }
  }
}

/**
 * Installs the first pass on a world: at the start of each step's TOI phase it does planck's own
 * reset (island flags, alpha0, TOI caches), settles the clear contacts, and hands over to planck
 * with the reset marked done. Does nothing if planck's internals are not as expected.
 */
export function installToiFirstPass(w: World): void {
  const world = w as unknown as WorldState;
  const solver = world.m_solver;
  if (!solver || typeof solver.solveWorldTOI !== 'function' || typeof world.m_stepComplete !== 'boolean') return;
  const planckToi = solver.solveWorldTOI;
  solver.solveWorldTOI = function (step: unknown): void {
    if (world.m_stepComplete) {
      for (let b = world.m_bodyList; b; b = b.m_next) {
        b.m_islandFlag = false;
        b.m_sweep.alpha0 = 0;
      }
      for (let c = world.m_contactList; c; c = c.m_next) {
        c.m_toiFlag = false;
        c.m_islandFlag = false;
        c.m_toiCount = 0;
        c.m_toi = 1;
      }
      settleClearContacts(world);
      // planck's loop skips its own reset (done above) and sets the flag again when it ends.
      world.m_stepComplete = false;
    }
    planckToi.call(this, step);
  };
}
