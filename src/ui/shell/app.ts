/**
 * The page: a header with the view tabs, the sticky readout bar, and the four views (Ride,
 * Explore, Board, Bond graph), each mounted once at start by the one contract of
 * src/ui/shell/context.ts and then only shown or hidden, so a ride keeps running and keeps its
 * state, charts and map while another view is on screen. The shell makes the one SimClient and
 * the one bus; the views get both through their context.
 */
import { SimClient } from '../../sim/worker/simClient.ts';
import { mountBoardPanel } from '../board/boardPanel.ts';
import { mountBondGraphPanel } from '../bondgraph/panel.ts';
import { h } from '../dom.ts';
import { fitCharts } from '../plotly.ts';
import { mountExplorePanel } from '../explore/panel.ts';
import { mountRideView } from '../ride/rideView.ts';
import { SnapshotBus } from '../snapshotBus.ts';
import { UNITS } from '../unitSystem.ts';
import { VIEWS, type MountView, type RideLink, type ViewContext, type ViewName } from './context.ts';
import { mountNav } from './nav.ts';
import { mountRideBar } from './rideBar.ts';
import { urlForView, viewFromUrl } from './viewUrl.ts';

const VIEW_LABEL: Record<ViewName, string> = Object.fromEntries(VIEWS.map((v) => [v.name, v.label])) as Record<ViewName, string>;

/** The explorer takes only what it reads of the context (src/ui/explore/panel.ts). */
const mountExploreView: MountView = (el, ctx) =>
  mountExplorePanel(el, {
    bus: ctx.bus,
    dashboard: { state: () => ctx.ride.state!(), open: (next, notes) => ctx.ride.open?.(next, notes) },
    keepButton: ctx.ride.keepButton,
    rideRoad: () => ctx.ride.sweepRoad?.(),
  });

/**
 * Every view by the one contract, in mounting order: the ride first, since the others borrow its
 * charts, state and Keep button (ctx.ride) when they mount.
 */
const MOUNT: Record<ViewName, MountView> = {
  ride: mountRideView,
  board: mountBoardPanel,
  bondgraph: mountBondGraphPanel,
  explore: mountExploreView,
};

export interface App {
  bus: SnapshotBus;
  show(view: ViewName): void;
  dispose(): void;
}

export function mountApp(root: HTMLElement, client?: SimClient): App {
  const bus = new SnapshotBus();
  const sim = client ?? new SimClient({
    onSnapshot: (snap) => bus.publishSnapshot(snap),
    onStatus: (status) => bus.publishStatus(status),
    onError: (e) => bus.publishError(e),
  });
  const ride: RideLink = {};
  let current: ViewName = viewFromUrl(location.href);
  const ctx: ViewContext = {
    client: sim,
    bus,
    units: () => UNITS[ride.state?.().units ?? 'imperial'],
    ride,
    show: (view) => {
      if (view !== current) history.pushState(null, '', urlForView(location.href, view));
      show(view);
    },
  };

  const nav = mountNav((view) => show(view));
  const header = h('header', { class: 'top' },
    h('div', { class: 'title' },
      h('h1', { text: 'E-bike with regenerative braking' }),
      h('p', { text: 'The bond-graph plant of Kalolia (2012), compiled from C to WebAssembly, running in your browser.' })),
    nav.el);
  const bar = h('div', { class: 'ride-bar', 'data-testid': 'ride-bar' });
  const views: Record<ViewName, HTMLElement> = {
    ride: h('div', { class: 'view view-ride', id: 'view-ride', 'data-view': 'ride', 'data-testid': 'view-ride', 'aria-label': 'Ride' }),
    explore: h('section', { class: 'view panel explore-panel', id: 'explore-panel', 'data-view': 'explore', 'data-testid': 'explore-panel', 'aria-label': 'Explore' }),
    board: h('section', { class: 'view panel board-panel', id: 'board-panel', 'data-view': 'board', 'data-testid': 'board-panel', 'aria-label': 'Board: firmware in the loop' }),
    bondgraph: h('section', { class: 'view panel bondgraph-panel', id: 'bondgraph-panel', 'data-view': 'bondgraph', 'data-testid': 'bondgraph-panel', 'aria-label': 'Bond graph' }),
  };
  const main = h('main', { class: 'views-main' }, ...Object.values(views));
  root.replaceChildren(header, bar, main);

  function show(view: ViewName): void {
    current = view;
    for (const [name, el] of Object.entries(views)) el.hidden = name !== view;
    nav.mark(view);
    document.title = `${VIEW_LABEL[view]} · E-bike regeneration simulator`;
    // Before anything paints: a chart drawn while the view was hidden is 700 px wide until fitted.
    fitCharts(views[view]);
    bus.publishShown(view);
    // Plotly's responsive charts measure their box on window resize; they were drawn hidden or narrower.
    dispatchEvent(new Event('resize'));
  }

  const disposers = (Object.keys(MOUNT) as ViewName[]).map((view) => MOUNT[view](views[view], ctx));
  disposers.push(mountRideBar(bar, ctx));
  show(current);

  return {
    bus,
    show: ctx.show,
    dispose() {
      for (const d of disposers.reverse()) d();
      nav.dispose();
      if (!client) sim.terminate();
      root.replaceChildren();
    },
  };
}
