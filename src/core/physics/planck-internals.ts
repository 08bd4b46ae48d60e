/**
 * The shapes of planck.js's private objects that our scalar replacements (planck-broadphase,
 * planck-contact, planck-distance, planck-island, planck-narrow, planck-rigid, planck-toi) read
 * and write: planck's own field names (`m_` prefixes included), declared once here. Each module declares its narrower
 * views of bodies, fixtures and contacts next to the code that uses them; the small value types
 * they share live here.
 */

/** planck's Vec2. */
export interface V {
  x: number;
  y: number;
}

/** planck's Rot (cosine, sine). */
export interface RotState {
  c: number;
  s: number;
}

/** planck's Transform: position and rotation. */
export interface XF {
  p: V;
  q: RotState;
}

/** planck's Sweep: centre of mass and angle at the substep's start (c0, a0) and end (c, a). */
export interface SweepState {
  localCenter: V;
  c0: V;
  c: V;
  a0: number;
  a: number;
  alpha0: number;
}

/** planck's Shape, circle and polygon fields together (the rigs make no other kind we handle). */
export interface ShapeState {
  m_type: string;
  m_radius: number;
  /** Circle centre (local). */
  m_p: V;
  /** Polygon vertices and outward face normals (local). */
  m_vertices: V[];
  m_normals: V[];
  m_count: number;
}

/** What the island solver's constraints read of a body: its masses and its solver position and velocity (planck's Position, Velocity). */
export interface SolverBodyState {
  m_invMass: number;
  m_invI: number;
  m_sweep: { localCenter: V };
  c_position: { c: V; a: number };
  c_velocity: { v: V; w: number };
}
