/**
 * A tiny schema checker that collects every problem with its JSON path instead of stopping at
 * the first. Used by the document, performance and take validators.
 */

export interface Problem {
  path: string;
  message: string;
}

import { LIMITS, quote } from './limits';

export class ValidationError extends Error {
  readonly problems: Problem[];
  /** `total` counts problems found beyond those kept in `problems` (a Checker keeps the first MAX_KEPT_PROBLEMS). */
  constructor(what: string, problems: Problem[], total = problems.length) {
    const shown = problems.slice(0, 20).map((p) => `  ${p.path}: ${p.message}`);
    if (total > 20) shown.push(`  … and ${total - 20} more`);
    super(`${what} is invalid (${total} problem${total === 1 ? '' : 's'}):\n${shown.join('\n')}`);
    this.name = 'ValidationError';
    this.problems = problems;
  }
}

/** What a value is, for a message: never "undefined", never a bare NaN, never a huge string. */
export function describe(value: unknown): string {
  if (value === undefined) return 'nothing';
  if (value === null) return 'null';
  if (Array.isArray(value)) return `an array of ${value.length}`;
  if (typeof value === 'number') return Number.isFinite(value) ? `the number ${value}` : `the non-finite number ${String(value)}`;
  if (typeof value === 'string') return value.length > 40 ? `a string of ${value.length} characters` : quote(value);
  if (typeof value === 'object') return 'an object';
  return typeof value;
}

export function joinPath(base: string, key: string | number): string {
  if (typeof key === 'number') return `${base}[${key}]`;
  if (/^[A-Za-z_$][\w$]*$/.test(key) && key.length <= 40) return base ? `${base}.${key}` : key;
  return `${base}[${quote(key)}]`;
}

/** A document can hold millions of mistakes; the first this many are kept, the rest only counted. */
export const MAX_KEPT_PROBLEMS = 1000;

/** Collects problems while walking a JSON value. */
export class Checker {
  readonly problems: Problem[] = [];
  /** Every problem found, kept or not. */
  total = 0;

  fail(path: string, message: string): void {
    this.total++;
    if (this.problems.length < MAX_KEPT_PROBLEMS) this.problems.push({ path: path || '(root)', message });
  }

  /** Throws the problems found, if any. */
  throwIfAny(what: string): void {
    if (this.total > 0) throw new ValidationError(what, this.problems, this.total);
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

  /** A string of at most `maxChars` characters (LIMITS.idChars unless told). */
  string(obj: Record<string, unknown>, key: string, path: string, opts: { optional?: boolean; nonEmpty?: boolean; maxChars?: number } = {}): string | undefined {
    const v = obj[key];
    const p = joinPath(path, key);
    if (v === undefined && opts.optional) return undefined;
    if (typeof v !== 'string') {
      this.fail(p, `expected a string, got ${describe(v)}`);
      return undefined;
    }
    if (opts.nonEmpty && v.length === 0) {
      this.fail(p, 'expected a non-empty string');
      return undefined;
    }
    const max = opts.maxChars ?? LIMITS.idChars;
    if (v.length > max) {
      this.fail(p, `expected at most ${max} characters, got ${v.length}`);
      return undefined;
    }
    return v;
  }

  /** An array of at most `max` entries (larger ones are not walked); `what` names them ("layers"). */
  list(value: unknown, path: string, max: number, what: string): value is unknown[] {
    if (!this.isArray(value, path)) return false;
    if (value.length <= max) return true;
    this.fail(path, `expected at most ${max} ${what}, got ${value.length}`);
    return false;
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
      this.fail(p, `expected a finite number, got ${describe(v)}`);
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
      this.fail(joinPath(path, key), `expected true or false, got ${describe(v)}`);
      return undefined;
    }
    return v;
  }

  oneOf<T extends string | number>(obj: Record<string, unknown>, key: string, path: string, options: readonly T[], opts: { optional?: boolean } = {}): T | undefined {
    const v = obj[key];
    if (v === undefined && opts.optional) return undefined;
    if (!options.includes(v as T)) {
      this.fail(joinPath(path, key), `expected one of ${options.map((o) => JSON.stringify(o)).join(', ')}, got ${describe(v)}`);
      return undefined;
    }
    return v as T;
  }

  vec2(v: unknown, p: string, opts: { min?: number; max?: number } = {}): [number, number] | undefined {
    if (!Array.isArray(v) || v.length !== 2) {
      this.fail(p, `expected [x, y], got ${describe(v)}`);
      return undefined;
    }
    const x = this.numberValue(v[0], `${p}[0]`, opts);
    const y = this.numberValue(v[1], `${p}[1]`, opts);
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
