/**
 * @deprecated Route import no longer takes an XML parser: GPX and KML are read by one
 * built-in parser (xmlReader.ts, saxes) in Node, the page and Workers alike, and
 * importRoute ignores its `xml` option. This type and browserXmlParser are kept only so
 * that callers written for the old option still compile; new code passes nothing.
 */
export type XmlParse = (text: string) => unknown;

/** @deprecated See the file header: importRoute ignores it. */
export function browserXmlParser(): XmlParse | undefined {
  if (typeof DOMParser === 'undefined') return undefined;
  return (text) => new DOMParser().parseFromString(text, 'application/xml');
}
