/**
 * The serial log: every valid line in either direction, with the page time it passed and its
 * raw text, kept in memory and persisted as it arrives through a LogStore (IndexedDB on the
 * page, memory in tests). A storage failure never costs a record: the in-memory log keeps
 * everything (up to maxRecords, oldest dropped first) and the failure is reported once.
 * CSV export/import and raw-capture import (logCsv.ts, re-exported here) make a log
 * replayable (replayTransport.ts).
 */
import { systemClock, type Clock, type TimerHandle } from './clock.ts';
import { toCsv } from './logCsv.ts';
import type { LogDirection, LogRecord } from './logRecord.ts';

export { CSV_COLUMNS, LogFormatError, fromCsv, fromLines, toCsv } from './logCsv.ts';

export type { LogDirection, LogRecord } from './logRecord.ts';

export type LogStoreErrorKind = 'unavailable' | 'full' | 'failed';

/** Why records could not be stored, in words for the page. */
export class LogStoreError extends Error {
  override name = 'LogStoreError';
  constructor(
    readonly kind: LogStoreErrorKind,
    message: string,
    override readonly cause?: unknown,
  ) {
    super(message);
  }
}

/** Where records persist. Implementations bound their own size, dropping the oldest. */
export interface LogStore {
  /** Stores one batch, in order, atomically. Rejects with a LogStoreError. */
  append(records: readonly LogRecord[]): Promise<void>;
  /** Every stored record, oldest first. */
  load(): Promise<LogRecord[]>;
  clear(): Promise<void>;
  close?(): void;
}

export const DEFAULT_MAX_RECORDS = 200_000;

/** A store in memory: for tests, and for pages where IndexedDB is unavailable. */
export class MemoryLogStore implements LogStore {
  readonly records: LogRecord[] = [];
  /** The next append rejects with this (tests of failure handling). */
  failNext: LogStoreError | undefined;
  appendCalls = 0;

  constructor(readonly maxRecords = DEFAULT_MAX_RECORDS) {}

  async append(records: readonly LogRecord[]): Promise<void> {
    ++this.appendCalls;
    const fail = this.failNext;
    if (fail) {
      this.failNext = undefined;
      throw fail;
    }
    this.records.push(...records);
    if (this.records.length > this.maxRecords) this.records.splice(0, this.records.length - this.maxRecords);
  }

  async load(): Promise<LogRecord[]> {
    return this.records.slice();
  }

  async clear(): Promise<void> {
    this.records.length = 0;
  }
}

export interface TelemetryLogOptions {
  store?: LogStore;
  /** Records kept in memory; the oldest go first. */
  maxRecords?: number;
  /** Records wait this long to be written together (one transaction per batch). */
  flushDelay_ms?: number;
  /** A batch this large is written without waiting. */
  flushRecords?: number;
  clock?: Clock;
  /** Called once per failure (after the first, persisting pauses until retryStorage()). */
  onStorageError?(error: LogStoreError): void;
}

export class TelemetryLog {
  private readonly list: LogRecord[] = [];
  private pending: LogRecord[] = [];
  private writing: Promise<void> | undefined;
  private inFlight = 0;
  private timer: TimerHandle | undefined;
  private dropped = 0;
  private error: LogStoreError | undefined;
  private readonly store: LogStore | undefined;
  private readonly maxRecords: number;
  private readonly flushDelay_ms: number;
  private readonly flushRecords: number;
  private readonly clock: Clock;

  constructor(private readonly options: TelemetryLogOptions = {}) {
    this.store = options.store;
    this.maxRecords = options.maxRecords ?? DEFAULT_MAX_RECORDS;
    this.flushDelay_ms = options.flushDelay_ms ?? 250;
    this.flushRecords = options.flushRecords ?? 500;
    this.clock = options.clock ?? systemClock;
  }

  /** A log holding what a store kept (e.g. after a reload), persisting new records to it. */
  static async restore(options: TelemetryLogOptions & { store: LogStore }): Promise<TelemetryLog> {
    const log = new TelemetryLog(options);
    const old = await options.store.load();
    log.list.push(...old.slice(-log.maxRecords));
    return log;
  }

  /** Adds one line at once to the in-memory log, and queues it for the store. */
  record(direction: LogDirection, time_ms: number, raw: string): LogRecord {
    const r: LogRecord = { time_ms: Math.round(time_ms * 1000) / 1000, direction, raw };
    this.list.push(r);
    // Trim in slices, not one record at a time: splice moves the whole array.
    const slack = Math.max(1, Math.floor(this.maxRecords / 100));
    if (this.list.length >= this.maxRecords + slack) {
      const excess = this.list.length - this.maxRecords;
      this.list.splice(0, excess);
      this.dropped += excess;
    }
    if (this.store) {
      this.pending.push(r);
      if (this.pending.length > this.maxRecords) this.pending.splice(0, this.pending.length - this.maxRecords);
      this.schedule();
    }
    return r;
  }

  /** The records, oldest first (at most maxRecords plus 1 % slack). */
  get records(): readonly LogRecord[] {
    return this.list;
  }

  get size(): number {
    return this.list.length;
  }

  /** Records dropped from memory to keep within maxRecords. */
  get droppedOldest(): number {
    return this.dropped;
  }

  /** The last storage failure, while persisting is paused by it. */
  get storageError(): LogStoreError | undefined {
    return this.error;
  }

  /** Records not yet confirmed stored. */
  get unsaved(): number {
    return this.pending.length + this.inFlight;
  }

  /** Writes what is pending now. Resolves when stored, or with the failure; never rejects. */
  async flush(): Promise<LogStoreError | undefined> {
    if (this.timer !== undefined) {
      this.clock.clearTimeout(this.timer);
      this.timer = undefined;
    }
    while (this.writing) await this.writing;
    if (!this.store || this.error || this.pending.length === 0) return this.error;
    const batch = this.pending;
    this.pending = [];
    this.inFlight = batch.length;
    const done = (): void => {
      this.writing = undefined;
      this.inFlight = 0;
    };
    this.writing = this.store.append(batch).then(done, (e: unknown) => {
      done();
      // Put the batch back in front: nothing is lost, and order is kept for the retry.
      this.pending = batch.concat(this.pending);
      this.error =
        e instanceof LogStoreError ? e : new LogStoreError('failed', `could not store the serial log (${e instanceof Error ? e.message : String(e)}); it is kept in memory`, e);
      this.options.onStorageError?.(this.error);
    });
    await this.writing;
    if (this.pending.length > 0 && !this.error) this.schedule();
    return this.error;
  }

  /** Resumes persisting after a failure (e.g. after the person freed space). */
  retryStorage(): Promise<LogStoreError | undefined> {
    this.error = undefined;
    return this.flush();
  }

  /** The log as CSV (logCsv.ts): a header, then one row per record. */
  toCsv(): string {
    return toCsv(this.list);
  }

  /** Empties the log and its store. */
  async clear(): Promise<void> {
    await this.flush();
    this.list.length = 0;
    this.pending = [];
    this.dropped = 0;
    await this.store?.clear();
  }

  private schedule(): void {
    if (this.error) return;
    if (this.pending.length >= this.flushRecords) {
      void this.flush();
    } else if (this.timer === undefined) {
      this.timer = this.clock.setTimeout(() => {
        this.timer = undefined;
        void this.flush();
      }, this.flushDelay_ms);
    }
  }
}
