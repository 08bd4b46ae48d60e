/**
 * Continuous particle–boundary collision that accounts for the boundary's own motion, run after
 * every physics step on both backends (docs/rigs.md, "Particles and moving boundaries").
 *
 * The engines sweep a fast particle against a moving rectangle only approximately (Box2D v3 does
 * not sweep bullets against the joints between two dynamic rectangles, and a drop can sink into
 * the crease where two segments meet, then fall out underneath). So, per frame, each collision
 * segment (handle to handle) and each particle are moved linearly from where they were at the end
 * of the last frame to where they are now; if the particle's signed distance to the segment's
 * line changes sign while it is over the segment (its projection within the segment, widened by
 * its radius so that creases between segments are closed), it crossed: it is put back on the side
 * it came from, just clear of the boundary, and its velocity relative to the boundary is
 * reflected with the particle's bounce. Nothing is allocated per frame.
 */

export interface SweepSegment {
  /** Indices into the handle position arrays (x, y interleaved). */
  a: number;
  b: number;
  /**
   * For a closed boundary, the sign of the signed distance of points outside it (0: open). A
   * particle that starts within the boundary's thickness is put back outside, whichever side of
   * the centre line it was on (otherwise, at a corner, two segments can each push it to the
   * other's wrong side and it ends inside).
   */
  outside?: number;
}

export interface SweepParticle {
  /** Position at the end of the previous frame (or where it spawned). */
  px: number;
  py: number;
  radius: number;
  bounce: number;
}

/** Per-particle correction, written by `sweepParticles` for the caller to apply. */
export interface SweepHit {
  x: number;
  y: number;
  vx: number;
  vy: number;
}

/**
 * Checks `count` particles (positions now in `pos`, x/y interleaved, previous in `particles[i]`)
 * against every segment (handle positions `prev` at the start of the frame, `cur` at its end).
 * For each crossing particle calls `hit(i, correction)`; the correction object is reused.
 * `vel` holds the particles' velocities now (read by the caller); `halfThickness` is half the
 * boundary's thickness. Returns the number of corrected particles.
 */
export class ParticleSweep {
  private readonly out: SweepHit = { x: 0, y: 0, vx: 0, vy: 0 };

