/**
 * A setting as the page names it to a person: its field's label, and a value (SI) as the field shows
 * it, a choice by its name and a number in the page's unit. The summary, the compare table and the
 * refusals speak this way, not in the plant's names ("drive_mode 1").
 */
import { SETTINGS } from '../sim/plantLayout.generated.ts';
import { enumChoices, fieldLabel } from './bike/fieldValue.ts';
import { fieldUnit, shown } from './bike/settingUnits.ts';
import type { UnitSystem } from './unitSystem.ts';

/** A choice's name without its explanation: "regeneration (i free; …)" → "regeneration". */
const choiceName = (text: string) => text.split(' (')[0].trim();

/** A setting's value as its field shows it: a choice by its name, a number in the page's unit. */
export function valueText(name: string, v: number | string, system: UnitSystem): string {
  const row = SETTINGS.find((s) => s.name === name);
  if (typeof v === 'string' || !row) return typeof v === 'number' ? shown(v) : v;
  if (row.unit === 'enum') {
    const choice = enumChoices(row).find(([k]) => k === v);
    return choice ? choiceName(choice[1]) : shown(v);
  }
  if (row.unit === 'bool') return v ? 'on' : 'off';
  const u = fieldUnit(row.unit, system, row.max);
  return `${shown(u.toView(v))}${u.label ? ` ${u.label}` : ''}`;
}

/** The field's label ("Rider mass"); a name the table does not know stays as it is. */
export function settingLabel(name: string): string {
  const row = SETTINGS.find((s) => s.name === name);
  return row ? fieldLabel(row) : name === 'preset' ? 'Preset' : name;
}
