// The stage asks for the engine's description every drawn frame; the cache runs describe() once
// per simulation step and again after a step, a reset, a new secondary motion or a new character.
import { describe, expect, it } from 'vitest';
import { DescriptionCache } from '../../src/render/describeCache';
import { Simulation, type SecondaryMotion } from '../../src/core/sim/simulation';
import type { MotionDescription } from '../../src/core/sim/description';
import { preparePuppet } from '../helpers/puppet';

/** A secondary motion that moves nothing and reports how often it was described (in guard.recoveries). */
function countingMotion(): SecondaryMotion & { calls: number } {
  const m = {
    calls: 0,
    step: () => {},
    reset: () => {},
    references: () => ({}),
    particles: () => [],
    destroy: () => {},
    setParameters: () => ({ applied: [], rebuild: [] }),
    describe: (): MotionDescription => {
      m.calls++;
      return { rigs: [], warnings: [], springs: [], references: [], collision: [], emitters: [], particles: [], guard: { recoveries: m.calls, last: null } };
    },
  };
  return m;
}

describe('DescriptionCache', () => {
  it('reuses the description within a step and refreshes it after a step or a reset', () => {
    const motion = countingMotion();
    const sim = new Simulation(preparePuppet(), { secondary: motion });
    const cache = new DescriptionCache();
    const first = cache.get(sim);
    for (let frame = 0; frame < 5; frame++) expect(cache.get(sim)).toBe(first);
    expect(motion.calls).toBe(1);

    sim.step();
    const second = cache.get(sim);
    expect(second).not.toBe(first);
    expect(second?.guard.recoveries).toBe(2);
    expect(cache.get(sim)).toBe(second);

    // A reset back to frame 0, twice: the frame number alone would not tell these apart.
    sim.reset();
    const third = cache.get(sim);
    sim.reset();
    const fourth = cache.get(sim);
    expect(new Set([second, third, fourth]).size).toBe(3);
    expect(motion.calls).toBe(4);
  });

  it('refreshes for a new secondary motion, an edited document or a new simulation (character), and after clear()', () => {
    const a = countingMotion();
    const sim = new Simulation(preparePuppet(), { secondary: a });
    const cache = new DescriptionCache();
    cache.get(sim);
    const b = countingMotion();
    sim.setSecondary(b);
    cache.get(sim);
    cache.get(sim);
    expect([a.calls, b.calls]).toEqual([1, 1]);

    // An edited document (parameters reach the rigs without a step): described again, once.
    const docA = { name: 'a' }, docB = { name: 'b' };
    cache.get(sim, docA);
    cache.get(sim, docA);
    cache.get(sim, docB);
    expect(b.calls).toBe(3);

    const c = countingMotion();
    const other = new Simulation(preparePuppet(), { secondary: c });
    cache.get(other);
    expect(c.calls).toBe(1);
    cache.clear();
    cache.get(other);
    expect(c.calls).toBe(2);
    sim.setSecondary(null);
    expect(cache.get(sim)).toBeNull();
  });
});
