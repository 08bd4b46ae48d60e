/** Skinning weights for one layer: `weights[v * handleCount + j]` is handle j's weight at vertex v. */
export interface WeightMatrix {
  vertexCount: number;
  handleCount: number;
  weights: Float32Array;
}
