/**
 * The DOM-based reference for the XML differential fuzz: @xmldom/xmldom parses the file
 * into a DOM, @tmcw/togeojson reads its geometry (gpx() and kml()), and the names,
 * counts and licence are read from the DOM by the rule in src/sim/routeImport/gpxRead.ts,
 * written here a second time with DOM queries. The route is then built by the same
 * routeFromGpx/routeFromKml as the import, so any difference comes from the reading.
 *
 * xmldom accepts some documents that XML forbids (see LENIENT in the test); where it
 * refuses, the import must refuse too.
 */
import { gpx } from '@tmcw/togeojson';
import type { Document, Element } from '@xmldom/xmldom';
import { geoJsonLines } from '../src/sim/routeImport/geoJsonLines.ts';
import { RouteImportError, type GeoRoute } from '../src/sim/routeImport/geoRoute.ts';
import type { GpxContent } from '../src/sim/routeImport/gpxRead.ts';
import { routeFromGpx, routeFromKml, type ImportOptions } from '../src/sim/routeImport/importRoute.ts';
import { xmldomParser } from '../src/sim/routeImport/xmldomParser.ts';

const all = (node: Document | Element, tag: string): Element[] => Array.from(node.getElementsByTagName(tag));
const firstChild = (node: Element | undefined, tag: string): Element | undefined =>
  node ? (Array.from(node.childNodes).find((c) => c.nodeType === 1 && c.nodeName === tag) as Element | undefined) : undefined;
const named = (el: Element | undefined): string | undefined => {
  const t = (el?.textContent ?? '').trim();
  return t === '' ? undefined : t;
};
const latLon = (pt: Element): boolean =>
  !Number.isNaN(Number.parseFloat(pt.getAttribute('lat') ?? '')) && !Number.isNaN(Number.parseFloat(pt.getAttribute('lon') ?? ''));

export function gpxFromDom(doc: Document, where: string): GpxContent {
  const lines = geoJsonLines(gpx(doc), where);
  const root = doc.documentElement as Element;
  const trkpts = all(doc, 'trkpt');
  const rtepts = all(doc, 'rtept');
  const usable = (owner: Element, seg: string, pt: string): boolean =>
    (seg === '' ? [owner] : all(owner, seg)).some((s) => all(s, pt).filter(latLon).length >= 2);
  const metadata = firstChild(root, 'metadata');
  return {
    version: root.getAttribute('version') ?? undefined,
    trackName: all(doc, 'trk').filter((t) => usable(t, 'trkseg', 'trkpt')).map((t) => named(firstChild(t, 'name'))).find((n) => n !== undefined),
    routeName: all(doc, 'rte').filter((r) => usable(r, '', 'rtept')).map((r) => named(firstChild(r, 'name'))).find((n) => n !== undefined),
    metaName: named(firstChild(metadata, 'name')) ?? named(firstChild(root, 'name')),
    licence: named(firstChild(firstChild(metadata, 'copyright'), 'license')),
    tracks: lines.tracks,
    routes: lines.routes,
    trkptCount: trkpts.length,
    rteptCount: rtepts.length,
    wptCount: all(doc, 'wpt').length,
    skippedPoints: [...trkpts, ...rtepts].filter((p) => !latLon(p)).length,
    shortLines: [...all(doc, 'trkseg').map((s) => all(s, 'trkpt')), ...all(doc, 'rte').map((r) => all(r, 'rtept'))].filter((ps) => ps.filter(latLon).length === 1).length,
  };
}

/** importRoute for GPX and KML text, the DOM way. Throws Error('xmldom: ...') where xmldom refuses the XML. */
export function referenceImport(text: string, options: ImportOptions & { fileName: string }): GeoRoute {
  const where = options.fileName;
  const ctx = { where, options, fallbackName: where.replace(/\.[^.]*$/, '') };
  let doc: Document;
  try {
    doc = xmldomParser(text.charCodeAt(0) === 0xfeff ? text.slice(1) : text);
  } catch (e) {
    throw new Error(`xmldom: ${(e as Error).message}`, { cause: e });
  }
  const root = doc.documentElement as Element;
  const local = root.localName ?? root.nodeName;
  if (local === 'gpx') return routeFromGpx(gpxFromDom(doc, where), ctx);
  if (local === 'kml') return routeFromKml(doc, ctx);
  throw new RouteImportError(`${where}: XML root element <${root.nodeName}> is neither <gpx> nor <kml>`);
}
