/**
 * Faster inner loops for saxes 6.0.0, the one XML parser of route import (xmlReader.ts).
 * Not a second parser: saxes's own state machine, with five of its methods given a fast
 * path for the common case and saxes's method itself for everything else.
 *
 * - captureNameChars (names), sAttribValueQuoted (attribute values), handleTextInRoot
 *   (character data): a charCodeAt loop over the characters saxes's per-character
 *   getCode() and switch would pass over with no effect but to advance i and column
 *   (and line at a \n in text): ASCII name characters; plain characters; plain
 *   characters and line feeds. If the run ends on the character saxes's loop would
 *   end on in the common case (a plain ASCII non-name character; the closing quote;
 *   '<'), the fast path does exactly what saxes does there (the same slice, the same
 *   i, prevI, column, line, positionAtNewLine, state and handler call). Anything else
 *   ('&', CR, ']', '>', a control character, a surrogate, the chunk's end) hands the
 *   call to saxes's method from the start, as nothing has been changed yet: every
 *   error, entity and line end is saxes's own work, with its message and position.
 * - write: saxes's, but its loop calls the nine states markup spends its time in
 *   directly (the rest through saxes's state table), so V8 can inline them; saxes's
 *   one call site for ~45 state functions could not be.
 * - processAttribsPlain: duplicate attributes found by comparing a tag's few names,
 *   not by a look-up of each in its attribute object.
 * - sOpenWaka: a whole start tag of the common form (ASCII names, name="value"
 *   attributes separated by spaces or tabs, no line end, in this chunk) or end tag
 *   "</name>" read at once, then saxes's effects replayed in its order with its
 *   positions and states (pushAttribPlain, processAttribsPlain, openTag or
 *   openSelfClosingTag done in place, attribList left empty as saxes leaves it; an end
 *   tag through saxes's own closeTag); its names handed out from small caches of
 *   strings (scanName).
 *
 * Why: on a 1 000 000-point GPX, saxes's name, attribute-value and text loops and its
 * state dispatch were ~60 % of the parse (CPU profile); then the ~12 state calls of a
 * start tag and the fresh name strings (hashed at each attribute store) were ~20 %.
 *
 * The fields and state numbers used are saxes's private ones, so this is tied to saxes
 * 6.0.0, pinned exactly in package.json. tests/xmlDifferentialSaxes.test.ts checks
 * that a parser with these paths gives the same events, errors, lines, columns and
 * positions as saxes as shipped, on seeded mutants and token soups, whole and in
 * chunks, and that every method, field and state number used here exists in saxes.
 */
import { SaxesParser } from 'saxes';

/** The private state and methods of a saxes parser the fast paths read, keep up to date or call. */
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
  tag: SaxesTagShape | null;
  attribList: { name: string; value: string }[];
  fail(message: string): void;
  readonly closed: boolean;
  carriedFromPrevious: string | undefined;
  stateTable: ((this: SaxesInternals) => void)[];
  end(): SaxesInternals;
  write(chunk: string | object | null): SaxesInternals;
  sText(): void;
  sOpenWaka(): void;
  sOpenTag(): void;
  sAttrib(): void;
  sAttribName(): void;
  sAttribValue(): void;
  sAttribValueClosed(): void;
  sCloseTag(): void;
  tags: unknown[];
  xmlnsOpt: boolean;
  closedRoot: boolean;
  sawRoot: boolean;
  xmlDeclPossible: boolean;
  openTagStartHandler: ((tag: SaxesTagShape) => void) | undefined;
  attributeHandler: ((attribute: { name: string; value: string }) => void) | undefined;
  openTagHandler: ((tag: SaxesTagShape) => void) | undefined;
  closeTagHandler: ((tag: SaxesTagShape) => void) | undefined;
  openTag(): void;
  openSelfClosingTag(): void;
  closeTag(): void;
}

/** The tag object saxes's sOpenTag makes when not in xmlns mode (the same shape, in the same order). */
interface SaxesTagShape {
  name: string;
  attributes: Record<string, string>;
  isSelfClosing?: boolean;
}

