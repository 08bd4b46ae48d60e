/** Error type for mesh construction problems that the caller should show to the user. */
export class MeshError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'MeshError';
  }
}
