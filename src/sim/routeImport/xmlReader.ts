/**
 * The one XML parser of route import: saxes (strict XML 1.0, streaming), in Node, the
 * page and Workers alike. GPX is read from its events (gpxRead.ts); KML gets a DOM built
 * from the same events (kmlDom.ts). So a file is refused or accepted by the same rules on
 * every path, and a comment, CDATA section or DOCTYPE costs nothing extra.
 *
 * Namespaces in XML 1.0 are checked here, on saxes's plain events, with saxes's own
 * rules and messages (prefixes bound, no "xmlns" element prefix, xml/xmlns bindings, no
 * undeclaring, one colon per name, none in PI targets, no two attributes of one
 * expanded name): saxes's xmlns mode does the same but costs twice the time, as it
 * resolves every name of every element. tests/xmlDifferential.test.ts checks on every
 * mutant that this layer refuses exactly what saxes's xmlns mode refuses.
 *
 * The parse stops at the first well-formedness error, which becomes a RouteImportError
 * "<file>: not well-formed XML at line L, column C: <what>", without any parser
 * boilerplate. Entities declared in a DTD are not expanded (saxes never does): a
 * reference to one is refused as an undefined entity, so no entity expansion attack
 * can reach the page.
 */
import { SaxesParser, type SaxesTagPlain } from 'saxes';
import { RouteImportError } from './geoRoute.ts';
import { installSaxesScans } from './saxesScan.ts';

export interface XmlTag {
  /** The qualified name as written (prefix:local). */
  name: string;
  local: string;
  /** Namespace URI, '' for none. */
  uri: string;
  /** Attribute values by qualified name (entity references decoded, white space normalised). */
  attributes: Record<string, string>;
  /** Namespace URI of one of this element's attributes ('' for an unprefixed one). */
  attributeUri(name: string): string;
}

export interface XmlHandler {
  /** The root element's start tag (a Tag of its own, which may be kept); may throw to stop the parse. */
  root?(tag: XmlTag): void;
  /** Every start tag; but for the root's, the tag is valid only during the call (it is reused). */
  open(tag: XmlTag): void;
  close(): void;
  /** Character data, entity references decoded, line ends normalised to \n. */
  text?(text: string): void;
  cdata?(text: string): void;
}

/** A reader can switch its text handler off where it needs no text: saxes then slices none. */
export interface XmlControl {
  wantText(on: boolean): void;
}

/**
 * saxes keeps each event handler in a property of its own ("textHandler"...), added by
 * a keyed store when on() is first called. V8 turns an object into a slow dictionary
 * after about seven such additions, and every character saxes reads then costs a
 * dictionary look-up: a parser with eight handlers read a GPX 4-5x slower than one with
 * seven. So every handler property is made here, by plain stores in the constructor,
 * before any on(). SAXES_HANDLER_PROPERTIES must be the names saxes's on() uses
 * (tests/routeImportXml.test.ts checks that); a name missing here only costs speed.
 */
export const SAXES_HANDLER_PROPERTIES = [
  'xmldeclHandler', 'textHandler', 'piHandler', 'doctypeHandler', 'commentHandler', 'openTagStartHandler', 'attributeHandler',
  'openTagHandler', 'closeTagHandler', 'cdataHandler', 'errorHandler', 'endHandler', 'readyHandler',
] as const;
type HandlerSlots = Record<(typeof SAXES_HANDLER_PROPERTIES)[number], unknown>;

/** XML 1.0 rules whatever the declaration says: the rules browsers and xmldom apply. */
interface ReaderOptions {
  xmlns: false;
  position: true;
  defaultXMLVersion: '1.0';
  forceXMLVersion: true;
}

class Parser extends SaxesParser<ReaderOptions> {
  constructor(options: ReaderOptions) {
    super(options);
    const slots = this as unknown as HandlerSlots;
    slots.xmldeclHandler = undefined;
    slots.textHandler = undefined;
    slots.piHandler = undefined;
    slots.doctypeHandler = undefined;
    slots.commentHandler = undefined;
    slots.openTagStartHandler = undefined;
    slots.attributeHandler = undefined;
    slots.openTagHandler = undefined;
    slots.closeTagHandler = undefined;
    slots.cdataHandler = undefined;
    slots.errorHandler = undefined;
    slots.endHandler = undefined;
    slots.readyHandler = undefined;
  }

  /** on('text') / off('text') by a plain store: GPX switches text on and off twice a point, on()'s keyed store cost more. */
  setTextHandler(handler: ((text: string) => void) | undefined): void {
    (this as unknown as HandlerSlots).textHandler = handler;
  }
}
// Names, attribute values and text are skimmed ahead of saxes's per-character loops (saxesScan.ts).
installSaxesScans(Parser.prototype);