/** saxes's own method names and fields this file calls, reads or replays (the test checks each exists on a parser). */
export const SAXES_SCANNED_METHODS = [
  'captureNameChars', 'sAttribValueQuoted', 'handleTextInRoot', 'processAttribsPlain', 'fail', 'end', 'write',
  'sText', 'sOpenWaka', 'sOpenTag', 'sAttrib', 'sAttribName', 'sAttribValue', 'sAttribValueClosed', 'sCloseTag',
  'openTag', 'openSelfClosingTag', 'closeTag', 'pushAttribPlain', 'processAttribsPlain',
] as const;
export const SAXES_SCANNED_FIELDS = [
  'chunk', 'chunkPosition', 'i', 'prevI', 'column', 'line', 'positionAtNewLine', 'name', 'text', 'q', 'forbiddenState', 'state', 'pushAttrib', 'tag', 'attribList',
  'carriedFromPrevious', 'stateTable', 'tags', 'xmlnsOpt', 'closedRoot', 'sawRoot', 'xmlDeclPossible',
  'fragmentOpt',
] as const;

/** saxes's FORBIDDEN_START: no "]" or "]]" just read, so a ">" is plain text. */
const FORBIDDEN_START = 0;
const NL = 0x0a;
const AMP = 0x26;
const LESS = 0x3c;
const GREATER = 0x3e;
const CLOSE_BRACKET = 0x5d;
/** saxes's state numbers (saxes.js's S_* constants; the test checks each against saxes.js). */
export const S_TEXT = 13;
export const S_OPEN_WAKA = 15;
export const S_OPEN_TAG = 34;
export const S_ATTRIB = 36;
export const S_ATTRIB_NAME = 37;
export const S_ATTRIB_VALUE = 39;
export const S_ATTRIB_VALUE_QUOTED = 40;
export const S_ATTRIB_VALUE_CLOSED = 41;
export const S_OPEN_TAG_SLASH = 35;
export const S_CLOSE_TAG = 43;
const CR = 0x0d;
/** getCode10 returns every code in [0x20, 0xD800) as itself: the plain characters. */
const FIRST_PLAIN = 0x20;
const FIRST_SURROGATE = 0xd800;
/** Up to this many attributes on a tag, duplicates are found by comparing names (processAttribsPlain). */
export const DUPLICATE_SCAN_MAX = 8;

/** XML 1.0 NameChar in ASCII: [A-Za-z0-9_:.-] (xmlchars's isNameChar, restricted to c < 128). */
const ASCII_NAME_CHAR = new Uint8Array(128);
/** XML 1.0 NameStartChar in ASCII: [A-Za-z_:] (xmlchars's isNameStartChar, restricted to c < 128). */
const ASCII_NAME_START = new Uint8Array(128);
for (let c = 0; c < 128; c++) {
  const ch = String.fromCharCode(c);
  ASCII_NAME_CHAR[c] = /[A-Za-z0-9_:.-]/.test(ch) ? 1 : 0;
  ASCII_NAME_START[c] = /[A-Za-z_:]/.test(ch) ? 1 : 0;
}
const SPACE = 0x20;
const TAB = 0x09;
const SLASH = 0x2f;
const EQUAL = 0x3d;
const DOUBLE_QUOTE = 0x22;
const SINGLE_QUOTE = 0x27;
/** Start tags of up to this many attributes are read whole by sOpenWaka's fast path; longer ones by saxes's states. */
export const FAST_TAG_MAX_ATTRIBUTES = 8;
/** Per attribute of the tag being read: the offsets of its opening and closing quotes. */
const spans = new Int32Array(FAST_TAG_MAX_ATTRIBUTES * 2);
/** The tag's attribute names and values, between reading them and storing them in the tag. */
const names: string[] = new Array<string>(FAST_TAG_MAX_ATTRIBUTES).fill('');
const values: string[] = new Array<string>(FAST_TAG_MAX_ATTRIBUTES).fill('');
/**
 * Names are handed out from two small caches of strings rather than sliced afresh: the
 * same characters, so nothing any handler can see changes, but V8 then hashes and
 * internalises each name once, not at every attribute store and tag-name comparison.
 * scanName first tries a guess (for an end tag, the open element's name; else the last
 * name that began with the same two characters) against the text, then reads the name
 * character by character and looks it up by its length and first and last characters.
 */
const NAME_CACHE_SIZE = 256;
const nameCache: string[] = new Array<string>(NAME_CACHE_SIZE).fill('');
const guessCache: string[] = new Array<string>(NAME_CACHE_SIZE).fill('');
/** The name scanName last read. */
let scanned = '';

