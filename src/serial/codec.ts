/**
 * The page side of serial protocols EB1 and EB2 (docs/serial-protocol.md): one line of text ⇄
 * one typed message, and a streaming receiver that takes any byte stream and never stops.
 * The two differ only in the check after '*': EB1 sends the XOR of the bytes between '$' and
 * '*' (2 hex digits); EB2 the same XOR and then their CRC-16/CCITT-FALSE (4 more).
 * Pure: no transports, no timers, no DOM. The checks run in the order native/protocol.h
 * lists, so the C board and this codec drop the same lines for the same reason.
 *
 * Text fields decode to plain text, one character per byte (Latin-1: bytes 0x80–0xFF
 * become U+0080–U+00FF), which keeps every byte the board can send and makes encode the
 * exact inverse of decode. A view must show decoded text with textContent, never as HTML.
 */
import {
  PROTOCOL_VERSION_MAX,
  type BoardKey,
  type Framing,
  type BoardMessage,
  type BoardModeName,
  type BoardScreenName,
  type TelemetryMessage,
  type TelemetrySample,
} from './messages.ts';

/** A line, '$' through "\r\n", as sent. */
export const LINE_MAX_BYTES = 96;
/** The same limit on receive, applied to the line without its terminator (which may be a bare "\n"). */
export const LINE_CONTENT_MAX_BYTES = LINE_MAX_BYTES - 2;
/** Decoded bytes of H's board name (PR_TEXT_MAX) and of an L row (PR_LCD_TEXT_MAX). */
export const BOARD_NAME_MAX_CHARS = 32;
export const LCD_TEXT_MAX_CHARS = 32;

export const DROP_REASONS = ['checksum', 'unknown-type', 'field-count', 'range', 'syntax', 'too-long'] as const;
/** Why a line was dropped; the names of tests/fixtures/serial/golden.txt and pr_drop_name(). */
export type DropReason = (typeof DROP_REASONS)[number];
export type DropCounts = Record<DropReason, number>;

/** Which framings a receiver takes: 1 (EB1), 2 (EB2) or both. */
export type Accept = Framing | 'any';

export type ParseResult =
  | { ok: true; message: BoardMessage; framing: Framing }
  | {
      ok: false;
      reason: DropReason;
      /** A sentence naming the problem, e.g. "field 1 (gear): 10 is out of range 1..9". */
      detail: string;
      /**
       * Set when the line is an intact H whose version this page does not know, even if the
       * rest of it does not fit version 1's layout: the connection can then say
       * "unsupported protocol version N" instead of silently dropping hellos.
       */
      helloVersion?: number;
      /**
       * Set when a receiver that takes EB2 only refused an intact EB1 line for its framing alone:
       * the message it would have been (a board that restarted sends an EB1 hello).
       */
      refusedEb1?: BoardMessage;
    };

export function emptyDropCounts(): DropCounts {
  return { checksum: 0, 'unknown-type': 0, 'field-count': 0, range: 0, syntax: 0, 'too-long': 0 };
}

const HEX = '0123456789ABCDEF';
const KEYS = '0123456789*#';
const MODES: readonly BoardModeName[] = ['OFF', 'POWER', 'REGEN'];
const SCREENS: readonly BoardScreenName[] = ['MAIN', 'GEAR'];
const INT32_MAX = 2 ** 31 - 1;
const UINT32_MAX = 2 ** 32 - 1;

/** XOR of the characters between '$' and '*', as two upper-case hex digits. */
export function checksumHex(body: string): string {
  let ck = 0;
  for (let i = 0; i < body.length; ++i) ck ^= body.charCodeAt(i) & 0xff;
  return HEX[ck >> 4] + HEX[ck & 15];
}

/** CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, not reflected, xorout 0; "123456789" → 0x29B1) of the characters' bytes. */
export function crc16(body: string): number {
  let crc = 0xffff;
  for (let i = 0; i < body.length; ++i) {
    crc ^= (body.charCodeAt(i) & 0xff) << 8;
    for (let k = 0; k < 8; ++k) crc = crc & 0x8000 ? ((crc << 1) ^ 0x1021) & 0xffff : (crc << 1) & 0xffff;
  }
  return crc;
}

