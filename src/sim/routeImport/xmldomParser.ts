/**
 * @xmldom/xmldom as a parser function, errors and fatal errors thrown (warnings, e.g. a
 * missing XML declaration, let through).
 *
 * Route import no longer uses it (see xmlParser.ts: importRoute ignores its `xml`
 * option): xmldom accepts documents XML forbids. It stays as the DOM side of the XML
 * differential fuzz (tests/xmlDifferentialReference.ts) and so that callers written for
 * the old option still compile.
 */
import { DOMParser, type Document } from '@xmldom/xmldom';

export function xmldomParser(text: string): Document {
  let first: string | undefined;
  const parser = new DOMParser({
    onError: (level, message) => {
      if (level === 'warning') return;
      first ??= message;
      throw new Error(message);
    },
  });
  try {
    const doc = parser.parseFromString(text, 'text/xml');
    if (!doc.documentElement) throw new Error('no root element');
    return doc;
  } catch (e) {
    throw new Error(first ?? (e instanceof Error ? e.message : String(e)), { cause: e });
  }
}
