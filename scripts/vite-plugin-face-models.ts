/**
 * Vite plugin: serves the face tracker's model files from the installed npm package
 * (@vladmandic/face-api/model) at `face-models/`, in the dev server and in the build, so the app
 * never fetches a model from anywhere else (docs/face.md). Only the models the tracker uses.
 */
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import type { Plugin } from 'vite';

/** The models src/face/tracker.ts loads: a detector and the two landmark nets. */
export const FACE_MODELS = ['tiny_face_detector_model', 'face_landmark_68_model', 'face_landmark_68_tiny_model'];

export function faceModelFiles(): string[] {
  return FACE_MODELS.flatMap((m) => [`${m}-weights_manifest.json`, `${m}.bin`]);
}

function modelDir(): string {
  const require = createRequire(import.meta.url);
  return join(dirname(require.resolve('@vladmandic/face-api/package.json')), 'model');
}

export function faceModelsPlugin(): Plugin {
  return {
    name: 'secondary-motion:face-models',
    configureServer(server) {
      const files = new Set(faceModelFiles());
      server.middlewares.use((req, res, next) => {
        const m = /\/face-models\/([^/?#]+)$/.exec(req.url?.split('?')[0] ?? '');
        if (!m || !files.has(m[1])) return next();
        res.setHeader('Content-Type', m[1].endsWith('.json') ? 'application/json' : 'application/octet-stream');
        res.end(readFileSync(join(modelDir(), m[1])));
      });
    },
    generateBundle() {
      for (const f of faceModelFiles()) this.emitFile({ type: 'asset', fileName: `face-models/${f}`, source: readFileSync(join(modelDir(), f)) });
    },
  };
}
