/**
 * What a setting's field holds, checked against the settings table: a value in SI,
 * or a message that names the field, says what was wrong and gives the range in the
 * units the field shows.
 */
import type { SettingRow } from './catalog.ts';
import { parseDecimal } from './decimalText.ts';
import { shown, type FieldUnit } from './settingUnits.ts';

export type FieldResult = { ok: true; value: number } | { ok: false; message: string };

export function fieldLabel(row: SettingRow): string {
  if (/^\d+ = /.test(row.description)) {
    const words = row.name.replace(/_(mps2|mps|kg|m|s|v|a|w|c|nm|deg|rpm|pct)$/, '').replace(/_/g, ' ');
    return words[0].toUpperCase() + words.slice(1);
  }
  const first = row.description.split(/ \(|; | — /)[0];
  // One word is a parenthesis cut short ("Motor (phase) current limit"): keep the words after it.
  const whole = /^\S+ \([^()]*\) [^(;—]+/.exec(row.description);
  // A measured value after the name ("Jf = (0.1014+0.1010)/2") is the default's source, not the name.
  return (!first.includes(' ') && whole ? whole[0] : first).replace(/\s*=\s*$/, '').trim();
}

export function rangeText(row: SettingRow, unit: FieldUnit): string {
  const lo = shown(unit.toView(row.min)), hi = shown(unit.toView(row.max));
  return `${lo} to ${hi}${unit.label ? ` ${unit.label}` : ''}`;
}

/** text is what the user typed; locale decides the decimal mark it may use (the browser's language). */
export function parseField(row: SettingRow, unit: FieldUnit, text: string, locale?: string): FieldResult {
  const name = `${fieldLabel(row)} (${row.name})`;
  const t = text.trim();
  const parsed = parseDecimal(t, locale);
  if (!parsed.ok) {
    if (parsed.reason === 'empty') return { ok: false, message: `${name}: empty; give a value from ${rangeText(row, unit)}` };
    return { ok: false, message: `${name}: ${parsed.reason}; the ride keeps the old value` };
  }
  const si = unit.fromView(parsed.value);
  if (si >= row.min && si <= row.max) return { ok: true, value: si };
  // Outside: only a range end typed back as the range text shows it (a rounded mph, °F or lb figure)
  // is that end; anything else, however close on a wide range, is a bad value and is refused.
  const end = si < row.min ? row.min : row.max;
  if (parsed.value === Number(shown(unit.toView(end)))) return { ok: true, value: end };
  return { ok: false, message: `${name}: ${t} is outside ${rangeText(row, unit)}; the ride keeps the old value` };
}

/** "0 = battery (…), 1 = regeneration (…)" → [[0, 'battery (…)'], …] */
export function enumChoices(row: SettingRow): [number, string][] {
  return row.description.split(/,\s*(?=\d+ = )/).map((part) => {
    const m = /^(\d+) = (.*)$/.exec(part.trim());
    return m ? ([Number(m[1]), m[2]] as [number, string]) : ([NaN, part] as [number, string]);
  }).filter(([v]) => Number.isFinite(v));
}