function hex4(v: number): string {
  return HEX[(v >> 12) & 15] + HEX[(v >> 8) & 15] + HEX[(v >> 4) & 15] + HEX[v & 15];
}

/** The check after '*' in a framing: the XOR (EB1), or the XOR and the CRC-16 (EB2). */
export function checkHex(body: string, framing: Framing): string {
  return framing === 2 ? checksumHex(body) + hex4(crc16(body)) : checksumHex(body);
}

function accepts(accept: Accept, framing: Framing): boolean {
  return accept === 'any' || accept === framing;
}

function needsEscape(code: number): boolean {
  // '$' '*' ',' '%' '<' '>': framing, the escape itself, and markup (so a raw log stays inert).
  return code < 0x20 || code > 0x7e || code === 0x24 || code === 0x2a || code === 0x2c || code === 0x25 || code === 0x3c || code === 0x3e;
}

/** Percent-encodes plain text (characters U+0000–U+00FF, one byte each). */
export function encodeText(text: string, field = 'text'): string {
  let out = '';
  for (let i = 0; i < text.length; ++i) {
    const c = text.charCodeAt(i);
    if (c > 0xff) throw new RangeError(`${field}: character U+${c.toString(16).toUpperCase().padStart(4, '0')} at ${i} is not one byte (EB1 text is bytes 0x00–0xFF)`);
    out += needsEscape(c) ? '%' + HEX[c >> 4] + HEX[c & 15] : text[i];
  }
  return out;
}

// ---- parsing -------------------------------------------------------------------

/** A field that failed: the reason and the sentence for ParseResult.detail. */
class FieldFault {
  constructor(
    readonly reason: DropReason,
    readonly detail: string,
  ) {}
}

function hexValue(c: string): number {
  return HEX.indexOf(c); // upper-case only, as on the board
}

function show(s: string): string {
  let out = '';
  for (const ch of s) {
    const c = ch.charCodeAt(0);
    out += c >= 0x20 && c <= 0x7e ? ch : `\\x${c.toString(16).toUpperCase().padStart(2, '0')}`;
  }
  return `'${out}'`;
}

/** Reads the fields of one line in order, each checked for syntax and then range. */
class Fields {
  private k = 0;
  constructor(
    private readonly values: string[],
    private readonly names: readonly string[],
  ) {}

  get count(): number {
    return this.values.length;
  }

  private next(): [string, string] {
    const i = this.k++;
    return [this.values[i], `field ${i + 1} (${this.names[i]})`];
  }

  int(lo: number, hi: number): number {
    const [s, label] = this.next();
    if (!/^-?[0-9]{1,11}$/.test(s) || s.length > 11) {
      throw new FieldFault('syntax', `${label}: ${show(s)} is not a decimal integer of at most 11 characters`);
    }
    const v = Number(s);
    if (v < lo || v > hi) throw new FieldFault('range', `${label}: ${v} is out of range ${lo}..${hi}`);
    return v === 0 ? 0 : v; // no -0 from "-0"
  }

  oneOf<T extends number>(allowed: readonly T[]): T {
    const save = this.k;
    const v = this.int(-Infinity, Infinity);
    if (!allowed.includes(v as T)) {
      throw new FieldFault('range', `field ${save + 1} (${this.names[save]}): ${v} is not one of ${allowed.join(', ')}`);
    }
    return v as T;
  }

  hex2(): number {
    const [s, label] = this.next();
    if (s.length !== 2 || hexValue(s[0]) < 0 || hexValue(s[1]) < 0) {
      throw new FieldFault('syntax', `${label}: ${show(s)} is not two upper-case hex digits`);
    }
    return hexValue(s[0]) * 16 + hexValue(s[1]);
  }

