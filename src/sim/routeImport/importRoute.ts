/**
 * Import a route from the text of a GPX (1.0, 1.1), KML or GeoJSON file, told apart
 * by content, not by file name. Whatever the input, the only thing thrown is a
 * RouteImportError naming the file and the problem; repairs (interpolated
 * elevations, dropped points, joined segments) are listed in route.warnings.
 *
 * GPX and KML go through one XML parser, saxes (xmlReader.ts), in Node, the page and
 * Workers alike: GPX streamed (gpxRead.ts), KML as a DOM built from the same events
 * (kmlDom.ts) for @tmcw/togeojson. Bytes become text through decodeRouteFile
 * (textEncoding.ts) before they get here.
 */
import { kml } from '@tmcw/togeojson';
import type { Document as XmlDocument } from '@xmldom/xmldom';
import { checkTrack, routeOfTrack, type RawTrack, type RouteTrack } from './buildRoute.ts';
import { geoJsonLines, type GeoJsonContent } from './geoJsonLines.ts';
import { RouteImportError, UNKNOWN_LICENCE, type GeoRoute } from './geoRoute.ts';
import { readGpx, type GpxContent } from './gpxRead.ts';
import { kmlDocument } from './kmlDom.ts';
import { joinLines } from './lines.ts';
import { encodingProblem } from './textEncoding.ts';
import { readXml, type XmlTag } from './xmlReader.ts';

export interface ImportOptions {
  /** Named in every message and the route's source; its stem names a route that has no name. */
  fileName?: string;
  /**
   * @deprecated Ignored: GPX and KML are read by one built-in parser everywhere, so no
   * parser is passed any more. Kept so that callers written for the old option compile.
   */
  xml?: unknown;
  /** Licence to record when the file states none (GPX 1.1 <copyright><license> is read). */
  licence?: string;
  maxPoints?: number;
  /** Characters of text refused before parsing: 200 M is ~3 million GPX points. */
  maxChars?: number;
}

const DEFAULT_MAX_CHARS = 200_000_000;

const stem = (fileName: string): string => fileName.replace(/^.*[\\/]/, '').replace(/\.[^.]*$/, '') || fileName;
const preview = (text: string): string => JSON.stringify(text.trim().slice(0, 24).replace(/[^\x20-\x7e]/g, '?'));

export function importRoute(text: string, options: ImportOptions = {}): GeoRoute {
  return routeOfTrack(importTrack(text, options));
}

/** importRoute's checked columns, before any GeoPoint is made (buildRoute.ts, RouteTrack): for the route job. */
export function importTrack(text: string, options: ImportOptions = {}): RouteTrack {
  const where = options.fileName ?? 'route file';
  try {
    return importUnchecked(text, options, where);
  } catch (e) {
    if (e instanceof RouteImportError) throw e;
    // A parser or library failing in a way nobody foresaw still reaches the caller as the typed error.
    throw new RouteImportError(`${where}: could not be imported (${e instanceof Error ? e.message : String(e)})`);
  }
}

function importUnchecked(raw: string, options: ImportOptions, where: string): RouteTrack {
  if (typeof raw !== 'string') throw new RouteImportError(`${where}: expected the file's text, got ${typeof raw}`);
  const maxChars = options.maxChars ?? DEFAULT_MAX_CHARS;
  if (raw.length > maxChars) throw new RouteImportError(`${where}: ${raw.length} characters is more than the limit of ${maxChars}`);
  const text = raw.charCodeAt(0) === 0xfeff ? raw.slice(1) : raw;
  const trimmed = text.trimStart();
  if (trimmed === '') throw new RouteImportError(`${where}: the file is empty`);
  const misread = encodingProblem(text, where);
  if (misread) throw misread;
  const ctx = { where, options, fallbackName: stem(where) };
  if (trimmed[0] === '{' || trimmed[0] === '[') return importGeoJson(text, ctx);
  if (trimmed[0] !== '<') throw new RouteImportError(`${where}: not a GPX, KML or GeoJSON file (it starts with ${preview(trimmed)})`);
  const root = xmlRoot(text, where);
  if (root.local === 'gpx') return trackFromGpx(readGpx(text, where), ctx);
  if (root.local === 'kml') return trackFromKml(kmlDocument(text, where), ctx);
  // Checked as XML first, so a malformed file is named as such whatever its root.
  readXml(text, where, { open() {}, close() {} });
  throw new RouteImportError(`${where}: XML root element <${root.name}> is neither <gpx> nor <kml>`);
}

/** The root element's start tag, read by the same parser (so a bad prolog is named as such); the rest is not read. */
function xmlRoot(text: string, where: string): XmlTag {
  const found = { tag: undefined as XmlTag | undefined };
  const stop = new Error('root found');
  try {
    readXml(text, where, {
      root(tag) {
        found.tag = tag;
        throw stop;
      },
      open() {},
      close() {},
    });
  } catch (e) {
    if (e !== stop) throw e;
  }
  if (!found.tag) throw new RouteImportError(`${where}: not well-formed XML (no root element)`);
  return found.tag;
}

/** What the importers share; exported with routeFromGpx and routeFromKml for the DOM reference in the tests. */
export interface ImportContext {
  where: string;
  options: ImportOptions;
  fallbackName: string;
}
type Ctx = ImportContext;

