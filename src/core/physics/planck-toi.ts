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
 *
 * The candidates the bound does not settle (drops touching or about to touch a part), between
 * circles and polygons, get their alpha from planck-distance.ts's scalar copy of TimeOfImpact
 * (bit-identical, no garbage) before planck's loop starts; planck's own TimeOfImpact then runs
 * only for other shapes and for contacts planck re-queries after a TOI sub-step.
 */
import { Settings, type World } from 'planck';
import { ROT, sweepRotation } from './planck-broadphase';
import { isProxyShape, setProxy, timeOfImpact, TOI_STATE, TOI_T, TOI_TOUCHING } from './planck-distance';
import type { ShapeState, SweepState as PlanckSweep, V } from './planck-internals';

/** planck's EPSILON. */
const EPSILON = 1e-9;

interface SweepState extends PlanckSweep {
  advance(alpha: number): void;
}
interface BodyState {
  m_type: string;
  m_bulletFlag: boolean;
  m_awakeFlag: boolean;
  m_islandFlag: boolean;
  m_sweep: SweepState;
  m_next: BodyState | null;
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
  m_subStepping: boolean;
  findNewContacts(): void;
  m_bodyList: BodyState | null;
  m_contactList: ContactState | null;
  m_solver: { solveWorldTOI: (step: unknown) => void };
}

/**
 * Scratch for the bounds below. Every intermediate double lives here or in a local: a double
 * returned from, passed to or stored by a function V8 does not inline is boxed into a new heap
 * number, and on the rain scene those boxes (some 60 queries per substep) were a third of the
 * rig step's garbage and the minor collections that follow. The helpers take objects and slot
 * indices (small integers, never boxed) and write their results into S.
 */
const S = new Float64Array(16);
/** A body's pose at the start of its sweep: rotation (c, s) and origin (x, y), at PA or PB. */
const PA = 0, PB = 4;
/** The world point pointGap measures, its result, the travels, the slop. */
const PX = 8, PY = 9, GAP = 10, TA = 11, TB = 12, TC = 13, SLOP = 14;

/**
 * The body's pose at its sweep's start (`which` 0) or end (1) into S[o..]: the rotation of
 * Sweep.getTransform's angle (a0 or a for finite angles but ±0, whose sine's sign does not matter
 * to a bound) from planck-broadphase.ts's sweepRotation (no sin/cos for the drops' angle 0, nor
 * for angles the island solver has looked up), the origin the centre less the rotated local centre.
 */
function pose(body: BodyState, which: number, o: number): void {
  sweepRotation(body, which);
  const sw = body.m_sweep;
  const c = ROT[0], s = ROT[1];
  const cx = which === 0 ? sw.c0.x : sw.c.x, cy = which === 0 ? sw.c0.y : sw.c.y;
  S[o] = c;
  S[o + 1] = s;
  S[o + 2] = cx - (c * sw.localCenter.x - s * sw.localCenter.y);
  S[o + 3] = cy - (s * sw.localCenter.x + c * sw.localCenter.y);
}

/**
 * How far any core point of the shape can move over the body's sweep, into S[k]: the centre's
 * travel plus the turn times the largest distance from the centre of mass to a core point.
 * (Lengths by Math.sqrt: Math.hypot is several times slower; these are bounds with a margin.)
 */
function travel(sw: SweepState, sh: ShapeState, k: number): void {
  const ddx = sw.c.x - sw.c0.x, ddy = sw.c.y - sw.c0.y;
  const dc = Math.sqrt(ddx * ddx + ddy * ddy);
  const da = Math.abs(sw.a - sw.a0);
  if (da === 0) {
    S[k] = dc;
    return;
  }
  const lc = sw.localCenter;
  let r = 0;
  if (sh.m_type === 'circle') {
    const x = sh.m_p.x - lc.x, y = sh.m_p.y - lc.y;
    r = Math.sqrt(x * x + y * y);
  } else {
    for (let i = 0; i < sh.m_count; i++) {
      const v = sh.m_vertices[i];
      const x = v.x - lc.x, y = v.y - lc.y;
      const d = Math.sqrt(x * x + y * y);
      if (d > r) r = d;
    }
  }
  S[k] = dc + da * r;
}

