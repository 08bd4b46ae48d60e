import { describe, expect, it } from 'vitest';
import { Simulation } from '../../src/core/sim/simulation';
import { boundPosition } from '../../src/core/deform/binding';
import { Skinner } from '../../src/core/deform/lbs';
import { preparePuppet } from '../helpers/puppet';
import { gridMesh, inverseDistanceWeights } from '../helpers/grid';

function maxDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

describe('linear blend skinning', () => {
  const mesh = gridMesh(0, 0, 100, 50, 10, 2);
  const handles: [number, number][] = [[0, 25], [100, 25]];
  const w = inverseDistanceWeights(mesh, handles);
  const sk = new Skinner(w);
  const out = new Float64Array(mesh.vertices.length);

  it('leaves the mesh at rest when handles are at rest', () => {
    sk.skin(mesh.vertices, handles.flat(), [0, 25, 0, 100, 25, 0], out);
    expect(maxDiff(out, mesh.vertices)).toBeLessThan(1e-9);
  });

  it('moves every vertex rigidly when all handles share one rigid motion', () => {
    const a = 0.7, c = Math.cos(a), s = Math.sin(a);
    // Rotate by a about (50, 25) and translate by (10, -5): handle j goes to R(c_j - p) + p + t.
    const move = ([x, y]: [number, number]): [number, number] => [c * (x - 50) - s * (y - 25) + 60, s * (x - 50) + c * (y - 25) + 20];
    const [p0, p1] = handles.map(move);
    sk.skin(mesh.vertices, handles.flat(), [p0[0], p0[1], a, p1[0], p1[1], a], out);
    const expected = new Float64Array(mesh.vertices.length);
    for (let v = 0; v < expected.length / 2; v++) {
      const [x, y] = move([mesh.vertices[2 * v], mesh.vertices[2 * v + 1]]);
      expected[2 * v] = x;
      expected[2 * v + 1] = y;
    }
    expect(maxDiff(out, expected)).toBeLessThan(1e-9);
  });

  it('puts each handle vertex exactly where its handle is', () => {
    sk.skin(mesh.vertices, handles.flat(), [5, 30, 0.3, 140, 10, -0.2], out);
    const v0 = 11; // vertex at (0, 25)
    const v1 = 21; // vertex at (100, 25)
    expect(out[2 * v0]).toBeCloseTo(5, 9);
    expect(out[2 * v0 + 1]).toBeCloseTo(30, 9);
    expect(out[2 * v1]).toBeCloseTo(140, 9);
    expect(out[2 * v1 + 1]).toBeCloseTo(10, 9);
  });
});

