import { ValidationError } from '../../src/core/format/check';

/** The problems a ValidationError reports (fails when `fn` does not throw one). */
export function problems(fn: () => unknown): { path: string; message: string }[] {
  try {
    fn();
  } catch (e) {
    if (e instanceof ValidationError) return e.problems;
    throw e;
  }
  throw new Error('expected a ValidationError');
}