/** Largest face separation of the world point (S[PX], S[PY]) from polygon `p` at pose S[o..], into S[GAP]. */
function pointGap(p: ShapeState, o: number): void {
  const c = S[o], s = S[o + 1];
  // The point in p's local frame.
  const dx = S[PX] - S[o + 2], dy = S[PY] - S[o + 3];
  const lx = c * dx + s * dy, ly = -s * dx + c * dy;
  let best = -Infinity;
  for (let i = 0; i < p.m_count; i++) {
    const n = p.m_normals[i], v = p.m_vertices[i];
    const g = n.x * (lx - v.x) + n.y * (ly - v.y);
    if (g > best) best = g;
  }
  S[GAP] = best;
}

/** The world centre of circle `sh` at pose S[o..] into (S[PX], S[PY]). */
function circleCentre(sh: ShapeState, o: number): void {
  const c = S[o], s = S[o + 1];
  S[PX] = S[o + 2] + c * sh.m_p.x - s * sh.m_p.y;
  S[PY] = S[o + 3] + s * sh.m_p.x + c * sh.m_p.y;
}

/** Largest gap along p's face normals between polygon p (pose S[oP..]) and polygon q (pose S[oQ..]), into S[k]. */
function faceGap(p: ShapeState, oP: number, q: ShapeState, oQ: number, k: number): void {
  const Pc = S[oP], Ps = S[oP + 1], Px = S[oP + 2], Py = S[oP + 3];
  const Qc = S[oQ], Qs = S[oQ + 1], Qx = S[oQ + 2], Qy = S[oQ + 3];
  let best = -Infinity;
  for (let i = 0; i < p.m_count; i++) {
    const n = p.m_normals[i], v = p.m_vertices[i];
    // The normal and vertex in world coordinates.
    const nx = Pc * n.x - Ps * n.y, ny = Ps * n.x + Pc * n.y;
    const vx = Px + Pc * v.x - Ps * v.y, vy = Py + Ps * v.x + Pc * v.y;
    let min = Infinity;
    for (let j = 0; j < q.m_count; j++) {
      const w = q.m_vertices[j];
      const wx = Qx + Qc * w.x - Qs * w.y, wy = Qy + Qs * w.x + Qc * w.y;
      const g = nx * (wx - vx) + ny * (wy - vy);
      if (g < min) min = g;
    }
    if (min > best) best = min;
  }
  S[k] = best;
}

/**
 * A lower bound on the distance between the two core shapes at the start of the sweeps (poses
 * S[PA..], S[PB..]) into S[GAP], NaN for shapes it does not bound: circle–circle the centre
 * distance; polygon–circle the largest face separation of the centre; polygon–polygon the
 * largest separating-axis gap over both polygons' face normals.
 */
function coreGap(sa: ShapeState, sb: ShapeState): void {
  const ta = sa.m_type, tb = sb.m_type;
  if (ta === 'circle' && tb === 'circle') {
    circleCentre(sa, PA);
    const ax = S[PX], ay = S[PY];
    circleCentre(sb, PB);
    const dx = S[PX] - ax, dy = S[PY] - ay;
    S[GAP] = Math.sqrt(dx * dx + dy * dy);
  } else if (ta === 'polygon' && tb === 'circle') {
    circleCentre(sb, PB);
    pointGap(sa, PA);
  } else if (ta === 'circle' && tb === 'polygon') {
    circleCentre(sa, PA);
    pointGap(sb, PB);
  } else if (ta === 'polygon' && tb === 'polygon') {
    faceGap(sa, PA, sb, PB, TA);
    faceGap(sb, PB, sa, PA, TB);
    S[GAP] = Math.max(S[TA], S[TB]);
  } else {
    S[GAP] = NaN;
  }
}

/**
 * Whether planck's TimeOfImpact is certain to find no impact for this contact over its bodies'
 * sweeps (from c0/a0 to c/a). Exported for the tests.
 */
export function surelyClear(c: ContactState, slop: number): boolean {
  S[SLOP] = slop;
  return clear(c);
}

