/**
 * One setting as a form field, built from its row of the settings table: label with
 * unit, the range as the input's min/max and in a hint, the default and where the
 * value comes from. A value is committed only once it checks out; otherwise the
 * message stays beside the field (aria-invalid) and the ride keeps the old value.
 */
import type { SettingName } from '../../sim/plant.ts';
import { h } from '../board/dom.ts';
import type { SettingRow } from './catalog.ts';
import { enumChoices, fieldLabel, parseField, rangeText } from './fieldValue.ts';
import { shown, type FieldUnit } from './settingUnits.ts';

/** The first dashboard's test ids, kept so scripts and tests that drove it still find these fields. */
const LEGACY_TESTID: Partial<Record<string, string>> = {
  drive_mode: 'mode-select',
  gear_ratio: 'gear-input',
  rider_mass_kg: 'mass-input',
  rider_weight_n: 'mass-input',
  pedal_torque_nm: 'pedal-input',
  start_voltage_v: 'voltage-input',
};

export interface SettingFieldOptions {
  row: SettingRow;
  unit: FieldUnit;
  value: number;
  base: number;
  source: string;
  onCommit(name: SettingName, value_si: number): void;
  /** A value the field refused: its text stays in the field with the message. */
  onRefuse?(name: SettingName, text: string, message: string): void;
}

export interface SettingField {
  el: HTMLElement;
  input: HTMLInputElement | HTMLSelectElement;
  showError(message: string): void;
  /**
   * Another owner (the board in the loop) sets this value: the field shows the owner's value and is
   * read-only with the reason beside it; undefined gives the field back to the user.
   */
  setOwner(reason: string | undefined): void;
  /** Shows a value (SI) the owner set, without committing it. */
  showValue(value_si: number): void;
  /** A note that is not an error (a reset-time change waiting for the next reset); empty hides it. */
  showNote(text: string): void;
}

export function settingField({ row, unit, value, base, source, onCommit, onRefuse }: SettingFieldOptions): SettingField {
  const name = row.name as SettingName;
  const id = `setting-${name}`;
  const testid = LEGACY_TESTID[name] ?? id;
  const label = fieldLabel(row);
  const error = h('p', { class: 'error field-error', id: `${id}-error`, 'data-testid': `error-${name}`, 'aria-live': 'polite' });
  const isChoice = row.unit === 'enum' || row.unit === 'bool';
  let input: HTMLInputElement | HTMLSelectElement;
  let baseText: string;
  if (isChoice) {
    const choices = row.unit === 'bool' ? ([[0, 'off'], [1, 'on']] as [number, string][]) : enumChoices(row);
    const select = h('select', { id, name, 'data-testid': testid, 'data-setting': name, 'aria-describedby': `${id}-hint ${id}-note ${id}-error` });
    for (const [v, text] of choices) select.add(new Option(text, String(v)));
    select.value = String(value);
    input = select;
    baseText = choices.find(([v]) => v === base)?.[1] ?? String(base);
  } else {
    input = h('input', {
      // Text, not number: see decimalText.ts for why the page reads the digits itself.
      id, name, type: 'text', inputmode: 'decimal', autocomplete: 'off', spellcheck: 'false',
      'data-min': shown(unit.toView(row.min)), 'data-max': shown(unit.toView(row.max)),
      value: shown(unit.toView(value)),
      'data-testid': testid, 'data-setting': name, 'data-unit': unit.label,
      'aria-describedby': `${id}-hint ${id}-note ${id}-error`,
    });
    baseText = `${shown(unit.toView(base))}${unit.label ? ` ${unit.label}` : ''}`;
  }
  const range = isChoice ? '' : `${rangeText(row, unit)} · `;
  // An enum's description is its list of choices, which the select already shows.
  const from = row.unit === 'enum' && source === row.description ? '' : ` · ${source}`;
  const hint = h('p', { class: 'hint', id: `${id}-hint`, 'data-testid': `hint-${name}` }, `${range}default ${baseText}${from}`);
  const labelText = `${label}${!isChoice && unit.label ? ` (${unit.label})` : ''}`;
  const el = h('div', { class: 'setting', 'data-setting-field': name },
    h('label', { for: id }, labelText), input, hint, error);

  const showError = (message: string) => {
    error.textContent = message;
    if (message) input.setAttribute('aria-invalid', 'true');
    else input.removeAttribute('aria-invalid');
  };
  const note = h('p', { class: 'hint pending', id: `${id}-note`, 'data-testid': `note-${name}`, 'aria-live': 'polite', hidden: '' });
  el.insertBefore(note, error);
  const showNote = (text: string) => {
    note.textContent = text;
    note.hidden = text === '';
  };
  const owner = h('p', { class: 'hint owner', id: `${id}-owner`, 'data-testid': `owner-${name}`, hidden: '' });
  el.insertBefore(owner, hint);
  const setOwner = (reason: string | undefined) => {
    owner.textContent = reason ?? '';
    owner.hidden = reason === undefined;
    input.disabled = reason !== undefined;
    if (reason !== undefined) {
      input.setAttribute('aria-describedby', `${id}-owner ${id}-hint ${id}-note ${id}-error`);
      el.dataset.owner = 'board';
      showError('');
    } else {
      input.setAttribute('aria-describedby', `${id}-hint ${id}-note ${id}-error`);
      delete el.dataset.owner;
    }
  };
  const showValue = (value_si: number) => {
    if (input instanceof HTMLSelectElement) {
      const v = String(value_si);
      // A state the user may not choose (the board's relays all open) still has to read as what it is.
      if (![...input.options].some((o) => o.value === v)) {
        const text = enumChoices(row).find(([k]) => String(k) === v)?.[1] ?? v;
        input.add(new Option(text, v));
      }
      input.value = v;
    } else input.value = shown(unit.toView(value_si));
  };
  input.addEventListener('change', () => {
    const text = input.value;
    const r = parseField(row, unit, text, navigator.language);
    if (!r.ok) {
      showError(r.message);
      onRefuse?.(name, text, r.message);
      return;
    }
    showError('');
    // A range end typed in rounded other units is the end: the field shows the end the ride gets.
    if (input instanceof HTMLInputElement && (r.value === row.min || r.value === row.max)) input.value = shown(unit.toView(r.value));
    onCommit(name, r.value);
  });
  return { el, input, showError, setOwner, showValue, showNote };
}
