/**
 * Validation of the character document (docs/character-format.md). `parseCharacter` checks the
 * whole document, reports every problem with its JSON path, and returns a normalised copy with
 * defaults filled in. A document with any problem is refused whole: nothing half-loads.
 */
import { Checker, ValidationError, aKind, describe, joinPath } from './check';
import { LIMITS, coordinateBound, quote } from './limits';
import {
  FORMAT_ID,
  FORMAT_VERSION,
  type CharacterDocument,
  type EmitterDef,
  type ForcesDef,
  type HandleDef,
  type HandleGroupDef,
  type LayerDef,
  type RigDef,
  type RigParams,
  type SimulationDef,
  type AlternativeDef,
  type TriggerDef,
} from './types';

export const RIG_PARAM_RANGES = {
  stretchiness: { min: 0, max: 100 },
  followStrength: { min: 1, max: 100 },
  restStrength: { min: 1, max: 100 },
  /** Frames; null means infinity (never decays). */
  followReturnDuration: { min: 0, max: Infinity },
} as const;

export const DEFAULT_SIMULATION: SimulationDef = { fps: 24, substeps: 4, seed: 1, backend: 'planck' };
export const MAX_SUBSTEPS = 32;

/** Largest stage side, px. */
export const MAX_STAGE_SIDE = 16384;
/** Directions are radians; beyond this many the number is a mistake (degrees, or garbage). */
const ANGLE = { min: -1e4, max: 1e4 } as const;

const HANDLE_KINDS = ['control', 'attachment', 'origin', 'response'] as const;
const TAGS = ['trailing', 'rest', 'collision'] as const;
const BLENDS = ['normal', 'add', 'multiply', 'screen'] as const;
/** Handles that inherit primary motion and so may serve as rig origins. */
const ORIGIN_KINDS = new Set(['origin', 'control', 'attachment']);

export function parseCharacter(input: unknown): CharacterDocument {
  const c = new Checker();
  const doc = checkDocument(input, c);
  c.throwIfAny('Character document');
  if (!doc) throw new ValidationError('Character document', c.problems);
  return doc;
}

/** Parses JSON text first, so a syntax error is reported the same way as a schema error. */
export function parseCharacterJson(text: string): CharacterDocument {
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (e) {
    throw new ValidationError('Character document', [{ path: '(root)', message: `not valid JSON: ${(e as Error).message}` }]);
  }
  return parseCharacter(json);
}

function checkDocument(input: unknown, c: Checker): CharacterDocument | undefined {
  if (!c.isObject(input, '')) return undefined;
  c.noUnknownKeys(input, '', ['format', 'version', 'name', 'size', 'background', 'layers', 'handles', 'rigs', 'groups', 'forces', 'emitters', 'simulation', 'triggers']);
  if (input.format !== FORMAT_ID) c.fail('format', `expected "${FORMAT_ID}", got ${describe(input.format)}`);
  const version = c.number(input, 'version', '', { integer: true, min: 1 });
  if (version !== undefined && version > FORMAT_VERSION) {
    c.fail('version', `this app reads versions up to ${FORMAT_VERSION}; the document is version ${version} (made by a newer app)`);
  }
  const name = c.string(input, 'name', '', { optional: true }) ?? 'Untitled';
  const size = c.vec2(input.size, 'size');
  const sizeOk = size !== undefined && size[0] >= 1 && size[1] >= 1 && size[0] <= MAX_STAGE_SIDE && size[1] <= MAX_STAGE_SIDE;
  if (size && !sizeOk) c.fail('size', `expected a width and height from 1 to ${MAX_STAGE_SIDE}, got [${size.join(', ')}]`);
  const background = c.string(input, 'background', '', { optional: true });
  // Every coordinate lies in a box around the stage (LIMITS.coordinateSpan × its larger side).
  const bound = coordinateBound(sizeOk ? size : [MAX_STAGE_SIDE, MAX_STAGE_SIDE]);

  const layers = checkLayers(input.layers, c, bound);
  // A list refused whole (over its limit) is not walked, so references into it are not checked
  // either (one problem, not thousands of "no layer" after it).
  // A layer refused for another field (its x, say) still exists for the handles that name it.
  const layerIds = tooMany(input.layers, LIMITS.layers) ? null : new Set([...layers.map((l) => l.id), ...rawIds(input.layers)]);
  const handles = checkHandles(input.handles, c, layers, layerIds, bound);
  const handleById = tooMany(input.handles, LIMITS.handles) || layerIds === null ? null : new Map(handles.map((h) => [h.id, h]));
  const rigs = input.rigs === undefined || !handleById ? [] : checkRigs(input.rigs, c, handleById);
  const rigIds = new Set(rigs.map((r) => r.id));
  const groups = input.groups === undefined || !handleById ? [] : checkGroups(input.groups, c, handleById, rigIds);
  const forces = input.forces === undefined ? {} : checkForces(input.forces, c);
  const emitters = input.emitters === undefined ? [] : checkEmitters(input.emitters, c, bound);
  const simulation = input.simulation === undefined ? { ...DEFAULT_SIMULATION } : checkSimulation(input.simulation, c);
  const triggers = input.triggers === undefined ? undefined : checkTriggers(input.triggers, c, layers);
  if (!size || !simulation) return undefined;
  return {
    format: FORMAT_ID,
    version: FORMAT_VERSION,
    name,
    size,
    ...(background !== undefined ? { background } : {}),
    layers,
    handles,
    rigs,
    groups,
    forces,
    emitters,
    simulation,
    ...(triggers ? { triggers } : {}),
  };
}

