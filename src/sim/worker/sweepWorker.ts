/**
 * A sweep pool's module Worker in the page: loads the wasm plant and hands every message to a
 * BatchSession, posting each event with its own transfer list. The pool is sweep/browserPool.ts.
 */
import { errorEventOf } from './batchErrors.ts';
import { BatchSession, type BatchEvent } from './batchSession.ts';
import type { Outgoing } from '../schedulerProtocol.ts';
import { loadEbikeBrowser } from '../wasm/loadBrowser.ts';

const scope = self as unknown as DedicatedWorkerGlobalScope;
const post = (out: Outgoing<BatchEvent>): void => {
  for (const { event, transfer } of out.posts) scope.postMessage(event, transfer);
};

const session = loadEbikeBrowser().then((core) => new BatchSession(core));
session.catch((e: unknown) => scope.postMessage(errorEventOf(e)));

scope.onmessage = (event: MessageEvent<unknown>) => {
  session.then(
    (s) => s.handle(event.data, post),
    (e: unknown) => scope.postMessage(errorEventOf(e)),
  );
};
