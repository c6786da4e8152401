/**
 * Rules between settings that the settings table's per-field ranges cannot state: values each in range whose
 * combination means nothing physically, refused before a ride starts (by the page at the field, by the CLI
 * naming the option) instead of ending the ride at once or dividing by nearly nothing.
 *
 * Each rule names the field to fix and says why, in SI (views convert the numbers they show). Rules the plant
 * itself enforces (the cadence band's order, the boost converter's input window) stay there, stated once.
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

/** The smallest rider the models mean: below it the "rider" is a rounding error, not a person (or a missing one). */
export const MIN_RIDER_MASS_KG = 1;

export function checkSettingRules(model: ModelDescription, settings: Settings): SettingViolation[] {
  const v = (name: string) => (settings as Record<string, number | undefined>)[name] ?? defaults[name];
  const out: SettingViolation[] = [];
  const reads = (name: string) => modelReads(model, name);

  if (reads('rider_mass_kg') && v('rider_mass_kg') < MIN_RIDER_MASS_KG) {
    out.push({
      field: 'rider_mass_kg',
      message: `a rider of ${v('rider_mass_kg')} kg: the road model's rider pedals, brakes and balances the bike, so give a mass of at least ${MIN_RIDER_MASS_KG} kg (the road tests' riders: about 70–80 kg)`,
    });
  }
  if (reads('rider_weight_n') && v('rider_weight_n') < MIN_RIDER_MASS_KG * v('gravity_mps2')) {
    out.push({
      field: 'rider_weight_n',
      message: `a rider weighing ${v('rider_weight_n')} N: give at least ${MIN_RIDER_MASS_KG * v('gravity_mps2')} N (${MIN_RIDER_MASS_KG} kg); the thesis's riders are 700 N and 800 N`,
    });
  }
  if (reads('start_voltage_v')) {
    const start = v('start_voltage_v');
    if (v('stop_below_on') === 1 && start <= v('stop_below_v')) {
      out.push({
        field: 'start_voltage_v',
        message: `the start voltage ${start} V is at or below the stop voltage ${v('stop_below_v')} V, so the ride would end before it began: raise the start voltage, or lower the stop voltage (stop_below_v) or turn its rule off (stop_below_on)`,
      });
    }
    if (v('stop_above_on') === 1 && start >= v('stop_above_v')) {
      out.push({
        field: 'start_voltage_v',
        message: `the start voltage ${start} V is at or above the charging runs' stop voltage ${v('stop_above_v')} V, so the ride would end before it began: lower the start voltage, or raise that stop voltage (stop_above_v)`,
      });
    }
  }
  if (reads('start_soc') && v('start_soc') <= 0) {
    out.push({ field: 'start_soc', message: 'a start at 0 % charge: the battery is empty before the ride begins; give a state of charge above 0' });
  }
  return out;
}