function checkLayers(value: unknown, c: Checker, bound: number): LayerDef[] {
  if (!c.list(value, 'layers', LIMITS.layers, 'layers')) return [];
  if (value.length === 0) c.fail('layers', 'expected at least one layer');
  const out: LayerDef[] = [];
  const seen = new Map<string, number>();
  value.forEach((raw, i) => {
    const p = `layers[${i}]`;
    if (!c.isObject(raw, p)) return;
    c.noUnknownKeys(raw, p, ['id', 'name', 'image', 'x', 'y', 'parent', 'order', 'visible', 'opacity', 'blend', 'mesh', 'alternatives']);
    const id = c.string(raw, 'id', p, { nonEmpty: true });
    if (id !== undefined) {
      if (seen.has(id)) c.fail(`${p}.id`, `duplicate layer id "${id}" (also layers[${seen.get(id)}])`);
      seen.set(id, i);
    }
    const image = c.string(raw, 'image', p, { nonEmpty: true, maxChars: LIMITS.imageRefChars });
    const x = c.number(raw, 'x', p, { min: -bound, max: bound });
    const y = c.number(raw, 'y', p, { min: -bound, max: bound });
    const name = c.string(raw, 'name', p, { optional: true });
    let parent: string | null = null;
    if (raw.parent !== null && raw.parent !== undefined) parent = c.string(raw, 'parent', p) ?? null;
    const order = c.number(raw, 'order', p, { optional: true }) ?? i;
    const visible = c.boolean(raw, 'visible', p, { optional: true });
    const opacity = c.number(raw, 'opacity', p, { optional: true, min: 0, max: 1 });
    const blend = c.oneOf(raw, 'blend', p, BLENDS, { optional: true });
    let mesh: LayerDef['mesh'];
    if (raw.mesh !== undefined && c.isObject(raw.mesh, `${p}.mesh`)) {
      c.noUnknownKeys(raw.mesh, `${p}.mesh`, ['spacing', 'dilate', 'alphaThreshold']);
      mesh = {};
      const spacing = c.number(raw.mesh, 'spacing', `${p}.mesh`, { optional: true, min: 2, max: 1000 });
      const dilate = c.number(raw.mesh, 'dilate', `${p}.mesh`, { optional: true, min: 0, max: 64 });
      const alphaThreshold = c.number(raw.mesh, 'alphaThreshold', `${p}.mesh`, { optional: true, min: 0, max: 254, integer: true });
      if (spacing !== undefined) mesh.spacing = spacing;
      if (dilate !== undefined) mesh.dilate = dilate;
      if (alphaThreshold !== undefined) mesh.alphaThreshold = alphaThreshold;
    }
    const alternatives = raw.alternatives === undefined ? undefined : checkAlternatives(raw.alternatives, c, `${p}.alternatives`);
    if (id === undefined || image === undefined || x === undefined || y === undefined) return;
    const layer: LayerDef = { id, image, x, y, parent, order };
    if (alternatives) layer.alternatives = alternatives;
    if (name !== undefined) layer.name = name;
    if (visible !== undefined) layer.visible = visible;
    if (opacity !== undefined) layer.opacity = opacity;
    if (blend !== undefined) layer.blend = blend;
    if (mesh) layer.mesh = mesh;
    out.push(layer);
  });
  // The tree: the stage is its root; top-level layers ("parent": null) hang from the stage, every
  // other layer from exactly one existing layer, and there are no cycles.
  const byId = new Map(out.map((l) => [l.id, l]));
  const index = new Map(out.map((l) => [l.id, value.findIndex((r) => (r as { id?: unknown })?.id === l.id)]));
  if (out.length > 0 && !out.some((l) => l.parent === null)) c.fail('layers', 'no top-level layer: at least one layer must have "parent": null (the stage is the root of the tree)');
  for (const l of out) {
    if (l.parent === null) continue;
    const p = `layers[${index.get(l.id)}].parent`;
    if (l.parent === l.id) c.fail(p, `layer "${l.id}" cannot be its own parent`);
    else if (!byId.has(l.parent)) c.fail(p, `no layer "${l.parent}"`);
  }
  for (const l of out) {
    const visited = new Set<string>();
    let cur: LayerDef | undefined = l;
    while (cur && cur.parent !== null) {
      if (visited.has(cur.id)) {
        const ids = [...visited];
        c.fail(`layers[${index.get(l.id)}].parent`, `layer "${l.id}" is in a parent cycle (${ids.slice(0, 6).map(quote).join(' → ')}${ids.length > 6 ? ` → … ${ids.length - 6} more` : ''})`);
        break;
      }
      visited.add(cur.id);
      cur = byId.get(cur.parent);
    }
  }
  return out;
}