  text(maxChars: number): string {
    const [s, label] = this.next();
    return decodeTextField(s, label, maxChars);
  }

  key(): BoardKey {
    const [s, label] = this.next();
    const key = decodeTextField(s, label, Infinity);
    if (key.length !== 1 || !KEYS.includes(key)) throw new FieldFault('range', `${label}: ${show(key)} is not a key (0-9, *, #)`);
    return key as BoardKey;
  }

  word<T extends string>(allowed: readonly T[]): T {
    const [s, label] = this.next();
    if (!allowed.includes(s as T)) throw new FieldFault('range', `${label}: ${show(s)} is not one of ${allowed.join(', ')}`);
    return s as T;
  }
}

function decodeTextField(s: string, label: string, maxChars: number): string {
  // Syntax faults anywhere in the field win over range faults, as on the board.
  let out = '';
  let nul = false;
  for (let i = 0; i < s.length; ++i) {
    const c = s.charCodeAt(i);
    if (c === 0x25) {
      const hi = i + 2 < s.length ? hexValue(s[i + 1]) : -1;
      const lo = i + 2 < s.length ? hexValue(s[i + 2]) : -1;
      if (hi < 0 || lo < 0) throw new FieldFault('syntax', `${label}: ${show(s.slice(i, i + 3))} at ${i} is not a %XX escape with upper-case hex`);
      const b = hi * 16 + lo;
      if (b === 0) nul = true;
      out += String.fromCharCode(b);
      i += 2;
    } else if (needsEscape(c)) {
      throw new FieldFault('syntax', `${label}: ${show(s[i])} at ${i} must be sent as %XX`);
    } else {
      out += s[i];
    }
  }
  if (nul) throw new FieldFault('range', `${label}: text holds a NUL byte (%00)`);
  if (out.length > maxChars) throw new FieldFault('range', `${label}: text is ${out.length} characters, at most ${maxChars}`);
  return out;
}

interface TypeSpec {
  name: BoardMessage['type'];
  /** Wire field names in order; fields past minFields are optional. */
  fields: readonly string[];
  minFields: number;
  decode(f: Fields): BoardMessage;
}

const TYPES: Record<string, TypeSpec> = {
  H: {
    name: 'hello',
    fields: ['version', 'board', 'adc_bits', 'period_ms'],
    minFields: 4,
    decode: (f) => ({ type: 'hello', version: f.int(1, INT32_MAX), board: f.text(BOARD_NAME_MAX_CHARS), adc_bits: f.oneOf([8, 10] as const), period_ms: f.int(1, 65535) }),
  },
  L: {
    name: 'lcd',
    fields: ['row', 'text'],
    minFields: 2,
    decode: (f) => ({ type: 'lcd', row: f.int(0, 1) as 0 | 1, text: f.text(LCD_TEXT_MAX_CHARS) }),
  },
  K: {
    name: 'key',
    fields: ['key', 'source'],
    minFields: 1,
    decode: (f) => {
      const key = f.key();
      return f.count === 2 ? { type: 'key', key, source: f.word(['L', 'R'] as const) } : { type: 'key', key };
    },
  },
  M: {
    name: 'mode',
    fields: ['mode', 'portb', 'screen', 'wait'],
    minFields: 4,
    decode: (f) => ({ type: 'mode', mode: f.word(MODES), portb: f.hex2(), screen: f.word(SCREENS), wait: f.int(0, 1) === 1 }),
  },
  G: {
    name: 'gear',
    fields: ['gear', 'setpoint_adc', 'position_adc'],
    minFields: 3,
    decode: (f) => ({ type: 'gear', gear: f.int(1, 9), setpoint_adc: f.int(0, 1023), position_adc: f.int(0, 1023) }),
  },
  T: {
    name: 'telemetry',
    fields: ['seq', 't_ms', 'vbat_adc', 'ibat_adc', 'hall_period_us', 'pot_adc', 'rx_bad'],
    minFields: 7,
    decode: (f) => ({
      type: 'telemetry',
      seq: f.int(0, 65535),
      t_ms: f.int(0, UINT32_MAX),
      vbat_adc: f.int(0, 1023),
      ibat_adc: f.int(0, 1023),
      hall_period_us: f.int(0, INT32_MAX),
      pot_adc: f.int(0, 1023),
      rx_bad: f.int(0, 65535),
    }),
  },
  Q: { name: 'query', fields: [], minFields: 0, decode: () => ({ type: 'query' }) },
  V: { name: 'versions', fields: ['max_version'], minFields: 1, decode: (f) => ({ type: 'versions', max_version: f.int(1, INT32_MAX) }) },
  P: {
    name: 'pid',
    fields: ['kp', 'ki_milli', 'kd'],
    minFields: 3,
    decode: (f) => ({ type: 'pid', kp: f.int(-32768, 32767), ki_milli: f.int(-32768, 32767), kd: f.int(-32768, 32767) }),
  },
};

