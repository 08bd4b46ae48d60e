/**
 * A tiny schema checker that collects every problem with its JSON path instead of stopping at
 * the first. Used by the document, performance and take validators.
 */

export interface Problem {
  path: string;
  message: string;
}

export class ValidationError extends Error {
  readonly problems: Problem[];
  constructor(what: string, problems: Problem[]) {
    const shown = problems.slice(0, 20).map((p) => `  ${p.path}: ${p.message}`);
    if (problems.length > 20) shown.push(`  … and ${problems.length - 20} more`);
    super(`${what} is invalid (${problems.length} problem${problems.length === 1 ? '' : 's'}):\n${shown.join('\n')}`);
    this.name = 'ValidationError';
    this.problems = problems;
  }
}

export function describe(value: unknown): string {
  if (value === null) return 'null';
  if (Array.isArray(value)) return `an array of ${value.length}`;
  if (typeof value === 'number') return Number.isFinite(value) ? `the number ${value}` : String(value);
  if (typeof value === 'string') return value.length > 40 ? 'a long string' : `"${value}"`;
  return typeof value;
}

export function joinPath(base: string, key: string | number): string {
  if (typeof key === 'number') return `${base}[${key}]`;
  if (/^[A-Za-z_$][\w$]*$/.test(key)) return base ? `${base}.${key}` : key;
  return `${base}[${JSON.stringify(key)}]`;
}

/** Collects problems while walking a JSON value. */
export class Checker {
  readonly problems: Problem[] = [];

  fail(path: string, message: string): void {
    this.problems.push({ path: path || '(root)', message });
  }

  isObject(value: unknown, path: string): value is Record<string, unknown> {
    if (typeof value === 'object' && value !== null && !Array.isArray(value)) return true;
    this.fail(path, `expected an object, got ${describe(value)}`);
    return false;
  }

  isArray(value: unknown, path: string): value is unknown[] {
    if (Array.isArray(value)) return true;
    this.fail(path, `expected an array, got ${describe(value)}`);
    return false;
  }

  string(obj: Record<string, unknown>, key: string, path: string, opts: { optional?: boolean; nonEmpty?: boolean } = {}): string | undefined {
    const v = obj[key];
    const p = joinPath(path, key);
    if (v === undefined && opts.optional) return undefined;
    if (typeof v !== 'string') {
      this.fail(p, `expected a string, got ${v === undefined ? 'nothing' : describe(v)}`);
      return undefined;
    }
    if (opts.nonEmpty && v.length === 0) {
      this.fail(p, 'expected a non-empty string');
      return undefined;
    }
    return v;
  }

  number(
    obj: Record<string, unknown>,
    key: string,
    path: string,
    opts: { optional?: boolean; min?: number; max?: number; integer?: boolean; nullable?: boolean } = {},
  ): number | undefined {
    const v = obj[key];
    const p = joinPath(path, key);
    if (v === undefined && opts.optional) return undefined;
    if (v === null && opts.nullable) return undefined;
    return this.numberValue(v, p, opts);
  }

  numberValue(v: unknown, p: string, opts: { min?: number; max?: number; integer?: boolean } = {}): number | undefined {
    if (typeof v !== 'number' || !Number.isFinite(v)) {
      this.fail(p, `expected a finite number, got ${v === undefined ? 'nothing' : describe(v)}`);
      return undefined;
    }
    if (opts.integer && !Number.isInteger(v)) {
      this.fail(p, `expected a whole number, got ${v}`);
      return undefined;
    }
    if (opts.min !== undefined && v < opts.min) {
      this.fail(p, `expected at least ${opts.min}, got ${v}`);
      return undefined;
    }
    if (opts.max !== undefined && v > opts.max) {
      this.fail(p, `expected at most ${opts.max}, got ${v}`);
      return undefined;
    }
    return v;
  }

  boolean(obj: Record<string, unknown>, key: string, path: string, opts: { optional?: boolean } = {}): boolean | undefined {
    const v = obj[key];
    if (v === undefined && opts.optional) return undefined;
    if (typeof v !== 'boolean') {
      this.fail(joinPath(path, key), `expected true or false, got ${v === undefined ? 'nothing' : describe(v)}`);
      return undefined;
    }
    return v;
  }

  oneOf<T extends string | number>(obj: Record<string, unknown>, key: string, path: string, options: readonly T[], opts: { optional?: boolean } = {}): T | undefined {
    const v = obj[key];
    if (v === undefined && opts.optional) return undefined;
    if (!options.includes(v as T)) {
      this.fail(joinPath(path, key), `expected one of ${options.map((o) => JSON.stringify(o)).join(', ')}, got ${v === undefined ? 'nothing' : describe(v)}`);
      return undefined;
    }
    return v as T;
  }

  vec2(v: unknown, p: string): [number, number] | undefined {
    if (!Array.isArray(v) || v.length !== 2) {
      this.fail(p, `expected [x, y], got ${describe(v)}`);
      return undefined;
    }
    const x = this.numberValue(v[0], `${p}[0]`);
    const y = this.numberValue(v[1], `${p}[1]`);
    return x === undefined || y === undefined ? undefined : [x, y];
  }

  /** Warns about keys the format does not know (typos silently ignored are worse than an error). */
  noUnknownKeys(obj: Record<string, unknown>, path: string, known: readonly string[]): void {
    for (const k of Object.keys(obj)) {
      if (!known.includes(k)) this.fail(joinPath(path, k), `unknown field (expected one of ${known.join(', ')})`);
    }
  }
}

/** "a control handle", "an origin handle", "an attachment handle". */
export function aKind(kind: string): string {
  return `${/^[aeiou]/.test(kind) ? 'an' : 'a'} ${kind}`;
}
