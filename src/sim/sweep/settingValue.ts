/**
 * One swept value of a plant setting, as a point rides it: a number, or for an enum setting
 * (drive_mode, battery_chemistry) one of its names, in the settings table's own units (the name's
 * suffix: rider_weight_n in N, rider_mass_kg in kg), inside the table's [min, max]. rider_mass_kg on
 * the thesis variants becomes rider_weight_n = m·g, as the CLI's --rider-mass-kg does.
 *
 * pointRide applies it to every point; the Explore form applies the same check to every value
 * typed before a sweep may start (sweepValueProblem), so a value no point could ride is refused
 * at its field, not once per point. Rules between settings (settingRules.ts) depend on the whole
 * point and stay with the ride.
 */
import { modelReads, type ModelDescription } from '../models.ts';
import { DRIVE_MODES, settingInfo, type SettingName } from '../plant.ts';
import { isSweepInputName } from './plan.ts';
import type { SweepValue } from './types.ts';

/** A value a point cannot ride with; field is the input's name. */
export class SweepInputError extends Error {
  override name = 'SweepInputError';
  constructor(
    readonly field: string,
    message: string,
  ) {
    super(message);
  }
}

const GRAVITY_MPS2 = settingInfo('gravity_mps2').default;
const ENUM_NAMES: Partial<Record<string, readonly string[]>> = { drive_mode: DRIVE_MODES, battery_chemistry: ['vrla', 'nmc', 'lifepo4'] };

/** A number, or an enum setting's name as its index. */
export function numberOf(name: string, v: SweepValue): number {
  const names = ENUM_NAMES[name];
  if (typeof v === 'string') {
    if (names?.includes(v)) return names.indexOf(v);
    throw new SweepInputError(name, `${name}: "${v}" is not ${names ? `one of ${names.join(', ')}` : 'a number'}`);
  }
  if (!Number.isFinite(v)) throw new SweepInputError(name, `${name}: ${v} is not a finite number`);
  return v;
}

/** The plant setting and value a swept setting sets on this model, or a SweepInputError naming what is wrong. */
export function settingOverride(model: ModelDescription, name: string, v: SweepValue): [SettingName, number] {
  if (!isSweepInputName(name)) throw new SweepInputError(name, `${name}: not a plant setting (docs/parameters.md)`);
  let target = name as SettingName;
  let value = numberOf(name, v);
  if (name === 'rider_mass_kg' && model.id !== 'road') {
    if (value < 0) throw new SweepInputError(name, `rider_mass_kg: ${value} is negative`);
    target = 'rider_weight_n';
    value *= GRAVITY_MPS2;
  } else if (!modelReads(model, name)) {
    throw new SweepInputError(name, `${name}: not read by the ${model.id} model`);
  }
  const info = settingInfo(target);
  if (value < info.min || value > info.max) {
    const range = `${info.min} to ${info.max}${info.unit === '1' ? '' : ` ${info.unit}`}`;
    throw new SweepInputError(
      name,
      target === name ? `${name}: ${value} is outside the allowed range ${range}` : `${name}: ${v} kg weighs ${value} N, outside ${target}'s allowed range ${range}`,
    );
  }
  return [target, value];
}