/** NameChars that are not NameStartChars (XML 1.0 5th ed. [4], [4a]). */
// eslint-disable-next-line no-misleading-character-class -- the combining marks U+0300–U+036F are name characters on their own here
const NOT_NAME_START = /^[-.0-9\u00B7\u0300-\u036F\u203F\u2040]/;
/** doctypedecl without '<!DOCTYPE' and '>' (XML 1.0 [28], [75]; the internal subset only bracketed). */
const DOCTYPE = /^\s+[^\s[>]+(?:\s+(?:SYSTEM\s+(?:"[^"]*"|'[^']*')|PUBLIC\s+(?:"[- \r\na-zA-Z0-9'()+,./:=?;!*#@$_%]*"|'[- \r\na-zA-Z0-9()+,./:=?;!*#@$_%]*')\s+(?:"[^"]*"|'[^']*')))?\s*(?:\[[\s\S]*\]\s*)?$/;
const XML_NAMESPACE = 'http://www.w3.org/XML/1998/namespace';
const XMLNS_NAMESPACE = 'http://www.w3.org/2000/xmlns/';

/** In-scope declarations of one element; most elements declare none and get no scope. */
interface Scope {
  depth: number;
  bindings: Map<string, string>;
}

/**
 * A class, not an object literal with a closure. The root gets a Tag of its own (a
 * caller may keep it); every other element is handed the one reused Tag of its parse,
 * valid only during its open() call: a Tag made per element was a tenth of readXml's
 * own time on a 1 000 000-point GPX.
 */
class Tag implements XmlTag {
  constructor(
    public name: string,
    public local: string,
    /** The resolved URI of a prefixed name; undefined for an unprefixed one, resolved when asked (GPX never asks). */
    private prefixedUri: string | undefined,
    public attributes: Record<string, string>,
    private readonly ns: Namespaces,
    private depth: number,
  ) {}

  set(name: string, local: string, prefixedUri: string | undefined, attributes: Record<string, string>, depth: number): this {
    this.name = name;
    this.local = local;
    this.prefixedUri = prefixedUri;
    this.attributes = attributes;
    this.depth = depth;
    return this;
  }

  get uri(): string {
    return this.prefixedUri ?? this.ns.resolveAt('', this.depth) ?? '';
  }

  attributeUri(name: string): string {
    if (name === 'xmlns') return XMLNS_NAMESPACE;
    const colon = name.indexOf(':');
    return colon < 0 ? '' : (this.ns.resolveAt(name.slice(0, colon), this.depth) ?? '');
  }
}

class Namespaces {
  private scopes: Scope[] = [{ depth: -1, bindings: new Map([['xml', XML_NAMESPACE], ['xmlns', XMLNS_NAMESPACE]]) }];
  private depth = 0;
  /** The Tag every element but the root is handed (see Tag). */
  private readonly shared = new Tag('', '', undefined, {}, this, 0);
  constructor(private readonly fail: (message: string) => never) {}

  resolve(prefix: string): string | undefined {
    for (let k = this.scopes.length - 1; k >= 0; k--) {
      const uri = this.scopes[k].bindings.get(prefix);
      if (uri !== undefined) return uri;
    }
    return undefined;
  }

  private qname(name: string): [string, string] {
    const colon = name.indexOf(':');
    if (colon < 0) return ['', name];
    const prefix = name.slice(0, colon);
    const local = name.slice(colon + 1);
    // The whole is an XML Name already; each part must also start as one (an NCName).
    if (prefix === '' || local === '' || local.includes(':') || NOT_NAME_START.test(local)) this.fail(`malformed name: ${name}.`);
    return [prefix, local];
  }

  private pairCheck(prefix: string, uri: string): void {
    if (prefix === 'xml' && uri !== XML_NAMESPACE) this.fail(`xml prefix must be bound to ${XML_NAMESPACE}.`);
    if (prefix === 'xmlns' && uri !== XMLNS_NAMESPACE) this.fail(`xmlns prefix must be bound to ${XMLNS_NAMESPACE}.`);
    if (uri === XMLNS_NAMESPACE) {
      this.fail(prefix === '' ? `the default namespace may not be set to ${uri}.` : `may not assign a prefix (even "xmlns") to the URI ${XMLNS_NAMESPACE}.`);
    }
    if (uri === XML_NAMESPACE && prefix !== 'xml') {
      this.fail(prefix === '' ? `the default namespace may not be set to ${uri}.` : 'may not assign the xml namespace to another prefix.');
    }
  }

  /**
   * special: some attribute of the tag starts with "x" or holds a colon (readXml's
   * attribute handler notes it). Without one no attribute can declare or use a prefix,
   * so the attributes are not walked: a for-in over saxes's null-prototype attribute
   * objects was a fifth of the parse of a large GPX. Nor is an unprefixed name split.
   */
  open(plain: SaxesTagPlain, special: boolean, root: boolean): XmlTag {
    const depth = this.depth++;
    const attributes = plain.attributes;
    if (!special && !root && plain.name.indexOf(':') < 0) return this.shared.set(plain.name, plain.name, undefined, attributes, depth);
    let prefixed: string[] | undefined;
    if (special) for (const name in attributes) {
      if (name.charCodeAt(0) === 120 /* x */ && (name === 'xmlns' || name.startsWith('xmlns:'))) {
        const local = name === 'xmlns' ? '' : this.qname(name)[1];
        const uri = attributes[name].trim();
        if (local !== '' && uri === '') this.fail('invalid attempt to undefine prefix in XML 1.0');
        let top = this.scopes[this.scopes.length - 1];
        if (top.depth !== depth) this.scopes.push((top = { depth, bindings: new Map() }));
        top.bindings.set(local, uri);
        this.pairCheck(local, uri);
      } else if (name.includes(':')) {
        (prefixed ??= []).push(name);
      }
    }
    let local = plain.name;
    let uri: string | undefined;
    if (local.includes(':')) {
      let prefix: string;
      [prefix, local] = this.qname(plain.name);
      if (prefix === 'xmlns') this.fail('tags may not have "xmlns" as prefix.');
      uri = this.resolve(prefix) ?? '';
      if (uri === '') this.fail(`unbound namespace prefix: ${JSON.stringify(prefix)}.`);
    }
    if (prefixed) {
      const seen = new Set<string>();
      for (const name of prefixed) {
        const [p, l] = this.qname(name);
        const u = this.resolve(p);
        if (u === undefined) this.fail(`unbound namespace prefix: ${JSON.stringify(p)}.`);
        const expanded = `{${u}}${l}`;
        if (seen.has(expanded)) this.fail(`duplicate attribute: ${expanded}.`);
        seen.add(expanded);
      }
    }
    return root ? new Tag(plain.name, local, uri, attributes, this, depth) : this.shared.set(plain.name, local, uri, attributes, depth);
  }

  /** Resolution as it was at an element's start tag (its scope may still be open below others). */
  resolveAt(prefix: string, depth: number): string | undefined {
    for (let k = this.scopes.length - 1; k >= 0; k--) {
      if (this.scopes[k].depth > depth) continue;
      const uri = this.scopes[k].bindings.get(prefix);
      if (uri !== undefined) return uri;
    }
    return undefined;
  }

  close(): void {
    const depth = --this.depth;
    if (this.scopes[this.scopes.length - 1].depth === depth) this.scopes.pop();
  }

  /** PI targets are NCNames in a namespace-aware document (errata NE08): no colon. */
  piTarget(target: string): void {
    if (target.includes(':')) this.fail(`malformed name: ${target}.`);
  }
}

const POSITION = /^(\d+):(\d+): ([\s\S]*?)\.?$/;
const VALID_REF = /&(?:[\p{L}_:][\p{L}\p{N}\p{M}._:\u00B7-]*|#[0-9]+|#x[0-9a-fA-F]+);/uy;

function lineColumn(text: string, at: number): string {
  let line = 1;
  let lineStart = 0;
  for (let k = text.indexOf('\n'); k >= 0 && k < at; k = text.indexOf('\n', k + 1)) {
    line++;
    lineStart = k + 1;
  }
  return `line ${line}, column ${at - lineStart + 1}`;
}

/**
 * saxes reads a bare '&' as the start of an entity name up to the next ';', so its own
 * error appears far later ("unclosed tag" at the end). The first '&' that starts no
 * reference at all names the real problem.
 */
function bareAmpersand(text: string, before: number): number {
  for (let at = text.indexOf('&'); at >= 0 && at < before; at = text.indexOf('&', at + 1)) {
    VALID_REF.lastIndex = at;
    if (!VALID_REF.test(text) && !inside(text, at, '<!--', '-->') && !inside(text, at, '<![CDATA[', ']]>')) return at;
  }
  return -1;
}

/** Whether offset at lies in an open...close section (an '&' there is plain text). */
function inside(text: string, at: number, open: string, close: string): boolean {
  const start = text.lastIndexOf(open, at);
  return start >= 0 && text.indexOf(close, start + open.length) >= at;
}

/** The symptoms saxes shows when an '&' swallowed the text after it. */
const AMPERSAND_SYMPTOM = /^(?:unclosed tag|unexpected end|disallowed character in entity name|undefined entity|unterminated)/;

/** Offset of the end of a 1-based line (the whole text if it has fewer lines, or for line 0). */
function endOfLine(text: string, line: number): number {
  if (line <= 0) return text.length;
  let at = -1;
  for (let k = 0; k < line; k++) {
    at = text.indexOf('\n', at + 1);
    if (at < 0) return text.length;
  }
  return at;
}

function explain(message: string): string {
  if (message === 'undefined entity') {
    return 'undefined entity (XML defines only &amp; &lt; &gt; &quot; &apos; and character references; entities declared in a DTD are not expanded)';
  }
  if (message.startsWith('version number must match')) return 'the XML declaration gives a version other than 1.x';
  if (message.startsWith('encoding value must match')) return 'the XML declaration gives a malformed encoding name';
  if (message === 'malformed character entity') return 'a character reference names no XML character (e.g. &#0;, a surrogate, or beyond U+10FFFF)';
  return message;
}

export function readXml(text: string, where: string, handler: XmlHandler, control?: (c: XmlControl) => void): void {
  const parser = new Parser({ xmlns: false, position: true, defaultXMLVersion: '1.0', forceXMLVersion: true });
  let failure: string | undefined;
  parser.on('error', (e) => {
    failure = e.message;
    throw e;
  });
  const ns = new Namespaces((message) => {
    parser.fail(message);
    throw new Error('unreachable: the error handler throws');
  });
  let sawRoot = false;
  let special = false;
  parser.on('attribute', (a) => {
    const name = a.name;
    if (name.charCodeAt(0) === 120 /* x */ || name.indexOf(':') >= 0) special = true;
  });
  parser.on('opentag', (plain) => {
    if (sawRoot) {
      const tag = ns.open(plain, special, false);
      special = false;
      handler.open(tag);
      return;
    }
    const tag = ns.open(plain, special, true);
    special = false;
    sawRoot = true;
    handler.root?.(tag);
    handler.open(tag);
  });
  parser.on('closetag', () => {
    ns.close();
    handler.close();
  });
  parser.on('processinginstruction', (pi) => ns.piTarget(pi.target));
  // saxes reads a DOCTYPE loosely ("<!DOCTYPE gpx a=1>" passes); its outer form is checked here. The
  // internal subset's declarations are not parsed (nothing in them is used: no entity is ever expanded).
  parser.on('doctype', (doctype) => {
    if (!DOCTYPE.test(doctype)) parser.fail('malformed DOCTYPE: only a name, an optional SYSTEM or PUBLIC identifier and an internal subset may follow <!DOCTYPE.');
  });
  // Every parser gets every handler property, in this order, even those it does not
  // use (set, then unset): saxes adds them as they are set, and parsers of different
  // shapes (the root sniffer, GPX, KML) made its character loop polymorphic, 3-6x slower.
  const onText = handler.text?.bind(handler);
  parser.on('text', onText ?? (() => {}));
  if (!onText) parser.off('text');
  parser.on('cdata', handler.cdata ? handler.cdata.bind(handler) : () => {});
  if (!handler.cdata) parser.off('cdata');
  control?.({
    wantText(on) {
      if (!onText) return;
      parser.setTextHandler(on ? onText : undefined);
    },
  });
  try {
    parser.write(text).close();
  } catch (e) {
    if (failure === undefined) throw e; // the handler's own error (a RouteImportError, a limit)
    throw notWellFormed(text, where, failure);
  }
  if (!sawRoot) throw new RouteImportError(`${where}: not well-formed XML (no root element)`);
}

function notWellFormed(text: string, where: string, saxesMessage: string): RouteImportError {
  const m = POSITION.exec(saxesMessage);
  const line = m ? Number(m[1]) : 0;
  const message = m ? m[3] : saxesMessage.replace(/\.$/, '');
  const amp = AMPERSAND_SYMPTOM.test(message) ? bareAmpersand(text, endOfLine(text, line)) : -1;
  if (amp >= 0) {
    return new RouteImportError(
      `${where}: not well-formed XML at ${lineColumn(text, amp)}: '&' starts no entity or character reference (an ampersand is written &amp;)`,
    );
  }
  const at = m ? `line ${m[1]}, column ${m[2]}` : 'an unknown place';
  return new RouteImportError(`${where}: not well-formed XML at ${at}: ${explain(message)}`);
}
