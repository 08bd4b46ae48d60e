/**
 * The backend-independent physics code, re-exported from its modules for existing importers:
 * validate.ts (input checks and normalised definitions), soft.ts (soft-constraint coefficients,
 * angle wrapping, substeps) and worldBase.ts (WorldBase: bookkeeping, kinematic targets, forces).
 */
export * from './validate';
export * from './soft';
export * from './worldBase';
