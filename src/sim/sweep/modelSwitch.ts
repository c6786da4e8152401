/**
 * A sweep's parameter rows when the sweep's model changes. The thesis variants and the road model
 * read different settings (docs/parameters.md); a row the new model does not read is switched to
 * that model's equivalent where there is an obvious one, its values converted, or else flagged so
 * that nothing runs until the user picks another setting.
 *
 * Equivalents (same physical quantity, so the sweep means the same thing):
 *   rider_weight_n (N)        → rider_mass_kg (kg) = N / g on the road model; the thesis variants take
 *                               rider_mass_kg as it is (the sweep turns it into m·g, settingValue.ts)
 *   rolling_coeff ↔ crr       the rolling resistance coefficient, dimensionless
 *   alpha_nm_per_a ↔ motor_ke_vs_per_rad  the motor's torque constant (N·m/A = V·s/rad in SI)
 *   start_voltage_v → start_rest_voltage_v  the sweep's own start voltage, read by every model
 * Anything else (pedal_torque_nm, re_ohm, cb_f on the road model; most road settings on the thesis
 * variants) has no single counterpart and is flagged.
 */
import { modelReads, type ModelDescription } from '../models.ts';
import { settingInfo } from '../plant.ts';
import { SPECIAL_AXES } from './types.ts';

const GRAVITY_MPS2 = settingInfo('gravity_mps2').default;

/** Whether a sweep on this model can take this input by name. */
export function modelTakesInput(model: ModelDescription, name: string): boolean {
  if ((SPECIAL_AXES as readonly string[]).includes(name)) return true;
  if (name === 'rider_mass_kg' && model.id !== 'road') return true;
  return name !== 'model_variant' && modelReads(model, name);
}

interface Equivalent {
  to: string;
  /** The factor from the old units to the new (the pairs are proportional). */
  factor: number;
  how: string;
}

function equivalent(model: ModelDescription, name: string): Equivalent | undefined {
  const road = model.id === 'road';
  if (road && name === 'rider_weight_n') return { to: 'rider_mass_kg', factor: 1 / GRAVITY_MPS2, how: `divided by g = ${GRAVITY_MPS2} m/s²` };
  if (road && name === 'rolling_coeff') return { to: 'crr', factor: 1, how: 'unchanged' };
  if (!road && name === 'crr') return { to: 'rolling_coeff', factor: 1, how: 'unchanged' };
  if (road && name === 'alpha_nm_per_a') return { to: 'motor_ke_vs_per_rad', factor: 1, how: 'unchanged (N·m/A = V·s/rad)' };
  if (!road && name === 'motor_ke_vs_per_rad') return { to: 'alpha_nm_per_a', factor: 1, how: 'unchanged (V·s/rad = N·m/A)' };
  if (name === 'start_voltage_v') return { to: 'start_rest_voltage_v', factor: 1, how: 'unchanged' };
  return undefined;
}

const NUMBER = /[-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?/gi;

/** Every number of a typed value list, range or lo:hi scaled by `factor`, to 6 significant digits (the rest as typed). */
export function scaleValuesText(text: string, factor: number): string {
  if (factor === 1) return text;
  return text.replace(NUMBER, (n) => String(Number((Number(n) * factor).toPrecision(6))));
}

export type RowSwitch =
  | { kind: 'kept'; name: string; values: string }
  | { kind: 'switched'; name: string; values: string; note: string }
  | { kind: 'unread'; name: string; values: string; problem: string };

/** A parameter row (its setting and its values as typed) for the sweep's new model. */
export function rowForModel(model: ModelDescription, name: string, values: string): RowSwitch {
  if (modelTakesInput(model, name)) return { kind: 'kept', name, values };
  const eq = equivalent(model, name);
  if (eq && modelTakesInput(model, eq.to)) {
    return { kind: 'switched', name: eq.to, values: scaleValuesText(values, eq.factor), note: `${name} is not read by the ${model.id} model: switched to ${eq.to}, the values ${eq.how}` };
  }
  return { kind: 'unread', name, values, problem: `${name} is not read by the ${model.id} model: choose one of its settings` };
}
