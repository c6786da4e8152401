/**
 * A single-pass reader for the plain GPX that GPS devices and route planners write:
 * elements, attributes and text, with an XML declaration at most. It reads the same
 * things @tmcw/togeojson reads (trkpt in trkseg in trk, rtept in rte, lat/lon by
 * parseFloat, the first <ele> inside a point, segments of fewer than two points
 * left out), 30–40 times faster than xmldom + togeojson, which take 7–9 s for
 * 200 000 points in Node (bench/importBench.ts).
 *
 * It checks what it relies on: tags nest and close, attribute values hold no '<',
 * every '&' is an XML reference, no text outside the root. Anything else (comments,
 * CDATA, a DOCTYPE, processing instructions) makes it decline (return null), and
 * the caller parses the file with the full XML parser and togeojson instead, so
 * the scanner is a fast path, never a second opinion on an odd file.
 */
import { emptyLine, type Line } from './lines.ts';
import { decodeXmlText, onlyXmlRefs } from './xmlText.ts';

export interface GpxContent {
  version?: string;
  /** Name of the first track or route, in their order; the metadata's name (1.1) or the root's (1.0). */
  trackName?: string;
  routeName?: string;
  metaName?: string;
  licence?: string;
  tracks: Line[];
  routes: Line[];
  /** Every trkpt, rtept and wpt element, used or not: the numbers error messages quote. */
  trkptCount: number;
  rteptCount: number;
  wptCount: number;
  /** Points without a numeric lat or lon, left out as togeojson does. */
  skippedPoints: number;
  /** Segments and routes of a single point, left out as togeojson does. */
  shortLines: number;
}

const TAG = /<(\/?)([A-Za-z_][\w.:-]*)((?:\s+[^\s<>"'=/]+\s*=\s*(?:"[^<"]*"|'[^<']*'))*)\s*(\/?)>/y;
const PROLOG = /^\s*<\?xml(?:\s[^<>?]*)?\?>/;

function attr(attrs: string, key: string): string | undefined {
  const m = new RegExp(`(?:^|\\s)${key}\\s*=\\s*(?:"([^"]*)"|'([^']*)')`).exec(attrs);
  return m ? decodeXmlText(m[1] ?? m[2]) : undefined;
}

// Built once: attr() above builds its RegExp per call, fine for the root, too slow per point.
const LAT = /(?:^|\s)lat\s*=\s*(?:"([^"]*)"|'([^']*)')/;
const LON = /(?:^|\s)lon\s*=\s*(?:"([^"]*)"|'([^']*)')/;
function coord(re: RegExp, attrs: string): number {
  const m = re.exec(attrs);
  return m ? Number.parseFloat(decodeXmlText(m[1] ?? m[2])) : NaN;
}

type Capture = 'ele' | 'trackName' | 'routeName' | 'metaName' | 'licence';

export function scanGpx(text: string): GpxContent | null {
  if (!onlyXmlRefs(text)) return null;
  const out: GpxContent = { tracks: [], routes: [], trkptCount: 0, rteptCount: 0, wptCount: 0, skippedPoints: 0, shortLines: 0 };
  const prolog = PROLOG.exec(text);
  let pos = prolog ? prolog[0].length : 0;
  const stack: string[] = [];
  let sawRoot = false;
  let line: Line | null = null; // the open trkseg or rte
  let inTrk = false;
  let inPoint = false;
  let lat = NaN;
  let lon = NaN;
  let ele = NaN;
  let eleSeen = false;
  let capture: Capture | null = null;
  let captureDepth = 0;
  let captured = '';

  for (;;) {
    const lt = text.indexOf('<', pos);
    const gapEnd = lt < 0 ? text.length : lt;
    if (capture) captured += text.slice(pos, gapEnd);
    else if (stack.length === 0 && text.slice(pos, gapEnd).trim() !== '') return null; // text outside the root
    if (lt < 0) break;
    const next = text.charCodeAt(lt + 1);
    if (next === 33 /* ! */ || next === 63 /* ? */) return null;
    TAG.lastIndex = lt;
    const m = TAG.exec(text);
    if (!m) return null;
    pos = TAG.lastIndex;
    const name = m[2];
    if (m[1] === '/') {
      if (m[3] !== '' || m[4] === '/' || stack.pop() !== name) return null;
    } else {
      const parent = stack.length > 0 ? stack[stack.length - 1] : '';
      if (stack.length === 0) {
        if (sawRoot || name !== 'gpx') return null;
        sawRoot = true;
        out.version = attr(m[3], 'version');
      }
      switch (name) {
        case 'trk':
          inTrk = true;
          break;
        case 'trkseg':
          if (inTrk && !line) line = emptyLine();
          break;
        case 'rte':
          if (!inTrk && !line) line = emptyLine();
          break;
        case 'trkpt':
        case 'rtept':
          if (name === 'trkpt') out.trkptCount++;
          else out.rteptCount++;
          if (line && !inPoint && (name === 'trkpt') === inTrk) {
            inPoint = true;
            lat = coord(LAT, m[3]);
            lon = coord(LON, m[3]);
            ele = NaN;
            eleSeen = false;
          }
          break;
        case 'wpt':
          out.wptCount++;
          break;
        case 'ele':
          if (inPoint && !eleSeen && !capture) capture = 'ele';
          break;
        case 'name':
          if (capture) break;
          if (parent === 'trk' && out.trackName === undefined) capture = 'trackName';
          else if (parent === 'rte' && out.routeName === undefined) capture = 'routeName';
          else if ((parent === 'metadata' || (parent === 'gpx' && stack.length === 1)) && out.metaName === undefined) {
            capture = 'metaName';
          }
          break;
        case 'license':
          if (!capture && parent === 'copyright' && out.licence === undefined) capture = 'licence';
          break;
      }
      if (capture && captureDepth === 0) {
        captureDepth = stack.length + 1;
        captured = '';
      }
      stack.push(name);
      if (m[4] !== '/') continue;
      stack.pop();
    }
    // An element has closed (end tag or self-closing).
    if (capture && stack.length + 1 === captureDepth) {
      const value = decodeXmlText(captured);
      if (capture === 'ele') {
        ele = Number.parseFloat(value);
        eleSeen = true;
      } else if (value.trim() !== '') {
        out[capture] = value.trim();
      }
      capture = null;
      captureDepth = 0;
    }
    if (inPoint && (name === 'trkpt' || name === 'rtept')) {
      inPoint = false;
      if (Number.isNaN(lat) || Number.isNaN(lon)) out.skippedPoints++;
      else if (line) {
        line.lat_deg.push(lat);
        line.lon_deg.push(lon);
        line.elevation_m.push(ele);
      }
    } else if ((name === 'trkseg' && inTrk) || (name === 'rte' && !inTrk)) {
      if (line && line.lat_deg.length >= 2) (name === 'rte' ? out.routes : out.tracks).push(line);
      else if (line && line.lat_deg.length === 1) out.shortLines++;
      line = null;
    } else if (name === 'trk') {
      inTrk = false;
    }
  }
  return sawRoot && stack.length === 0 ? out : null;
}
