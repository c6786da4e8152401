/**
 * The types every route module shares: the grade table (angle θ in rad against distance in m,
 * piecewise linear) and the one error of route reading. Apart from routes.ts so the modules that
 * routes.ts itself uses (elevation/gradeFromElevation.ts, routeImport/geoRoute.ts) need not import it.
 */
export interface GradeTable {
  distance_m: number[];
  angle_rad: number[];
}

/** A route file or route data that cannot be used; the message names the file and the field. */
export class RouteFormatError extends Error {
  override name = 'RouteFormatError';
}
