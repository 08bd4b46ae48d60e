/**
 * A three-layer test puppet built without artwork: a square body (root) with two control
 * handles, a hat welded to its top edge and an arm hinged at its right edge with a hand control.
 */
import { parseCharacter } from '../../src/core/format/validate';
import type { CharacterDocument } from '../../src/core/format/types';
import { assembleCharacter, layerJob, type LayerGeometry, type PreparedCharacter } from '../../src/core/sim/prepare';
import { gridMesh, handGeometry } from './grid';

export function puppetDoc(): CharacterDocument {
  return parseCharacter({
    format: 'secondary-motion/character',
    version: 1,
    name: 'puppet',
    size: [400, 300],
    layers: [
      { id: 'body', image: 'body.png', x: 0, y: 0, parent: null, order: 0 },
      { id: 'hat', image: 'hat.png', x: 30, y: -30, parent: 'body', order: 1 },
      { id: 'arm', image: 'arm.png', x: 90, y: 40, parent: 'body', order: 2 },
    ],
    handles: [
      { id: 'left', kind: 'control', layer: 'body', x: 20, y: 50 },
      { id: 'right', kind: 'control', layer: 'body', x: 80, y: 50 },
      { id: 'hatWeld', kind: 'attachment', layer: 'hat', x: 50, y: 0, attach: 'weld' },
      { id: 'shoulder', kind: 'attachment', layer: 'arm', x: 100, y: 50, attach: 'hinge' },
      { id: 'hand', kind: 'control', layer: 'arm', x: 180, y: 50 },
    ],
  });
}

export function preparePuppet(doc = puppetDoc()): PreparedCharacter {
  const meshes = {
    body: gridMesh(0, 0, 100, 100, 10, 10),
    hat: gridMesh(30, -30, 40, 40, 4, 4),
    arm: gridMesh(90, 40, 100, 20, 10, 2),
  } as const;
  const geometries = new Map<string, LayerGeometry>();
  for (const layer of doc.layers) {
    const job = layerJob(doc, layer);
    const mesh = meshes[layer.id as keyof typeof meshes];
    const deformers = [...job.primary, ...job.secondary].map((i) => job.points[i]);
    geometries.set(layer.id, handGeometry(layer.id, mesh, job.points, deformers, job.primary.length));
  }
  return assembleCharacter(doc, geometries);
}
