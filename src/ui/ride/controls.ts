/** The ride view's fixed controls (route, ride buttons, units), found under the view's own element; the Bike section builds its own (src/ui/bike). */
import type { DashboardState } from '../dashboardState.ts';

export function findControls(root: HTMLElement) {
  const $ = <T extends HTMLElement>(id: string) => {
    const el = root.querySelector<T>(`#${id}`);
    if (!el) throw new Error(`the ride view has no #${id}`);
    return el;
  };
  return {
    units: $<HTMLSelectElement>('units'),
    route: $<HTMLSelectElement>('route'),
    importFile: $<HTMLInputElement>('import'),
    warp: $<HTMLSelectElement>('warp'),
    xAxis: $<HTMLSelectElement>('x-axis'),
    gradeWindow: $<HTMLInputElement>('grade-window'),
    exportGpx: $<HTMLButtonElement>('export-gpx'),
    exportGeoJson: $<HTMLButtonElement>('export-geojson'),
    exportCsv: $<HTMLButtonElement>('export-csv'),
    step: $<HTMLButtonElement>('step'),
    toEnd: $<HTMLButtonElement>('to-end'),
    reset: $<HTMLButtonElement>('reset'),
    keep: $<HTMLButtonElement>('keep'),
    share: $<HTMLButtonElement>('share'),
    defaults: $<HTMLButtonElement>('defaults'),
    inputError: $<HTMLParagraphElement>('input-error'),
    stateNotes: $<HTMLParagraphElement>('state-notes'),
    reloadNotes: $<HTMLParagraphElement>('reload-notes'),
    routeInfo: $<HTMLParagraphElement>('route-info'),
    map: $<HTMLDivElement>('map'),
    mapNote: $<HTMLParagraphElement>('map-note'),
    plotLive: $<HTMLDivElement>('plot-live'),
    plotElevation: $<HTMLDivElement>('plot-elevation'),
    profileEdit: $<HTMLInputElement>('profile-edit'),
    summary: $<HTMLTableElement>('summary'),
    compare: $<HTMLTableElement>('compare'),
    bikeSection: $<HTMLDivElement>('bike-section'),
    routeFeatures: $<HTMLDivElement>('route-features'),
  };
}

export type RideControls = ReturnType<typeof findControls>;

export function writeControls(controls: RideControls, s: DashboardState): void {
  controls.units.value = s.units;
  controls.route.value = s.routeId;
  controls.warp.value = String(s.warp);
  controls.xAxis.value = s.xAxis;
  controls.gradeWindow.value = String(s.grade_window_m);
}

/** A number field's value, or a message naming the field when it is not a number in range. */
export function readNumber(input: HTMLInputElement, label: string): number | string {
  const v = input.valueAsNumber;
  const lo = Number(input.min), hi = Number(input.max);
  if (!Number.isFinite(v)) return `${label}: "${input.value}" is not a number`;
  if (v < lo || v > hi) return `${label}: ${v} is outside ${lo} to ${hi}`;
  return v;
}