/** A layer's swap set: ids unique within the layer, each with an image. */
function checkAlternatives(value: unknown, c: Checker, p: string): AlternativeDef[] {
  if (!c.list(value, p, LIMITS.alternativesPerLayer, 'alternatives')) return [];
  const out: AlternativeDef[] = [];
  const seen = new Map<string, number>();
  value.forEach((raw, j) => {
    const q = `${p}[${j}]`;
    if (!c.isObject(raw, q)) return;
    c.noUnknownKeys(raw, q, ['id', 'name', 'image']);
    const id = c.string(raw, 'id', q, { nonEmpty: true });
    if (id !== undefined) {
      if (seen.has(id)) c.fail(`${q}.id`, `duplicate alternative id "${id}" (also ${p}[${seen.get(id)}])`);
      seen.set(id, j);
    }
    const image = c.string(raw, 'image', q, { nonEmpty: true, maxChars: LIMITS.imageRefChars });
    const name = c.string(raw, 'name', q, { optional: true });
    if (id !== undefined && image !== undefined) out.push({ id, image, ...(name !== undefined ? { name } : {}) });
  });
  return out;
}

/** Triggers: unique ids and keys, a real layer, and for a swap one of its alternatives. */
function checkTriggers(value: unknown, c: Checker, layers: LayerDef[]): TriggerDef[] {
  if (!c.list(value, 'triggers', LIMITS.triggers, 'triggers')) return [];
  const out: TriggerDef[] = [];
  const ids = new Map<string, number>();
  const keys = new Map<string, number>();
  const layerById = new Map(layers.map((l) => [l.id, l]));
  value.forEach((raw, i) => {
    const p = `triggers[${i}]`;
    if (!c.isObject(raw, p)) return;
    c.noUnknownKeys(raw, p, ['id', 'name', 'key', 'mode', 'action', 'layer', 'alternative']);
    const id = c.string(raw, 'id', p, { nonEmpty: true });
    if (id !== undefined) {
      if (ids.has(id)) c.fail(`${p}.id`, `duplicate trigger id "${id}" (also triggers[${ids.get(id)}])`);
      ids.set(id, i);
    }
    const name = c.string(raw, 'name', p, { optional: true });
    const key = c.string(raw, 'key', p, { optional: true, nonEmpty: true });
    if (key !== undefined) {
      if (key.length > 32) c.fail(`${p}.key`, `expected a key name (KeyboardEvent.key) of at most 32 characters, got ${key.length}`);
      else if (keys.has(key.toLowerCase())) c.fail(`${p}.key`, `key ${quote(key)} already fires triggers[${keys.get(key.toLowerCase())}]; a key fires one trigger`);
      keys.set(key.toLowerCase(), i);
    }
    const mode = c.oneOf(raw, 'mode', p, ['momentary', 'latched'] as const);
    const action = c.oneOf(raw, 'action', p, ['swap', 'toggle'] as const);
    const layerId = c.string(raw, 'layer', p, { nonEmpty: true });
    const layer = layerId === undefined ? undefined : layerById.get(layerId);
    if (layerId !== undefined && !layer) c.fail(`${p}.layer`, `no layer ${quote(layerId)}`);
    let alternative: string | undefined;
    if (action === 'swap') {
      alternative = c.string(raw, 'alternative', p, { nonEmpty: true });
      if (alternative !== undefined && layer && !layer.alternatives?.some((a) => a.id === alternative)) {
        c.fail(`${p}.alternative`, `layer "${layer.id}" has no alternative ${quote(alternative)}${layer.alternatives?.length ? ` (it has ${layer.alternatives.slice(0, 8).map((a) => quote(a.id)).join(', ')})` : ' (it has no swap set)'}`);
      }
    } else if (raw.alternative !== undefined) c.fail(`${p}.alternative`, 'only swap triggers name an alternative (this one toggles the layer)');
    if (id === undefined || !mode || !action || layerId === undefined || (action === 'swap' && alternative === undefined)) return;
    out.push({ id, mode, action, layer: layerId, ...(alternative !== undefined ? { alternative } : {}), ...(key !== undefined ? { key } : {}), ...(name !== undefined ? { name } : {}) });
  });
  return out;
}

