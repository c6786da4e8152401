/**
 * The lines of a GeoJSON object (RFC 7946): LineString and MultiLineString
 * geometries, in feature order, positions [lon°, lat°, elevation m?]. Used for
 * GeoJSON files and for what @tmcw/togeojson makes of GPX (tracks marked
 * _gpxType "trk", routes "rte") and KML. A malformed position is an error naming
 * its place in the object; a missing or null elevation is NaN (interpolated later).
 */
import { RouteImportError } from './geoRoute.ts';
import { emptyLine, type Line } from './lines.ts';

export interface GeoJsonContent {
  tracks: Line[];
  routes: Line[];
  trackName?: string;
  routeName?: string;
  /** Point and MultiPoint positions: a file of only these gets its own message. */
  pointCount: number;
}

type Obj = Record<string, unknown>;
const isObj = (v: unknown): v is Obj => typeof v === 'object' && v !== null && !Array.isArray(v);

function readLine(coords: unknown, path: string): Line {
  if (!Array.isArray(coords)) throw new RouteImportError(`${path} must be an array of positions`);
  const line = emptyLine();
  for (let k = 0; k < coords.length; k++) {
    const p = coords[k] as unknown;
    if (!Array.isArray(p) || p.length < 2 || typeof p[0] !== 'number' || typeof p[1] !== 'number') {
      throw new RouteImportError(`${path}[${k}] is not a [longitude, latitude] position (${JSON.stringify(p)?.slice(0, 60)})`);
    }
    line.lon_deg.push(p[0]);
    line.lat_deg.push(p[1]);
    line.elevation_m.push(typeof p[2] === 'number' ? p[2] : NaN);
  }
  return line;
}

export function geoJsonLines(root: unknown, where: string): GeoJsonContent {
  const out: GeoJsonContent = { tracks: [], routes: [], pointCount: 0 };

  const geometry = (g: unknown, path: string, isRoute: boolean, name: string | undefined): void => {
    if (g === null) return;
    if (!isObj(g)) throw new RouteImportError(`${path} must be a GeoJSON geometry object`);
    const before = out.tracks.length + out.routes.length;
    const sink = isRoute ? out.routes : out.tracks;
    switch (g.type) {
      case 'LineString':
        sink.push(readLine(g.coordinates, `${path}.coordinates`));
        break;
      case 'MultiLineString':
        if (!Array.isArray(g.coordinates)) throw new RouteImportError(`${path}.coordinates must be an array of lines`);
        g.coordinates.forEach((c, i) => sink.push(readLine(c, `${path}.coordinates[${i}]`)));
        break;
      case 'Point':
        out.pointCount++;
        break;
      case 'MultiPoint':
        out.pointCount += Array.isArray(g.coordinates) ? g.coordinates.length : 0;
        break;
      case 'GeometryCollection':
        if (!Array.isArray(g.geometries)) throw new RouteImportError(`${path}.geometries must be an array`);
        g.geometries.forEach((c, i) => geometry(c, `${path}.geometries[${i}]`, isRoute, name));
        break;
      case 'Polygon':
      case 'MultiPolygon':
        break;
      default:
        throw new RouteImportError(`${path}: "${String(g.type)}" is not a GeoJSON geometry type`);
    }
    if (name !== undefined && out.tracks.length + out.routes.length > before) {
      if (isRoute) out.routeName ??= name;
      else out.trackName ??= name;
    }
  };

  const feature = (f: unknown, path: string): void => {
    if (!isObj(f) || f.type !== 'Feature') throw new RouteImportError(`${path} must be a GeoJSON Feature`);
    const props = isObj(f.properties) ? f.properties : {};
    const name = typeof props.name === 'string' && props.name.trim() !== '' ? props.name.trim() : undefined;
    geometry(f.geometry, `${path}.geometry`, props._gpxType === 'rte', name);
  };

  if (!isObj(root)) throw new RouteImportError(`${where}: a GeoJSON file must hold a JSON object`);
  if (root.type === 'FeatureCollection') {
    if (!Array.isArray(root.features)) throw new RouteImportError(`${where}: "features" must be an array`);
    root.features.forEach((f, i) => feature(f, `${where}: features[${i}]`));
  } else if (root.type === 'Feature') {
    feature(root, `${where}: feature`);
  } else {
    geometry(root, `${where}: geometry`, false, undefined);
  }
  return out;
}
