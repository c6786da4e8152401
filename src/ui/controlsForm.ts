/** The settings form: reads the dashboard state from the controls and writes it back. */
import type { DashboardState } from './dashboardState.ts';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

export const controls = {
  units: $<HTMLSelectElement>('units'),
  route: $<HTMLSelectElement>('route'),
  importFile: $<HTMLInputElement>('import'),
  mode: $<HTMLSelectElement>('mode'),
  mass: $<HTMLInputElement>('mass'),
  gear: $<HTMLInputElement>('gear'),
  pedal: $<HTMLInputElement>('pedal'),
  voltage: $<HTMLInputElement>('voltage'),
  model: $<HTMLSelectElement>('model'),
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
  routeInfo: $<HTMLParagraphElement>('route-info'),
};

export function writeControls(s: DashboardState): void {
  controls.units.value = s.units;
  controls.route.value = s.routeId;
  controls.mode.value = String(s.drive_mode);
  controls.mass.value = String(s.rider_mass_kg);
  controls.gear.value = String(s.gear_ratio);
  controls.pedal.value = String(s.pedal_torque_nm);
  controls.voltage.value = String(s.start_voltage_v);
  controls.model.value = String(s.model_variant);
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
