/**
 * chahan.h, abi.ts and the module cannot drift (issue 17): the functions chahan.wasm exports,
 * those crates/chahan-capi/include/chahan.h declares and those abi.ts lists (REQUIRED_EXPORTS,
 * OPTIONAL_EXPORTS; tsc checks that list against the ChahanExports interface) are one set.
 * crates/chahan-capi/tests/c_abi.rs checks the header against libchahan.so the same way.
 */
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import { OPTIONAL_EXPORTS, REQUIRED_EXPORTS } from 'chahan';
import { wasmPath } from './wasm-module';

/** Names followed by `(` in the header: its function declarations. */
function headerFunctions(): string[] {
  const header = readFileSync(resolve(__dirname, '../../crates/chahan-capi/include/chahan.h'), 'utf8');
  return [...new Set([...header.matchAll(/\b(chahan_\w+)\s*\(/g)].map((m) => m[1]!))].sort();
}

/** The module's function exports (not memory, nor the linker's __data_end / __heap_base). */
function moduleFunctions(): string[] {
  const module = new WebAssembly.Module(readFileSync(wasmPath));
  return WebAssembly.Module.exports(module)
    .filter((e) => e.kind === 'function')
    .map((e) => e.name)
    .sort();
}

describe('the C ABI in three places', () => {
  it('chahan.h declares exactly the functions chahan.wasm exports', () => {
    expect(headerFunctions()).toEqual(moduleFunctions());
  });
  it('abi.ts lists exactly the functions chahan.wasm exports', () => {
    const listed = [...REQUIRED_EXPORTS, ...OPTIONAL_EXPORTS].filter((n) => n !== 'memory').sort();
    expect(listed).toEqual(moduleFunctions());
  });
});
