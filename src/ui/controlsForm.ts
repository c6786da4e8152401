/** The page's fixed controls (route, ride buttons, units); the Bike section builds its own (src/ui/bike). */
import type { DashboardState } from './dashboardState.ts';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

export const controls = {
  units: $<HTMLSelectElement>('units'),
  route: $<HTMLSelectElement>('route'),
  importFile: $<HTMLInputElement>('import'),
  warp: $<HTMLSelectElement>('warp'),
  xAxis: $<HTMLSelectElement>('x-axis'),
  gradeWindow: $<HTMLInputElement>('grade-window'),
  exportGpx: $<HTMLButtonElement>('export-gpx'),
  exportGeoJson: $<HTMLButtonElement>('export-geojson'),
  exportCsv: $<HTMLButtonElement>('export-csv'),
  run: $<HTMLButtonElement>('run'),
  pause: $<HTMLButtonElement>('pause'),
  step: $<HTMLButtonElement>('step'),
  toEnd: $<HTMLButtonElement>('to-end'),
  reset: $<HTMLButtonElement>('reset'),
  keep: $<HTMLButtonElement>('keep'),
  share: $<HTMLButtonElement>('share'),
  defaults: $<HTMLButtonElement>('defaults'),
  status: $<HTMLParagraphElement>('status'),
  inputError: $<HTMLParagraphElement>('input-error'),
  stateNotes: $<HTMLParagraphElement>('state-notes'),
  routeInfo: $<HTMLParagraphElement>('route-info'),
};

export function writeControls(s: DashboardState): void {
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

export function setStatus(text: string, error = false): void {
  controls.status.textContent = text;
  controls.status.classList.toggle('error', error);
}
