/**
 * Scanline coverage check: counts opaque grid cells whose sample points are
 * not inside the polygon (even-odd over all rings). Used to guarantee that the
 * simplified boundary still covers every opaque pixel centre (texels outside
 * the mesh are never drawn). Cost is O(cells + total ring row span).
 */

export function uncoveredCells(
  rings: Float64Array[], bin: Uint8Array, w: number, h: number, offsets: readonly number[],
): number {
  // bucket segments by the grid rows they span
  const rowsOf: number[][] = Array.from({ length: h }, () => []);
  const segs: number[] = [];
  for (const r of rings) {
    const n = r.length >> 1;
    for (let i = 0; i < n; i++) {
      const j = (i + 1) % n;
      const ay = r[2 * i + 1], by = r[2 * j + 1];
      if (ay === by) continue;
      const id = segs.length;
      segs.push(r[2 * i], ay, r[2 * j], by);
      const lo = Math.max(0, Math.floor(Math.min(ay, by))), hi = Math.min(h - 1, Math.floor(Math.max(ay, by)));
      for (let row = lo; row <= hi; row++) rowsOf[row].push(id);
    }
  }
  let missing = 0;
  const xs: number[] = [];
  for (let j = 0; j < h; j++) {
    let any = false;
    for (let i = 0; i < w; i++) if (bin[j * w + i]) { any = true; break; }
    if (!any) continue;
    for (const oy of offsets) {
      const y = j + oy;
      xs.length = 0;
      for (const id of rowsOf[j]) {
        const ay = segs[id + 1], by = segs[id + 3];
        if ((ay > y) !== (by > y)) xs.push(segs[id] + ((y - ay) / (by - ay)) * (segs[id + 2] - segs[id]));
      }
      xs.sort((a, b) => a - b);
      for (let i = 0; i < w; i++) {
        if (!bin[j * w + i]) continue;
        for (const ox of offsets) {
          const x = i + ox;
          // count crossings left of x
          let lo = 0, hi = xs.length;
          while (lo < hi) { const mid = (lo + hi) >> 1; if (xs[mid] < x) lo = mid + 1; else hi = mid; }
          if ((lo & 1) === 0) missing++;
        }
      }
    }
  }
  return missing;
}
