/**
 * Rules between settings that the settings table's per-field ranges cannot state: values each in range whose
 * combination means nothing physically, refused before a ride starts (by the page at the field, by the CLI
 * naming the option) instead of ending the ride at once or dividing by nearly nothing.
 *
 * Each rule names the field to fix and says why. Its values are shown by `show`: in the settings table's own
 * (SI) units by default, as the CLI's options take them; the page passes its field units, so a rider typed in
 * lb is refused in lb. Rules the plant itself enforces (the cadence band's order, the boost converter's input
 * window) stay there, stated once.
 */
import { SETTINGS } from './plantLayout.generated.ts';
import { modelReads, type ModelDescription } from './models.ts';
import type { Settings } from './plant.ts';

export interface SettingViolation {
  /** The setting to change (where the message is shown). */
  field: string;
  message: string;
}

const defaults = Object.fromEntries(SETTINGS.map((s) => [s.name, s.default])) as Record<string, number>;
const tableUnit = Object.fromEntries(SETTINGS.map((s) => [s.name, s.unit])) as Record<string, string>;

/** A setting's value (SI) as a rule's message shows it, with its unit. */
export type ShowSetting = (name: string, value_si: number) => string;

/** The settings table's unit, the number as it is. */
export const inTableUnits: ShowSetting = (name, value_si) => {
  const unit = tableUnit[name];
  return unit && unit !== '1' ? `${value_si} ${unit}` : String(value_si);
};

/** The smallest rider the models mean: below it the "rider" is a rounding error, not a person (or a missing one). */
export const MIN_RIDER_MASS_KG = 1;

export function checkSettingRules(model: ModelDescription, settings: Settings, show: ShowSetting = inTableUnits): SettingViolation[] {
  const v = (name: string) => (settings as Record<string, number | undefined>)[name] ?? defaults[name];
  /** A setting's value as the user reads it; `at` another value of the same quantity. */
  const q = (name: string, at = v(name)) => show(name, at);
  const out: SettingViolation[] = [];
  const reads = (name: string) => modelReads(model, name);

  if (reads('rider_mass_kg') && v('rider_mass_kg') < MIN_RIDER_MASS_KG) {
    out.push({
      field: 'rider_mass_kg',
      message: `a rider of ${q('rider_mass_kg')}: the road model's rider pedals, brakes and balances the bike, so give a mass of at least ${q('rider_mass_kg', MIN_RIDER_MASS_KG)} (the road tests' riders: about ${q('rider_mass_kg', 70)} to ${q('rider_mass_kg', 80)})`,
    });
  }
  if (reads('rider_weight_n') && v('rider_weight_n') < MIN_RIDER_MASS_KG * v('gravity_mps2')) {
    out.push({
      field: 'rider_weight_n',
      message: `a rider weighing ${q('rider_weight_n')}: give at least ${q('rider_weight_n', MIN_RIDER_MASS_KG * v('gravity_mps2'))} (${MIN_RIDER_MASS_KG} kg); the thesis's riders are ${q('rider_weight_n', 700)} and ${q('rider_weight_n', 800)}`,
    });
  }
  if (reads('start_voltage_v')) {
    const start = v('start_voltage_v');
    if (v('stop_below_on') === 1 && start <= v('stop_below_v')) {
      out.push({
        field: 'start_voltage_v',
        message: `the start voltage ${q('start_voltage_v')} is at or below the stop voltage ${q('stop_below_v')}, so the ride would end before it began: raise the start voltage, or lower the stop voltage (stop_below_v) or turn its rule off (stop_below_on)`,
      });
    }
    if (v('stop_above_on') === 1 && start >= v('stop_above_v')) {
      out.push({
        field: 'start_voltage_v',
        message: `the start voltage ${q('start_voltage_v')} is at or above the charging runs' stop voltage ${q('stop_above_v')}, so the ride would end before it began: lower the start voltage, or raise that stop voltage (stop_above_v)`,
      });
    }
  }
  if (reads('start_soc') && v('start_soc') <= 0) {
    out.push({ field: 'start_soc', message: 'a start at 0 % charge: the battery is empty before the ride begins; give a state of charge above 0' });
  }
  return out;
}