/** The string ids of a raw list's entries. */
function rawIds(value: unknown): string[] {
  return Array.isArray(value) ? value.flatMap((v) => (typeof (v as { id?: unknown })?.id === 'string' ? [(v as { id: string }).id] : [])) : [];
}

function tooMany(value: unknown, max: number): boolean {
  return Array.isArray(value) && value.length > max;
}

function checkHandles(value: unknown, c: Checker, layers: LayerDef[], layerIds: Set<string> | null, bound: number): HandleDef[] {
  if (value === undefined) return [];
  if (!c.list(value, 'handles', LIMITS.handles, 'handles')) return [];
  const perLayer = new Map<string, number>();
  const out: HandleDef[] = [];
  const seen = new Map<string, number>();
  const attachmentOf = new Map<string, number>();
  const layerById = new Map(layers.map((l) => [l.id, l]));
  value.forEach((raw, i) => {
    const p = `handles[${i}]`;
    if (!c.isObject(raw, p)) return;
    c.noUnknownKeys(raw, p, ['id', 'kind', 'layer', 'x', 'y', 'attach', 'tags', 'name']);
    const id = c.string(raw, 'id', p, { nonEmpty: true });
    if (id !== undefined) {
      if (seen.has(id)) c.fail(`${p}.id`, `duplicate handle id "${id}" (also handles[${seen.get(id)}])`);
      seen.set(id, i);
    }
    const kind = c.oneOf(raw, 'kind', p, HANDLE_KINDS);
    const layer = c.string(raw, 'layer', p, { nonEmpty: true });
    if (layer !== undefined && layerIds && !layerIds.has(layer)) c.fail(`${p}.layer`, `no layer "${layer}"`);
    if (layer !== undefined) {
      const n = (perLayer.get(layer) ?? 0) + 1;
      perLayer.set(layer, n);
      if (n === LIMITS.handlesPerLayer + 1) c.fail(`${p}.layer`, `layer "${layer}" has more than ${LIMITS.handlesPerLayer} handles`);
    }
    const x = c.number(raw, 'x', p, { min: -bound, max: bound });
    const y = c.number(raw, 'y', p, { min: -bound, max: bound });
    const name = c.string(raw, 'name', p, { optional: true });
    const h: Partial<HandleDef> = { id, kind, layer, x, y };
    if (kind === 'attachment') {
      h.attach = c.oneOf(raw, 'attach', p, ['hinge', 'weld'] as const);
      if (layer !== undefined && layerById.get(layer)?.parent === null) {
        c.fail(`${p}.layer`, `attachment on the top-level layer "${layer}": attachments tie a child layer to its parent layer`);
      }
      if (layer !== undefined) {
        if (attachmentOf.has(layer)) c.fail(p, `layer "${layer}" already has an attachment (handles[${attachmentOf.get(layer)}]); a layer has one parent and one attachment`);
        attachmentOf.set(layer, i);
      }
    } else if (raw.attach !== undefined) {
      c.fail(`${p}.attach`, `only attachment handles have "attach" (this is ${aKind(kind ?? 'other')} handle)`);
    }
    if (raw.tags !== undefined) {
      if (kind !== 'response') c.fail(`${p}.tags`, `only response handles have tags (this is ${aKind(kind ?? 'other')} handle)`);
      else if (c.list(raw.tags, `${p}.tags`, 3 * TAGS.length, 'tags')) {
        const tags: HandleDef['tags'] = [];
        raw.tags.forEach((t, j) => {
          if (!TAGS.includes(t as (typeof TAGS)[number])) c.fail(`${p}.tags[${j}]`, `expected one of ${TAGS.join(', ')}, got ${describe(t)}`);
          else if (!tags.includes(t as (typeof TAGS)[number])) tags.push(t as (typeof TAGS)[number]);
        });
        h.tags = tags;
      }
    } else if (kind === 'response') h.tags = [];
    if (name !== undefined) h.name = name;
    if (id !== undefined && kind !== undefined && layer !== undefined && x !== undefined && y !== undefined) out.push(h as HandleDef);
  });
  return out;
}

