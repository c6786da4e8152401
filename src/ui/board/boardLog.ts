/**
 * The persisted serial log of the board panel: a TelemetryLog (src/serial/telemetryLog.ts)
 * on IndexedDB, restored at start, or in memory when storage is unavailable (then said
 * once). Connection events carry page milliseconds (performance.now(), which restarts at
 * every load), so records are stamped in Unix milliseconds (performance.timeOrigin + t):
 * a log restored from an earlier visit then stays in time order with this visit's lines,
 * which fromCsv and replay need, and the CSV's time_ms says when a line really came.
 */
import { IndexedDbLogStore } from '../../serial/indexedDbLogStore.ts';
import { TelemetryLog, type LogDirection, type LogStoreError } from '../../serial/telemetryLog.ts';

export class BoardLog {
  private log: TelemetryLog = new TelemetryLog();
  readonly ready: Promise<void>;

  constructor(private readonly onStorageNote: (text: string) => void) {
    // The log writes in batches (a quarter second apart): hand the last one to IndexedDB
    // as the page goes, so a reload keeps the lines of its final moments too.
    addEventListener('pagehide', this.flushOnHide);
    this.ready = IndexedDbLogStore.open().then(
      async (store) => {
        const onStorageError = (e: LogStoreError) => this.onStorageNote(e.message);
        const restored = await TelemetryLog.restore({ store, onStorageError });
        // Lines that came while the store opened go after the restored ones.
        for (const r of this.log.records) restored.record(r.direction, r.time_ms, r.raw);
        this.log = restored;
        if (restored.size > 0) this.onStorageNote(`${restored.size} lines of earlier sessions restored from browser storage.`);
      },
      (e: LogStoreError) => this.onStorageNote(e.message),
    );
  }

  private readonly flushOnHide = () => void this.log.flush();

  /** Hands the last batch to storage and stops listening to the page (the panel's dispose). */
  dispose(): void {
    removeEventListener('pagehide', this.flushOnHide);
    void this.log.flush();
  }

  /** at_ms: page milliseconds, as the connection's events carry them. */
  record(direction: LogDirection, at_ms: number, raw: string): void {
    this.log.record(direction, performance.timeOrigin + at_ms, raw);
  }

  get size(): number {
    return this.log.size;
  }

  get records() {
    return this.log.records;
  }

  toCsv(): string {
    return this.log.toCsv();
  }

  async clear(): Promise<void> {
    await this.log.clear();
  }
}