  run(
    segments: readonly SweepSegment[],
    prev: Float64Array,
    cur: Float64Array,
    particles: readonly SweepParticle[],
    pos: Float64Array,
    vel: Float64Array,
    count: number,
    dt: number,
    halfThickness: number,
    hit: (i: number, c: SweepHit) => void,
  ): number {
    let fixed = 0;
    const o = this.out;
    for (let i = 0; i < count; i++) {
      const P = particles[i];
      const x0 = P.px, y0 = P.py;
      let x1 = pos[2 * i], y1 = pos[2 * i + 1];
      let moved = false;
      let vx = vel[2 * i], vy = vel[2 * i + 1];
      const clear = P.radius + halfThickness;
      // The last two segments that corrected the particle (a fold, when they keep undoing each other).
      let lastSeg = -1, prevSeg = -1;
      // A correction against one segment can push the particle across another where the
      // boundary folds: check again (a few passes at most).
      let again = true;
      for (let pass = 0; again && pass < 4; pass++) {
        again = false;
        for (let s = 0; s < segments.length; s++) {
          const S = segments[s];
          const ax0 = prev[2 * S.a], ay0 = prev[2 * S.a + 1], bx0 = prev[2 * S.b], by0 = prev[2 * S.b + 1];
          const ax1 = cur[2 * S.a], ay1 = cur[2 * S.a + 1], bx1 = cur[2 * S.b], by1 = cur[2 * S.b + 1];
          // Cheap reject: the particle's path and the swept segment's boxes do not meet.
          const pminX = Math.min(x0, x1) - clear, pmaxX = Math.max(x0, x1) + clear;
          if (pmaxX < Math.min(ax0, ax1, bx0, bx1) || pminX > Math.max(ax0, ax1, bx0, bx1)) continue;
          const pminY = Math.min(y0, y1) - clear, pmaxY = Math.max(y0, y1) + clear;
          if (pmaxY < Math.min(ay0, ay1, by0, by1) || pminY > Math.max(ay0, ay1, by0, by1)) continue;
          const ex0 = bx0 - ax0, ey0 = by0 - ay0, ex1 = bx1 - ax1, ey1 = by1 - ay1;
          const l0 = Math.hypot(ex0, ey0), l1 = Math.hypot(ex1, ey1);
          if (l0 < 1e-6 || l1 < 1e-6) continue;
          // Signed distances from the segment's line, before and after.
          const d0 = (ex0 * (y0 - ay0) - ey0 * (x0 - ax0)) / l0;
          const d1 = (ex1 * (y1 - ay1) - ey1 * (x1 - ax1)) / l1;
          if ((d0 >= 0) === (d1 >= 0) || d0 === 0) continue;
          // When the line passed the particle: the segment and the particle both move linearly,
          // so cross(b - a, p - a) is quadratic in t; its first root in [0, 1] where the particle
          // is over the segment (a short segment moving far, its end sweeping past a particle,
          // can cross it mid-frame although the particle is beyond its end before and after).
          const dex = ex1 - ex0, dey = ey1 - ey0;
          const qx = x0 - ax0, qy = y0 - ay0, dqx = x1 - ax1 - qx, dqy = y1 - ay1 - qy;
          const c0 = ex0 * qy - ey0 * qx, c1 = ex0 * dqy - ey0 * dqx + dex * qy - dey * qx, c2 = dex * dqy - dey * dqx;
          let t = -1, u = 0;
          for (let r = 0; r < 2; r++) {
            let tr: number;
            if (Math.abs(c2) <= 1e-9 * (Math.abs(c1) + Math.abs(c0))) tr = r === 0 && c1 !== 0 ? -c0 / c1 : NaN;
            else {
              const disc = c1 * c1 - 4 * c2 * c0;
              if (disc < 0) break;
              const sq = Math.sqrt(disc), lo = (-c1 - sq) / (2 * c2), hi = (-c1 + sq) / (2 * c2);
              tr = r === 0 ? Math.min(lo, hi) : Math.max(lo, hi);
            }
            if (!(tr >= 0 && tr <= 1)) continue;
            const ex = ex0 + dex * tr, ey = ey0 + dey * tr;
            const len2 = ex * ex + ey * ey;
            if (len2 < 1e-12) continue;
            const ur = ((qx + dqx * tr) * ex + (qy + dqy * tr) * ey) / len2;
            const margin = P.radius / Math.sqrt(len2);
            if (ur < -margin || ur > 1 + margin) continue;
            t = tr;
            u = ur;
            break;
          }
          if (t < 0) continue;
          // Crossed: back to the side it came from, just clear of the boundary as it is now.
          const uc = Math.min(1, Math.max(0, u));
          const side = S.outside && Math.abs(d0) < clear ? S.outside : d0 > 0 ? 1 : -1;
          const nx = (-ey1 / l1) * side, ny = (ex1 / l1) * side;
          const cx = ax1 + ex1 * uc, cy = ay1 + ey1 * uc;
          // Boundary velocity at that point over this frame.
          const svx = (cx - (ax0 + ex0 * uc)) / dt, svy = (cy - (ay0 + ey0 * uc)) / dt;
          const along = (x1 - cx) * (ex1 / l1) + (y1 - cy) * (ey1 / l1);
          const keep = Math.min(Math.max(along, -uc * l1), (1 - uc) * l1);
          x1 = cx + (ex1 / l1) * keep + nx * (clear + 0.5);
          y1 = cy + (ey1 / l1) * keep + ny * (clear + 0.5);
          let rvx = vx - svx, rvy = vy - svy;
          const vn = rvx * nx + rvy * ny;
          if (vn < 0) {
            rvx -= (1 + P.bounce) * vn * nx;
            rvy -= (1 + P.bounce) * vn * ny;
          }
          vx = svx + rvx;
          vy = svy + rvy;
          moved = true;
          again = true;
          if (s !== lastSeg) {
            prevSeg = lastSeg;
            lastSeg = s;
          }
        }
      }
      if (again && prevSeg >= 0) {
        // Still undoing each other after the last pass: the particle is pinched in the fold
        // between two segments (it started within the thickness of both, on opposite sides of
        // each). It moves with the handle they share, keeping its place in the fold.
        const A = segments[lastSeg], B = segments[prevSeg];
        const h = A.a === B.a || A.a === B.b ? A.a : A.b === B.a || A.b === B.b ? A.b : -1;
        if (h >= 0) {
          const hvx = (cur[2 * h] - prev[2 * h]) / dt, hvy = (cur[2 * h + 1] - prev[2 * h + 1]) / dt;
          x1 = x0 + hvx * dt;
          y1 = y0 + hvy * dt;
          vx = hvx;
          vy = hvy;
        }
      }
      if (moved) {
        o.x = x1;
        o.y = y1;
        o.vx = vx;
        o.vy = vy;
        pos[2 * i] = x1;
        pos[2 * i + 1] = y1;
        hit(i, o);
        fixed++;
      }
    }
    return fixed;
  }
}
