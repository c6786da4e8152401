/**
 * The serial log as CSV (RFC 4180: "\r\n" rows, fields quoted when they hold a comma, quote,
 * line break or edge space), and back; and a raw capture (one EB1 or EB2 line per line, as a
 * terminal program saves it) as log records.
 *
 * Columns: time_ms, direction, type, raw, then values decoded from raw for a spreadsheet:
 * battery_v, battery_a, wheel_speed_mps, pot_adc (telemetry rows) and lcd_row, lcd_text
 * (LCD rows, decoded plain text). Import reads only time_ms, direction and raw (the
 * decoded columns are derived, and checked only for type), so a derived lcd_text that
 * starts with = + - @ may be prefixed with ' to keep spreadsheets from running it as a
 * formula without losing anything. Raw captures are read by logCapture.ts (fromLines, re-exported here).
 */
import { parseLine, telemetryToSample } from './codec.ts';
import type { BoardMessage } from './messages.ts';
import { LogFormatError, type LogDirection, type LogRecord } from './logRecord.ts';
import { readableExcerpt } from './logText.ts';

export { LogFormatError };
export { fromLines, readCapture, type CaptureRead, type SkippedLine } from './logCapture.ts';

export const CSV_COLUMNS = ['time_ms', 'direction', 'type', 'raw', 'battery_v', 'battery_a', 'wheel_speed_mps', 'pot_adc', 'lcd_row', 'lcd_text'] as const;

function csvField(value: string): string {
  return /[",\r\n]|^\s|\s$/.test(value) ? `"${value.replace(/"/g, '""')}"` : value;
}

function inertForSpreadsheets(text: string): string {
  return /^[=+\-@\t\r]/.test(text) ? `'${text}` : text;
}

const fixed = (x: number, digits: number) => (Number.isFinite(x) ? x.toFixed(digits) : '');

function row(r: LogRecord): string {
  const parsed = parseLine(r.raw);
  const m: BoardMessage | undefined = parsed.ok ? parsed.message : undefined;
  const cells: string[] = [String(r.time_ms), r.direction, m?.type ?? 'invalid', r.raw, '', '', '', '', '', ''];
  if (m?.type === 'telemetry') {
    const s = telemetryToSample(m);
    cells[4] = fixed(s.battery_v, 3);
    cells[5] = fixed(s.battery_a, 3);
    cells[6] = fixed(s.wheel_speed_mps, 3);
    cells[7] = String(s.pot_adc);
  } else if (m?.type === 'lcd') {
    cells[8] = String(m.row);
    cells[9] = inertForSpreadsheets(m.text);
  }
  return cells.map(csvField).join(',');
}

export function toCsv(records: readonly LogRecord[]): string {
  return [CSV_COLUMNS.join(','), ...records.map(row)].map((l) => l + '\r\n').join('');
}

/** Splits CSV into rows of fields, each with the line number it starts on. */
function* csvRows(text: string): Generator<{ line: number; fields: string[] }> {
  let i = text.charCodeAt(0) === 0xfeff ? 1 : 0; // a BOM from a spreadsheet
  let line = 1;
  while (i < text.length) {
    const start = line;
    const fields: string[] = [];
    for (;;) {
      let value = '';
      if (text[i] === '"') {
        ++i;
        for (;;) {
          if (i >= text.length) throw new LogFormatError(start, 'a quoted field is never closed');
          const c = text[i++];
          if (c === '"') {
            if (text[i] === '"') {
              value += '"';
              ++i;
            } else break;
          } else {
            if (c === '\n') ++line;
            value += c;
          }
        }
        if (i < text.length && text[i] !== ',' && text[i] !== '\r' && text[i] !== '\n') {
          throw new LogFormatError(line, `unexpected ${readableExcerpt(text[i])} after a quoted field`);
        }
      } else {
        while (i < text.length && text[i] !== ',' && text[i] !== '\r' && text[i] !== '\n') {
          if (text[i] === '"') throw new LogFormatError(line, 'a quote inside an unquoted field');
          value += text[i++];
        }
      }
      fields.push(value);
      if (text[i] === ',') {
        ++i;
        continue;
      }
      if (text[i] === '\r') ++i;
      if (text[i] === '\n') ++i;
      ++line;
      break;
    }
    if (!(fields.length === 1 && fields[0] === '')) yield { line: start, fields };
  }
}

/** Reads toCsv's output (or an edited copy) back into records. Throws LogFormatError. */
export function fromCsv(text: string): LogRecord[] {
  const rows = csvRows(text);
  const head = rows.next();
  if (head.done) throw new LogFormatError(1, 'the file is empty; expected a header starting time_ms,direction,type,raw');
  const columns = head.value.fields;
  const at = (name: string) => columns.indexOf(name);
  const [iTime, iDir, iType, iRaw] = [at('time_ms'), at('direction'), at('type'), at('raw')];
  if (iTime < 0 || iDir < 0 || iRaw < 0) {
    throw new LogFormatError(head.value.line, `the header needs the columns time_ms, direction and raw; found ${columns.join(', ')}`);
  }
  const out: LogRecord[] = [];
  let previous = -Infinity;
  for (const { line, fields } of rows) {
    if (fields.length !== columns.length) throw new LogFormatError(line, `${fields.length} fields, the header has ${columns.length}`);
    const timeText = fields[iTime].trim();
    const time_ms = Number(timeText);
    if (timeText === '' || !Number.isFinite(time_ms)) throw new LogFormatError(line, `time_ms ${readableExcerpt(fields[iTime])} is not a number`);
    if (time_ms < previous) throw new LogFormatError(line, `time_ms ${time_ms} is before the previous row's ${previous}`);
    previous = time_ms;
    const direction = fields[iDir];
    if (direction !== 'in' && direction !== 'out') throw new LogFormatError(line, `direction ${readableExcerpt(direction)} is neither in nor out`);
    const raw = fields[iRaw];
    const parsed = parseLine(raw);
    if (!parsed.ok) throw new LogFormatError(line, `raw line ${readableExcerpt(raw)} is not valid EB1/EB2 (${parsed.reason}: ${parsed.detail})`);
    if (iType >= 0 && fields[iType] !== parsed.message.type) {
      throw new LogFormatError(line, `type ${readableExcerpt(fields[iType])} does not match the raw line, which is ${parsed.message.type}`);
    }
    out.push({ time_ms, direction: direction as LogDirection, raw });
  }
  return out;
}
