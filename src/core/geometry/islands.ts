/**
 * Opaque islands: connected-component labelling and merging.
 *
 * Islands are 4-connected components of the (dilated) region's samples. A
 * 4-connected sample set is always one marching-squares component, so if the
 * labelling reports one island the traced boundary has exactly one outer ring.
 *
 * To merge islands we compute a Euclidean minimum spanning tree over them from
 * the discrete Voronoi diagram of the opaque pixels (feature transform): two
 * islands whose Voronoi cells touch get a candidate edge between their nearest
 * pixels, and Kruskal picks the tree. The caller then either dilates globally
 * (enough to close the longest tree edge) or draws thick "bridge" capsules
 * along the tree edges into the distance field.
 */

export interface Components {
  labels: Int32Array; // −1 outside, else component id
  count: number;
  sizes: number[];
}

/** Labels 4-connected components (8-connected with `eight`). */
export function labelComponents(w: number, h: number, inside: Uint8Array, eight = false): Components {
  const labels = new Int32Array(w * h).fill(-1);
  const stack = new Int32Array(w * h);
  const sizes: number[] = [];
  let count = 0;
  for (let s = 0; s < w * h; s++) {
    if (!inside[s] || labels[s] >= 0) continue;
    let top = 0;
    stack[top++] = s;
    labels[s] = count;
    let size = 0;
    while (top > 0) {
      const p = stack[--top];
      size++;
      const x = p % w, y = (p - x) / w;
      if (x > 0 && inside[p - 1] && labels[p - 1] < 0) { labels[p - 1] = count; stack[top++] = p - 1; }
      if (x < w - 1 && inside[p + 1] && labels[p + 1] < 0) { labels[p + 1] = count; stack[top++] = p + 1; }
      if (y > 0 && inside[p - w] && labels[p - w] < 0) { labels[p - w] = count; stack[top++] = p - w; }
      if (y < h - 1 && inside[p + w] && labels[p + w] < 0) { labels[p + w] = count; stack[top++] = p + w; }
      if (eight) {
        let q = p - w - 1;
        if (y > 0 && x > 0 && inside[q] && labels[q] < 0) { labels[q] = count; stack[top++] = q; }
        q = p - w + 1;
        if (y > 0 && x < w - 1 && inside[q] && labels[q] < 0) { labels[q] = count; stack[top++] = q; }
        q = p + w - 1;
        if (y < h - 1 && x > 0 && inside[q] && labels[q] < 0) { labels[q] = count; stack[top++] = q; }
        q = p + w + 1;
        if (y < h - 1 && x < w - 1 && inside[q] && labels[q] < 0) { labels[q] = count; stack[top++] = q; }
      }
    }
    sizes.push(size);
    count++;
  }
  return { labels, count, sizes };
}

export interface IslandEdge {
  /** Cell indices of the two nearest pixels joined by this edge. */
  a: number;
  b: number;
  length: number;
}

/**
 * Minimum spanning tree over components, using the nearest-opaque-pixel
 * `feature` map (index of nearest source cell per cell, −1 if none).
 */
export function islandSpanningTree(w: number, h: number, comps: Components, feature: Int32Array): IslandEdge[] {
  const { labels, count } = comps;
  if (count <= 1) return [];
  const best = new Map<number, IslandEdge>();
  const consider = (p: number, q: number): void => {
    const fp = feature[p], fq = feature[q];
    if (fp < 0 || fq < 0) return;
    let la = labels[fp], lb = labels[fq];
    if (la === lb || la < 0 || lb < 0) return;
    let a = fp, b = fq;
    if (la > lb) { const t = la; la = lb; lb = t; a = fq; b = fp; }
    const dx = (a % w) - (b % w), dy = Math.floor(a / w) - Math.floor(b / w);
    const length = Math.hypot(dx, dy);
    const key = la * count + lb;
    const cur = best.get(key);
    if (!cur || length < cur.length || (length === cur.length && a + b * 1e-9 < cur.a + cur.b * 1e-9)) best.set(key, { a, b, length });
  };
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const p = y * w + x;
      if (x + 1 < w) consider(p, p + 1);
      if (y + 1 < h) consider(p, p + w);
    }
  }
  const edges = [...best.values()].sort((e, f) => e.length - f.length || e.a - f.a || e.b - f.b);
  const parent = new Int32Array(count);
  for (let i = 0; i < count; i++) parent[i] = i;
  const find = (i: number): number => {
    while (parent[i] !== i) { parent[i] = parent[parent[i]]; i = parent[i]; }
    return i;
  };
  const tree: IslandEdge[] = [];
  for (const e of edges) {
    const ra = find(labels[e.a]), rb = find(labels[e.b]);
    if (ra === rb) continue;
    parent[ra] = rb;
    tree.push(e);
    if (tree.length === count - 1) break;
  }
  return tree;
}

/**
 * Write a capsule of the given radius around segment a→b (cell indices) into a
 * squared-distance field so that the iso level `iso` sits `radius` from the
 * segment: d2 = min(d2, (dist · iso / radius)^2).
 */
export function drawBridge(w: number, h: number, d2: Float32Array, a: number, b: number, radius: number, iso: number): void {
  const ax = (a % w) + 0.5, ay = Math.floor(a / w) + 0.5;
  const bx = (b % w) + 0.5, by = Math.floor(b / w) + 0.5;
  const x0 = Math.max(0, Math.floor(Math.min(ax, bx) - radius - 1)), x1 = Math.min(w - 1, Math.ceil(Math.max(ax, bx) + radius + 1));
  const y0 = Math.max(0, Math.floor(Math.min(ay, by) - radius - 1)), y1 = Math.min(h - 1, Math.ceil(Math.max(ay, by) + radius + 1));
  const dx = bx - ax, dy = by - ay;
  const len2 = dx * dx + dy * dy;
  const k = iso / radius;
  for (let y = y0; y <= y1; y++) {
    for (let x = x0; x <= x1; x++) {
      const px = x + 0.5 - ax, py = y + 0.5 - ay;
      let t = len2 > 0 ? (px * dx + py * dy) / len2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      const ex = px - t * dx, ey = py - t * dy;
      const v = (ex * ex + ey * ey) * k * k;
      const i = y * w + x;
      if (v < d2[i]) d2[i] = v;
    }
  }
}
