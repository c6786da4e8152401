/**
 * The page's LogStore: the serial log in IndexedDB, so a long ride survives a reload.
 * One transaction per batch (TelemetryLog batches its records), records under an
 * auto-increment key so their order is the key order, and a bound (200 000 records by
 * default) kept in the same transaction by deleting the oldest keys. Failures become
 * LogStoreErrors with a message for the page: 'unavailable' (no IndexedDB, private mode,
 * blocked by the browser's settings), 'full' (quota), 'failed' (anything else).
 */
import { DEFAULT_MAX_RECORDS, LogStoreError, type LogRecord, type LogStore } from './telemetryLog.ts';

export interface IndexedDbLogStoreOptions {
  dbName?: string;
  maxRecords?: number;
  /** window.indexedDB, or a stand-in. */
  indexedDB?: IDBFactory;
}

const STORE = 'records';

/** What is kept per record: short keys, since there may be 200 000 of them. */
interface Row {
  t: number;
  d: 'i' | 'o';
  r: string;
}

/** A LogStoreError for a failure of IndexedDB, in words for the page. */
export function storageError(e: unknown, doing: string): LogStoreError {
  const name = (e as { name?: string } | null)?.name;
  const text = e instanceof Error || e instanceof DOMException ? e.message : String(e);
  if (name === 'QuotaExceededError') {
    return new LogStoreError('full', `browser storage is full while ${doing}: the serial log continues in memory only; download it as CSV, then clear the stored log`, e);
  }
  if (name === 'SecurityError' || name === 'InvalidStateError' || name === 'UnknownError') {
    return new LogStoreError('unavailable', `browser storage is unavailable (${text || name}), e.g. in a private window or with site data blocked: the serial log is kept in memory only`, e);
  }
  return new LogStoreError('failed', `could not store the serial log while ${doing} (${name ? `${name}: ` : ''}${text}): it is kept in memory`, e);
}

function request<T>(req: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error);
  });
}

function done(tx: IDBTransaction): Promise<void> {
  return new Promise((resolve, reject) => {
    tx.oncomplete = () => resolve();
    // A transaction aborted by a quota error carries it in tx.error.
    tx.onabort = () => reject(tx.error ?? new DOMException('transaction aborted', 'AbortError'));
    tx.onerror = () => {
      /* onabort follows with the error */
    };
  });
}

export class IndexedDbLogStore implements LogStore {
  private count: number;

  private constructor(
    private readonly db: IDBDatabase,
    readonly maxRecords: number,
    count: number,
  ) {
    this.count = count;
  }

  /** Opens (or creates) the database. Rejects with a LogStoreError ('unavailable' when there is no usable IndexedDB). */
  static async open(options: IndexedDbLogStoreOptions = {}): Promise<IndexedDbLogStore> {
    const factory = options.indexedDB ?? (globalThis as { indexedDB?: IDBFactory }).indexedDB;
    if (!factory) throw new LogStoreError('unavailable', 'this browser offers no IndexedDB: the serial log is kept in memory only');
    let db: IDBDatabase;
    try {
      const req = factory.open(options.dbName ?? 'ebike-serial-log', 1);
      req.onupgradeneeded = () => req.result.createObjectStore(STORE, { autoIncrement: true });
      db = await new Promise<IDBDatabase>((resolve, reject) => {
        req.onsuccess = () => resolve(req.result);
        req.onerror = () => reject(req.error);
        req.onblocked = () => reject(new DOMException('another tab holds an older version of the log database open', 'InvalidStateError'));
      });
    } catch (e) {
      // Failing to open at all means no storage, whatever the browser called it.
      const name = (e as { name?: string } | null)?.name ?? 'Error';
      const text = e instanceof Error || e instanceof DOMException ? e.message : String(e);
      throw new LogStoreError('unavailable', `browser storage is unavailable (${name}: ${text}), e.g. in a private window or with site data blocked: the serial log is kept in memory only`, e);
    }
    try {
      const count = await request(db.transaction(STORE, 'readonly').objectStore(STORE).count());
      return new IndexedDbLogStore(db, options.maxRecords ?? DEFAULT_MAX_RECORDS, count);
    } catch (e) {
      db.close();
      throw storageError(e, 'opening the log database');
    }
  }

  async append(records: readonly LogRecord[]): Promise<void> {
    if (records.length === 0) return;
    try {
      const tx = this.db.transaction(STORE, 'readwrite');
      const finished = done(tx);
      const store = tx.objectStore(STORE);
      for (const r of records) store.add({ t: r.time_ms, d: r.direction === 'in' ? 'i' : 'o', r: r.raw } satisfies Row);
      const excess = this.count + records.length - this.maxRecords;
      if (excess > 0) {
        // The oldest `excess` keys: walk to the last of them and delete everything up to it.
        const cursorReq = store.openKeyCursor();
        let skipped = false;
        cursorReq.onsuccess = () => {
          const cursor = cursorReq.result;
          if (!cursor) return;
          if (!skipped && excess > 1) {
            skipped = true;
            cursor.advance(excess - 1);
            return;
          }
          store.delete(IDBKeyRange.upperBound(cursor.key));
        };
      }
      await finished;
      this.count = Math.min(this.maxRecords, this.count + records.length);
    } catch (e) {
      throw storageError(e, `writing ${records.length} records`);
    }
  }

  async load(): Promise<LogRecord[]> {
    try {
      const rows = await request(this.db.transaction(STORE, 'readonly').objectStore(STORE).getAll() as IDBRequest<Row[]>);
      return rows.map((row) => ({ time_ms: row.t, direction: row.d === 'i' ? 'in' : 'out', raw: row.r }));
    } catch (e) {
      throw storageError(e, 'reading the stored log');
    }
  }

  async clear(): Promise<void> {
    try {
      const tx = this.db.transaction(STORE, 'readwrite');
      const finished = done(tx);
      tx.objectStore(STORE).clear();
      await finished;
      this.count = 0;
    } catch (e) {
      throw storageError(e, 'clearing the stored log');
    }
  }

  close(): void {
    this.db.close();
  }
}
