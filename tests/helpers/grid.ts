/** Test helpers: small meshes and hand-made geometry, independent of the mesher and BBW. */
import type { TriMesh } from '../../src/core/geometry/types';
import type { LayerGeometry } from '../../src/core/sim/prepare';
import type { WeightMatrix } from '../../src/core/weights/types';

/** A (cols+1) x (rows+1) grid of vertices over [x0, x0+w] x [y0, y0+h], two triangles per cell. */
export function gridMesh(x0: number, y0: number, w: number, h: number, cols: number, rows: number): TriMesh {
  const verts: number[] = [];
  const tris: number[] = [];
  for (let j = 0; j <= rows; j++) for (let i = 0; i <= cols; i++) verts.push(x0 + (w * i) / cols, y0 + (h * j) / rows);
  const id = (i: number, j: number) => j * (cols + 1) + i;
  for (let j = 0; j < rows; j++)
    for (let i = 0; i < cols; i++) {
      tris.push(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      tris.push(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return { vertices: new Float64Array(verts), triangles: new Uint32Array(tris) };
}

export function nearestVertex(mesh: TriMesh, x: number, y: number): number {
  let best = 0, bd = Infinity;
  for (let v = 0; v < mesh.vertices.length / 2; v++) {
    const d = (mesh.vertices[2 * v] - x) ** 2 + (mesh.vertices[2 * v + 1] - y) ** 2;
    if (d < bd) { bd = d; best = v; }
  }
  return best;
}

/** Inverse-distance weights (exact 1 at each handle), a stand-in for BBW in deformation tests. */
export function inverseDistanceWeights(mesh: TriMesh, handles: [number, number][]): WeightMatrix {
  const n = mesh.vertices.length / 2, h = handles.length;
  const w = new Float32Array(n * h);
  for (let v = 0; v < n; v++) {
    let sum = 0;
    const x = mesh.vertices[2 * v], y = mesh.vertices[2 * v + 1];
    const hit = handles.findIndex(([hx, hy]) => Math.hypot(hx - x, hy - y) < 1e-9);
    for (let j = 0; j < h; j++) {
      const d = Math.hypot(handles[j][0] - x, handles[j][1] - y);
      const wj = hit >= 0 ? (j === hit ? 1 : 0) : 1 / (d * d * d);
      w[v * h + j] = wj;
      sum += wj;
    }
    for (let j = 0; j < h; j++) w[v * h + j] /= sum;
  }
  return { vertexCount: n, handleCount: h, weights: w };
}

/**
 * Hand-made geometry for a layer whose handles sit on grid vertices: `deformers` are the rest
 * positions of its deformers (primary first), `handlePoints` of all its handles in document order.
 */
export function handGeometry(layerId: string, mesh: TriMesh, handlePoints: [number, number][], deformers: [number, number][], primaryCount: number): LayerGeometry {
  const full = deformers.length === 0 ? null : deformers.length === 1 ? ones(mesh) : inverseDistanceWeights(mesh, deformers);
  const primary = deformers.length === primaryCount ? full : primaryCount === 0 ? null : primaryCount === 1 ? ones(mesh) : inverseDistanceWeights(mesh, deformers.slice(0, primaryCount));
  const n = mesh.vertices.length / 2;
  return {
    layerId,
    mesh,
    uv: new Float32Array(2 * n),
    pointVertex: Int32Array.from(handlePoints, ([x, y]) => nearestVertex(mesh, x, y)),
    deformerRest: new Float64Array(deformers.flat()),
    primaryCount,
    full,
    primary,
    stats: { vertices: n, triangles: mesh.triangles.length / 3, minAngleDeg: 45, meanMinAngleDeg: 45, boundaryVertices: 0, islandsMerged: 0, holes: 0, notes: [], interiorMinAngleDeg: 45, spacingUsed: 0, dilateUsed: 0, downsample: 1 },
    seconds: 0,
  };
}

function ones(mesh: TriMesh): WeightMatrix {
  const n = mesh.vertices.length / 2;
  return { vertexCount: n, handleCount: 1, weights: new Float32Array(n).fill(1) };
}
