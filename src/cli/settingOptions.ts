/**
 * The command-line names of the plant's settings (native/plant.h's table, through
 * plantLayout.generated.ts): a setting's name with dashes (--cda-m2 for cda_m2), but for the few
 * whose option predates the table. The sim CLI takes them as options; the sweep CLI takes them as
 * --param and --set names, so a sweep point is spelled as the single run that reproduces it.
 */
import type { SettingName } from '../sim/plant.ts';
import { SETTINGS } from '../sim/plantLayout.generated.ts';

/** Settings whose CLI option predates the table, under another name or with more to it. */
export const HAND_WRITTEN_OPTIONS: Partial<Record<SettingName, string>> = {
  gear_ratio: 'gear',
  drive_mode: 'mode',
  model_variant: 'model',
  rider_mass_kg: 'rider-mass-kg',
};

export const optionOf = (name: SettingName): string => HAND_WRITTEN_OPTIONS[name] ?? name.replace(/_/g, '-');

/** Every setting by its option, in table order. */
export const settingOfOption: ReadonlyMap<string, SettingName> = new Map(SETTINGS.map((s) => [optionOf(s.name), s.name]));

/** The setting an option or a setting name stands for; undefined for neither. */
export const settingNamed = (text: string): SettingName | undefined =>
  settingOfOption.get(text) ?? (SETTINGS.some((s) => s.name === text) ? (text as SettingName) : undefined);
