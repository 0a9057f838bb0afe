/** The app's chahan.wasm (public/chahan.wasm, next to index.html): the package's default location in this build. */
export function defaultWasmUrl(): URL {
  return new URL('chahan.wasm', document.baseURI);
}
