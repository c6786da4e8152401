/**
 * A log file chosen for replay, from its bytes to records: binary files refused (logText.ts),
 * a CSV from "Download log as CSV" read strictly (logCsv.ts), anything else read as a raw
 * capture that skips what the receiver would drop (logCapture.ts), with a note saying so.
 * Pure, so it runs the same in Node and in the worker that keeps it off the page's main
 * thread (logFileWorker.ts): reading costs about 5 µs a line, 7 s for a 50 MB capture.
 *
 * Records cross from the worker as columns (packRecords): times and directions in typed
 * arrays, transferred, and the raw lines joined by "\n" (a valid line holds no line break) in
 * chunks, so the page rebuilds them a chunk per task instead of structured-cloning a million
 * objects in one go (which held the page's thread for most of a second).
 */
import { captureNote, readCapture } from './logCapture.ts';
import { fromCsv } from './logCsv.ts';
import { LogFormatError, type LogRecord } from './logRecord.ts';
import { BinaryLogError, logFileText } from './logText.ts';

/** The largest file a replay reads: 64 MiB, about 1.8 million raw lines (a 50-hour capture at 10 Hz). */
export const MAX_LOG_FILE_BYTES = 64 * 1024 * 1024;

export type LogFileRead = { ok: true; records: LogRecord[]; note: string } | { ok: false; message: string };

const mib = (bytes: number) => `${(bytes / 1024 / 1024).toFixed(1)} MiB`;

/** The refusal of a file too large to replay, before a byte of it is read; undefined when it fits. */
export function logFileSizeProblem(name: string, size: number): string | undefined {
  if (size <= MAX_LOG_FILE_BYTES) return undefined;
  return `${name} is ${mib(size)}; a replay reads at most ${mib(MAX_LOG_FILE_BYTES)} (about 1.8 million lines). Split the capture (e.g. split -C 60m) and replay a part.`;
}

/** Reads a log file's bytes; every failure is a message naming the file and the problem. */
export function readLogFile(name: string, bytes: Uint8Array): LogFileRead {
  const tooLarge = logFileSizeProblem(name, bytes.length);
  if (tooLarge) return { ok: false, message: tooLarge };
  let records: LogRecord[];
  let note = '';
  try {
    const text = logFileText(bytes);
    // A CSV export starts with its header; anything else is taken as a raw capture, one line per line.
    if (/^\uFEFF?time_ms,/.test(text)) records = fromCsv(text);
    else {
      const read = readCapture(text);
      records = read.records;
      const first = read.skipped[0];
      if (!records.some((r) => r.direction === 'in')) return { ok: false, message: `${name} holds no lines from a board${first ? ` (line ${first.line}: ${first.text})` : ''}.` };
      note = captureNote(name, read);
    }
  } catch (e) {
    if (e instanceof LogFormatError || e instanceof BinaryLogError) return { ok: false, message: `${name}, ${e.message}` };
    throw e;
  }
  if (!records.some((r) => r.direction === 'in')) return { ok: false, message: `${name} holds no lines from a board.` };
  return { ok: true, records, note };
}

/** Records per chunk of packed raw text: one chunk is a few milliseconds of work to rebuild. */
export const PACK_CHUNK = 20_000;

export interface PackedRecords {
  time_ms: Float64Array;
  /** 1 in, 0 out. */
  inbound: Uint8Array;
  /** The raw lines, PACK_CHUNK to a string, joined by "\n". */
  raw: string[];
}

export function packRecords(records: readonly LogRecord[]): { packed: PackedRecords; transfer: Transferable[] } {
  const time_ms = new Float64Array(records.length);
  const inbound = new Uint8Array(records.length);
  const raw: string[] = [];
  records.forEach((r, i) => {
    time_ms[i] = r.time_ms;
    inbound[i] = r.direction === 'in' ? 1 : 0;
  });
  for (let i = 0; i < records.length; i += PACK_CHUNK) raw.push(records.slice(i, i + PACK_CHUNK).map((r) => r.raw).join('\n'));
  return { packed: { time_ms, inbound, raw }, transfer: [time_ms.buffer, inbound.buffer] };
}

const nextTask = () => new Promise<void>((resolve) => setTimeout(resolve, 0));

/** The records again, a chunk per task, so that rebuilding a million of them never holds the page's thread for long. */
export async function unpackRecords(p: PackedRecords): Promise<LogRecord[]> {
  const out: LogRecord[] = [];
  for (let c = 0; c < p.raw.length; ++c) {
    if (c > 0) await nextTask();
    const lines = p.raw[c].split('\n');
    const base = c * PACK_CHUNK;
    for (let k = 0; k < lines.length; ++k) out.push({ time_ms: p.time_ms[base + k], direction: p.inbound[base + k] ? 'in' : 'out', raw: lines[k] });
  }
  return out;
}
