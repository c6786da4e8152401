/**
 * The persisted serial log of the board panel: a TelemetryLog (src/serial/telemetryLog.ts)
 * on IndexedDB, restored at start, or in memory when storage is unavailable (then said
 * once). Times are page milliseconds; a log restored from an earlier visit ends at a later
 * time than this page's clock starts, so new records are offset past it and the log stays
 * in time order (fromCsv refuses a log that goes back in time).
 */
import { IndexedDbLogStore } from '../../serial/indexedDbLogStore.ts';
import { TelemetryLog, type LogDirection, type LogStoreError } from '../../serial/telemetryLog.ts';

const GAP_AFTER_RESTORED_MS = 1000;

export class BoardLog {
  private log: TelemetryLog = new TelemetryLog();
  private offset_ms = 0;
  readonly ready: Promise<void>;

  constructor(private readonly onStorageNote: (text: string) => void) {
    this.ready = IndexedDbLogStore.open().then(
      async (store) => {
        const onStorageError = (e: LogStoreError) => this.onStorageNote(e.message);
        const restored = await TelemetryLog.restore({ store, onStorageError });
        // Lines that came while the store opened go after the restored ones.
        const early = this.log.records;
        const last = restored.records.at(-1)?.time_ms;
        if (last !== undefined) this.offset_ms = Math.max(0, last + GAP_AFTER_RESTORED_MS - (early[0]?.time_ms ?? performance.now()));
        for (const r of early) restored.record(r.direction, r.time_ms + this.offset_ms, r.raw);
        this.log = restored;
        if (restored.size > 0) this.onStorageNote(`${restored.size} lines of earlier sessions restored from browser storage.`);
      },
      (e: LogStoreError) => this.onStorageNote(e.message),
    );
  }

  record(direction: LogDirection, at_ms: number, raw: string): void {
    this.log.record(direction, at_ms + this.offset_ms, raw);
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
    this.offset_ms = 0;
  }
}
