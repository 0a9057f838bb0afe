// chahan loads chahan.wasm with new URL('./chahan.wasm', import.meta.url): `vite build` copies
// it; the dev server must not pre-bundle the package (that would move the module away from it).
// Linked from this repository (file:../../packages/chahan), the package lies outside this
// folder: one three.js (dedupe), and the dev server may serve its files (fs.allow).
export default {
  optimizeDeps: { exclude: ['chahan'] },
  resolve: { dedupe: ['three'] },
  server: { fs: { allow: ['.', '../../packages/chahan'] } },
  build: { target: 'es2022', chunkSizeWarningLimit: 1000 },
};
