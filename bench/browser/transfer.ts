/**
 * Plain data with typed arrays <-> JSON-safe values, to hand prepared geometry from Node to the
 * browser bench page. Typed arrays become {"$typed": "<constructor>", "data": [...]} (JSON numbers
 * round-trip float64 exactly); an object met twice becomes {"$same": "<path>"} so shared objects
 * (a layer's `full` and `primary` weights) stay shared.
 */
type Typed = Float64Array | Float32Array | Int32Array | Uint32Array | Uint16Array | Uint8Array;
const TYPED: Record<string, new (a: number[]) => Typed> = { Float64Array, Float32Array, Int32Array, Uint32Array, Uint16Array, Uint8Array };

export function encode(value: unknown, seen = new Map<object, string>(), path = '$'): unknown {
  if (value === null || typeof value !== 'object') return value;
  const again = seen.get(value);
  if (again) return { $same: again };
  seen.set(value, path);
  if (ArrayBuffer.isView(value)) return { $typed: value.constructor.name, data: Array.from(value as Typed) };
  if (value instanceof Map) return { $map: [...value.entries()].map(([k, v], i) => [k, encode(v, seen, `${path}.m${i}`)]) };
  if (Array.isArray(value)) return value.map((v, i) => encode(v, seen, `${path}[${i}]`));
  const out: Record<string, unknown> = {};
  for (const [k, v] of Object.entries(value)) out[k] = encode(v, seen, `${path}.${k}`);
  return out;
}

export function decode(value: unknown, seen = new Map<string, unknown>(), path = '$'): unknown {
  if (value === null || typeof value !== 'object') return value;
  const v = value as Record<string, unknown>;
  if (typeof v.$same === 'string') return seen.get(v.$same);
  let out: unknown;
  if (typeof v.$typed === 'string') out = new TYPED[v.$typed](v.data as number[]);
  else if (Array.isArray(v.$map)) out = new Map((v.$map as [unknown, unknown][]).map(([k, x], i) => [k, decode(x, seen, `${path}.m${i}`)]));
  else if (Array.isArray(value)) {
    const arr: unknown[] = [];
    seen.set(path, arr);
    value.forEach((x, i) => arr.push(decode(x, seen, `${path}[${i}]`)));
    return arr;
  } else {
    const obj: Record<string, unknown> = {};
    seen.set(path, obj);
    for (const [k, x] of Object.entries(v)) obj[k] = decode(x, seen, `${path}.${k}`);
    return obj;
  }
  seen.set(path, out);
  return out;
}
