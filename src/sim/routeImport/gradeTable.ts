/**
 * A GeoRoute's grade table for the plant: its elevations smoothed and turned into
 * angles (../elevation/gradeFromElevation.ts), checked as the plant will check it.
 */
import { DEFAULT_GRADE_WINDOW_M, gradeFromElevation, type GradeOptions } from '../elevation/gradeFromElevation.ts';
import { checkGradeTable, MAX_ANGLE_RAD, type GradeTable } from '../routes.ts';
import { RouteImportError, type GeoRoute } from './geoRoute.ts';

export function routeGradeTable(route: GeoRoute, options: GradeOptions = {}): { grade: GradeTable; warnings: string[] } {
  const where = route.source;
  if (route.needsElevation || route.points.some((p) => p.elevation_m === undefined)) {
    throw new RouteImportError(`${where}: the route has no elevations; fill them (elevation client or flat fallback) first`);
  }
  let result;
  try {
    result = gradeFromElevation(
      { distance_m: route.points.map((p) => p.distance_m), elevation_m: route.points.map((p) => p.elevation_m as number) },
      MAX_ANGLE_RAD,
      options,
    );
  } catch (e) {
    throw new RouteImportError(`${where}: cannot derive a grade (${(e as Error).message})`);
  }
  checkGradeTable(result.grade, `${where}: derived grade`);
  const warnings =
    result.clamped > 0
      ? [`${result.clamped} interval(s) steeper than ±${MAX_ANGLE_RAD} rad were clamped (window ${options.window_m ?? DEFAULT_GRADE_WINDOW_M} m)`]
      : [];
  return { grade: result.grade, warnings };
}
