import { ValidationError } from '../../src/core/format/check';

/** The problems a call refuses with (it must throw a ValidationError). */
export function problems(fn: () => unknown): { path: string; message: string }[] {
  try {
    fn();
  } catch (e) {
    if (e instanceof ValidationError) return e.problems;
    throw e;
  }
  throw new Error('expected a ValidationError');
}
