/**
 * The ride's drawn or imported route as a sweep's road: the form offers it as "route: the ride's
 * route (its name)", a spec names it by the dashboard's own id for it ("custom"), and the sweep
 * hands the road to its workers as it was when Run was pressed (SweepOptions.roads), with the stop
 * signs and surfaces placed on it, so each point rides the road the ride rides. A share link or
 * a scenario set names the route only by that id: where the page has no drawn or imported route
 * it is refused with a message, not swapped for another.
 */
import type { RideRoad } from '../../sim/rideRoad.ts';
import type { SweepRoad } from '../../sim/sweep/types.ts';

/** The dashboard's routeId for a drawn or imported route (dashboardState.ts). */
export const RIDE_ROUTE_ID = 'custom';

export interface RideSweepRoad extends SweepRoad {
  name: string;
}

export function rideSweepRoad(name: string, road: RideRoad): RideSweepRoad {
  return { name, road, route: { id: RIDE_ROUTE_ID, name, ...(road.length_m !== undefined ? { length_m: road.length_m } : {}) } };
}

export const NO_RIDE_ROUTE = 'the ride has no drawn or imported route now: draw or import one in the Ride view, or choose another ride';