/** surelyClear with the slop in S[SLOP]. */
function clear(c: ContactState): boolean {
  const sa = c.m_fixtureA.m_shape, sb = c.m_fixtureB.m_shape;
  const bA = c.m_fixtureA.m_body, bB = c.m_fixtureB.m_body;
  const swA = bA.m_sweep, swB = bB.m_sweep;
  pose(bA, 0, PA);
  pose(bB, 0, PB);
  coreGap(sa, sb);
  const gap = S[GAP];
  if (!(gap > 0)) return false;
  const slop = S[SLOP];
  const target = Math.max(slop, sa.m_radius + sb.m_radius - 3 * slop);
  const tolerance = 0.25 * slop;
  // Rounding in GJK and in these bounds is far below a thousandth of the slop.
  const margin = 1e-3 * slop;
  travel(swA, sa, TA);
  travel(swB, sb, TB);
  let move = S[TA] + S[TB];
  if (sa.m_type === 'polygon' && sb.m_type === 'circle') {
    circleTravelOn(swA, swB, sb);
    move = Math.min(move, S[TC]);
  } else if (sa.m_type === 'circle' && sb.m_type === 'polygon') {
    circleTravelOn(swB, swA, sa);
    move = Math.min(move, S[TC]);
  }
  const need = target + tolerance + margin;
  if (gap - move > need) return true;
  // Every travel bound above bounds a speed (per unit of sweep time), so the core distance d(t)
  // is Lipschitz with constant `move`: d(t) >= d(0) - move·t and d(t) >= d(1) - move·(1 - t), and
  // the larger of the two is at least their mean, (d(0) + d(1) - move) / 2, and at least
  // d(1) - move. With the gap at the end of the sweeps that settles drops sliding along a
  // surface (gap about the same at both ends) moving up to twice as far.
  pose(bA, 1, PA);
  pose(bB, 1, PB);
  coreGap(sa, sb);
  const end = S[GAP];
  return Math.max(end - move, 0.5 * (gap + end - move)) > need;
}

/**
 * How far a circle's centre (shape `c` on sweep swC) can move in the frame of a polygon's body
 * (sweep swP) over the sweeps, into S[TC], which bounds how much the polygon–circle gap can
 * close. With u(t) the vector from the polygon body's centre of mass to the circle's centre,
 * the centre in the polygon's frame moves at most |u'| + |aP'|·|u| per unit t, where
 * |u'| <= |Δ(cC - cP)| + |ΔaC|·|rC| and |u(t)| <= |u(0)| + that. Much less than the two
 * travels when a drop rides on a moving part (both move together).
 */
function circleTravelOn(swP: SweepState, swC: SweepState, c: ShapeState): void {
  const dcx = swC.c.x - swC.c0.x - (swP.c.x - swP.c0.x), dcy = swC.c.y - swC.c0.y - (swP.c.y - swP.c0.y);
  const rx = c.m_p.x - swC.localCenter.x, ry = c.m_p.y - swC.localCenter.y;
  const du = Math.sqrt(dcx * dcx + dcy * dcy) + Math.abs(swC.a - swC.a0) * Math.sqrt(rx * rx + ry * ry);
  // u(0): the circle's centre at the sweep's start less the polygon body's centre of mass.
  const ca = Math.cos(swC.a0), sa = Math.sin(swC.a0);
  const ux = swC.c0.x + ca * rx - sa * ry - swP.c0.x, uy = swC.c0.y + sa * rx + ca * ry - swP.c0.y;
  S[TC] = du + Math.abs(swP.a - swP.a0) * (Math.sqrt(ux * ux + uy * uy) + du);
}

/**
 * planck's loop's filter for an enabled contact it may query: no sensor, at least one body
 * awake and not static, at least one a bullet or not dynamic.
 */
function candidate(c: ContactState): boolean {
  const fA = c.m_fixtureA, fB = c.m_fixtureB;
  if (fA.m_isSensor || fB.m_isSensor) return false;
  const bA = fA.m_body, bB = fB.m_body;
  const activeA = bA.m_awakeFlag && bA.m_type !== 'static';
  const activeB = bB.m_awakeFlag && bB.m_type !== 'static';
  if (!activeA && !activeB) return false;
  const collideA = bA.m_bulletFlag || bA.m_type !== 'dynamic';
  const collideB = bB.m_bulletFlag || bB.m_type !== 'dynamic';
  return collideA || collideB;
}

/**
 * One TOI candidate whose bodies' sweeps start at the same alpha0 (planck's loop has advanced
 * the one behind, or the step has just begun): its alpha as planck's loop computes it, stored as
 * planck stores it (m_toi, m_toiFlag). Settled by the bound when surely clear, otherwise, for
 * circles and polygons, by the scalar TimeOfImpact over the rest of the sweeps (alpha =
 * alpha0 + (1 - alpha0)·t when touching, else 1). Returns false, changing nothing, for other
 * shapes and unusable (NaN) sweeps: planck's own loop queries those.
 */
