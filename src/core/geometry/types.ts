/** Shared geometry types. Plain typed arrays so they cross worker boundaries cheaply. */

/** Alpha channel of a layer image: one byte per pixel, row-major, top row first. */
export interface AlphaMask {
  width: number;
  height: number;
  data: Uint8Array;
}

/** A triangle mesh in character space. */
export interface TriMesh {
  /** Interleaved x, y per vertex (length 2n). */
  vertices: Float64Array;
  /** Three vertex indices per triangle (length 3m), counter-clockwise in y-down space is not assumed. */
  triangles: Uint32Array;
}

export function vertexCount(mesh: TriMesh): number {
  return mesh.vertices.length >> 1;
}

export function triangleCount(mesh: TriMesh): number {
  return (mesh.triangles.length / 3) | 0;
}
