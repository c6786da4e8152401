/**
 * A geometric route: the points of an imported GPX, KML or GeoJSON file (or of a
 * route file's "points"), with the cumulative horizontal distance along them.
 *
 *   distance_m[0] = 0,  distance_m[k] = distance_m[k−1] + haversine(p[k−1], p[k])   (m)
 *
 * Elevations are metres above sea level as the file gives them; a route whose file
 * had none is marked needsElevation and carries no elevation_m at all.
 */
import { RouteFormatError } from '../routeTypes.ts';

export interface GeoPoint {
  lat_deg: number;
  lon_deg: number;
  elevation_m?: number;
  /** Cumulative horizontal distance from the first point. */
  distance_m: number;
}

export type GeoFormat = 'gpx' | 'kml' | 'geojson' | 'ebike-route';

/** The importer's warning for a route with no elevation at all; answered (and replaced) by the elevation fill's own note. */
export const NEEDS_ELEVATION_WARNING = 'no point has an elevation: the route needs elevation (elevation client or flat fallback)';

export interface GeoRoute {
  name: string;
  /** Where the geometry came from (file name and format). */
  source: string;
  licence: string;
  format: GeoFormat;
  points: GeoPoint[];
  /** True when no point has an elevation: fill it (elevation client or flat fallback) before deriving a grade. */
  needsElevation: boolean;
  /** Things that were repaired or ignored on the way in, one sentence each. */
  warnings: string[];
}

/** Every failure of import, export or elevation processing; a RouteFormatError, so existing callers catch it. */
export class RouteImportError extends RouteFormatError {
  override name = 'RouteImportError';
}

export const UNKNOWN_LICENCE = 'unknown: imported file, check its own terms before sharing';