export function routeFromGpx(c: GpxContent, ctx: Ctx): GeoRoute {
  return routeOfTrack(trackFromGpx(c, ctx));
}

function trackFromGpx(c: GpxContent, ctx: Ctx): RouteTrack {
  const { where, options } = ctx;
  const total = c.trkptCount + c.rteptCount;
  const useTracks = c.tracks.length > 0;
  const lines = useTracks ? c.tracks : c.routes;
  if (lines.length === 0) {
    if (total === 0) {
      throw new RouteImportError(
        c.wptCount > 0
          ? `${where}: GPX holds ${c.wptCount} waypoint(s) but no track or route (trkpt or rtept); waypoints alone are not a route`
          : `${where}: GPX holds no track or route points (trkpt or rtept)`,
      );
    }
    if (total === 1) throw new RouteImportError(`${where}: GPX holds only one point; a route needs at least two`);
    throw new RouteImportError(
      `${where}: no GPX track segment or route has two points with a numeric lat and lon (${total} points, ${c.skippedPoints} without lat/lon)`,
    );
  }
  const warnings: string[] = [];
  if (c.skippedPoints > 0) warnings.push(`${c.skippedPoints} GPX point(s) without a numeric lat/lon were left out`);
  if (c.shortLines > 0) warnings.push(`${c.shortLines} GPX segment(s) or route(s) of a single point were left out`);
  if (useTracks && c.routes.length > 0) warnings.push(`the file also holds ${c.routes.length} GPX route(s); the track was used`);
  const track = joinLines(lines, useTracks ? 'GPX track segments' : 'GPX routes', warnings);
  return checkTrack(track, {
    name: (useTracks ? c.trackName : c.routeName) ?? c.metaName ?? ctx.fallbackName,
    source: `${where} (GPX ${c.version ?? 'of unstated version'})`,
    licence: options.licence ?? c.licence ?? UNKNOWN_LICENCE,
    format: 'gpx',
    where,
    warnings,
    maxPoints: options.maxPoints,
  });
}

function fromLines(content: GeoJsonContent, ctx: Ctx, kind: 'KML' | 'GeoJSON', warnings: string[]): RawTrack {
  const lines = [...content.tracks, ...content.routes];
  const usable = lines.filter((l) => l.lat_deg.length >= 2);
  if (usable.length === 0) {
    const points = content.pointCount + lines.reduce((s, l) => s + l.lat_deg.length, 0);
    const path = kind === 'KML' ? 'LineString or gx:Track' : 'LineString or MultiLineString';
    if (points === 1) throw new RouteImportError(`${ctx.where}: ${kind} holds only one point; a route needs at least two`);
    throw new RouteImportError(
      points === 0
        ? `${ctx.where}: ${kind} holds no ${path}`
        : `${ctx.where}: ${kind} holds ${points} point(s) but no ${path} of two points or more`,
    );
  }
  if (usable.length < lines.length) warnings.push(`${lines.length - usable.length} ${kind} line(s) of a single point were left out`);
  return joinLines(usable, `${kind} lines`, warnings);
}

export function routeFromKml(doc: XmlDocument, ctx: Ctx): GeoRoute {
  return routeOfTrack(trackFromKml(doc, ctx));
}

function trackFromKml(doc: XmlDocument, ctx: Ctx): RouteTrack {
  const content = geoJsonLines(kml(doc), ctx.where);
  const warnings: string[] = [];
  const track = fromLines(content, ctx, 'KML', warnings);
  // Paths drawn in Google Earth are clamped to the ground with altitude 0: no elevation, not sea level.
  if (!track.elevation_m.some((h) => h !== 0)) {
    track.elevation_m.fill(NaN);
    warnings.push('every KML altitude is 0 (a path clamped to the ground): taken as no elevation');
  }
  // The file's own name: the first direct <name> of the first <Document>, as for GPX's <metadata>.
  const docEl = doc.getElementsByTagName('Document')[0];
  const docName = docEl ? Array.from(docEl.childNodes).find((c) => c.nodeName === 'name')?.textContent?.trim() : undefined;
  return checkTrack(track, {
    name: content.trackName ?? (docName || undefined) ?? ctx.fallbackName,
    source: `${ctx.where} (KML)`,
    licence: ctx.options.licence ?? UNKNOWN_LICENCE,
    format: 'kml',
    where: ctx.where,
    warnings,
    maxPoints: ctx.options.maxPoints,
  });
}

function importGeoJson(text: string, ctx: Ctx): RouteTrack {
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (e) {
    throw new RouteImportError(`${ctx.where}: not valid JSON (${(e as Error).message})`);
  }
  const content = geoJsonLines(json, ctx.where);
  const warnings: string[] = [];
  const track = fromLines(content, ctx, 'GeoJSON', warnings);
  const props = (json as { properties?: { licence?: unknown; license?: unknown } }).properties;
  const fileLicence = typeof props?.licence === 'string' ? props.licence : typeof props?.license === 'string' ? props.license : undefined;
  return checkTrack(track, {
    name: content.trackName ?? content.routeName ?? ctx.fallbackName,
    source: `${ctx.where} (GeoJSON)`,
    licence: ctx.options.licence ?? fileLicence ?? UNKNOWN_LICENCE,
    format: 'geojson',
    where: ctx.where,
    warnings,
    maxPoints: ctx.options.maxPoints,
  });
}
