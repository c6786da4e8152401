/**
 * A DOM for @tmcw/togeojson's kml(), built from the one XML parser's events
 * (xmlReader.ts) with @xmldom/xmldom's DOM implementation, used as a tree only, never
 * as a parser: xmldom's own parser accepts what XML refuses (&#0;, unquoted attribute
 * values, "]]>" in text...). Elements and attributes keep their namespaces, which
 * togeojson needs for gx:Track. Comments and processing instructions are left out
 * (no text or geometry is in them).
 */
import { DOMImplementation, type Document, type Element, type Node } from '@xmldom/xmldom';
import { readXml } from './xmlReader.ts';

export function kmlDocument(text: string, where: string): Document {
  const doc = new DOMImplementation().createDocument(null, '');
  const open: (Document | Element)[] = [doc];
  const append = (node: Node): void => {
    open[open.length - 1].appendChild(node);
  };
  readXml(text, where, {
    open(tag) {
      const el = doc.createElementNS(tag.uri || null, tag.name);
      for (const name of Object.keys(tag.attributes)) el.setAttributeNS(tag.attributeUri(name) || null, name, tag.attributes[name]);
      append(el);
      open.push(el);
    },
    close() {
      open.pop();
    },
    // Text outside the root is whitespace (anything else is refused); a Document holds none.
    text(t) {
      if (open.length > 1) append(doc.createTextNode(t));
    },
    cdata(t) {
      append(doc.createCDATASection(t));
    },
  });
  return doc;
}
