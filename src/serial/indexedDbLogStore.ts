/**
 * The page's LogStore: the serial log in IndexedDB, so a long ride survives a reload.
 * One transaction and one stored row per batch (TelemetryLog batches its records): a
 * virtual board at 1000× logs 10,000 lines a second, and a row per line made IndexedDB's
 * add() a tenth of the page's main thread. Rows sit under an auto-increment key, so their
 * order is the key order. The bound (200 000 records by default) is kept per record in the
 * same transaction: whole oldest rows are deleted, and the oldest survivor is cut. Failures become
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

/** Version 1 kept a row per record in 'records'; version 2 a row per batch in 'batches'. */
const DB_VERSION = 2;
const STORE = 'batches';
const OLD_STORE = 'records';

/** One batch: times, directions ('i'/'o', one character per record) and raw lines, in order. */
interface Row {
  t: number[];
  d: string;
  r: string[];
}

const rowOf = (records: readonly LogRecord[]): Row => ({
  t: records.map((r) => r.time_ms),
  d: records.map((r) => (r.direction === 'in' ? 'i' : 'o')).join(''),
  r: records.map((r) => r.raw),
});

const cut = (row: Row, from: number): Row => ({ t: row.t.slice(from), d: row.d.slice(from), r: row.r.slice(from) });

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
  /** Stored rows, oldest first: their keys and record counts. */
  private rows: { key: IDBValidKey; n: number }[];
  private count: number;

  private constructor(
    private readonly db: IDBDatabase,
    readonly maxRecords: number,
    rows: { key: IDBValidKey; n: number }[],
  ) {
    this.rows = rows;
    this.count = rows.reduce((sum, r) => sum + r.n, 0);
  }

  /** Opens (or creates) the database. Rejects with a LogStoreError ('unavailable' when there is no usable IndexedDB). */
  static async open(options: IndexedDbLogStoreOptions = {}): Promise<IndexedDbLogStore> {
    const factory = options.indexedDB ?? (globalThis as { indexedDB?: IDBFactory }).indexedDB;
    if (!factory) throw new LogStoreError('unavailable', 'this browser offers no IndexedDB: the serial log is kept in memory only');
    let db: IDBDatabase;
    try {
      const req = factory.open(options.dbName ?? 'ebike-serial-log', DB_VERSION);
      req.onupgradeneeded = () => {
        // A version-1 log (a row per record, from before the batch rows) is not carried over.
        if (req.result.objectStoreNames.contains(OLD_STORE)) req.result.deleteObjectStore(OLD_STORE);
        if (!req.result.objectStoreNames.contains(STORE)) req.result.createObjectStore(STORE, { autoIncrement: true });
      };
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
      const store = db.transaction(STORE, 'readonly').objectStore(STORE);
      const [keys, values] = await Promise.all([request(store.getAllKeys()), request(store.getAll() as IDBRequest<Row[]>)]);
      return new IndexedDbLogStore(db, options.maxRecords ?? DEFAULT_MAX_RECORDS, keys.map((key, k) => ({ key, n: values[k].r.length })));
    } catch (e) {
      db.close();
      throw storageError(e, 'opening the log database');
    }
  }

  async append(records: readonly LogRecord[]): Promise<void> {
    if (records.length === 0) return;
    // A batch larger than the bound keeps only its newest records.
    const batch = records.length > this.maxRecords ? records.slice(records.length - this.maxRecords) : records;
    try {
      const tx = this.db.transaction(STORE, 'readwrite');
      const finished = done(tx);
      const store = tx.objectStore(STORE);
      const added = request(store.add(rowOf(batch)));
      const rows = this.rows.slice();
      let excess = this.count + batch.length - this.maxRecords;
      while (excess > 0 && rows.length > 0) {
        const oldest = rows[0];
        if (oldest.n <= excess) {
          store.delete(oldest.key);
          excess -= oldest.n;
          rows.shift();
        } else {
          const from = excess;
          const got = store.get(oldest.key) as IDBRequest<Row>;
          got.onsuccess = () => store.put(cut(got.result, from), oldest.key);
          rows[0] = { key: oldest.key, n: oldest.n - from };
          excess = 0;
        }
      }
      const key = await added;
      await finished;
      rows.push({ key, n: batch.length });
      this.rows = rows;
      this.count = rows.reduce((sum, r) => sum + r.n, 0);
    } catch (e) {
      throw storageError(e, `writing ${records.length} records`);
    }
  }

  async load(): Promise<LogRecord[]> {
    try {
      const rows = await request(this.db.transaction(STORE, 'readonly').objectStore(STORE).getAll() as IDBRequest<Row[]>);
      return rows.flatMap((row) => row.r.map((raw, k): LogRecord => ({ time_ms: row.t[k], direction: row.d[k] === 'i' ? 'in' : 'out', raw })));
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
      this.rows = [];
      this.count = 0;
    } catch (e) {
      throw storageError(e, 'clearing the stored log');
    }
  }

  close(): void {
    this.db.close();
  }
}