function fail(reason: DropReason, detail: string, helloVersion?: number): ParseResult {
  return helloVersion === undefined ? { ok: false, reason, detail } : { ok: false, reason, detail, helloVersion };
}

/**
 * Decodes one line. `text` runs from '$' to the check; one trailing "\n" and then one
 * "\r" are stripped first, so a line as received may be passed whole. Each character is
 * one byte (as LineDecoder builds it). `accept` names the framings taken (both by default).
 * Never throws.
 */
export function parseLine(text: string, accept: Accept = 'any'): ParseResult {
  let s = text;
  if (s.endsWith('\n')) s = s.slice(0, -1);
  if (s.endsWith('\r')) s = s.slice(0, -1);
  return parseContent(s, accept);
}

/** parseLine on a line already without its terminator. */
function parseContent(s: string, accept: Accept): ParseResult {
  if (s.length > LINE_CONTENT_MAX_BYTES) {
    return fail('too-long', `line is ${s.length} bytes without its terminator; at most ${LINE_CONTENT_MAX_BYTES} (${LINE_MAX_BYTES} with \\r\\n)`);
  }
  if (s.length < 1 || s[0] !== '$') return fail('syntax', "line does not start with '$'");
  let star = -1;
  for (let i = 1; i < s.length; ++i) {
    const c = s.charCodeAt(i);
    if (c === 0x2a) {
      star = i;
      break;
    }
    if (c < 0x20 || c > 0x7e) return fail('syntax', `byte ${show(s[i])} at column ${i + 1} is not printable ASCII`);
  }
  if (star < 0) return fail('syntax', "no '*' before the checksum");
  const checkLength = s.length - star - 1;
  const framing: Framing | undefined = checkLength === 2 ? 1 : checkLength === 6 ? 2 : undefined;
  // An EB1-only receiver sees an EB2 check as the wrong length, as EB1 always did.
  if (framing === undefined || (framing === 2 && !accepts(accept, 2))) {
    return fail('syntax', `'*' must be followed by ${accept === 1 ? 'exactly two checksum characters' : accept === 2 ? 'six check characters (XOR and CRC-16)' : 'two (EB1) or six (EB2) check characters'}, found ${checkLength}`);
  }
  const body = s.slice(1, star);
  if (!accepts(accept, framing)) {
    const asEb1 = parseContent(s, 1);
    const refused = fail('checksum', 'the line has only the EB1 XOR; EB2 needs the CRC-16 after it');
    return asEb1.ok && !refused.ok ? { ...refused, refusedEb1: asEb1.message } : refused;
  }
  const given = s.slice(star + 1);
  const xor = checksumHex(body);
  if (given.slice(0, 2) !== xor) return fail('checksum', `checksum ${show(given.slice(0, 2))} does not match the line's ${xor}`);
  if (framing === 2) {
    const crc = hex4(crc16(body));
    if (given.slice(2) !== crc) return fail('checksum', `CRC-16 ${show(given.slice(2))} does not match the line's ${crc}`);
  }
  if (!/^EB[A-Z](,|$)/.test(body)) return fail('syntax', "line must begin '$EB', one upper-case type letter, then ',' or '*'");
  const letter = body[2];
  const spec = TYPES[letter];
  const values = body.length > 3 ? body.slice(4).split(',') : [];
  // An intact H of another version is reported even if its fields do not fit version 1.
  let helloVersion: number | undefined;
  if (letter === 'H' && values.length > 0 && /^[0-9]{1,10}$/.test(values[0]) && Number(values[0]) > PROTOCOL_VERSION_MAX) {
    helloVersion = Number(values[0]);
  }
  if (!spec) return fail('unknown-type', `unknown message type '${letter}'`);
  if (values.length < spec.minFields || values.length > spec.fields.length) {
    const want = spec.minFields === spec.fields.length ? `${spec.fields.length}` : `${spec.minFields} or ${spec.fields.length}`;
    const names = spec.fields.length ? ` (${spec.fields.join(', ')})` : '';
    return fail('field-count', `${letter} takes ${want} field${want === '1' ? '' : 's'}${names}, got ${values.length}`, helloVersion);
  }
  try {
    return { ok: true, message: spec.decode(new Fields(values, spec.fields)), framing };
  } catch (e) {
    if (e instanceof FieldFault) return fail(e.reason, `${letter} ${e.detail}`, helloVersion);
    throw e;
  }
}