function checkParams(value: unknown, c: Checker, p: string): RigParams {
  const params: RigParams = {};
  if (value === undefined) return params;
  if (!c.isObject(value, p)) return params;
  c.noUnknownKeys(value, p, Object.keys(RIG_PARAM_RANGES));
  for (const key of ['stretchiness', 'followStrength', 'restStrength'] as const) {
    const v = c.number(value, key, p, { optional: true, ...RIG_PARAM_RANGES[key] });
    if (v !== undefined) params[key] = v;
  }
  if (value.followReturnDuration === null) params.followReturnDuration = null;
  else {
    const v = c.number(value, 'followReturnDuration', p, { optional: true, min: 0 });
    if (v !== undefined) params.followReturnDuration = v;
  }
  return params;
}

function checkHandleList(value: unknown, c: Checker, p: string, handles: Map<string, HandleDef>, want: (h: HandleDef) => string | null): string[] {
  if (!c.list(value, p, LIMITS.handlesPerRig, 'handles')) return [];
  const out: string[] = [];
  const listed = new Set<string>();
  value.forEach((v, i) => {
    if (typeof v !== 'string') return c.fail(`${p}[${i}]`, `expected a handle id, got ${describe(v)}`);
    const h = handles.get(v);
    if (!h) return c.fail(`${p}[${i}]`, `no handle ${quote(v)}`);
    if (listed.has(v)) return c.fail(`${p}[${i}]`, `handle "${v}" is listed twice`);
    listed.add(v);
    const problem = want(h);
    if (problem) return c.fail(`${p}[${i}]`, problem);
    out.push(v);
  });
  return out;
}

