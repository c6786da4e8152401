/**
 * The ride summary (distance, time, energy out of and back into the battery,
 * Wh per distance, final voltage) and the compare table of a kept run against the
 * present one.
 */
import type { RunSummary } from '../sim/run.ts';
import type { Units } from './unitSystem.ts';

interface Line {
  label: string;
  value: (s: RunSummary, u: Units) => number;
  unit: (u: Units) => string;
  digits: number;
}

const netWh = (s: RunSummary) => s.energy_wh.battery_out - s.energy_wh.battery_in;

export const SUMMARY_LINES: Line[] = [
  { label: 'distance', value: (s, u) => u.distance(s.distance_m), unit: (u) => u.distanceLabel, digits: 2 },
  { label: 'time', value: (s) => s.duration_min, unit: () => 'min', digits: 1 },
  { label: 'energy out of the battery', value: (s) => s.energy_wh.battery_out, unit: () => 'Wh', digits: 1 },
  { label: 'energy back into the battery', value: (s) => s.energy_wh.battery_in, unit: () => 'Wh', digits: 1 },
  { label: 'pedal work', value: (s) => s.energy_wh.pedal_work, unit: () => 'Wh', digits: 1 },
  {
    label: 'net battery energy per distance',
    value: (s, u) => (u.distance(s.distance_m) > 0 ? netWh(s) / u.distance(s.distance_m) : 0),
    unit: (u) => `Wh/${u.distanceLabel}`,
    digits: 2,
  },
  { label: 'mean current', value: (s) => s.mean_current_a, unit: () => 'A', digits: 3 },
  { label: 'final voltage', value: (s) => s.final_voltage_v, unit: () => 'V', digits: 2 },
  { label: 'max speed', value: (s, u) => u.speed(s.max_speed_mps), unit: (u) => u.speedLabel, digits: 2 },
];

function row(cells: string[], header = false): HTMLTableRowElement {
  const tr = document.createElement('tr');
  cells.forEach((text, k) => {
    const cell = document.createElement(header || k === 0 ? 'th' : 'td');
    cell.textContent = text;
    tr.append(cell);
  });
  return tr;
}

export function renderSummary(table: HTMLTableElement, s: RunSummary | undefined, u: Units): void {
  if (!s) {
    table.replaceChildren();
    return;
  }
  table.replaceChildren(
    row(['ended by', s.stop_reason]),
    row(['model / mode', `${s.model} / ${s.mode}`]),
    ...SUMMARY_LINES.map((l) => row([l.label, `${l.value(s, u).toFixed(l.digits)} ${l.unit(u)}`])),
  );
}

export function renderCompare(table: HTMLTableElement, kept: RunSummary | undefined, now: RunSummary | undefined, u: Units, keptLabel: string, nowLabel: string): void {
  if (!kept || !now) {
    table.replaceChildren(row(['Keep a run, then ride again to compare.']));
    return;
  }
  table.replaceChildren(
    row(['', keptLabel, nowLabel, 'difference'], true),
    ...SUMMARY_LINES.map((l) => {
      const a = l.value(kept, u), b = l.value(now, u);
      const rel = a !== 0 ? ` (${(((b - a) / Math.abs(a)) * 100).toFixed(1)} %)` : '';
      return row([`${l.label} (${l.unit(u)})`, a.toFixed(l.digits), b.toFixed(l.digits), `${(b - a).toFixed(l.digits)}${rel}`]);
    }),
  );
}
