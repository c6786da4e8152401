/**
 * A GeoRoute's grade table for the plant: its elevations smoothed and turned into
 * angles (../elevation/gradeFromElevation.ts), checked as the plant will check it.
 *
 * Rows are merged to IMPORT_GRADE_TOLERANCE_RAD: the table's θ(s), straight between
 * the rows kept, is within 1e-5 rad of the smoothed grade at every 10 m node. That is
 * 0.001 % of grade, a height error of at most 1 cm per km, and m·g·1e-5 ≈ 0.01 N on a
 * 100 kg bike and rider, a thousandth of its rolling resistance; a steady climb, a
 * flat or a straight line of any length becomes two rows (docs/route-format.md).
 */
import { DEFAULT_GRADE_STEP_M, gradeFromElevation, type GradeOptions } from '../elevation/gradeFromElevation.ts';
import { checkGradeTable, MAX_ANGLE_RAD, type GradeTable } from '../routes.ts';
import { trackOfRoute, type RouteTrack } from './buildRoute.ts';
import { RouteImportError, type GeoRoute } from './geoRoute.ts';

export const IMPORT_GRADE_TOLERANCE_RAD = 1e-5;

export function routeGradeTable(route: GeoRoute, options: GradeOptions = {}): { grade: GradeTable; warnings: string[] } {
  return trackGradeTable(trackOfRoute(route), options);
}

/** routeGradeTable of a route's columns (buildRoute.ts), so a route job needs no GeoPoints for it. */
export function trackGradeTable(track: RouteTrack, options: GradeOptions = {}): { grade: GradeTable; warnings: string[] } {
  const where = track.source;
  const { distance_m, elevation_m } = track;
  if (elevation_m === undefined) {
    throw new RouteImportError(`${where}: the route has no elevations; fill them (elevation client or flat fallback) first`);
  }
  let result;
  try {
    result = gradeFromElevation({ distance_m, elevation_m }, MAX_ANGLE_RAD, { tolerance_rad: IMPORT_GRADE_TOLERANCE_RAD, ...options });
  } catch (e) {
    throw new RouteImportError(`${where}: cannot derive a grade (${(e as Error).message})`);
  }
  checkGradeTable(result.grade, `${where}: derived grade`);
  const warnings: string[] = [];
  if (result.clamped > 0) warnings.push(`${result.clamped} interval(s) steeper than ±${MAX_ANGLE_RAD} rad were clamped (window ${result.window_m} m)`);
  if (result.step_m > (options.step_m ?? DEFAULT_GRADE_STEP_M)) {
    warnings.push(
      `the route is too long for a grade node every ${options.step_m ?? DEFAULT_GRADE_STEP_M} m: the grade is taken every ${result.step_m.toFixed(result.step_m < 100 ? 2 : 0)} m, smoothed over ${result.window_m.toFixed(0)} m`,
    );
  }
  return { grade: result.grade, warnings };
}