// ---- encoding ------------------------------------------------------------------

function int(value: number, lo: number, hi: number, field: string): string {
  if (!Number.isInteger(value) || value < lo || value > hi) throw new RangeError(`${field}: ${value} is not an integer in ${lo}..${hi}`);
  return String(value);
}

function textOf(text: string, maxChars: number, field: string): string {
  if (text.length > maxChars) throw new RangeError(`${field}: ${text.length} characters, at most ${maxChars}`);
  if (text.includes('\0')) throw new RangeError(`${field}: holds a NUL character`);
  return encodeText(text, field);
}

function fieldsOf(m: BoardMessage): [string, string[]] {
  switch (m.type) {
    case 'hello':
      return ['H', [int(m.version, 1, INT32_MAX, 'hello.version'), textOf(m.board, BOARD_NAME_MAX_CHARS, 'hello.board'), int(m.adc_bits, 8, 10, 'hello.adc_bits'), int(m.period_ms, 1, 65535, 'hello.period_ms')]];
    case 'lcd':
      return ['L', [int(m.row, 0, 1, 'lcd.row'), textOf(m.text, LCD_TEXT_MAX_CHARS, 'lcd.text')]];
    case 'key': {
      if (m.key.length !== 1 || !KEYS.includes(m.key)) throw new RangeError(`key.key: ${JSON.stringify(m.key)} is not one of 0-9 * #`);
      if (m.source !== undefined && m.source !== 'L' && m.source !== 'R') throw new RangeError(`key.source: ${JSON.stringify(m.source)} is not L or R`);
      const key = encodeText(m.key);
      return ['K', m.source === undefined ? [key] : [key, m.source]];
    }
    case 'mode':
      if (!MODES.includes(m.mode)) throw new RangeError(`mode.mode: ${JSON.stringify(m.mode)} is not one of ${MODES.join(', ')}`);
      if (!SCREENS.includes(m.screen)) throw new RangeError(`mode.screen: ${JSON.stringify(m.screen)} is not one of ${SCREENS.join(', ')}`);
      int(m.portb, 0, 255, 'mode.portb');
      return ['M', [m.mode, HEX[m.portb >> 4] + HEX[m.portb & 15], m.screen, m.wait ? '1' : '0']];
    case 'gear':
      return ['G', [int(m.gear, 1, 9, 'gear.gear'), int(m.setpoint_adc, 0, 1023, 'gear.setpoint_adc'), int(m.position_adc, 0, 1023, 'gear.position_adc')]];
    case 'telemetry':
      return [
        'T',
        [
          int(m.seq, 0, 65535, 'telemetry.seq'),
          int(m.t_ms, 0, UINT32_MAX, 'telemetry.t_ms'),
          int(m.vbat_adc, 0, 1023, 'telemetry.vbat_adc'),
          int(m.ibat_adc, 0, 1023, 'telemetry.ibat_adc'),
          int(m.hall_period_us, 0, INT32_MAX, 'telemetry.hall_period_us'),
          int(m.pot_adc, 0, 1023, 'telemetry.pot_adc'),
          int(m.rx_bad, 0, 65535, 'telemetry.rx_bad'),
        ],
      ];
    case 'query':
      return ['Q', []];
    case 'pid':
      return ['P', [int(m.kp, -32768, 32767, 'pid.kp'), int(m.ki_milli, -32768, 32767, 'pid.ki_milli'), int(m.kd, -32768, 32767, 'pid.kd')]];
    case 'versions':
      return ['V', [int(m.max_version, 1, INT32_MAX, 'versions.max_version')]];
  }
}

