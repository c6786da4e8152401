/**
 * The log-file Worker: reads a replay file (logFileRead.ts) off the page's main thread, so a
 * 50 MB capture never freezes the page (or starves the link's watchdog). One job per worker.
 */
/// <reference lib="webworker" />
import { packRecords, readLogFile } from './logFileRead.ts';

export interface LogFileJob {
  file: File;
}

export type LogFileWorkerEvent =
  | { type: 'done'; packed: import('./logFileRead.ts').PackedRecords; note: string }
  | { type: 'refused'; message: string }
  | { type: 'error'; message: string };

const scope = self as unknown as DedicatedWorkerGlobalScope;

scope.onmessage = async (e: MessageEvent<LogFileJob>) => {
  const { file } = e.data;
  try {
    const read = readLogFile(file.name, new Uint8Array(await file.arrayBuffer()));
    if (!read.ok) return scope.postMessage({ type: 'refused', message: read.message } satisfies LogFileWorkerEvent);
    // A replay plays the board's lines only: the page's own (Q, K, P) need not cross.
    const { packed, transfer } = packRecords(read.records.filter((r) => r.direction === 'in'));
    scope.postMessage({ type: 'done', packed, note: read.note } satisfies LogFileWorkerEvent, transfer);
  } catch (err) {
    scope.postMessage({ type: 'error', message: `${file.name} could not be read: ${err instanceof Error ? err.message : String(err)}` } satisfies LogFileWorkerEvent);
  }
};
