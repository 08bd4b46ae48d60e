import { defineConfig } from 'vite';
import react from '@vitejs/plugin-react';
import { offlinePlugin } from './scripts/vite-plugin-offline.ts';
import { faceModelsPlugin } from './scripts/vite-plugin-face-models.ts';

// Cross-origin isolation gives the page precise performance.now() (the HUD's timings).
const isolation = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

export default defineConfig({
  plugins: [react(), faceModelsPlugin(), offlinePlugin()],
  base: './',
  server: { headers: isolation },
  preview: { headers: isolation },
  worker: { format: 'es' },
  build: {
    target: 'es2022',
    chunkSizeWarningLimit: 4000,
    // live.html: the stage alone, driven from the editor (docs/live-output.md).
    // render.html: a fixed-size stage with the takes panel, for automated performances and export.
    rollupOptions: { input: { main: 'index.html', render: 'render.html', live: 'live.html' } },
  },
});
