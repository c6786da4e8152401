/**
 * The ride summary and the compare table. Each run records what it used (model,
 * preset, route, every setting, the changes made mid-ride) beside what it did
 * (distance, time, energy, and for the road model charge, motor heat, stops and
 * walks), and what ended it or, for a ride not ended, what the bike is doing (held, standing
 * or stalled at rest: atRest.ts), so two runs can be told apart from the table alone. A number outside the
 * plausibility bounds (sim/plausibility.ts, docs/plausibility.md) carries a ⚠ and its reason; a number
 * that is right but reads as a fault (sim/rideNotes.ts) carries a note in brackets, without a ⚠.
 */
import { OUTPUTS } from '../sim/plantLayout.generated.ts';
import { DRIVE_MODES } from '../sim/plant.ts';
import { flagOfField, plausibilityFlags, type PlausibilityFlag } from '../sim/plausibility.ts';
import { noteOfField, rideNotes } from '../sim/rideNotes.ts';
import type { RunSummary } from '../sim/run.ts';
import { settingLabel, valueText } from './settingText.ts';
import { atRest, type AtRest } from './atRest.ts';
import { riderStateText } from './bike/riderState.ts';
import { UNITS, type Units, type UnitSystem } from './unitSystem.ts';

export interface RunRecord {
  summary: RunSummary;
  /** Every output after the last row (OUTPUTS order). */
  outputs: Float64Array;
  model: string;
  /** The preset's label, "(modified)" when values were changed; absent for the thesis variants. */
  preset?: string;
  route: string;
  /** Every setting the plant was loaded with, by name (the values the ride started with, and mid-ride changes it took). */
  settings: Record<string, number>;
  /**
   * Reset-time settings (start charge, start speed …: src/ui/bike/resetSettings.ts) changed after the
   * ride started: the value the next reset takes. The ride did not use them; `settings` has what it did.
   */
  pending?: Record<string, number>;
  /** Mid-ride changes, in order ("3.2 min: Drive mode: battery → regeneration"). */
  changes: string[];
  road: boolean;
  /** The board was in the loop (its open relays make the bike stand, not stall: atRest.ts). */
  board?: boolean;
}

interface Line {
  label: string;
  value: (r: RunRecord, u: Units) => number | undefined;
  unit: (u: Units) => string;
  digits: number;
  /** Road model only. */
  road?: boolean;
  /** The summary field whose plausibility flag (sim/plausibility.ts) is shown beside the number. */
  field?: string;
  /** The summary field whose note (sim/rideNotes.ts) is shown beside the number. */
  note?: string;
}

const out = (r: RunRecord, name: (typeof OUTPUTS)[number]) => r.outputs[OUTPUTS.indexOf(name)];
const netWh = (s: RunSummary) => s.energy_wh.battery_out - s.energy_wh.battery_in;
/** Below this a ride is too short for an energy per distance to mean anything. */
const MIN_DISTANCE_FOR_RATE_M = 100;

export const SUMMARY_LINES: Line[] = [
  { label: 'distance', value: (r, u) => u.distance(r.summary.distance_m), unit: (u) => u.distanceLabel, digits: 2, field: 'distance_m' },
  { label: 'time', value: (r) => r.summary.duration_min, unit: () => 'min', digits: 1, field: 'duration_s' },
  { label: 'energy out of the battery', value: (r) => r.summary.energy_wh.battery_out, unit: () => 'Wh', digits: 1 },
  { label: 'energy back into the battery', value: (r) => r.summary.energy_wh.battery_in, unit: () => 'Wh', digits: 1 },
  { label: 'pedal work', value: (r) => r.summary.energy_wh.pedal_work, unit: () => 'Wh', digits: 1 },
  {
    label: 'net battery energy per distance',
    value: (r, u) => (r.summary.distance_m >= MIN_DISTANCE_FOR_RATE_M ? netWh(r.summary) / u.distance(r.summary.distance_m) : undefined),
    unit: (u) => `Wh/${u.distanceLabel}`,
    digits: 2,
  },
  { label: 'mean current', value: (r) => r.summary.mean_current_a, unit: () => 'A', digits: 3 },
  { label: 'final voltage', value: (r) => r.summary.final_voltage_v, unit: () => 'V', digits: 2, field: 'final_voltage_v' },
  { label: 'max speed', value: (r, u) => u.speed(r.summary.max_speed_mps), unit: (u) => u.speedLabel, digits: 2, field: 'max_speed_mps', note: 'max_speed_mps' },
  { label: 'max cadence', value: (r) => r.summary.max_pedal_rpm, unit: () => 'rpm', digits: 0, field: 'max_pedal_rpm' },
  { label: 'state of charge at the end', value: (r) => out(r, 'soc') * 100, unit: () => '%', digits: 1, road: true },
  {
    label: 'hottest motor winding',
    value: (r) => out(r, 'max_motor_temp_c'),
    unit: () => '°C',
    digits: 1,
    road: true,
    field: 'road.max_motor_temp_c',
  },
  { label: 'stop signs stopped at', value: (r) => out(r, 'stops_made'), unit: () => '', digits: 0, road: true },
  { label: 'walks', value: (r) => out(r, 'walk_count'), unit: () => '', digits: 0, road: true },
  { label: 'time walking', value: (r) => out(r, 'walk_time_s') / 60, unit: () => 'min', digits: 1, road: true },
  { label: 'air drag loss', value: (r) => out(r, 'drag_loss_j') / 3600, unit: () => 'Wh', digits: 1, road: true, field: 'energy_wh.drag' },
  { label: 'friction brake loss', value: (r) => out(r, 'brake_loss_j') / 3600, unit: () => 'Wh', digits: 1, road: true, field: 'energy_wh.brakes' },
  { label: 'regenerated into the battery', value: (r) => out(r, 'regen_energy_j') / 3600, unit: () => 'Wh', digits: 1, road: true, note: 'energy_wh.regenerated' },
];

