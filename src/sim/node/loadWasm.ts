/** Node-only loading of the committed wasm (CLI, tests, benchmarks). */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { EbikeCore, instantiateEbikeSync } from '../wasm/ebikeCore.ts';

export const WASM_PATH = fileURLToPath(new URL('../../../public/wasm/ebike.wasm', import.meta.url));

let cached: WebAssembly.Module | undefined;

/** A fresh instance (its own memory) of the compiled module; compiling happens once. */
export function loadEbikeNode(path: string = WASM_PATH): EbikeCore {
  if (path !== WASM_PATH) return instantiateEbikeSync(new WebAssembly.Module(readFileSync(path)));
  cached ??= new WebAssembly.Module(readFileSync(path));
  return instantiateEbikeSync(cached);
}