function settle(c: ContactState): boolean {
  if (clear(c)) {
    c.m_toi = 1;
    c.m_toiFlag = true;
    return true;
  }
  const sa = c.m_fixtureA.m_shape, sb = c.m_fixtureB.m_shape;
  if (!isProxyShape(sa) || !isProxyShape(sb)) return false;
  const swA = c.m_fixtureA.m_body.m_sweep;
  setProxy(0, sa);
  setProxy(1, sb);
  if (!timeOfImpact(swA, c.m_fixtureB.m_body.m_sweep, 1)) return false;
  const alpha0 = swA.alpha0;
  c.m_toi = TOI_STATE[0] === TOI_TOUCHING ? Math.min(alpha0 + (1 - alpha0) * TOI_T[0], 1) : 1;
  c.m_toiFlag = true;
  return true;
}

/**
 * The contacts planck's loop re-queries after a TOI sub-step (those whose m_toiFlag it cleared:
 * the sub-step's bodies' contacts, and new ones), done first in the loop's own order with its
 * own filters and its own sweep advances (Sweep.advance of the body behind, as the loop does
 * before each query), so the loop then finds them cached. Runs right after the sub-step's
 * findNewContacts, where the loop's next walk starts. Stops at the first contact it cannot
 * settle: from there on planck's walk does the advances and queries itself, in its order.
 */
function requery(world: WorldState): void {
  S[SLOP] = Settings.linearSlop * Settings.lengthUnitsPerMeter;
  const maxSubSteps = Settings.maxSubSteps;
  for (let c = world.m_contactList; c; c = c.m_next) {
    if (!c.m_enabledFlag || c.m_toiCount > maxSubSteps || c.m_toiFlag || !candidate(c)) continue;
    const swA = c.m_fixtureA.m_body.m_sweep, swB = c.m_fixtureB.m_body.m_sweep;
    if (swA.alpha0 < swB.alpha0) swA.advance(swB.alpha0);
    else if (swB.alpha0 < swA.alpha0) swB.advance(swA.alpha0);
    if (!settle(c)) return;
  }
}

/**
 * planck's reset of every contact's TOI state, and of the contacts planck would then query, in
 * its own terms (enabled, no sensor, one body active, one body a bullet or not dynamic), those
 * that surelyClear settles: marked as planck marks a computed "no impact". Run only at the start
 * of a step's TOI phase, after the bodies' reset (every sweep starts at alpha 0). The other
 * candidates between circles and polygons get their alpha here too, from planck-distance.ts's
 * scalar TimeOfImpact (the value planck's loop would compute in its first pass: no body has
 * advanced yet). Returns 0 when planck's loop would find nothing to do (every candidate settled,
 * none with an alpha it would advance to), otherwise a positive number.
 */
function resetAndSettle(world: WorldState): number {
  S[SLOP] = Settings.linearSlop * Settings.lengthUnitsPerMeter;
  let left = 0;
  let minAlpha = 1;
  for (let c = world.m_contactList; c; c = c.m_next) {
    c.m_toiFlag = false;
    c.m_islandFlag = false;
    c.m_toiCount = 0;
    c.m_toi = 1;
    if (!c.m_enabledFlag || !candidate(c)) continue;
    if (!settle(c)) {
      left++;
      continue;
    }
    if (c.m_toi < minAlpha) minAlpha = c.m_toi;
  }
  // planck's loop would find no contact to advance to (none below 1, or the least within
  // 10 EPSILON of it) and only mark the step complete.
  if (left === 0 && !(minAlpha < 1 && !(1 - 10 * EPSILON < minAlpha))) return 0;
  return left + 1;
}

/**
 * Installs the first pass on a world: at the start of each step's TOI phase it does planck's own
 * reset (island flags, alpha0, TOI caches) and settles the clear contacts. If none is left,
 * planck's loop would walk the contacts, find every alpha 1 and only mark the step complete:
 * that is done here instead. Otherwise planck's loop runs with the reset marked done, and after
 * each of its TOI sub-steps the contacts it will re-query are settled first (requery). Does
 * nothing if planck's internals are not as expected.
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
      if (resetAndSettle(world) === 0) return;
      // planck's loop skips its own reset (done above) and sets the flag again when it ends.
      world.m_stepComplete = false;
    }
    // For the loop's run, its findNewContacts at the end of each TOI sub-step is followed by
    // requery (unless sub-stepping: then the loop stops there and queries nothing more).
    innerFind = world.findNewContacts;
    world.findNewContacts = findThenRequery;
    try {
      planckToi.call(this, step);
    } finally {
      world.findNewContacts = innerFind;
      innerFind = null;
    }
  };
  let innerFind: (() => void) | null = null;
  const findThenRequery = function (): void {
    innerFind!.call(world);
    if (!world.m_subStepping) requery(world);
  };
}
