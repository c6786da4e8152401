/**
 * The XML parser is injected: the page passes the browser's DOMParser
 * (browserXmlParser), Node and the tests pass @xmldom/xmldom (xmldomParser.ts),
 * so this layer never touches a global DOM. A parser throws, or returns a document
 * that may hold a <parsererror> (the browser's way of failing); parseXml turns
 * both into a RouteImportError.
 */
import type { gpx } from '@tmcw/togeojson';
import { RouteImportError } from './geoRoute.ts';

/** What @tmcw/togeojson accepts: a DOM Document or an xmldom Document. */
export type XmlDocument = Parameters<typeof gpx>[0];
export type XmlParse = (text: string) => XmlDocument;

/** The little of the DOM read here, common to the browser's and xmldom's (whose typings differ). */
export interface XmlElement {
  nodeType: number;
  nodeName: string;
  textContent: string | null;
  childNodes: ArrayLike<XmlElement>;
  getAttribute(name: string): string | null;
  getElementsByTagName(tag: string): ArrayLike<XmlElement>;
}
export interface XmlTree {
  documentElement: XmlElement | null;
  getElementsByTagName(tag: string): ArrayLike<XmlElement>;
}
export const xmlTree = (doc: XmlDocument): XmlTree => doc as unknown as XmlTree;

/** The browser's DOMParser, or undefined where there is none (Node, workers). */
export function browserXmlParser(): XmlParse | undefined {
  if (typeof DOMParser === 'undefined') return undefined;
  return (text) => new DOMParser().parseFromString(text, 'application/xml');
}

export function parseXml(parse: XmlParse | undefined, text: string, where: string): XmlDocument {
  if (!parse) {
    throw new RouteImportError(`${where}: no XML parser available here; pass one (xmldomParser in Node)`);
  }
  let doc: XmlDocument;
  try {
    doc = parse(text);
  } catch (e) {
    throw new RouteImportError(`${where}: not well-formed XML (${e instanceof Error ? e.message : String(e)})`);
  }
  const failure = xmlTree(doc).getElementsByTagName('parsererror')[0];
  if (failure) {
    const reason = (failure.textContent ?? '').trim().split('\n')[0] || 'the parser refused it';
    throw new RouteImportError(`${where}: not well-formed XML (${reason})`);
  }
  if (!doc.documentElement) throw new RouteImportError(`${where}: not well-formed XML (no root element)`);
  return doc;
}
