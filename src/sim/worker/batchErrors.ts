/** A worker that could not start (the wasm did not load): one error event for the pool. */
import type { BatchEvent } from './batchSession.ts';

export const errorEventOf = (e: unknown): BatchEvent => ({
  type: 'error',
  message: `sweep worker could not start: ${e instanceof Error ? e.message : String(e)}`,
});