/**
 * The end of the run of ASCII name characters starting at start (whose first character
 * is one), exactly where a charCodeAt loop over ASCII_NAME_CHAR would stop; the run's
 * string in scanned. guess may be '' (none).
 */
function scanName(chunk: string, start: number, guess: string): number {
  const head = ((chunk.charCodeAt(start) << 5) ^ (chunk.charCodeAt(start + 1) | 0)) & (NAME_CACHE_SIZE - 1);
  if (guess === '') guess = guessCache[head];
  const length = guess.length;
  if (length !== 0) {
    let k = 0;
    while (k < length && guess.charCodeAt(k) === chunk.charCodeAt(start + k)) k++;
    if (k === length) {
      // Every character of a guess is an ASCII name character; the run ends where the guess does if the next is none.
      const c = chunk.charCodeAt(start + length);
      if (!(c < 128 && ASCII_NAME_CHAR[c] === 1)) {
        scanned = guess;
        return start + length;
      }
    }
  }
  let end = start + 1;
  let c = chunk.charCodeAt(end);
  while (c < 128 && ASCII_NAME_CHAR[c] === 1) c = chunk.charCodeAt(++end);
  scanned = guessCache[head] = nameAt(chunk, start, end);
  return end;
}

function nameAt(chunk: string, start: number, end: number): string {
  const length = end - start;
  const slot = (chunk.charCodeAt(start) * 7 + length * 31 + chunk.charCodeAt(end - 1)) & (NAME_CACHE_SIZE - 1);
  const cached = nameCache[slot];
  if (cached.length === length) {
    let k = 0;
    while (k < length && cached.charCodeAt(k) === chunk.charCodeAt(start + k)) k++;
    if (k === length) return cached;
  }
  return (nameCache[slot] = chunk.slice(start, end));
}
/** sOpenWaka's fast path is running (a handler it calls may parse another text: that one takes saxes's path). */
let replaying = false;

