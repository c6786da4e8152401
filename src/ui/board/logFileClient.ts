/**
 * Reads a replay file in its own worker (src/serial/logFileWorker.ts) and hands back the
 * records, or the message naming why the file is refused. A file over the limit is refused
 * before it is read. The worker ends with its job; stop() ends it early (a newer choice).
 */
import { logFileSizeProblem, unpackRecords, type LogFileRead } from '../../serial/logFileRead.ts';
import type { LogFileWorkerEvent } from '../../serial/logFileWorker.ts';

export class LogFileReader {
  private worker: Worker | undefined;
  private settle: ((r: LogFileRead | undefined) => void) | undefined;

  /** The file's records; undefined when stop() or a newer read superseded this one. */
  read(file: File): Promise<LogFileRead | undefined> {
    this.stop();
    const tooLarge = logFileSizeProblem(file.name, file.size);
    if (tooLarge) return Promise.resolve({ ok: false, message: tooLarge });
    const worker = new Worker(new URL('../../serial/logFileWorker.ts', import.meta.url), { type: 'module' });
    this.worker = worker;
    return new Promise((resolve) => {
      this.settle = resolve;
      const finish = (r: LogFileRead) => {
        if (this.worker !== worker) return;
        this.end();
        resolve(r);
      };
      worker.onmessage = (e: MessageEvent<LogFileWorkerEvent>) => {
        const m = e.data;
        if (m.type !== 'done') return finish({ ok: false, message: m.message });
        void unpackRecords(m.packed).then((records) => finish({ ok: true, records, note: m.note }));
      };
      worker.onerror = (e) => finish({ ok: false, message: `${file.name} could not be read: ${e.message || 'the reading worker failed'}` });
      worker.postMessage({ file });
    });
  }

  get busy(): boolean {
    return this.worker !== undefined;
  }

  stop(): void {
    const settle = this.settle;
    this.end();
    settle?.(undefined);
  }

  private end(): void {
    this.worker?.terminate();
    this.worker = undefined;
    this.settle = undefined;
  }
}
