/**
 * The one contract every view of the page follows: `mount(element, context) → dispose`.
 *
 * A view builds everything it shows inside `element`, observes the ride only through
 * `context.bus`, drives it only through `context.client`, and the function it returns removes
 * every observer, listener outside its element, timer and worker it started, so that after it
 * nothing of the view is left subscribed (tests/browser/appShell.test.ts counts them).
 */
import type { SimClient } from '../../sim/worker/simClient.ts';
import type { DashboardState } from '../dashboardState.ts';
import type { RideSweepRoad } from '../explore/rideRoute.ts';
import type { LiveCharts } from '../liveCharts.ts';
import type { SnapshotBus } from '../snapshotBus.ts';
import type { Units } from '../unitSystem.ts';

/** What the ride view lends the others while it is mounted (it owns the ride's state). */
export interface RideLink {
  state?: () => DashboardState;
  /** Another whole state (a run opened from Explore); shows the Ride view. */
  open?: (next: DashboardState, notes: string[]) => void;
  /** The live charts, for the board's digital-twin overlay. */
  charts?: LiveCharts;
  /** "Keep run for compare": the explorer's curves keep the same run. */
  keepButton?: HTMLElement;
  /** The ride's drawn or imported route as a sweep road (with the stops and surfaces placed on it); undefined on a library route. */
  sweepRoad?: () => RideSweepRoad | undefined;
  /** Puts the ride's route-work progress line (with Cancel) after this element (the bar's status line). */
  showRouteProgress?: (after: HTMLElement) => void;
}

export interface ViewContext {
  client: SimClient;
  bus: SnapshotBus;
  /** The page's units, as the ride's state has them (imperial until the ride view is mounted). */
  units: () => Units;
  ride: RideLink;
  /** Makes a view the one shown (navigation from inside a view). */
  show: (view: ViewName) => void;
}

export type Dispose = () => void;
export type MountView = (element: HTMLElement, context: ViewContext) => Dispose;

export const VIEWS = [
  { name: 'ride', label: 'Ride' },
  { name: 'explore', label: 'Explore' },
  { name: 'board', label: 'Board' },
  { name: 'bondgraph', label: 'Bond graph' },
] as const;

export type ViewName = (typeof VIEWS)[number]['name'];