/** Gives proto (a SaxesParser subclass's prototype) the fast paths of the header. */
export function installSaxesScans(proto: SaxesParser): void {
  const base = SaxesParser.prototype as unknown as SaxesInternals;
  const own = proto as unknown as SaxesInternals;
  const captureNameChars = base.captureNameChars;
  const sAttribValueQuoted = base.sAttribValueQuoted;
  const handleTextInRoot = base.handleTextInRoot;

  // saxes's processAttribsPlain, which asks the tag's (empty, null-prototype) attribute
  // object whether each name is there yet: a keyed look-up of a freshly sliced string,
  // which V8 hashes and looks up in its string table first, a fifth of the parse of a
  // large GPX. The object is empty when saxes calls this (sOpenTag makes it; readXml sets
  // no opentagstart handler that could fill it), so a name is a duplicate exactly when
  // an earlier attribute of the same tag has it, and up to DUPLICATE_SCAN_MAX attributes the names are compared directly
  // (short strings, mostly of different lengths); beyond that, saxes's look-up. Either
  // way a duplicate fails at the same attribute, in the same order, and the store is
  // saxes's. (Emptying the list for reuse, list.length = 0, cost more than a new array.)
  (own as unknown as { processAttribsPlain(this: SaxesInternals): void }).processAttribsPlain = function (this: SaxesInternals): void {
    const list = this.attribList;
    const attributes = (this.tag as SaxesTagShape).attributes;
    const n = list.length;
    for (let k = 0; k < n; k++) {
      const { name, value } = list[k];
      let duplicate = false;
      if (n <= DUPLICATE_SCAN_MAX) {
        for (let j = 0; j < k; j++) {
          if (list[j].name === name) {
            duplicate = true;
            break;
          }
        }
      } else duplicate = attributes[name] !== undefined;
      if (duplicate) this.fail(`duplicate attribute: ${name}.`);
      attributes[name] = value;
    }
    this.attribList = [];
  };

  // saxes's write, but for its loop: saxes calls stateTable[state] for every state it
  // enters, ~20 a GPX point, one call site for ~45 functions that V8 cannot inline. The
  // states markup spends its time in are called directly here (the same methods), the
  // rest through saxes's table.
  own.write = function (this: SaxesInternals, input: string | object | null): SaxesInternals {
    if (this.closed) {
      this.fail('cannot write after close; assign an onready handler.');
      return this;
    }
    let end = false;
    let chunk: string;
    if (input === null) {
      end = true;
      chunk = '';
    } else chunk = typeof input === 'object' ? input.toString() : input;
    if (this.carriedFromPrevious !== undefined) {
      chunk = `${this.carriedFromPrevious}${chunk}`;
      this.carriedFromPrevious = undefined;
    }
    let limit = chunk.length;
    const lastCode = chunk.charCodeAt(limit - 1);
    if (!end && (lastCode === CR || (lastCode >= 0xd800 && lastCode <= 0xdbff))) {
      this.carriedFromPrevious = chunk[limit - 1];
      limit--;
      chunk = chunk.slice(0, limit);
    }
    const stateTable = this.stateTable;
    this.chunk = chunk;
    this.i = 0;
    while (this.i < limit) {
      switch (this.state) {
        case S_TEXT:
          this.sText();
          break;
        case S_OPEN_WAKA:
          this.sOpenWaka();
          break;
        case S_OPEN_TAG:
          this.sOpenTag();
          break;
        case S_ATTRIB:
          this.sAttrib();
          break;
        case S_ATTRIB_NAME:
          this.sAttribName();
          break;
        case S_ATTRIB_VALUE:
          this.sAttribValue();
          break;
        case S_ATTRIB_VALUE_QUOTED:
          this.sAttribValueQuoted();
          break;
        case S_ATTRIB_VALUE_CLOSED:
          this.sAttribValueClosed();
          break;
        case S_CLOSE_TAG:
          this.sCloseTag();
          break;
        default:
          stateTable[this.state].call(this);
      }
    }
    this.chunkPosition += limit;
    return end ? this.end() : this;
  };

  const sOpenWaka = base.sOpenWaka;
  // saxes reads a start tag in ~12 state calls (sOpenWaka, sOpenTag, then sAttrib,
  // sAttribName, sAttribValue, sAttribValueQuoted, sAttribValueClosed per attribute), an
  // end tag in two, each reading one character through getCode. Here a tag in the common
  // form (ASCII names; attributes name="value" of plain characters, separated by spaces
  // or tabs; no line end inside; all in this chunk) is first read without changing
  // anything; if it is not of that form, saxes's sOpenWaka runs from the start. If it is,
  // saxes's effects are replayed in saxes's order, each with the position, state, name
  // and q saxes has at that moment: sOpenWaka's and sOpenTag's stores, opentagstart,
  // pushAttribPlain's attribute event per attribute, then what openTag (or
  // openSelfClosingTag) does once processAttribsPlain has stored the attributes: a tag
  // with a duplicate attribute, where saxes fails, is left to saxes. An end tag
  // "</name>" sets saxes's name and position and calls saxes's own closeTag. With no
  // line end inside, saxes's column advances by one per character read.
  own.sOpenWaka = function (this: SaxesInternals): void {
    const chunk = this.chunk;
    const i0 = this.i;
    let c = chunk.charCodeAt(i0);
    if (replaying || this.name !== '' || this.xmlnsOpt) return sOpenWaka.call(this);
    const column0 = this.column;
    if (c === SLASH) {
      c = chunk.charCodeAt(i0 + 1);
      if (!(c < 128 && ASCII_NAME_CHAR[c] === 1)) return sOpenWaka.call(this);
      const tags = this.tags;
      const open = tags.length === 0 ? '' : (tags[tags.length - 1] as SaxesTagShape).name;
      const j = scanName(chunk, i0 + 1, open);
      if (chunk.charCodeAt(j) !== GREATER) return sOpenWaka.call(this);
      this.state = S_CLOSE_TAG;
      this.xmlDeclPossible = false;
      this.name = scanned;
      this.prevI = j;
      this.i = j + 1;
      this.column = column0 + (j + 1 - i0);
      this.closeTag();
      return;
    }
    if (!(c < 128 && ASCII_NAME_START[c] === 1) || this.closedRoot || this.text !== '') return sOpenWaka.call(this);
    const nameEnd = scanName(chunk, i0, '');
    const name = scanned;
    // The state saxes is in when it reads the tag's last '>': after the name, after a
    // value's closing quote, after white space, or after '/'.
    let endState = S_OPEN_TAG;
    let n = 0;
    let at = nameEnd;
    for (;;) {
      c = chunk.charCodeAt(at);
      if (c === GREATER) break;
      if (c === SLASH) {
        if (chunk.charCodeAt(at + 1) !== GREATER) return sOpenWaka.call(this);
        endState = S_OPEN_TAG_SLASH;
        at++;
        break;
      }
      if (c !== SPACE && c !== TAB) return sOpenWaka.call(this);
      let k = at + 1;
      c = chunk.charCodeAt(k);
      while (c === SPACE || c === TAB) c = chunk.charCodeAt(++k);
      if (c === GREATER || c === SLASH) {
        endState = S_ATTRIB;
        at = k;
        continue;
      }
      if (!(c < 128 && ASCII_NAME_START[c] === 1) || n === FAST_TAG_MAX_ATTRIBUTES) return sOpenWaka.call(this);
      k = scanName(chunk, k, '');
      if (chunk.charCodeAt(k) !== EQUAL) return sOpenWaka.call(this);
      names[n] = scanned;
      const equal = k;
      const q = chunk.charCodeAt(++k);
      if (q !== DOUBLE_QUOTE && q !== SINGLE_QUOTE) return sOpenWaka.call(this);
      c = chunk.charCodeAt(++k);
      while (c >= FIRST_PLAIN && c < FIRST_SURROGATE && c !== q && c !== AMP && c !== LESS) c = chunk.charCodeAt(++k);
      if (c !== q) return sOpenWaka.call(this);
      spans[2 * n] = equal + 1;
      spans[2 * n + 1] = k;
      n++;
      endState = S_ATTRIB_VALUE_CLOSED;
      at = k + 1;
    }
    // The whole tag is of the common form, and ends at at ('>'). Its names, and whether
    // two attributes share one (saxes then fails at the '>': its path takes the tag).
    for (let a = 1; a < n; a++) {
      const attributeName = names[a];
      for (let b = 0; b < a; b++) if (names[b] === attributeName) return sOpenWaka.call(this);
    }
    if (this.attribList.length !== 0) return sOpenWaka.call(this);
    // Replay saxes: sOpenWaka, sOpenTag, per attribute pushAttribPlain at its closing
    // quote, then openTag (processAttribsPlain: the attributes stored in order, none a
    // duplicate; attribList, which saxes empties there, is left empty) or
    // openSelfClosingTag.
    replaying = true;
    try {
      this.xmlDeclPossible = false;
      this.state = S_OPEN_TAG;
      this.prevI = nameEnd;
      this.i = nameEnd + 1;
      this.column = column0 + (nameEnd + 1 - i0);
      const tag: SaxesTagShape = (this.tag = { name, attributes: Object.create(null) as Record<string, string> });
      const start = this.openTagStartHandler;
      if (start !== undefined) start.call(this, tag);
      this.sawRoot = true;
      for (let a = 0; a < n; a++) {
        const quote = spans[2 * a];
        const close = spans[2 * a + 1];
        this.state = S_ATTRIB_VALUE_QUOTED;
        const attributeName = (this.name = names[a]);
        this.q = chunk.charCodeAt(quote);
        this.prevI = close;
        this.i = close + 1;
        this.column = column0 + (close + 1 - i0);
        const value = (values[a] = chunk.slice(quote + 1, close));
        const onAttribute = this.attributeHandler;
        if (onAttribute !== undefined) onAttribute.call(this, { name: attributeName, value });
        this.name = this.text = '';
        this.q = null;
        this.state = S_ATTRIB_VALUE_CLOSED;
      }
      this.state = endState;
      this.prevI = at;
      this.i = at + 1;
      this.column = column0 + (at + 1 - i0);
      const attributes = tag.attributes;
      for (let a = 0; a < n; a++) attributes[names[a]] = values[a];
      const onOpen = this.openTagHandler;
      const tags = this.tags;
      if (endState === S_OPEN_TAG_SLASH) {
        tag.isSelfClosing = true;
        if (onOpen !== undefined) onOpen.call(this, tag);
        const onClose = this.closeTagHandler;
        if (onClose !== undefined) onClose.call(this, tag);
        const top = (this.tag = (tags[tags.length - 1] as SaxesTagShape | undefined) ?? null);
        if (top === null) this.closedRoot = true;
      } else {
        tag.isSelfClosing = false;
        if (onOpen !== undefined) onOpen.call(this, tag);
        tags.push(tag);
      }
      this.state = S_TEXT;
      this.name = '';
    } finally {
      replaying = false;
    }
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