/** Each run's flags, worked out once (a record is never changed after it is made). */
const flagsOf = new WeakMap<RunRecord, PlausibilityFlag[]>();
function flagOf(r: RunRecord, l: Pick<Line, 'field'>): string | undefined {
  if (!l.field) return undefined;
  let flags = flagsOf.get(r);
  if (!flags) flagsOf.set(r, (flags = plausibilityFlags(r.summary)));
  return flagOfField(flags, l.field);
}

/** The ride's note on a line's number, or undefined (notes are cheap: worked out when shown). */
const noteOf = (r: RunRecord, l: Line): string | undefined => (l.note ? noteOfField(rideNotes(r.summary), l.note) : undefined);
const noted = (text: string, note: string | undefined) => (note ? `${text} (${note})` : text);

/** Why this run's bike stands, when its plant status is "stalled" (the words the status line and the chart mark use). */
export const recordAtRest = (r: RunRecord): AtRest => atRest({ road: r.road, settings: r.settings, soc: r.road ? out(r, 'soc') : undefined, board: r.board });

/**
 * What ended the ride (its stop reason), or for a ride that has not ended what the bike is doing: a bike at
 * rest is held, standing or stalled (atRest.ts), a ride paused mid-way is riding, walking or stopped at a
 * stop sign, never "stalled" or "running".
 */
export function endedByText(r: RunRecord): string {
  const reason = r.summary.stop_reason;
  if (notStarted(r)) return NOT_STARTED;
  if (reason === 'stalled') {
    const rest = recordAtRest(r);
    return `not ended: ${rest.word} (${rest.why}); a changed input sets it moving`;
  }
  if (reason === 'running') return `not ended: ${r.road ? riderStateText(out(r, 'rider_state')) : 'riding'}`;
  return reason;
}

/** The stop reason, with a ⚠ when the cut-off stopped a pack with charge left (the distance line says why). */
const endedByCell = (r: RunRecord): string | Node =>
  notStarted(r) ? NOT_STARTED : flagged(endedByText(r), flagOf(r, { field: 'distance_m' }) && 'the cut-off, not an empty pack: see distance');

/** The number as shown, and beside it a ⚠ with the reason when it is not physically possible as shown. */
function flagged(text: string, flag: string | undefined): string | Node {
  if (!flag) return text;
  const cell = document.createElement('span');
  cell.className = 'flagged';
  cell.dataset.flag = 'true';
  cell.textContent = `${text} ⚠ ${flag}`;
  return cell;
}

const TOO_SHORT = `— (under ${MIN_DISTANCE_FOR_RATE_M} m)`;

function row(cells: (string | Node)[], header = false): HTMLTableRowElement {
  const tr = document.createElement('tr');
  cells.forEach((c, k) => {
    const cell = document.createElement(header || k === 0 ? 'th' : 'td');
    cell.append(c);
    tr.append(cell);
  });
  return tr;
}

