/**
 * What a setting's field holds, checked against the settings table: a value in SI,
 * or a message that names the field, says what was wrong and gives the range in the
 * units the field shows.
 */
import type { SettingRow } from './catalog.ts';
import { parseDecimal } from '../decimalText.ts';
import { shown, shownRangeEnd, type FieldUnit } from './settingUnits.ts';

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

/** The range ends as the range text shows them: 4 significant digits after a conversion (shownRangeEnd), 6 if those would read alike. */
function rangeEnds(row: SettingRow, unit: FieldUnit): [string, string] {
  const lo = shownRangeEnd(unit.toView(row.min)), hi = shownRangeEnd(unit.toView(row.max));
  // Both ends must read apart, or typing the figure could not say which end it is.
  return lo === hi && row.min !== row.max ? [shown(unit.toView(row.min)), shown(unit.toView(row.max))] : [lo, hi];
}

export function rangeText(row: SettingRow, unit: FieldUnit): string {
  const [lo, hi] = rangeEnds(row, unit);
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
  // A range end typed as the page shows it is exactly that end, on whichever side of the true end
  // its rounding fell: the range text's figure (shownRangeEnd, "67.11 mph" for 30 m/s) or the field's
  // own while it holds the end (shown, "67.1081"). Anything else outside, however close, is refused.
  const hint = rangeEnds(row, unit);
  for (const [k, end] of [row.min, row.max].entries()) {
    if (parsed.value === Number(hint[k]) || parsed.value === Number(shown(unit.toView(end)))) return { ok: true, value: end };
  }
  const si = unit.fromView(parsed.value);
  if (si >= row.min && si <= row.max) return { ok: true, value: si };
  return { ok: false, message: `${name}: ${t} is outside ${rangeText(row, unit)}; the ride keeps the old value` };
}

/** "0 = battery (…), 1 = regeneration (…)" → [[0, 'battery (…)'], …] */
export function enumChoices(row: SettingRow): [number, string][] {
  return row.description.split(/,\s*(?=\d+ = )/).map((part) => {
    const m = /^(\d+) = (.*)$/.exec(part.trim());
    return m ? ([Number(m[1]), m[2]] as [number, string]) : ([NaN, part] as [number, string]);
  }).filter(([v]) => Number.isFinite(v));
}
