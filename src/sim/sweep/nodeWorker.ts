/**
 * A sweep pool's worker thread in Node (nodePool.ts): the wasm plant and a BatchSession. The
 * pool hands it the compiled wasm module (workerData.wasmModule), so no worker compiles or reads
 * it again and the thread needs no path to it (it may run from a bundle elsewhere:
 * nodeWorkerBundle.ts); without one it loads the committed file.
 */
import { parentPort, workerData } from 'node:worker_threads';
import { loadEbikeNode } from '../node/loadWasm.ts';
import { instantiateEbikeSync } from '../wasm/ebikeCore.ts';
import { BatchSession } from '../worker/batchSession.ts';
import { errorEventOf } from '../worker/batchErrors.ts';

const port = parentPort!;
const given = (workerData as { wasmModule?: WebAssembly.Module } | null | undefined)?.wasmModule;
let session: BatchSession | undefined;
try {
  session = new BatchSession(given ? instantiateEbikeSync(given) : loadEbikeNode());
} catch (e) {
  port.postMessage(errorEventOf(e));
}
port.on('message', (msg: unknown) => {
  session?.handle(msg, (out) => {
    for (const { event, transfer } of out.posts) port.postMessage(event, transfer);
  });
});