/**
 * The canonical line of a message in a framing (EB1 by default), '$' through "\r\n". Throws
 * RangeError naming the field when a value is out of range, or when the line would exceed
 * 96 bytes (an H whose board name needs many escapes). parseLine(encodeMessage(m, f)) gives
 * m back, in framing f.
 */
export function encodeMessage(msg: BoardMessage, framing: Framing = 1): string {
  const [letter, fields] = fieldsOf(msg);
  const body = `EB${letter}${fields.map((f) => ',' + f).join('')}`;
  const line = `$${body}*${checkHex(body, framing)}\r\n`;
  if (line.length > LINE_MAX_BYTES) throw new RangeError(`${msg.type}: the line would be ${line.length} bytes, at most ${LINE_MAX_BYTES}`);
  return line;
}

/** encodeMessage as the bytes to write (every character of a line is ASCII). */
export function encodeMessageBytes(msg: BoardMessage, framing: Framing = 1): Uint8Array {
  return asciiBytes(encodeMessage(msg, framing));
}

export function asciiBytes(text: string): Uint8Array {
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) out[i] = text.charCodeAt(i) & 0xff;
  return out;
}

// ---- telemetry scaling -----------------------------------------------------------

/** Wheel circumference of the thesis's bike: 2π · 0.3345 m. */
export const WHEEL_CIRCUMFERENCE_M = 2 * Math.PI * 0.3345;

/** SI values of one T line, by the scaling of docs/serial-protocol.md (10-bit vbat/ibat, Vref 5 V). */
export function telemetryToSample(t: TelemetryMessage): TelemetrySample {
  return {
    t_ms: t.t_ms,
    battery_v: (t.vbat_adc * 60) / 1023,
    battery_a: ((t.ibat_adc - 512) * 20) / 512,
    // 0 means no Hall pulse for 2 s: the wheel stands.
    wheel_speed_mps: t.hall_period_us === 0 ? 0 : WHEEL_CIRCUMFERENCE_M / (t.hall_period_us * 1e-6),
    pot_adc: t.pot_adc,
  };
}

// ---- streaming receiver ------------------------------------------------------------

/** One valid line: the message, its framing, and its text as received ('$' to the check, no terminator). */
export interface DecodedLine {
  message: BoardMessage;
  framing: Framing;
  raw: string;
}

/** One dropped line; raw shows what was buffered, non-printable bytes as \xNN. */
export interface DroppedLine {
  reason: DropReason;
  detail: string;
  raw: string;
  helloVersion?: number;
  /** An intact EB1 line refused only for its framing (see ParseResult). */
  refusedEb1?: BoardMessage;
}

export interface LineDecoderHandlers {
  onLine?(line: DecodedLine): void;
  onDrop?(drop: DroppedLine): void;
}

