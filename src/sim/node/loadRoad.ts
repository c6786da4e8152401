/**
 * A road from any route file the project reads, in Node: route JSON (ebike-route/1), GPX,
 * GeoJSON or KML, told apart by content. A geometric file without elevations is taken as
 * flat, with a note, as the dashboard does when the elevation service is out of reach
 * (the CLI makes no network calls).
 */
import { flatElevation } from '../elevation/applyElevations.ts';
import { roadOfPoints, roadOfRoute, type RideRoad } from '../rideRoad.ts';
import { NEEDS_ELEVATION_WARNING } from '../routeImport/geoRoute.ts';
import { importRoute } from '../routeImport/importRoute.ts';
import { routeGradeTable } from '../routeImport/gradeTable.ts';
import { parseRouteText } from '../routes.ts';
import type { RouteInfo } from '../run.ts';
import { readRoadFile } from './routeFiles.ts';

export interface LoadedRoad {
  road: RideRoad;
  route: RouteInfo;
  /** Repairs and fallbacks, one sentence each. */
  notes: string[];
}

/** A JSON object with a "format" or "grade" is meant as a route file (its parser names what is wrong); GeoJSON has neither. */
function isRouteJson(text: string): boolean {
  if (!/^\s*\{/.test(text)) return false;
  try {
    const json = JSON.parse(text) as Record<string, unknown>;
    return 'format' in json || 'grade' in json;
  } catch {
    return /"ebike-route\//.test(text.slice(0, 4096)) || !/"type"\s*:/.test(text.slice(0, 4096));
  }
}

/** Why a route without elevations rides flat, and how to give it its hills (the CLI makes no network calls). */
export const flatRouteNote = (path: string): string =>
  `${path}: no point has an elevation, so the route is taken as flat (grade 0 everywhere). ` +
  'To ride its hills, give the points elevations: <ele> in GPX, a third coordinate in GeoJSON or KML, ' +
  'or import the file on the dashboard (it fetches elevations) and save it with "Route as GPX".';

export function loadRoadFile(path: string): LoadedRoad {
  const text = readRoadFile(path);
  if (isRouteJson(text)) {
    const route = parseRouteText(text, path);
    return {
      road: roadOfRoute(route),
      route: { id: route.id, name: route.name, ...(route.length_m !== undefined ? { length_m: route.length_m } : {}) },
      notes: route.reconstructed ? [`reconstructed route, not a recorded GPS trace: ${route.source}`] : [],
    };
  }
  let geo = importRoute(text, { fileName: path });
  // The importer's "needs elevation" is answered here by the flat fallback: one note says both, not two.
  const notes = geo.warnings.filter((w) => w !== NEEDS_ELEVATION_WARNING);
  if (geo.needsElevation) {
    geo = flatElevation(geo);
    notes.push(flatRouteNote(path));
  }
  const { grade, warnings } = routeGradeTable(geo);
  notes.push(...warnings);
  const road = roadOfPoints(geo.points, grade);
  return { road, route: { name: geo.name, ...(road.length_m !== undefined ? { length_m: road.length_m } : {}) }, notes };
}
