/** Takes: recorded performances (docs/takes.md). */
export * from './types';
export * from './identity';
export * from './validate';
export * from './replay';
export * from './record';
export * from './passes';
