/**
 * GPX read from the XML parser's events (xmlReader.ts) in one pass, with the meaning
 * @tmcw/togeojson gives a GPX DOM, so a streamed file and a DOM give the same route
 * (tests/xmlDifferential.test.ts checks that on 100 000 mutants):
 *
 * - every <trk> in the file is a track, in start-tag order, and its segments are every
 *   <trkseg> inside it at any depth; a segment's points are every <trkpt> inside it at
 *   any depth, in start-tag order (getElementsByTagName). So a <trkpt> nested in a
 *   <trkpt> is a point of its own, after its parent, and a nested <trk> or <trkseg>
 *   repeats its points in the enclosing one. <rte> and <rtept> likewise;
 * - a point's lat and lon are parseFloat of its attributes; one without both is left out;
 *   its elevation is parseFloat of the text of the first <ele> inside it (at any depth;
 *   the first, even if that one is empty), none if not a number;
 * - a segment or route of fewer than two points is left out.
 *
 * Names (one rule for GPX, KML and GeoJSON, gpxpy's fields): the route is named after
 * the first track (or route, when no track has points) that contributes points and
 * whose first direct <name> child holds text; else after the file: the first direct
 * <name> of the root's first <metadata> child (GPX 1.1), else of the root (GPX 1.0);
 * else the file's stem. Names are trimmed; a blank one counts as none.
 *
 * Memory and time are linear in the file: a point is pushed once per segment that holds
 * it (once, but for nested segments), text is kept only inside <ele> and <name>.
 */
import { LineBuilder, type Line } from './lines.ts';
import { parseDecimal } from './parseDecimal.ts';
import { readXml, type XmlControl, type XmlTag } from './xmlReader.ts';

export interface GpxContent {
  version?: string;
  /** See the header: the first contributing, named track or route; the file's own name. */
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
  /** trkseg and rte elements holding exactly one point with lat and lon. */
  shortLines: number;
}

interface Seg {
  line: LineBuilder;
}
interface Owner {
  segs: Seg[];
  name?: string;
}
/** An open point: where its elevation goes once its first <ele> is read (one line, but for nested segments). */
interface OpenPoint {
  eleStarted: boolean;
  line: LineBuilder | null;
  index: number;
  more: { line: LineBuilder; index: number }[] | null;
}
/** Text being collected for an element; objects with a kind, not closures: one is made per <ele>. */
const CAPTURE_ELE = 0;
const CAPTURE_OWNER_NAME = 1;
const CAPTURE_ROOT_NAME = 2;
const CAPTURE_METADATA_NAME = 3;
const CAPTURE_LICENSE = 4;
interface Capture {
  depth: number;
  kind: number;
  text: string;
  /** For an <ele>: the point (or, rarely, the points) waiting for it. */
  point?: OpenPoint;
  points?: OpenPoint[];
  owner?: Owner;
}

// Element kinds on the open-element stack; OTHER for everything togeojson ignores.
const OTHER = 0;
const TRK = 1;
const TRKSEG = 2;
const TRKPT = 3;
const RTE = 4;
const RTEPT = 5;
const ELE = 6;
const METADATA = 7;
const COPYRIGHT = 8;
const NAME = 9;
const LICENSE = 10;
const WPT = 11;
/**
 * The kind of an element by its qualified name, by length and then ===: a Map look-up
 * hashed every name saxes had just sliced, a fifth of this reader's own time.
 */
function kindOf(name: string): number {
  switch (name.length) {
    case 3:
      return name === 'ele' ? ELE : name === 'trk' ? TRK : name === 'rte' ? RTE : name === 'wpt' ? WPT : OTHER;
    case 4:
      return name === 'name' ? NAME : OTHER;
    case 5:
      return name === 'trkpt' ? TRKPT : name === 'rtept' ? RTEPT : OTHER;
    case 6:
      return name === 'trkseg' ? TRKSEG : OTHER;
    case 7:
      return name === 'license' ? LICENSE : OTHER;
    case 8:
      return name === 'metadata' ? METADATA : OTHER;
    case 9:
      return name === 'copyright' ? COPYRIGHT : OTHER;
    default:
      return OTHER;
  }
}
/** For the kinds whose first child of a parent matters, a bit in childSeen. */
const FIRST_BIT: number[] = [];
FIRST_BIT[NAME] = 1;
FIRST_BIT[METADATA] = 2;
FIRST_BIT[COPYRIGHT] = 4;
FIRST_BIT[LICENSE] = 8;

