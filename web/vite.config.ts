import { fileURLToPath } from 'node:url';
import { defineConfig, type Plugin } from 'vitest/config';

/** Writes precache.json: the bundle's files, which the service worker (public/sw.js) caches. */
function precacheList(): Plugin {
  return {
    name: 'chahan-precache',
    apply: 'build',
    generateBundle(_options, bundle) {
      const files = Object.keys(bundle).filter((f) => !f.endsWith('.map')).sort();
      this.emitFile({ type: 'asset', fileName: 'precache.json', source: JSON.stringify({ files }, null, 1) });
    },
  };
}

// base './' so that dist/ works from any path (a static host subfolder, file servers for phones).
export default defineConfig({
  base: './',
  publicDir: 'public',
  plugins: [precacheList()],
  // The one binding: the npm package's sources (packages/chahan), not a copy.
  resolve: {
    alias: [
      { find: /^chahan$/, replacement: fileURLToPath(new URL('../packages/chahan/src/index.ts', import.meta.url)) },
      // The app serves chahan.wasm itself (public/, precached): the package's default location
      // (next to its module, dist/chahan.wasm) does not exist in its sources.
      { find: /^\.\/default-wasm\.js$/, replacement: fileURLToPath(new URL('./src/wasm/default-wasm.ts', import.meta.url)) },
    ],
  },
  build: {
    target: 'es2022',
    // three.js alone is ~600 kB minified; that is expected, not a problem worth a warning.
    chunkSizeWarningLimit: 1500,
  },
  server: { host: '127.0.0.1' },
  preview: { host: '127.0.0.1' },
  test: {
    include: ['test/**/*.test.ts'],
    environment: 'node',
  },
});
