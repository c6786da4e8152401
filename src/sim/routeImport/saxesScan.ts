/**
 * Faster inner loops for saxes 6.0.0, the one XML parser of route import (xmlReader.ts):
 * not a second parser, but a run-ahead in front of three of saxes's own scanning
 * methods (and its attribute list reused, not remade, at every start tag). Each run-ahead skips only characters that the saxes method would itself pass
 * over without effect but to advance i and column (and line at a \n): ASCII name
 * characters in a name, plain characters in an attribute value, plain characters and
 * line feeds in text. It records what it skipped exactly as saxes would (the slice in
 * name or text; i, column, line, positionAtNewLine), then calls saxes's method, which
 * reads on from there and meets the character that ends the run, so every decision,
 * event and error message (with its line and column) is saxes's own.
 *
 * Why: saxes reads every character through getCode() and a switch; on a 1 000 000-point
 * GPX its name, attribute-value and text loops were ~40 % of the parse. The run-ahead is
 * a charCodeAt loop with one comparison per character.
 *
 * The fields touched are saxes's private ones (saxes.d.ts marks them private), so this
 * is tied to saxes 6.0.0, pinned exactly in package.json: tests/xmlDifferentialSaxes
 * .test.ts checks that a parser with the run-aheads gives the same events and errors as
 * saxes as shipped, on every mutant of the differential corpus, and fails if a saxes
 * update renames a method or field used here (it checks they exist).
 */
import { SaxesParser } from 'saxes';

/** The private state of a saxes parser the run-aheads read and keep up to date. */
interface SaxesInternals {
  chunk: string;
  chunkPosition: number;
  i: number;
  column: number;
  line: number;
  positionAtNewLine: number;
  name: string;
  text: string;
  q: number | null;
  forbiddenState: number;
  prevI: number;
  state: number;
  pushAttrib(name: string, value: string): void;
  textHandler: ((text: string) => void) | undefined;
  captureNameChars(): number;
  sAttribValueQuoted(): void;
  handleTextInRoot(): void;
  tag: { attributes: Record<string, string> };
  attribList: { name: string; value: string }[];
  fail(message: string): void;
}

/** saxes's own method names and fields this file relies on (the test checks each exists on a parser). */
export const SAXES_SCANNED_METHODS = ['captureNameChars', 'sAttribValueQuoted', 'handleTextInRoot', 'processAttribsPlain', 'fail'] as const;
export const SAXES_SCANNED_FIELDS = [
  'chunk', 'chunkPosition', 'i', 'prevI', 'column', 'line', 'positionAtNewLine', 'name', 'text', 'q', 'forbiddenState', 'state', 'pushAttrib', 'tag', 'attribList',
] as const;

/** saxes's FORBIDDEN_START: no "]" or "]]" just read, so a ">" is plain text. */
const FORBIDDEN_START = 0;
const NL = 0x0a;
const AMP = 0x26;
const LESS = 0x3c;
const GREATER = 0x3e;
const CLOSE_BRACKET = 0x5d;
/** saxes's state numbers (saxes.js: S_OPEN_WAKA, S_ATTRIB_VALUE_CLOSED). */
export const S_OPEN_WAKA = 15;
export const S_ATTRIB_VALUE_CLOSED = 41;
/** getCode10 returns every code in [0x20, 0xD800) as itself: the plain characters. */
const FIRST_PLAIN = 0x20;
const FIRST_SURROGATE = 0xd800;

/** XML 1.0 NameChar in ASCII: [A-Za-z0-9_:.-] (xmlchars's isNameChar, restricted to c < 128). */
const ASCII_NAME_CHAR = new Uint8Array(128);
for (let c = 0; c < 128; c++) {
  const ch = String.fromCharCode(c);
  ASCII_NAME_CHAR[c] = /[A-Za-z0-9_:.-]/.test(ch) ? 1 : 0;
}

