/**
 * Everything the plant is told about the road, and the one function that tells it:
 * the grade, the heading of travel (for the map's wind, when the route has geometry),
 * the surface, the stop signs, and the route's end (max_distance_m), so every ride
 * stops where its route stops, in the CLI as in the dashboard.
 */
import type { Plant } from './plant.ts';
import type { GeoPoint } from './routeImport/geoRoute.ts';
import { bearing_rad } from './routeImport/geodesy.ts';
import { checkGradeTable, type GradeTable, type Route, type SurfaceTable } from './routes.ts';

export interface HeadingTable {
  distance_m: number[];
  /** Compass, in [0, 2π): 0 north, π/2 east. */
  heading_rad: number[];
}

export interface RideRoad {
  grade: GradeTable;
  /** The route's end; absent: the road goes on (the thesis's profiles). */
  length_m?: number;
  heading?: HeadingTable;
  surface?: SurfaceTable;
  stops_m?: number[];
}

/**
 * Heading as a step table: constant along each segment between two points, stepping at
 * the points. A step, not a line, because interpolating 350° to 10° would sweep through
 * south. Segments of zero length (repeated GPS fixes) have no heading and are skipped.
 */
export function headingTable(points: readonly Pick<GeoPoint, 'lat_deg' | 'lon_deg' | 'distance_m'>[]): HeadingTable | undefined {
  const distance_m: number[] = [];
  const heading_rad: number[] = [];
  for (let k = 0; k + 1 < points.length; k++) {
    const a = points[k];
    const b = points[k + 1];
    if (!(b.distance_m > a.distance_m)) continue;
    const h = bearing_rad(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg);
    distance_m.push(a.distance_m, b.distance_m);
    heading_rad.push(h, h);
  }
  return distance_m.length ? { distance_m, heading_rad } : undefined;
}

export function roadOfRoute(route: Route): RideRoad {
  const road: RideRoad = { grade: route.grade };
  if (route.length_m !== undefined) road.length_m = route.length_m;
  if (route.points) {
    const heading = headingTable(route.points);
    if (heading) road.heading = heading;
  }
  if (route.surface) road.surface = route.surface;
  if (route.stops_m) road.stops_m = route.stops_m;
  return road;
}

/** An imported or drawn route: its points, and the grade derived from them. */
export function roadOfPoints(points: readonly GeoPoint[], grade: GradeTable): RideRoad {
  const road: RideRoad = { grade };
  if (points.length >= 2) road.length_m = points[points.length - 1].distance_m;
  const heading = headingTable(points);
  if (heading) road.heading = heading;
  return road;
}

/** With stop signs added (merged in order, duplicates once). */
export function withStops(road: RideRoad, stops_m: readonly number[]): RideRoad {
  const all = [...(road.stops_m ?? []), ...stops_m].sort((a, b) => a - b);
  return { ...road, stops_m: all.filter((x, i) => i === 0 || x !== all[i - 1]) };
}

/**
 * Tells the plant about the road. The route's end lowers max_distance_m, never raises it,
 * so a shorter limit the user set stays. Tables a model does not read are accepted and ignored;
 * a table the road lacks is not sent (a fresh plant has none).
 */
export function applyRoad(plant: Plant, road: RideRoad): void {
  checkGradeTable(road.grade, 'grade');
  plant.setGradeTable(road.grade.distance_m, road.grade.angle_rad);
  if (road.heading) plant.setHeadingTable(road.heading.distance_m, road.heading.heading_rad);
  if (road.surface) plant.setSurfaceTable(road.surface.distance_m, road.surface.crr);
  if (road.stops_m?.length) plant.setStops(road.stops_m);
  if (road.length_m !== undefined) plant.set('max_distance_m', Math.min(road.length_m, plant.get('max_distance_m')));
}