describe('primary motion: controls, hinge and weld', () => {
  it('translating the root carries both children by the same amount', () => {
    const sim = new Simulation(preparePuppet());
    const rest = { hat: Float64Array.from(sim.layerVertices('hat')), arm: Float64Array.from(sim.layerVertices('arm')), body: Float64Array.from(sim.layerVertices('body')) };
    sim.setControl('left', 20 + 30, 50 + 20);
    sim.setControl('right', 80 + 30, 50 + 20);
    sim.step();
    for (const id of ['body', 'hat', 'arm'] as const) {
      const v = sim.layerVertices(id);
      const shifted = rest[id].map((x, i) => x + (i % 2 === 0 ? 30 : 20));
      expect(maxDiff(v, shifted), id).toBeLessThan(1e-6);
    }
    // The hand control, not held, rode along with its layer.
    const hand = sim.handlePose('hand');
    expect(hand[0]).toBeCloseTo(210, 6);
    expect(hand[1]).toBeCloseTo(70, 6);
  });

  it('a weld turns the child with the parent; a hinge lets it keep its orientation', () => {
    const sim = new Simulation(preparePuppet());
    // Turn the body a quarter turn about its centre (50, 50) with both controls.
    sim.setControl('left', 50, 20);
    sim.setControl('right', 50, 80);
    sim.step();
    const weld = sim.handlePose('hatWeld');
    expect(weld[2]).toBeCloseTo(Math.PI / 2, 3);
    // The weld point (50, 0) is carried to (100, 50) by the quarter turn.
    expect(weld[0]).toBeCloseTo(100, 3);
    expect(weld[1]).toBeCloseTo(50, 3);
    const hinge = sim.handlePose('shoulder');
    expect(hinge[2]).toBeCloseTo(0, 9);
    // Shoulder (100, 50) -> (50, 100).
    expect(hinge[0]).toBeCloseTo(50, 3);
    expect(hinge[1]).toBeCloseTo(100, 3);
    // Hat vertices turned by 90 degrees about (50, 50): (x, y) -> (100 - y, x).
    const hat = sim.layerVertices('hat');
    const restHat = preparePuppet().layers.find((l) => l.def.id === 'hat')!.geometry.mesh.vertices;
    let err = 0;
    for (let i = 0; i < hat.length; i += 2) err = Math.max(err, Math.hypot(hat[i] - (100 - restHat[i + 1]), hat[i + 1] - restHat[i]));
    expect(err).toBeLessThan(1e-3);
  });

  it('the attachment point always coincides with the parent mesh at that point', () => {
    const prepared = preparePuppet();
    const sim = new Simulation(prepared);
    const body = prepared.layers[prepared.layerIndex.get('body')!];
    const arm = prepared.layers[prepared.layerIndex.get('arm')!];
    const hat = prepared.layers[prepared.layerIndex.get('hat')!];
    // A non-rigid pose: only one control moves.
    for (const [x, y] of [[120, 10], [40, 140], [-60, 55]] as const) {
      sim.setControl('right', x, y);
      sim.step();
      const bodyVerts = sim.layerVertices('body');
      for (const [child, id] of [[arm, 'shoulder'], [hat, 'hatWeld']] as const) {
        const p = boundPosition(body.geometry.mesh, bodyVerts, child.parentBinding!);
        const a = sim.handlePose(id);
        expect(Math.hypot(a[0] - p[0], a[1] - p[1]), id).toBeLessThan(1e-9);
        // And the child's own mesh vertex at the attachment is there too.
        const v = child.handleVertices[0];
        const cv = sim.layerVertices(child.def.id);
        expect(Math.hypot(cv[2 * v] - p[0], cv[2 * v + 1] - p[1]), `${id} vertex`).toBeLessThan(1e-6);
      }
    }
  });

  it('dragging a hinged child by its own control swivels it about the hinge', () => {
    const sim = new Simulation(preparePuppet());
    // Hand from (180, 50) to straight below the shoulder (100, 50): a quarter turn.
    sim.setControl('hand', 100, 130);
    sim.step();
    const shoulder = sim.handlePose('shoulder');
    expect(shoulder[0]).toBeCloseTo(100, 9);
    expect(shoulder[1]).toBeCloseTo(50, 9);
    expect(shoulder[2]).toBeCloseTo(Math.PI / 2, 6);
    // The arm's far end (190, 50) swings to about (100, 140).
    const arm = sim.layerVertices('arm');
    const prepared = preparePuppet();
    const restArm = prepared.layers[prepared.layerIndex.get('arm')!].geometry.mesh.vertices;
    let tip = 0;
    for (let i = 0; i < restArm.length; i += 2) if (restArm[i] === 190 && restArm[i + 1] === 50) tip = i;
    expect(arm[tip]).toBeCloseTo(100, 1);
    expect(arm[tip + 1]).toBeCloseTo(140, 1);
  });

  it('a released control stays where it was left and then rides with its layer', () => {
    const sim = new Simulation(preparePuppet());
    sim.setControl('hand', 150, 90);
    sim.step();
    sim.releaseControl('hand');
    sim.step();
    expect(sim.handlePose('hand').slice(0, 2)).toEqual([150, 90]);
    sim.setControl('left', 30, 50);
    sim.setControl('right', 90, 50);
    sim.step();
    const hand = sim.handlePose('hand');
    expect(hand[0]).toBeCloseTo(160, 6);
    expect(hand[1]).toBeCloseTo(90, 6);
  });

  it('refuses non-finite input and unknown handles with a clear message', () => {
    const sim = new Simulation(preparePuppet());
    expect(() => sim.setControl('left', NaN, 0)).toThrow(/finite/);
    expect(() => sim.setControl('nope', 0, 0)).toThrow(/no handle "nope"/);
    expect(() => sim.setControl('hatWeld', 0, 0)).toThrow(/attachment handle, not a control/);
  });

  it('reset returns to the rest pose exactly', () => {
    const prepared = preparePuppet();
    const sim = new Simulation(prepared);
    const rest = Float64Array.from(sim.layerVertices('arm'));
    sim.setControl('hand', 10, 10);
    sim.step();
    sim.reset();
    expect(maxDiff(sim.layerVertices('arm'), rest)).toBe(0);
  });
});