/** Makes proto (a SaxesParser subclass's prototype) run ahead in names, attribute values and text. */
export function installSaxesScans(proto: SaxesParser): void {
  const base = SaxesParser.prototype as unknown as SaxesInternals;
  const own = proto as unknown as SaxesInternals;
  const captureNameChars = base.captureNameChars;
  const sAttribValueQuoted = base.sAttribValueQuoted;
  const handleTextInRoot = base.handleTextInRoot;

  // saxes's processAttribsPlain with an indexed loop and the attribute list emptied for
  // reuse rather than replaced (a new array every start tag, a million at a million points).
  (own as unknown as { processAttribsPlain(this: SaxesInternals): void }).processAttribsPlain = function (this: SaxesInternals): void {
    const list = this.attribList;
    const attributes = this.tag.attributes;
    for (let k = 0; k < list.length; k++) {
      const { name, value } = list[k];
      if (attributes[name] !== undefined) this.fail(`duplicate attribute: ${name}.`);
      attributes[name] = value;
    }
    list.length = 0;
  };

  own.captureNameChars = function (this: SaxesInternals): number {
    const chunk = this.chunk;
    const start = this.i;
    let i = start;
    let c = chunk.charCodeAt(i);
    while (c < 128 && ASCII_NAME_CHAR[c] === 1) c = chunk.charCodeAt(++i);
    // Ended by a plain ASCII character (not a name character): saxes's getCode reads it
    // as itself and captureNameChars returns it. Anything else (the chunk's end, a control
    // character, non-ASCII) goes to saxes from the start, as nothing has been changed yet.
    if (!(c >= FIRST_PLAIN && c < 128)) return captureNameChars.call(this);
    this.name += chunk.slice(start, i);
    this.prevI = i;
    this.i = i + 1;
    this.column += i - start + 1;
    return c;
  };

  own.sAttribValueQuoted = function (this: SaxesInternals): void {
    const chunk = this.chunk;
    const q = this.q;
    const start = this.i;
    let i = start;
    let c = chunk.charCodeAt(i);
    while (c >= FIRST_PLAIN && c < FIRST_SURROGATE && c !== q && c !== AMP && c !== LESS) c = chunk.charCodeAt(++i);
    // Ended by the closing quote: saxes's case q. Anything else ('&', '<', white space
    // other than ' ', the chunk's end, what getCode checks) goes to saxes from the start.
    if (c !== q) return sAttribValueQuoted.call(this);
    this.prevI = i;
    this.i = i + 1;
    this.column += i - start + 1;
    this.pushAttrib(this.name, this.text + chunk.slice(start, i));
    this.name = this.text = '';
    this.q = null;
    this.state = S_ATTRIB_VALUE_CLOSED;
  };

  own.handleTextInRoot = function (this: SaxesInternals): void {
    const chunk = this.chunk;
    const start = this.i;
    let i = start;
    let line = this.line;
    let column = this.column;
    let lineStart = -1;
    let c = chunk.charCodeAt(i);
    for (; ; c = chunk.charCodeAt(++i)) {
      if (c >= FIRST_PLAIN && c < FIRST_SURROGATE) {
        if (c === LESS || c === AMP || c === CLOSE_BRACKET || c === GREATER) break;
        column++;
      } else if (c === NL) {
        line++;
        column = 0;
        lineStart = i + 1;
      } else break;
    }
    // Ended by '<': saxes's case LESS, after only plain characters and line feeds (each
    // of which resets its "]]>" watch). Anything else ('&', ']', '>', CR, the chunk's
    // end, what getCode checks) goes to saxes from the start.
    if (c !== LESS) return handleTextInRoot.call(this);
    this.prevI = i;
    this.i = i + 1;
    this.column = column + 1;
    this.line = line;
    if (lineStart >= 0) this.positionAtNewLine = this.chunkPosition + lineStart;
    this.state = S_OPEN_WAKA;
    const handler = this.textHandler;
    if (handler !== undefined) {
      const text = this.text;
      const slice = chunk.slice(start, i);
      if (text.length !== 0) {
        handler(text + slice);
        this.text = '';
      } else if (slice.length !== 0) {
        handler(slice);
      }
    }
    this.forbiddenState = FORBIDDEN_START;
  };
}
