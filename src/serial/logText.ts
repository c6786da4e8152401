/**
 * A log file's bytes as text, and lines quoted readably in messages. A file chosen for replay
 * may be anything (a firmware image, a zip): one that is mostly not text is refused with the
 * offset of its first binary byte, not parsed into a line of mojibake. A text log with a few
 * bad bytes is read, and its messages quote lines with control characters as \xNN and
 * undecodable UTF-8 as \uFFFD (the replacement character the decoder put there), capped.
 */

/** Bytes looked at to judge whether a file is text (a log's first lines say it). */
export const TEXT_SNIFF_BYTES = 8192;
/** More than this share of non-text bytes in the sniffed part makes the file binary. */
export const BINARY_SHARE = 0.1;
/** Characters of a line quoted in a message. */
export const EXCERPT_CHARS = 40;

/** A file that is not a text log; the message names the first binary byte. */
export class BinaryLogError extends Error {
  override name = 'BinaryLogError';
  constructor(readonly offset: number) {
    super(`this is not a text log (binary data at byte ${offset})`);
  }
}

/** Control bytes a text log may hold: tab, line feed, form feed, carriage return. */
const isTextControl = (b: number) => b === 9 || b === 10 || b === 12 || b === 13;

/** Length of the valid UTF-8 sequence starting at i (1–4), or 0 if it is not one. */
function utf8Length(bytes: Uint8Array, i: number): number {
  const b = bytes[i];
  if (b < 0x80) return 1;
  const n = b >= 0xc2 && b <= 0xdf ? 2 : b >= 0xe0 && b <= 0xef ? 3 : b >= 0xf0 && b <= 0xf4 ? 4 : 0;
  if (n === 0 || i + n > bytes.length) return 0;
  for (let k = 1; k < n; k++) if ((bytes[i + k] & 0xc0) !== 0x80) return 0;
  // Overlong three- and four-byte forms, surrogates, and code points past U+10FFFF.
  const c1 = bytes[i + 1];
  if ((b === 0xe0 && c1 < 0xa0) || (b === 0xed && c1 > 0x9f) || (b === 0xf0 && c1 < 0x90) || (b === 0xf4 && c1 > 0x8f)) return 0;
  return n;
}

/**
 * The offset of the first binary byte if the file is binary: a NUL (no text log has one), or
 * more than BINARY_SHARE of the first TEXT_SNIFF_BYTES bytes neither printable nor UTF-8.
 * undefined for a text file.
 */
export function binaryOffset(bytes: Uint8Array): number | undefined {
  const end = Math.min(bytes.length, TEXT_SNIFF_BYTES);
  let first: number | undefined;
  let bad = 0;
  let nul = false;
  for (let i = 0; i < end; ) {
    const b = bytes[i];
    // A sequence the sniff window cuts is judged by the whole file's bytes.
    const n = utf8Length(bytes, i);
    if (n === 0 || (b < 0x20 && !isTextControl(b)) || b === 0x7f) {
      first ??= i;
      bad++;
      nul ||= b === 0;
      i++;
    } else i += n;
  }
  if (first === undefined) return undefined;
  return nul || bad > BINARY_SHARE * end ? first : undefined;
}

/** A log file's text (a BOM kept, for the CSV check); throws BinaryLogError for a binary file. */
export function logFileText(bytes: Uint8Array): string {
  const at = binaryOffset(bytes);
  if (at !== undefined) throw new BinaryLogError(at);
  return new TextDecoder('utf-8', { ignoreBOM: true }).decode(bytes);
}

const hex2 = (c: number) => c.toString(16).toUpperCase().padStart(2, '0');

/**
 * A line as a message quotes it: in double quotes, C0/C1 controls and DEL as \xNN, U+FFFD
 * as \uFFFD, a backslash or quote escaped, at most `max` characters of the line, then "…".
 */
export function readableExcerpt(line: string, max = EXCERPT_CHARS): string {
  const chars = Array.from(line);
  let out = '';
  for (const ch of chars.slice(0, max)) {
    const c = ch.codePointAt(0)!;
    if (c < 0x20 || (c >= 0x7f && c <= 0x9f)) out += `\\x${hex2(c)}`;
    else if (c === 0xfffd) out += '\\uFFFD';
    else if (ch === '\\' || ch === '"') out += `\\${ch}`;
    else out += ch;
  }
  return `"${out}${chars.length > max ? '…' : ''}"`;
}
