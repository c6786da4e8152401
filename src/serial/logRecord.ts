/**
 * One line of the serial log, as the log (telemetryLog.ts) keeps it and its CSV (logCsv.ts)
 * writes and reads it: a file of its own so that neither of the two imports the other's types.
 */
export type LogDirection = 'in' | 'out';

export interface LogRecord {
  /** Milliseconds on the recorder's clock (the board panel uses Unix ms), rounded to 1 µs so a CSV round trip is exact. */
  time_ms: number;
  /** in: board → page; out: page → board. */
  direction: LogDirection;
  /** The line from '$' to the checksum, without "\r\n". */
  raw: string;
}

/** A log file that cannot be read; the message names the line. */
export class LogFormatError extends Error {
  override name = 'LogFormatError';
  constructor(
    readonly line: number,
    message: string,
  ) {
    super(`line ${line}: ${message}`);
  }
}
