/**
 * A change made mid-ride as the summary lists it and the chart marks it: the field's label, and
 * its values as the field shows them (a choice by its name, a number in the page's unit), so
 * "drive_mode 0 → 1" reads "Drive mode: battery → regeneration".
 */
import { SETTINGS } from '../../sim/plantLayout.generated.ts';
import type { RideMark } from '../../sim/run.ts';
import { enumChoices, fieldLabel } from '../bike/fieldValue.ts';
import { fieldUnit, shown } from '../bike/settingUnits.ts';
import type { UnitSystem } from '../unitSystem.ts';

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

export function changeLabel(name: string): string {
  const row = SETTINGS.find((s) => s.name === name);
  return row ? fieldLabel(row) : name === 'preset' ? 'Preset' : name;
}

/** "1.2 min: Drive mode: battery → regeneration", and the chart's shorter "Drive mode → regeneration". */
export function changeText(m: Pick<RideMark, 'time_s' | 'name' | 'from' | 'to'>, system: UnitSystem): { entry: string; mark: string } {
  const label = changeLabel(m.name);
  const to = valueText(m.name, m.to, system);
  return {
    entry: `${(m.time_s / 60).toFixed(1)} min: ${label}: ${valueText(m.name, m.from, system)} → ${to}`,
    mark: `${label} → ${to}`,
  };
}
