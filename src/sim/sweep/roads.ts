/**
 * The roads a sweep rides, named up front so the pool's owner can load them once (files in
 * Node, fetch in the page) and hand them to every worker with the spec: the base's route or
 * scenario, and every route and scenario an axis names.
 */
import { findScenario } from '../scenarios.ts';
import { roadOfRoute } from '../rideRoad.ts';
import type { Route } from '../routes.ts';
import type { SweepRoad, SweepSpec } from './types.ts';

export function sweepRouteIds(spec: SweepSpec): string[] {
  const ids = new Set<string>();
  const add = (kind: 'route' | 'scenario', v: unknown) => {
    if (typeof v !== 'string') return;
    const id = kind === 'route' ? v : findScenario(v)?.routeId;
    if (id !== undefined) ids.add(id);
  };
  add('route', spec.base.route);
  add('scenario', spec.base.scenario);
  const axes = spec.sampling.kind === 'grid' ? spec.sampling.axes : (spec.sampling.fixed ?? []);
  for (const a of axes) {
    if (a.name === 'route' || a.name === 'scenario') for (const v of a.values) add(a.name, v);
  }
  return [...ids].sort();
}

/** A library route as a sweep road (the same road and route record the CLI builds from it). */
export function sweepRoadOfRoute(route: Route): SweepRoad {
  return {
    road: roadOfRoute(route),
    route: { id: route.id, name: route.name, ...(route.length_m !== undefined ? { length_m: route.length_m } : {}) },
  };
}
