/**
 * A route file's bytes to text, by one function in Node (the CLI) and the page, so a
 * file is decoded, or refused, the same way everywhere (TextDecoder is the WHATWG
 * Encoding Standard in both):
 *
 * - a byte-order mark decides: UTF-8, UTF-16LE or UTF-16BE; a UTF-32 mark is refused;
 * - without one, UTF-16 is recognised by a NUL byte beside the first character (every
 *   GPX, KML and GeoJSON file starts with '<', '{', '[' or white space, all ASCII): it
 *   is decoded as UTF-16LE or BE, as XML 1.0 Appendix F describes;
 * - otherwise an XML declaration's encoding="..." is honoured when the Encoding
 *   Standard knows it (e.g. ISO-8859-1, windows-1252), refused by name when not;
 *   everything else is UTF-8;
 * - bytes that are not valid in the encoding are refused, naming the offset, never
 *   turned silently into U+FFFD;
 * - a UTF-16 file whose declaration names an 8-bit encoding, or the reverse, is refused.
 *
 * Every refusal says "encoding" and what to do. encodingProblem() finds the marks of a
 * file decoded the wrong way in text that arrives already decoded (importRoute's input).
 */
import { RouteImportError } from './geoRoute.ts';

const DECLARED = /^<\?xml[^>]*?\sencoding\s*=\s*["']([A-Za-z0-9._-]+)["']/;
const ADVICE = 'save it as UTF-8 and import it again';

type Utf16 = 'utf-16le' | 'utf-16be';

function sniffUtf16(b: Uint8Array): Utf16 | undefined {
  if (b.length < 2) return undefined;
  if (b[0] !== 0 && b[1] === 0) return 'utf-16le';
  if (b[0] === 0 && b[1] !== 0) return 'utf-16be';
  return undefined;
}

/** Offset of the first byte that is not well-formed UTF-8 (or -1). */
function badUtf8At(b: Uint8Array): number {
  let k = 0;
  while (k < b.length) {
    const c = b[k];
    const n = c < 0x80 ? 0 : c >= 0xc2 && c <= 0xdf ? 1 : c >= 0xe0 && c <= 0xef ? 2 : c >= 0xf0 && c <= 0xf4 ? 3 : -1;
    if (n < 0) return k;
    for (let j = 1; j <= n; j++) if (k + j >= b.length || (b[k + j] & 0xc0) !== 0x80) return k;
    // Overlong forms, surrogates and code points beyond U+10FFFF.
    if ((c === 0xe0 && b[k + 1] < 0xa0) || (c === 0xed && b[k + 1] >= 0xa0) || (c === 0xf0 && b[k + 1] < 0x90) || (c === 0xf4 && b[k + 1] >= 0x90)) return k;
    k += n + 1;
  }
  return -1;
}

function decode(bytes: Uint8Array, label: string, where: string, what: string): string {
  let decoder: TextDecoder;
  try {
    decoder = new TextDecoder(label, { fatal: true, ignoreBOM: false });
  } catch {
    throw new RouteImportError(`${where}: encoding problem: the XML declaration names the encoding "${label}", which is not supported here; ${ADVICE}`);
  }
  try {
    return decoder.decode(bytes);
  } catch {
    const at = label === 'utf-8' ? badUtf8At(bytes) : -1;
    const place = at >= 0 ? ` (byte ${at}, 0x${bytes[at].toString(16).padStart(2, '0')}, starts no UTF-8 character)` : '';
    const hint = label === 'utf-8' ? '; if it is Latin-1 or Windows-1252, say so in its XML declaration or ' : '; ';
    throw new RouteImportError(`${where}: encoding problem: the file is not valid ${what}${place}${hint}${ADVICE}`);
  }
}

export function decodeRouteFile(bytes: Uint8Array, where: string): string {
  const b = bytes;
  if ((b[0] === 0x00 && b[1] === 0x00 && b[2] === 0xfe && b[3] === 0xff) || (b[0] === 0xff && b[1] === 0xfe && b[2] === 0x00 && b[3] === 0x00)) {
    throw new RouteImportError(`${where}: encoding problem: the file is UTF-32, which is not supported; ${ADVICE}`);
  }
  let utf16: Utf16 | undefined;
  let body = b;
  if (b[0] === 0xef && b[1] === 0xbb && b[2] === 0xbf) return decode(b.subarray(3), 'utf-8', where, 'UTF-8');
  if (b[0] === 0xff && b[1] === 0xfe) [utf16, body] = ['utf-16le', b.subarray(2)];
  else if (b[0] === 0xfe && b[1] === 0xff) [utf16, body] = ['utf-16be', b.subarray(2)];
  else utf16 = sniffUtf16(b);
  if (utf16) {
    if (body.length % 2 !== 0) throw new RouteImportError(`${where}: encoding problem: the file is UTF-16 but holds an odd number of bytes (truncated?); ${ADVICE}`);
    const text = decode(body, utf16, where, utf16 === 'utf-16le' ? 'UTF-16LE' : 'UTF-16BE');
    const declared = DECLARED.exec(text)?.[1];
    if (declared && !/^utf-16(?:le|be)?$/i.test(declared)) {
      throw new RouteImportError(`${where}: encoding problem: the file is UTF-16 but its XML declaration says encoding="${declared}"; ${ADVICE}`);
    }
    return text;
  }
  // The declaration is ASCII in every encoding it may name.
  const head = new TextDecoder('latin1').decode(b.subarray(0, 256));
  const declared = DECLARED.exec(head)?.[1];
  if (declared && /^utf-16/i.test(declared)) {
    throw new RouteImportError(`${where}: encoding problem: the XML declaration says encoding="${declared}" but the file is not UTF-16 (no byte-order mark, no NUL bytes); ${ADVICE}`);
  }
  if (declared && !/^utf-?8$/i.test(declared)) return decode(b, declared, where, declared);
  return decode(b, 'utf-8', where, 'UTF-8');
}

/**
 * What text decoded the wrong way looks like: a UTF-16 file read as UTF-8 or Latin-1
 * (a mangled mark, NULs between the characters), or UTF-16 with its bytes swapped.
 */
export function encodingProblem(text: string, where: string): RouteImportError | undefined {
  const head = text.slice(0, 64);
  const say = (what: string) => new RouteImportError(`${where}: encoding problem: ${what}; ${ADVICE}`);
  if (head.startsWith('\ufffe')) return say('the file is UTF-16 read with its bytes swapped (a reversed byte-order mark)');
  if (/^(?:\ufffd\ufffd|\u00ff\u00fe|\u00fe\u00ff)/.test(head)) return say('the file is UTF-16 (it starts with a UTF-16 byte-order mark) but was read as 8-bit text');
  // '<\0?\0x\0' or '\0<\0?\0x': ASCII characters with NULs between them (other binary junk is not text at all).
  // eslint-disable-next-line no-control-regex -- the NUL bytes are what this looks for
  if (/^(?:[\t\n\r\x20-\x7e]\u0000){3}|^(?:\u0000[\t\n\r\x20-\x7e]){3}/.test(head)) {
    return say('the file looks like UTF-16 (NUL bytes between its characters) read as 8-bit text');
  }
  return undefined;
}