/** A label, then one cell across the value columns (what both runs share). */
function spanning(label: string, content: Node): HTMLTableRowElement {
  const tr = row([label, content]);
  tr.cells[1].colSpan = 3;
  return tr;
}

/** "-0.0" is a rounding artefact, not a sign. */
const fixed = (v: number, digits: number) => (Math.abs(v) < 0.5 * 10 ** -digits ? (0).toFixed(digits) : v.toFixed(digits));
const fmt = (v: number | undefined, digits: number) => (v === undefined ? TOO_SHORT : fixed(v, digits));
const linesFor = (r: RunRecord) => SUMMARY_LINES.filter((l) => !l.road || r.road);
const withUnit = (text: string, unit: string) => (unit ? `${text} ${unit}` : text);

/** The drive mode as the Drive mode field names it ("regeneration", not the plant's "regen"). */
const modeText = (mode: string) => {
  const k = DRIVE_MODES.indexOf(mode as (typeof DRIVE_MODES)[number]);
  return k < 0 ? mode : valueText('drive_mode', k, 'si');
};

/**
 * Before the first step the outputs are the start state, not anything the ride did (a start on a climb too
 * steep to ride reads as one walk at walking speed): no statistics until the ride runs, as the readouts
 * show none (src/ui/readouts.ts). A ride that ends at once has run.
 */
export const notStarted = (r: RunRecord): boolean => out(r, 'time_s') === 0 && r.summary.stop_reason === 'running';

const NOT_STARTED = 'not started';

/** " (pending: 0.5 at the next reset; not used by this run)" for a reset-time change the ride has not used; else "". */
const pendingNote = (r: RunRecord, name: string, system: UnitSystem) => {
  const v = r.pending?.[name];
  return v === undefined ? '' : ` (pending: ${valueText(name, v, system)} at the next reset; not used by this run)`;
};

const systemOf = (u: Units): UnitSystem => (u === UNITS.si ? 'si' : 'imperial');

/** "Rider mass (rider_mass_kg) = 176.37 lb": the field's words, and the plant's name for scripts and the CLI. */
const settingEntry = (name: string, v: number, system: UnitSystem) => `${settingLabel(name)} (${name}) = ${valueText(name, v, system)}`;

/** Settings as one collapsed list, titled `what`. */
function settingsList(entries: string[], what: string, testid: string): HTMLElement {
  const d = document.createElement('details');
  const s = document.createElement('summary');
  s.textContent = `${entries.length} ${what}`;
  const p = document.createElement('p');
  p.className = 'settings-used';
  p.dataset.testid = testid;
  p.textContent = entries.join('; ');
  d.append(s, p);
  return d;
}

/**
 * Both runs' inputs, as the compare table lists them: each setting either run was loaded with, by its
 * field's label and in the page's units, split into those that differ (a row each, both values) and
 * those the two share (one value), so nothing either run used is left out of the table.
 */
export function compareInputs(kept: RunRecord, now: RunRecord, system: UnitSystem): { differing: [label: string, kept: string, now: string][]; same: string[] } {
  const names = [...new Set([...Object.keys(kept.settings), ...Object.keys(now.settings)])];
  const v = (r: RunRecord, name: string) => (r.settings[name] === undefined ? 'not read' : valueText(name, r.settings[name], system) + pendingNote(r, name, system));
  const differing = names.filter((n) => kept.settings[n] !== now.settings[n]).map((n): [string, string, string] => [`${settingLabel(n)} (${n})`, v(kept, n), v(now, n)]);
  // What both started with; a change pending in either is said for that run.
  const same = names.filter((n) => kept.settings[n] === now.settings[n]).map((n) => {
    const notes = ([[kept, 'the kept run'], [now, 'this run']] as const).flatMap(([r, who]) => {
      const p = r.pending?.[n];
      return p === undefined ? [] : [`pending in ${who}: ${valueText(n, p, system)} at the next reset, not used by it`];
    });
    return settingEntry(n, kept.settings[n], system) + (notes.length ? ` (${notes.join('; ')})` : '');
  });
  return { differing, same };
}

