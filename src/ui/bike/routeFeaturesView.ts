/**
 * Stop signs, surfaces and wind along the ride's route. A click on the profile (or on
 * the route on the map, with its tool chosen) places a stop sign or starts a surface
 * there; each is listed with a button to remove it. Wind is a speed and a direction
 * against the route's heading when the route has map geometry, else a plain head- or
 * tailwind. Only the road model reads any of them, and the section says so.
 */
import type { SettingName } from '../../sim/plant.ts';
import { SURFACES, surfaceById } from '../../sim/surfaces.ts';
import { h } from '../board/dom.ts';
import { MAX_STOPS, type DashboardState, type RouteFeatures } from '../dashboardState.ts';
import { UNITS, type UnitSystem } from '../unitSystem.ts';
import { buildField } from './bikeSection.ts';

export type PlaceTool = 'none' | 'stop' | 'surface';

export interface RouteFeaturesHandlers {
  change(features: RouteFeatures): void;
  setting(name: SettingName, value_si: number): void;
}

const EMPTY: RouteFeatures = { stops_m: [], surfaces: [] };

export class RouteFeaturesView {
  private tool: PlaceTool = 'none';
  private surface = 'gravel';
  private features: RouteFeatures = EMPTY;
  private length_m = Infinity;

  constructor(private readonly root: HTMLElement, private readonly on: RouteFeaturesHandlers) {}

  get placing(): PlaceTool {
    return this.tool;
  }

  render(state: DashboardState, features: RouteFeatures | undefined, opts: { hasGeometry: boolean; length_m?: number }): void {
    this.features = features ?? EMPTY;
    this.length_m = opts.length_m ?? Infinity;
    const u = UNITS[state.units];
    const dist = (x_m: number) => `${u.distance(x_m).toFixed(2)} ${u.distanceLabel}`;
    const road = state.model === 'road';

    const tool = h('select', { id: 'place-tool', 'data-testid': 'place-tool' },
      h('option', { value: 'none', text: 'nothing (hover only)' }),
      h('option', { value: 'stop', text: 'place a stop sign' }),
      h('option', { value: 'surface', text: 'start a surface there' }));
    tool.value = this.tool;
    tool.addEventListener('change', () => {
      this.tool = tool.value as PlaceTool;
      surfaceLabel.hidden = this.tool !== 'surface';
    });
    const surfaceSelect = h('select', { id: 'surface-choice', 'data-testid': 'surface-select' });
    for (const s of [...SURFACES].sort((a, b) => Number(b.tyre === 'bicycle') - Number(a.tyre === 'bicycle'))) {
      surfaceSelect.add(new Option(`${s.label} (crr ${s.crr})`, s.id));
    }
    surfaceSelect.value = this.surface;
    surfaceSelect.addEventListener('change', () => (this.surface = surfaceSelect.value));
    const surfaceLabel = h('label', { for: 'surface-choice' }, 'Surface to place');
    surfaceLabel.append(surfaceSelect);
    surfaceLabel.hidden = this.tool !== 'surface';

    const stops = h('ul', { class: 'feature-list', 'data-testid': 'stop-list' });
    this.features.stops_m.forEach((x, k) => {
      const remove = h('button', { type: 'button', class: 'secondary small', 'aria-label': `remove the stop sign at ${dist(x)}`, text: '×' });
      remove.addEventListener('click', () => this.emit({ ...this.features, stops_m: this.features.stops_m.filter((_, j) => j !== k) }));
      stops.append(h('li', { 'data-stop-m': String(x) }, `stop sign at ${dist(x)} `, remove));
    });
    const surfaces = h('ul', { class: 'feature-list', 'data-testid': 'surface-list' });
    this.features.surfaces.forEach((s, k) => {
      const known = surfaceById(s.surface);
      const remove = h('button', { type: 'button', class: 'secondary small', 'aria-label': `remove the surface from ${dist(s.from_m)}`, text: '×' });
      remove.addEventListener('click', () => this.emit({ ...this.features, surfaces: this.features.surfaces.filter((_, j) => j !== k) }));
      surfaces.append(h('li', {}, `from ${dist(s.from_m)}: ${known ? `${known.label} (crr ${known.crr})` : `unknown surface "${s.surface}", ignored`} `, remove));
    });

    const wind = h('div', { class: 'wind' });
    // A plain headwind applies whatever the heading; a compass wind needs a route with a heading.
    for (const name of opts.hasGeometry ? ['wind_speed_mps', 'wind_from_deg', 'headwind_mps'] : ['headwind_mps']) {
      const f = buildField({ state, units: state.units as UnitSystem, name, onCommit: (n, v) => this.on.setting(n, v) });
      if (f) wind.append(f.el);
    }

    this.root.replaceChildren(
      h('p', { class: 'hint' }, road
        ? 'Click the elevation profile (or the route on the map) to place what the tool says.'
        : 'Stop signs, surfaces and wind are read by the road model only; this model ignores them.'),
      h('label', { for: 'place-tool' }, 'Click places', tool),
      surfaceLabel,
      stops,
      surfaces,
      wind,
    );
  }

  /** A click at this distance along the route, with the chosen tool. */
  placeAt(distance_m: number): boolean {
    if (this.tool === 'none' || !(distance_m >= 0) || distance_m > this.length_m) return false;
    if (this.tool === 'stop') {
      if (this.features.stops_m.length >= MAX_STOPS) return false;
      const stops_m = [...this.features.stops_m, Math.round(distance_m)].sort((a, b) => a - b).filter((x, i, a) => i === 0 || x !== a[i - 1]);
      this.emit({ ...this.features, stops_m });
    } else {
      const from_m = Math.round(distance_m);
      const surfaces = [...this.features.surfaces.filter((s) => s.from_m !== from_m), { from_m, surface: this.surface }].sort((a, b) => a.from_m - b.from_m);
      this.emit({ ...this.features, surfaces });
    }
    return true;
  }

  private emit(f: RouteFeatures): void {
    this.on.change(f);
  }
}
