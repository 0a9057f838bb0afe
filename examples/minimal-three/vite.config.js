// chahan loads chahan.wasm with new URL('./chahan.wasm', import.meta.url): `vite build` copies
// it; the dev server must not pre-bundle the package (that would move the module away from it).
export default { optimizeDeps: { exclude: ['chahan'] }, build: { target: 'es2022' } };
