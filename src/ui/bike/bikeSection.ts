/**
 * The Bike section: the model (road by default; the thesis variants labelled with
 * what they leave out), the road model's preset, and every setting the model reads,
 * built from the settings table and grouped as the table groups them. The section
 * holds no values of its own: it draws a DashboardState and reports edits.
 */
import type { SettingName } from '../../sim/plant.ts';
import { h } from '../board/dom.ts';
import type { DashboardState } from '../dashboardState.ts';
import type { UnitSystem } from '../unitSystem.ts';
import { baseValue, MODELS, modelById, PRESETS, sourceOf, type ModelId } from './catalog.ts';
import { effectiveValues, PAGE_OWNED, presetEdits } from './rideSettings.ts';
import { settingField, type SettingField } from './settingField.ts';
import { fieldUnit } from './settingUnits.ts';

/** Drawn with the route (wind), not with the bike. */
export const ROUTE_SECTION_SETTINGS = new Set<string>(['headwind_mps', 'wind_speed_mps', 'wind_from_deg']);

/** First, outside the groups: what a rider changes between rides. */
const PRIMARY = ['drive_mode', 'gear_ratio', 'rider_mass_kg', 'rider_weight_n', 'pedal_torque_nm', 'rider_power_w', 'start_voltage_v', 'start_soc'];

const GROUPS: { id: string; title: string; open: boolean }[] = [
  { id: 'vehicle', title: 'Vehicle', open: false },
  { id: 'motor', title: 'Motor', open: false },
  { id: 'controller', title: 'Controller', open: false },
  { id: 'regen_chain', title: 'Regeneration chain (chapter VI)', open: false },
  { id: 'regen_strategy', title: 'Regeneration strategy: when braking may regenerate', open: false },
  { id: 'battery', title: 'Battery', open: false },
  { id: 'rider', title: 'Rider', open: false },
  { id: 'thesis', title: 'Thesis plant (App. A, B.2)', open: false },
  { id: 'run', title: 'Run: start and stop rules', open: false },
  { id: 'integrator', title: 'Integrator', open: false },
];

export interface BikeSectionHandlers {
  model(id: ModelId): void;
  preset(id: string): void;
  setting(name: SettingName, value_si: number): void;
}

export interface BuildFieldOptions {
  state: DashboardState;
  units: UnitSystem;
  name: string;
  onCommit(name: SettingName, value_si: number): void;
  onRefuse?(name: SettingName, text: string, message: string): void;
}

/** One of the present model's settings as a field (also used by the route section for wind). */
export function buildField({ state, units, name, onCommit, onRefuse }: BuildFieldOptions): SettingField | undefined {
  const row = modelById(state.model).settings.find((s) => s.name === name);
  if (!row) return undefined;
  const values = effectiveValues(state);
  return settingField({
    row,
    unit: fieldUnit(row.unit, units, row.max),
    value: values[row.name],
    base: baseValue(state.model, state.preset, row),
    source: sourceOf(state.model, state.preset, row),
    onCommit,
    onRefuse,
  });
}

export class BikeSection {
  private readonly fields = new Map<string, SettingField>();
  private readonly openGroups = new Set(GROUPS.filter((g) => g.open).map((g) => g.id));
  /** Settings another owner sets (the board in the loop), with the reason shown at each field. */
  private owned = new Map<string, string>();
  private ownedValues = new Map<string, number>();
  /**
   * Values refused at their field (by the table's range, or by the plant), with the user's text: a
   * redraw of the section (a route loading, another field's edit) shows them again, never the old
   * value in their place, and Play stays refused until they are fixed.
   */
  private readonly refused = new Map<string, { text: string; message: string }>();
  /** Notes beside fields that are not errors: reset-time changes waiting for the next reset. */
  private notes = new Map<string, string>();
  private unitsDrawn: UnitSystem | undefined;

  constructor(private readonly root: HTMLElement, private readonly on: BikeSectionHandlers) {}