function checkRigs(value: unknown, c: Checker, handles: Map<string, HandleDef>): RigDef[] {
  if (!c.list(value, 'rigs', LIMITS.rigs, 'rigs')) return [];
  const out: RigDef[] = [];
  const seen = new Set<string>();
  const originProblem = (h: HandleDef) => (ORIGIN_KINDS.has(h.kind) ? null : `handle "${h.id}" is ${aKind(h.kind)} handle; an origin must be an origin, control or attachment handle`);
  const responseProblem = (tag: 'trailing' | 'rest' | 'collision') => (h: HandleDef) =>
    h.kind !== 'response' ? `handle "${h.id}" is ${aKind(h.kind)} handle; expected a response handle tagged ${tag}` : h.tags?.includes(tag) ? null : `response handle "${h.id}" is not tagged "${tag}"`;
  value.forEach((raw, i) => {
    const p = `rigs[${i}]`;
    if (!c.isObject(raw, p)) return;
    const id = c.string(raw, 'id', p, { nonEmpty: true });
    if (id !== undefined) {
      if (seen.has(id)) c.fail(`${p}.id`, `duplicate rig id "${id}"`);
      seen.add(id);
    }
    const type = c.oneOf(raw, 'type', p, ['follow', 'rest', 'collision'] as const);
    const params = checkParams(raw.params, c, `${p}.params`);
    const enabled = c.boolean(raw, 'enabled', p, { optional: true });
    const name = c.string(raw, 'name', p, { optional: true });
    const gravity = c.oneOf(raw, 'gravity', p, ['drawn', 'sag'] as const, { optional: true });
    const base = { id: id ?? '', params, ...(enabled !== undefined ? { enabled } : {}), ...(name !== undefined ? { name } : {}), ...(gravity ? { gravity } : {}) };
    if (type === 'follow') {
      c.noUnknownKeys(raw, p, ['id', 'name', 'type', 'enabled', 'params', 'origin', 'handles', 'gravity']);
      let origin: string | null = null;
      if (raw.origin !== null && raw.origin !== undefined) {
        origin = checkHandleList([raw.origin], c, `${p}.origin`, handles, originProblem)[0] ?? null;
      }
      const list = checkHandleList(raw.handles, c, `${p}.handles`, handles, responseProblem('trailing'));
      if (id !== undefined) out.push({ ...base, type, origin, handles: list });
    } else if (type === 'rest') {
      c.noUnknownKeys(raw, p, ['id', 'name', 'type', 'enabled', 'params', 'structure', 'origins', 'handles', 'gravity']);
      const structure = c.oneOf(raw, 'structure', p, ['lattice', 'rope'] as const);
      const origins = raw.origins === undefined ? [] : checkHandleList(raw.origins, c, `${p}.origins`, handles, originProblem);
      const list = checkHandleList(raw.handles, c, `${p}.handles`, handles, responseProblem('rest'));
      if (id !== undefined && structure) out.push({ ...base, type, structure, origins, handles: list });
    } else if (type === 'collision') {
      c.noUnknownKeys(raw, p, ['id', 'name', 'type', 'enabled', 'params', 'closed', 'origins', 'handles', 'gravity']);
      const closed = c.boolean(raw, 'closed', p);
      const origins = raw.origins === undefined ? [] : checkHandleList(raw.origins, c, `${p}.origins`, handles, originProblem);
      const list = checkHandleList(raw.handles, c, `${p}.handles`, handles, responseProblem('collision'));
      // Too few boundary handles is not an error (a rig is built click by click): rigWarnings
      // reports it and the rig does nothing until it has enough.
      if (id !== undefined && closed !== undefined) out.push({ ...base, type, closed, origins, handles: list });
    }
  });
  return out;
}

function checkGroups(value: unknown, c: Checker, handles: Map<string, HandleDef>, rigIds: Set<string>): HandleGroupDef[] {
  if (!c.list(value, 'groups', LIMITS.groups, 'groups')) return [];
  const out: HandleGroupDef[] = [];
  value.forEach((raw, i) => {
    const p = `groups[${i}]`;
    if (!c.isObject(raw, p)) return;
    c.noUnknownKeys(raw, p, ['id', 'name', 'handles', 'overrides']);
    const id = c.string(raw, 'id', p, { nonEmpty: true });
    const name = c.string(raw, 'name', p, { optional: true });
    const list = checkHandleList(raw.handles, c, `${p}.handles`, handles, () => null);
    const overrides: Record<string, RigParams> = {};
    if (raw.overrides !== undefined && c.isObject(raw.overrides, `${p}.overrides`)) {
      const entries = Object.entries(raw.overrides);
      if (entries.length > LIMITS.overridesPerGroup) c.fail(`${p}.overrides`, `expected at most ${LIMITS.overridesPerGroup} overrides, got ${entries.length}`);
      else
        for (const [rig, params] of entries) {
          const rp = joinPath(`${p}.overrides`, rig);
          if (rig !== '*' && !rigIds.has(rig)) c.fail(rp, `no rig ${quote(rig)} (use a rig id or "*")`);
          overrides[rig] = checkParams(params, c, rp);
        }
    }
    if (id !== undefined) out.push({ id, handles: list, overrides, ...(name !== undefined ? { name } : {}) });
  });
  return out;
}

