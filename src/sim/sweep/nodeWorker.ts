/** A sweep pool's worker thread in Node (nodePool.ts): the wasm plant and a BatchSession. */
import { parentPort } from 'node:worker_threads';
import { loadEbikeNode } from '../node/loadWasm.ts';
import { BatchSession } from '../worker/batchSession.ts';
import { errorEventOf } from '../worker/batchErrors.ts';

const port = parentPort!;
let session: BatchSession | undefined;
try {
  session = new BatchSession(loadEbikeNode());
} catch (e) {
  port.postMessage(errorEventOf(e));
}
port.on('message', (msg: unknown) => {
  session?.handle(msg, (out) => {
    for (const { event, transfer } of out.posts) port.postMessage(event, transfer);
  });
});
