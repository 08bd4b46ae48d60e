import { describe, expect, it } from 'vitest';
import { parseBBWInput } from '../../src/core/weights/meshInput';

const base = { vertices: [[0, 0], [1, 0], [0, 1], [1, 1]], triangles: [[0, 1, 2], [1, 3, 2]], handles: [[0, 0], [0.9, 1.1]] };
const text = (o: unknown) => JSON.stringify(o);

describe('parseBBWInput (CLI input)', () => {
  it('parses and snaps handles to the nearest vertex', () => {
    const r = parseBBWInput(text(base));
    expect(Array.from(r.handleVertices)).toEqual([0, 3]);
    expect(Array.from(r.mesh.triangles)).toEqual([0, 1, 2, 1, 3, 2]);
    expect(r.mesh.vertices.length).toBe(8);
  });

  it('reports errors with their JSON path', () => {
    expect(() => parseBBWInput('{')).toThrow(/invalid JSON/);
    expect(() => parseBBWInput('[1]')).toThrow(/\(root\): expected an object/);
    expect(() => parseBBWInput(text({ ...base, triangles: undefined }))).toThrow(/^triangles: missing field/);
    expect(() => parseBBWInput(text({ ...base, triangles: [[0, 1, 2], [1, 900, 2]] }))).toThrow(
      'triangles[1][1]: index 900 out of range (mesh has 4 vertices)',
    );
    expect(() => parseBBWInput(text({ ...base, triangles: [[0, 1]] }))).toThrow(/triangles\[0\]: expected an array of 3 numbers/);
    expect(() => parseBBWInput(text({ ...base, vertices: [[0, 0], [1, 'a'], [0, 1], [1, 1]] }))).toThrow(/vertices\[1\]\[1\]: expected a finite number/);
    expect(() => parseBBWInput(text({ ...base, triangles: [[0, 1.5, 2]] }))).toThrow(/triangles\[0\]\[1\]: expected an integer/);
    expect(() => parseBBWInput(text({ ...base, handles: [] }))).toThrow(/handles: no handles/);
    expect(() => parseBBWInput(text({ ...base, handles: [[0, 0], [0.01, 0]] }))).toThrow(/handles\[1\]: snaps to vertex 0/);
  });
});