function checkForces(value: unknown, c: Checker): ForcesDef {
  const out: ForcesDef = {};
  if (!c.isObject(value, 'forces')) return out;
  c.noUnknownKeys(value, 'forces', ['gravity', 'wind']);
  if (value.gravity !== undefined && c.isObject(value.gravity, 'forces.gravity')) {
    const magnitude = c.number(value.gravity, 'magnitude', 'forces.gravity', { min: 0, max: 100000 });
    const direction = c.number(value.gravity, 'direction', 'forces.gravity', ANGLE);
    if (magnitude !== undefined && direction !== undefined) out.gravity = { magnitude, direction };
  }
  if (value.wind !== undefined && c.isObject(value.wind, 'forces.wind')) {
    const speed = c.number(value.wind, 'speed', 'forces.wind', { min: 0, max: 100000 });
    const direction = c.number(value.wind, 'direction', 'forces.wind', ANGLE);
    const randomness = c.number(value.wind, 'randomness', 'forces.wind', { min: 0, max: 1 });
    if (speed !== undefined && direction !== undefined && randomness !== undefined) out.wind = { speed, direction, randomness };
  }
  return out;
}

function checkEmitters(value: unknown, c: Checker, bound: number): EmitterDef[] {
  if (!c.list(value, 'emitters', LIMITS.emitters, 'emitters')) return [];
  const out: EmitterDef[] = [];
  let alive = 0;
  value.forEach((raw, i) => {
    const p = `emitters[${i}]`;
    if (!c.isObject(raw, p)) return;
    c.noUnknownKeys(raw, p, ['id', 'name', 'a', 'b', 'direction', 'speed', 'rate', 'lifetime', 'radius', 'bounce', 'friction', 'image', 'enabled']);
    const id = c.string(raw, 'id', p, { nonEmpty: true });
    const a = c.vec2(raw.a, `${p}.a`, { min: -bound, max: bound });
    const b = c.vec2(raw.b, `${p}.b`, { min: -bound, max: bound });
    const direction = c.number(raw, 'direction', p, ANGLE);
    const speed = c.number(raw, 'speed', p, { min: 0, max: 100000 });
    const rate = c.number(raw, 'rate', p, { min: 0, max: 2000 });
    const lifetime = c.number(raw, 'lifetime', p, { min: 0, max: 600 });
    const radius = c.number(raw, 'radius', p, { min: 0.5, max: 500 });
    const bounce = c.number(raw, 'bounce', p, { optional: true, min: 0, max: 1 });
    const friction = c.number(raw, 'friction', p, { optional: true, min: 0, max: 1 });
    const image = c.string(raw, 'image', p, { optional: true, maxChars: LIMITS.imageRefChars });
    const enabled = c.boolean(raw, 'enabled', p, { optional: true });
    const name = c.string(raw, 'name', p, { optional: true });
    if (rate !== undefined && lifetime !== undefined) {
      const before = alive;
      alive += rate * lifetime;
      if (alive > LIMITS.particlesAlive && before <= LIMITS.particlesAlive) c.fail(p, `the emitters so far keep about ${Math.round(alive)} particles alive (rate × lifetime); at most ${LIMITS.particlesAlive}`);
    }
    if (id === undefined || !a || !b || direction === undefined || speed === undefined || rate === undefined || lifetime === undefined || radius === undefined) return;
    const e: EmitterDef = { id, a, b, direction, speed, rate, lifetime, radius };
    if (bounce !== undefined) e.bounce = bounce;
    if (friction !== undefined) e.friction = friction;
    if (image !== undefined) e.image = image;
    if (enabled !== undefined) e.enabled = enabled;
    if (name !== undefined) e.name = name;
    out.push(e);
  });
  return out;
}

function checkSimulation(value: unknown, c: Checker): SimulationDef | undefined {
  if (!c.isObject(value, 'simulation')) return undefined;
  c.noUnknownKeys(value, 'simulation', ['fps', 'substeps', 'seed', 'backend']);
  const fps = c.oneOf(value, 'fps', 'simulation', [24, 30, 60, 120] as const, { optional: true }) ?? DEFAULT_SIMULATION.fps;
  const substeps = c.number(value, 'substeps', 'simulation', { optional: true, integer: true, min: 1, max: MAX_SUBSTEPS }) ?? DEFAULT_SIMULATION.substeps;
  const seed = c.number(value, 'seed', 'simulation', { optional: true, integer: true, min: 0, max: 2 ** 32 - 1 }) ?? DEFAULT_SIMULATION.seed;
  const backend = c.oneOf(value, 'backend', 'simulation', ['planck', 'box2d3'] as const, { optional: true }) ?? DEFAULT_SIMULATION.backend;
  return { fps, substeps, seed, backend };
}