  render(state: DashboardState, units: UnitSystem): void {
    // A route that finishes loading re-renders the section: a field being typed in keeps its text,
    // focus and caret, or the half-typed value would vanish and its change event read the old one.
    const typing = [...this.fields].find(([, f]) => f.input === document.activeElement && f.input instanceof HTMLInputElement);
    const typed = typing && { name: typing[0], input: typing[1].input as HTMLInputElement };
    const carried = typed && { name: typed.name, text: typed.input.value, start: typed.input.selectionStart, end: typed.input.selectionEnd };
    this.fields.clear();
    // Text typed in other units would be read in the new ones: a unit change drops the refused texts.
    if (this.unitsDrawn !== undefined && this.unitsDrawn !== units) this.refused.clear();
    this.unitsDrawn = units;
    const model = modelById(state.model);
    const modelSelect = h('select', { id: 'model', 'data-testid': 'model-select', 'aria-describedby': 'model-caveat' });
    for (const m of MODELS) modelSelect.add(new Option(m.caveat && m.id !== 'road' ? `${m.label} — ${m.caveat}` : m.label, m.id));
    modelSelect.value = state.model;
    modelSelect.addEventListener('change', () => this.on.model(modelSelect.value as ModelId));
    const caveat = h('p', { class: 'hint', id: 'model-caveat', 'data-testid': 'model-caveat' }, model.id === 'road' ? `Simplifies: ${model.caveat}.` : `Leaves out: ${model.caveat}. Not a model of a bike on a real road.`);
    const parts: Node[] = [h('label', { for: 'model' }, 'Model'), modelSelect, caveat];

    if (model.id === 'road') {
      const presetSelect = h('select', { id: 'preset', 'data-testid': 'preset-select' });
      for (const p of PRESETS) presetSelect.add(new Option(p.label, p.id));
      presetSelect.value = state.preset;
      presetSelect.addEventListener('change', () => this.on.preset(presetSelect.value));
      const edited = presetEdits(state);
      const preset = PRESETS.find((p) => p.id === state.preset);
      const note = edited.length
        ? `modified: ${edited.length} value${edited.length === 1 ? '' : 's'} changed (${edited.slice(0, 4).join(', ')}${edited.length > 4 ? ', …' : ''}); choose the preset again to restore it`
        : (preset?.description ?? '');
      parts.push(
        h('label', { for: 'preset' }, 'Preset'),
        presetSelect,
        h('p', { class: 'hint', 'data-testid': 'preset-state', 'data-modified': edited.length > 0 ? 'true' : 'false' }, note),
      );
    }

    const shownNames: string[] = model.settings.map((s) => s.name as string).filter((n) => !PAGE_OWNED.has(n) && !ROUTE_SECTION_SETTINGS.has(n));
    const add = (name: string, into: HTMLElement) => {
      const f = buildField({
        state, units, name,
        onCommit: (n, v) => {
          this.refused.delete(n);
          this.on.setting(n, v);
        },
        onRefuse: (n, text, message) => void this.refused.set(n, { text, message }),
      });
      if (!f) return;
      this.fields.set(name, f);
      into.append(f.el);
    };
    const primary = h('div', { class: 'settings-primary', 'data-testid': 'settings-primary' });
    for (const name of PRIMARY) if (shownNames.includes(name)) add(name, primary);
    parts.push(primary);
    for (const g of GROUPS) {
      const names = model.settings.filter((s) => s.group === g.id && shownNames.includes(s.name) && !PRIMARY.includes(s.name)).map((s) => s.name);
      if (names.length === 0) continue;
      const details = h('details', { class: 'settings-group', 'data-group': g.id, 'data-testid': `group-${g.id}` });
      details.open = this.openGroups.has(g.id);
      details.addEventListener('toggle', () => (details.open ? this.openGroups.add(g.id) : this.openGroups.delete(g.id)));
      details.append(h('summary', {}, `${g.title} (${names.length})`));
      for (const name of names) add(name, details);
      parts.push(details);
    }
    this.root.replaceChildren(...parts);
    const again = carried && this.fields.get(carried.name)?.input;
    if (carried && again instanceof HTMLInputElement) {
      again.value = carried.text;
      again.focus();
      again.setSelectionRange(carried.start, carried.end);
    }
    for (const [n, { text, message }] of this.refused) {
      const f = this.fields.get(n);
      if (!f || this.owned.has(n)) continue;
      f.input.value = text;
      f.showError(message);
    }
    for (const [n, text] of this.notes) this.fields.get(n)?.showNote(text);
    for (const [n, reason] of this.owned) {
      const f = this.fields.get(n);
      f?.setOwner(reason);
      const v = this.ownedValues.get(n);
      if (f && v !== undefined) f.showValue(v);
    }
  }

  /**
   * Hands these settings to another owner (reason shown at each field), or back to the user (an empty map):
   * while the board owns mode and gear, their fields show the board's values and cannot be edited.
   */
  setOwned(owned: ReadonlyMap<string, string>): void {
    for (const n of this.owned.keys()) if (!owned.has(n)) this.fields.get(n)?.setOwner(undefined);
    for (const [n, reason] of owned) if (this.owned.get(n) !== reason) this.fields.get(n)?.setOwner(reason);
    if (owned.size === 0) this.ownedValues.clear();
    this.owned = new Map(owned);
  }

  /** The owner's present value of an owned setting (SI), as the ride reports it. */
  showOwnedValue(name: string, value_si: number): void {
    if (!this.owned.has(name) || this.ownedValues.get(name) === value_si) return;
    this.ownedValues.set(name, value_si);
    this.fields.get(name)?.showValue(value_si);
  }

  /**
   * A value the ride refused (the plant's own check) after the field accepted it: the field shows the
   * user's text with the message, as a value its range refused would.
   */
  refuse(name: string, text: string, message: string): void {
    this.refused.set(name, { text, message });
    const f = this.fields.get(name);
    if (!f) return;
    f.input.value = text;
    f.showError(message);
  }

  /** Forgets every refused text (a whole new state: the defaults, a run opened from elsewhere). */
  clearRefused(): void {
    this.refused.clear();
  }

  /** The notes beside fields (name → text), replacing the last ones. */
  setNotes(notes: ReadonlyMap<string, string>): void {
    for (const n of this.notes.keys()) if (!notes.has(n)) this.fields.get(n)?.showNote('');
    for (const [n, text] of notes) this.fields.get(n)?.showNote(text);
    this.notes = new Map(notes);
  }

  /** The first field (in page order) whose value was refused and still shows its message. */
  firstInvalid(): SettingField | undefined {
    for (const f of this.fields.values()) if (f.input.getAttribute('aria-invalid') === 'true') return f;
    return undefined;
  }

  isOwned(name: string): boolean {
    return this.owned.has(name);
  }

  /** A message at the field (empty clears it); with focus, the field is scrolled to and focused. */
  fieldError(name: string, message: string, focus = false): boolean {
    const f = this.fields.get(name);
    if (!f) return false;
    f.showError(message);
    if (focus && message) {
      const group = f.el.closest('details');
      if (group) group.open = true;
      f.input.focus();
    }
    return true;
  }

  /** Writes a value without rebuilding (a mid-ride change made elsewhere, e.g. the board). */
  field(name: string): SettingField | undefined {
    return this.fields.get(name);
  }
}