export function renderSummary(table: HTMLTableElement, r: RunRecord | undefined, u: Units): void {
  if (!r) {
    table.replaceChildren();
    return;
  }
  const system = systemOf(u);
  const settingsRow = (title: string) =>
    row([title, settingsList(Object.entries(r.settings).map(([n, v]) => settingEntry(n, v, system) + pendingNote(r, n, system)), 'settings', 'settings-used')]);
  const pending = Object.entries(r.pending ?? {});
  const pendingRow = pending.length
    ? [row(['pending until the next reset', pending.map(([n, v]) => `${settingLabel(n)} (${n}) = ${valueText(n, v, system)}`).join('; ')])]
    : [];
  if (notStarted(r)) {
    table.replaceChildren(
      row(['ended by', `${NOT_STARTED}: press Play, Step or To the end`]),
      row(['model / mode', `${r.model} / ${modeText(r.summary.mode)}`]),
      ...(r.preset ? [row(['preset', r.preset])] : []),
      row(['route', r.route]),
      ...pendingRow,
      settingsRow('settings it starts with'),
    );
    return;
  }
  table.replaceChildren(
    row(['ended by', endedByCell(r)]),
    // After a mid-ride change the mode and the settings are the ride's last ones; the changes say what came before.
    row([r.changes.length ? 'model / mode at the end' : 'model / mode', `${r.model} / ${modeText(r.summary.mode)}`]),
    ...(r.preset ? [row(['preset', r.preset])] : []),
    row(['route', r.route]),
    ...linesFor(r).map((l) => {
      const v = l.value(r, u);
      const text = noted(withUnit(fmt(v, l.digits), v === undefined ? '' : l.unit(u)), noteOf(r, l));
      return row([l.label, flagged(text, v === undefined ? undefined : flagOf(r, l))]);
    }),
    row(['changed mid-ride', r.changes.length ? r.changes.join('; ') : 'nothing']),
    ...pendingRow,
    settingsRow(r.changes.length ? 'settings at the end' : 'settings used'),
  );
}

/**
 * b against a: the difference, and a percentage only against a baseline of at least
 * a hundred units of the last digit shown; against a near-zero baseline a percentage
 * says nothing (issue 12's "−5829.7 %").
 */
export function difference(a: number, b: number, digits: number): string {
  // fixed(), not toFixed(): a difference that rounds to zero has no sign ("-0.00 (-0.0 %)").
  const d = fixed(b - a, digits);
  const unitOfLastDigit = 10 ** -digits;
  return Math.abs(a) >= 100 * unitOfLastDigit ? `${d} (${fixed(((b - a) / Math.abs(a)) * 100, 1)} %)` : d;
}

const endedBy = (r: RunRecord) => endedByText(r);

export function renderCompare(table: HTMLTableElement, kept: RunRecord | undefined, now: RunRecord | undefined, u: Units, keptLabel: string, nowLabel: string): void {
  if (!kept || !now) {
    table.replaceChildren(row([kept ? `${keptLabel || 'A run'} is kept: ride to compare.` : 'Keep a run, then ride again to compare.']));
    return;
  }
  const inputs = compareInputs(kept, now, systemOf(u));
  table.replaceChildren(
    row(['', keptLabel, nowLabel, 'difference'], true),
    row(['model', kept.model, now.model, kept.model === now.model ? 'same' : 'differs']),
    row(['preset', kept.preset ?? '—', now.preset ?? '—', kept.preset === now.preset ? 'same' : 'differs']),
    row(['route', kept.route, now.route, kept.route === now.route ? 'same' : 'differs']),
    row(['ended by', endedByCell(kept), endedByCell(now), endedBy(kept) === endedBy(now) ? 'same' : 'differs']),
    row(['changed mid-ride', kept.changes.join('; ') || 'nothing', now.changes.join('; ') || 'nothing', '']),
    ...inputs.differing.map(([label, a, b]) => row([label, a, b, 'differs'])),
    ...(inputs.same.length ? [spanning('settings the same in both', settingsList(inputs.same, 'the same in both', 'compare-same'))] : []),
    ...SUMMARY_LINES.filter((l) => !l.road || (kept.road && now.road)).map((l) => {
      const label = l.unit(u) ? `${l.label} (${l.unit(u)})` : l.label;
      if (notStarted(kept) || notStarted(now)) return row([label, notStarted(kept) ? NOT_STARTED : fmt(l.value(kept, u), l.digits), notStarted(now) ? NOT_STARTED : fmt(l.value(now, u), l.digits), '—']);
      const a = l.value(kept, u), b = l.value(now, u);
      if (a === undefined || b === undefined) return row([label, fmt(a, l.digits), fmt(b, l.digits), '—']);
      return row([label, flagged(noted(fixed(a, l.digits), noteOf(kept, l)), flagOf(kept, l)), flagged(noted(fixed(b, l.digits), noteOf(now, l)), flagOf(now, l)), difference(a, b, l.digits)]);
    }),
  );
}
