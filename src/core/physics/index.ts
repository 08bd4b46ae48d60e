/**
 * Entry point of the physics backend layer: createPhysicsWorld('planck' | 'box2d3', options).
 * Async because Box2D v3 is WASM (loaded once, cached); planck resolves immediately. The box2d3
 * backend is imported lazily so planck-only bundles do not pull in the WASM glue.
 */
import { PlanckWorld } from './planck';
import type { BackendName, PhysicsWorld, WorldOptions } from './types';

export type * from './types';
export { recommendedSubsteps, makeSoft, wrapAngle } from './soft';

export const PHYSICS_BACKENDS: readonly BackendName[] = ['planck', 'box2d3'];

export async function createPhysicsWorld(backend: BackendName = 'planck', options: WorldOptions = {}): Promise<PhysicsWorld> {
  if (backend === 'planck') return new PlanckWorld(options);
  if (backend === 'box2d3') {
    const { Box2D3World, loadBox2D3 } = await import('./box2d3');
    const B = await loadBox2D3(options.box2d3);
    return new Box2D3World(B, options);
  }
  throw new Error(`physics: unknown backend ${String(backend)} (expected 'planck' or 'box2d3')`);
}