// saxes makes attributes with a null prototype, so a plain look-up is safe.
const attr = (tag: XmlTag, name: string): string | undefined => tag.attributes[name];
const coordinate = (tag: XmlTag, name: string): number => {
  const v = attr(tag, name);
  return v === undefined ? NaN : parseDecimal(v);
};

export function readGpx(text: string, where: string): GpxContent {
  const out: GpxContent = { tracks: [], routes: [], trkptCount: 0, rteptCount: 0, wptCount: 0, skippedPoints: 0, shortLines: 0 };
  const kinds: number[] = [];
  const tracks: Owner[] = [];
  const routes: Owner[] = [];
  const openTracks: Owner[] = [];
  const openRoutes: Owner[] = [];
  const openRouteLines: Seg[] = [];
  const openSegs: Seg[] = [];
  const openPoints: (OpenPoint | null)[] = [];
  const captures: Capture[] = [];
  // One OpenPoint per depth of point nesting, one Capture per depth of captures, reused:
  // a point's capture is finished before the point closes, so nothing outlives its slot.
  const pointPool: OpenPoint[] = [];
  const capturePool: Capture[] = [];
  let control: XmlControl | undefined;
  /** Per open element, which of <name>, <metadata>, <copyright>, <license> it has had as a child (bits). */
  const childSeen: number[] = [];
  /** The root's first <metadata> child, and its first <copyright> child, are open. */
  let inMetadata = false;
  let inCopyright = false;
  let rootName: string | undefined;
  let metadataName: string | undefined;

  const capture = (depth: number, kind: number, owner?: Owner, point?: OpenPoint, points?: OpenPoint[]): void => {
    const slot = captures.length;
    if (slot === 0) control?.wantText(true);
    let c = capturePool[slot];
    if (c === undefined) capturePool[slot] = c = { depth, kind, text: '', owner, point, points };
    else {
      c.depth = depth;
      c.kind = kind;
      c.text = '';
      c.owner = owner;
      c.point = point;
      c.points = points;
    }
    captures.push(c);
  };
  const setEle = (p: OpenPoint, h: number): void => {
    if (p.line) p.line.elevation_m[p.index] = h;
    if (p.more) for (const m of p.more) m.line.elevation_m[m.index] = h;
  };
  const finish = (c: Capture): void => {
    switch (c.kind) {
      case CAPTURE_ELE: {
        const h = parseDecimal(c.text);
        if (Number.isNaN(h)) return;
        if (c.point) setEle(c.point, h);
        if (c.points) for (const p of c.points) setEle(p, h);
        return;
      }
      case CAPTURE_OWNER_NAME:
        (c.owner as Owner).name = c.text;
        return;
      case CAPTURE_ROOT_NAME:
        rootName = c.text;
        return;
      case CAPTURE_METADATA_NAME:
        metadataName = c.text;
        return;
      case CAPTURE_LICENSE: {
        const licence = c.text.trim();
        if (licence !== '') out.licence = licence;
      }
    }
  };
  const addText = (t: string): void => {
    for (let k = 0; k < captures.length; k++) captures[k].text += t;
  };
  /** True the first time the element at depth has a child of this kind (for the kinds in FIRST_BIT). */
  const firstChild = (depth: number, kind: number): boolean => {
    const bit = FIRST_BIT[kind];
    if (bit === undefined || depth < 0) return false;
    const seen = childSeen[depth];
    childSeen[depth] = seen | bit;
    return (seen & bit) === 0;
  };

  readXml(
    text,
    where,
    {
      root(tag) {
        out.version = attr(tag, 'version');
      },
      open(tag) {
        const name = tag.name;
        const kind = kindOf(name);
        const depth = kinds.length; // of this element; its parent is at depth - 1
        const parentKind = depth > 0 ? kinds[depth - 1] : -1;
        const isFirst = kind >= METADATA && kind <= LICENSE ? firstChild(depth - 1, kind) : false;
        kinds.push(kind);
        childSeen.push(0);
        switch (kind) {
          case TRK: {
            const trk: Owner = { segs: [] };
            tracks.push(trk);
            openTracks.push(trk);
            break;
          }
          case TRKSEG: {
            const seg: Seg = { line: new LineBuilder() };
            for (const trk of openTracks) trk.segs.push(seg);
            openSegs.push(seg);
            break;
          }
          case RTE: {
            const seg: Seg = { line: new LineBuilder() };
            const rte: Owner = { segs: [seg] };
            routes.push(rte);
            openRoutes.push(rte);
            openRouteLines.push(seg);
            break;
          }
          case TRKPT:
          case RTEPT: {
            if (kind === TRKPT) out.trkptCount++;
            else out.rteptCount++;
            const lat = coordinate(tag, 'lat');
            const lon = coordinate(tag, 'lon');
            if (Number.isNaN(lat) || Number.isNaN(lon)) {
              out.skippedPoints++;
              openPoints.push(null);
              break;
            }
            const holders = kind === TRKPT ? openSegs : openRouteLines;
            const slot = openPoints.length;
            let point = pointPool[slot];
            if (point === undefined) pointPool[slot] = point = { eleStarted: false, line: null, index: 0, more: null };
            else {
              point.eleStarted = false;
              point.line = null;
              point.index = 0;
              point.more = null;
            }
            for (let h = 0; h < holders.length; h++) {
              const line = holders[h].line;
              const index = line.push(lat, lon);
              if (point.line === null) {
                point.line = line;
                point.index = index;
              } else {
                (point.more ??= []).push({ line, index });
              }
            }
            openPoints.push(point);
            break;
          }
          case ELE: {
            // Usually one open point, the innermost; a nested one leaves its parents waiting too.
            let first: OpenPoint | undefined;
            let others: OpenPoint[] | undefined;
            for (const p of openPoints) {
              if (p && !p.eleStarted) {
                p.eleStarted = true;
                if (!first) first = p;
                else (others ??= []).push(p);
              }
            }
            if (first) capture(depth, CAPTURE_ELE, undefined, first, others);
            break;
          }
          case METADATA:
            if (depth === 1 && isFirst) inMetadata = true;
            break;
          case COPYRIGHT:
            if (depth === 2 && inMetadata && isFirst) inCopyright = true;
            break;
          case WPT:
            out.wptCount++;
            break;
          case NAME:
            if (isFirst) {
              const owner = parentKind === TRK ? openTracks[openTracks.length - 1] : parentKind === RTE ? openRoutes[openRoutes.length - 1] : undefined;
              if (owner) capture(depth, CAPTURE_OWNER_NAME, owner);
              else if (depth === 1) capture(depth, CAPTURE_ROOT_NAME);
              else if (depth === 2 && inMetadata) capture(depth, CAPTURE_METADATA_NAME);
            }
            break;
          case LICENSE:
            if (isFirst && depth === 3 && inCopyright) capture(depth, CAPTURE_LICENSE);
        }
      },
      close() {
        const depth = kinds.length - 1;
        const kind = kinds.pop() as number;
        childSeen.pop();
        while (captures.length > 0 && captures[captures.length - 1].depth === depth) {
          finish(captures.pop() as Capture);
          if (captures.length === 0) control?.wantText(false);
        }
        switch (kind) {
          case TRK:
            openTracks.pop();
            break;
          case TRKSEG:
          case RTE: {
            const seg = (kind === TRKSEG ? openSegs : openRouteLines).pop() as Seg;
            if (kind === RTE) openRoutes.pop();
            if (seg.line.length === 1) out.shortLines++;
            break;
          }
          case TRKPT:
          case RTEPT:
            openPoints.pop();
            break;
          case METADATA:
            if (depth === 1) inMetadata = false;
            break;
          case COPYRIGHT:
            if (depth === 2) inCopyright = false;
            break;
        }
      },
      text: addText,
      cdata: addText,
    },
    (c) => {
      control = c;
      c.wantText(false);
    },
  );

  const named = (n: string | undefined): string | undefined => {
    const t = n?.trim();
    return t ? t : undefined;
  };
  // A segment nested in another is held by more than one track: one Line per segment.
  const lines = new Map<LineBuilder, Line>();
  const lineOf = (b: LineBuilder): Line => {
    let line = lines.get(b);
    if (line === undefined) lines.set(b, (line = b.line()));
    return line;
  };
  for (const trk of tracks) {
    const usable = trk.segs.filter((s) => s.line.length >= 2);
    if (usable.length === 0) continue;
    for (const s of usable) out.tracks.push(lineOf(s.line));
    out.trackName ??= named(trk.name);
  }
  for (const rte of routes) {
    const line = rte.segs[0].line;
    if (line.length < 2) continue;
    out.routes.push(lineOf(line));
    out.routeName ??= named(rte.name);
  }
  out.metaName = named(metadataName) ?? named(rootName);
  return out;
}