/**
 * The receiving rules of docs/serial-protocol.md over a byte stream, with a buffer of at
 * most 96 bytes: '$' opens a line (a line still open is dropped: too-long if it had
 * overflowed, else syntax); '\n' closes it (one '\r' before it is stripped); a byte with
 * no line open is dropped uncounted; a line longer than the buffer is dropped whole at its
 * '\n' (or the next '$') and counted once as too-long. It never stops.
 */
export class LineDecoder {
  private readonly buf = new Uint8Array(LINE_MAX_BYTES);
  private n = 0;
  private open = false;
  private overflow = false;
  private readonly counts = emptyDropCounts();
  private ok = 0;
  /** The framings taken; the connection narrows it to 2 once the board speaks EB2. */
  accept: Accept = 'any';

  constructor(private readonly handlers: LineDecoderHandlers = {}) {}

  /** Feeds bytes; returns the messages of the lines they completed. */
  push(bytes: Uint8Array): BoardMessage[] {
    return this.pushLines(bytes).map((l) => l.message);
  }

  /** Feeds bytes; returns the lines they completed, each with its raw text for the log. */
  pushLines(bytes: Uint8Array): DecodedLine[] {
    const out: DecodedLine[] = [];
    for (let i = 0; i < bytes.length; ++i) {
      const b = bytes[i];
      if (b === 0x24) {
        if (this.open) this.drop(this.overflow ? 'too-long' : 'syntax', this.overflow ? `line longer than ${LINE_MAX_BYTES} bytes, cut by a new '$'` : "line cut short by a new '$'");
        this.open = true;
        this.overflow = false;
        this.buf[0] = b;
        this.n = 1;
      } else if (!this.open) {
        // Between lines: noise, dropped uncounted.
      } else if (b === 0x0a) {
        this.close(out);
      } else if (!this.overflow) {
        if (this.n < LINE_MAX_BYTES) this.buf[this.n++] = b;
        else this.overflow = true;
      }
    }
    return out;
  }

  /** Forgets a partly received line without counting it (a reopened port starts afresh). */
  reset(): void {
    this.open = false;
    this.overflow = false;
    this.n = 0;
  }

  /** Lines dropped so far, by reason. */
  get drops(): Readonly<DropCounts> {
    return { ...this.counts };
  }

  get dropTotal(): number {
    return DROP_REASONS.reduce((sum, r) => sum + this.counts[r], 0);
  }

  get linesOk(): number {
    return this.ok;
  }

  private close(out: DecodedLine[]): void {
    const overflow = this.overflow;
    let n = this.n;
    this.open = false;
    this.overflow = false;
    this.n = 0;
    if (overflow) {
      this.drop('too-long', `line longer than ${LINE_MAX_BYTES} bytes`);
      return;
    }
    if (n > 0 && this.buf[n - 1] === 0x0d) --n;
    const text = String.fromCharCode(...this.buf.subarray(0, n));
    const r = parseContent(text, this.accept);
    if (r.ok) {
      ++this.ok;
      const line = { message: r.message, framing: r.framing, raw: text };
      out.push(line);
      this.handlers.onLine?.(line);
    } else {
      this.drop(r.reason, r.detail, text, r.helloVersion, r.refusedEb1);
    }
  }

  private drop(reason: DropReason, detail: string, text?: string, helloVersion?: number, refusedEb1?: BoardMessage): void {
    ++this.counts[reason];
    if (!this.handlers.onDrop) return;
    const raw = printable(text ?? String.fromCharCode(...this.buf.subarray(0, this.n)));
    const d: DroppedLine = { reason, detail, raw };
    if (helloVersion !== undefined) d.helloVersion = helloVersion;
    if (refusedEb1 !== undefined) d.refusedEb1 = refusedEb1;
    this.handlers.onDrop(d);
  }
}

function printable(s: string): string {
  let out = '';
  for (let i = 0; i < s.length; ++i) {
    const c = s.charCodeAt(i);
    out += c >= 0x20 && c <= 0x7e && c !== 0x5c ? s[i] : `\\x${c.toString(16).toUpperCase().padStart(2, '0')}`;
  }
  return out;
}
