/**
 * Where chahan.wasm is by default: next to this module (dist/chahan.wasm). Its own module so
 * that bundlers see the `new URL(..., import.meta.url)` pattern they copy assets for, and so
 * that the web app, which builds the package from source and serves the module itself,
 * can point it elsewhere (web/vite.config.ts).
 */
export function defaultWasmUrl(): URL {
  return new URL('./chahan.wasm', import.meta.url);
}
