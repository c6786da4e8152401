/**
 * A raw capture (one EB1 or EB2 line per text line, "\r\n" or "\n", as a terminal program saves
 * it) as log records. Blank lines and lines starting with '#' are skipped.
 *
 * A capture has no page times, so they come from the board's clock: each telemetry line's t_ms
 * relative to the first, and every other line takes the time of the line before; a capture
 * without telemetry is all at 0. t_ms wraps at 2³², so a step back is a wrap only when it goes
 * back by more than half the range (from near 2³² to near 0); a smaller step back is the board
 * restarting (its clock starts at 0 again), and the replay goes straight on from there instead
 * of waiting the 49.7 days a wrap would mean.
 *
 * Q, P and K without a source are page → board ('out'), the rest board → page ('in').
 *
 * Real captures are not clean: `cat` starts mid-line, a capture stopped mid-frame ends
 * mid-line, and a cable plugged in at the wrong baud rate writes noise. The live receiver
 * drops such lines and reads on (docs/serial-protocol.md, "Receiving"), and so does
 * readCapture: a line that is not valid EB1/EB2 is skipped and listed (the first
 * SKIPPED_LISTED, with the count of all), and a valid line after noise on the same text line is
 * read from its own '$', as the receiver would. fromLines is the strict form, for a file that
 * must be clean: it throws a LogFormatError naming the first such line.
 */
import { boardClockStep } from './boardClock.ts';
import { parseLine } from './codec.ts';
import type { BoardMessage } from './messages.ts';
import { LogFormatError, type LogRecord } from './logRecord.ts';
import { readableExcerpt } from './logText.ts';

/** Skipped lines described one by one; past these only the count grows. */
export const SKIPPED_LISTED = 5;


export interface SkippedLine {
  /** 1-based text line. */
  line: number;
  /** Why, with the line quoted readably. */
  text: string;
}

export interface CaptureRead {
  records: LogRecord[];
  /** Text lines that were not valid EB1/EB2, all counted. */
  skippedCount: number;
  /** The first SKIPPED_LISTED of them. */
  skipped: SkippedLine[];
  /** Text lines where the board's clock went back (it restarted). */
  restarts: number[];
}

/** The messages only the page sends. */
function fromPage(m: BoardMessage): boolean {
  return m.type === 'query' || m.type === 'pid' || (m.type === 'key' && m.source === undefined);
}

/** Reads a capture, skipping what is not EB1/EB2 (strict: throws at the first such line instead). */
export function readCapture(text: string, { strict = false } = {}): CaptureRead {
  const read: CaptureRead = { records: [], skippedCount: 0, skipped: [], restarts: [] };
  let time_ms = 0;
  let lastBoard_ms: number | undefined;
  const lines = text.split('\n');
  for (let index = 0; index < lines.length; ++index) {
    const full = lines[index];
    const raw0 = full.endsWith('\r') ? full.slice(0, -1) : full;
    if (raw0.trim() === '' || raw0.startsWith('#')) continue;
    let raw = raw0;
    let parsed = parseLine(raw);
    if (!parsed.ok && !strict) {
      // The receiver starts a new line at every '$': noise before it is not the line's.
      const dollar = raw0.lastIndexOf('$');
      if (dollar > 0) {
        const tail = parseLine(raw0.slice(dollar));
        if (tail.ok) {
          parsed = tail;
          raw = raw0.slice(dollar);
        }
      }
    }
    if (!parsed.ok) {
      const why = `${readableExcerpt(raw0)} is not valid EB1/EB2 (${parsed.reason}: ${parsed.detail})`;
      if (strict) throw new LogFormatError(index + 1, why);
      if (read.skipped.length < SKIPPED_LISTED) read.skipped.push({ line: index + 1, text: why });
      read.skippedCount++;
      continue;
    }
    const m = parsed.message;
    if (m.type === 'telemetry') {
      if (lastBoard_ms !== undefined) {
        const step = boardClockStep(lastBoard_ms, m.t_ms);
        time_ms += step.step_ms;
        if (step.restart) read.restarts.push(index + 1);
      }
      lastBoard_ms = m.t_ms;
    }
    read.records.push({ time_ms, direction: fromPage(m) ? 'out' : 'in', raw });
  }
  return read;
}

/** A clean capture's records; throws LogFormatError naming the first line that is not valid EB1 or EB2. */
export function fromLines(text: string): LogRecord[] {
  return readCapture(text, { strict: true }).records;
}

/** What a replay of this capture leaves out or bridges, in one sentence for the page; '' when nothing. */
export function captureNote(name: string, read: CaptureRead): string {
  const parts: string[] = [];
  if (read.skippedCount > 0) {
    const more = read.skippedCount - read.skipped.length;
    const listed = read.skipped.map((s) => `line ${s.line}: ${s.text}`).join('; ');
    parts.push(`${read.skippedCount} line${read.skippedCount === 1 ? ' is' : 's are'} not valid EB1/EB2 and skipped, as the receiver drops them (${listed}${more > 0 ? `; and ${more} more` : ''})`);
  }
  if (read.restarts.length > 0) {
    const at = read.restarts.slice(0, SKIPPED_LISTED).join(', ');
    parts.push(`the board's clock went back at line${read.restarts.length === 1 ? '' : 's'} ${at}${read.restarts.length > SKIPPED_LISTED ? ' …' : ''} (the board restarted): the replay goes straight on there`);
  }
  return parts.length === 0 ? '' : `${name}: ${parts.join('; ')}.`;
}
