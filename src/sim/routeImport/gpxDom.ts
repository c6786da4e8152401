/**
 * GPX through the full XML parser and @tmcw/togeojson: the reference path, and the
 * one taken for any file the fast scanner (gpxScan.ts) declines. It fills the same
 * GpxContent, so both paths end in the same route.
 */
import { gpx } from '@tmcw/togeojson';
import { geoJsonLines } from './geoJsonLines.ts';
import type { GpxContent } from './gpxScan.ts';
import { xmlTree, type XmlDocument, type XmlElement as El, type XmlTree } from './xmlParser.ts';

const all = (node: XmlTree | El, tag: string): El[] => Array.from(node.getElementsByTagName(tag));
const childText = (node: El | null | undefined, tag: string): string | undefined => {
  if (!node) return undefined;
  for (const c of Array.from(node.childNodes)) {
    if (c.nodeType === 1 && c.nodeName === tag) {
      const t = (c.textContent ?? '').trim();
      return t === '' ? undefined : t;
    }
  }
  return undefined;
};
const hasLatLon = (pt: El): boolean =>
  !Number.isNaN(Number.parseFloat(pt.getAttribute('lat') || '')) && !Number.isNaN(Number.parseFloat(pt.getAttribute('lon') || ''));

export function gpxFromDom(xml: XmlDocument, where: string): GpxContent {
  const lines = geoJsonLines(gpx(xml), where);
  const doc = xmlTree(xml);
  const root = doc.documentElement;
  const metadata = all(doc, 'metadata')[0];
  const copyright = all(doc, 'copyright')[0];
  const trkpts = all(doc, 'trkpt');
  const rtepts = all(doc, 'rtept');
  let skippedPoints = 0;
  for (const pt of trkpts) if (!hasLatLon(pt)) skippedPoints++;
  for (const pt of rtepts) if (!hasLatLon(pt)) skippedPoints++;
  let shortLines = 0;
  for (const seg of [...all(doc, 'trkseg'), ...all(doc, 'rte')]) {
    if (all(seg, seg.nodeName === 'rte' ? 'rtept' : 'trkpt').filter(hasLatLon).length === 1) shortLines++;
  }
  return {
    version: root?.getAttribute('version') ?? undefined,
    trackName: lines.trackName,
    routeName: lines.routeName,
    metaName: childText(metadata, 'name') ?? childText(root, 'name'),
    licence: childText(copyright, 'license'),
    tracks: lines.tracks,
    routes: lines.routes,
    trkptCount: trkpts.length,
    rteptCount: rtepts.length,
    wptCount: all(doc, 'wpt').length,
    skippedPoints,
    shortLines,
  };
}
