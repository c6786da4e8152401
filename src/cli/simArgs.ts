/**
 * The sim CLI's options, turned into a model, a preset, plant settings and run options.
 * Every setting of native/plant.h is an option, generated from the table (--cda-m2 for
 * cda_m2), checked against its range and against the model that reads it. Pure: no I/O,
 * so the tests can check every refusal message directly.
 */
import { parseNumber, parsePositive, parseStrictArgs, refuseBoth, UsageError } from './cliArgs.ts';
import { HAND_WRITTEN_OPTIONS, optionOf, settingOfOption } from './settingOptions.ts';
import { DEFAULT_MODEL_ID, isModelId, MODEL_IDS, MODELS, modelReads, type ModelDescription, type ModelId } from '../sim/models.ts';
import { DRIVE_MODES, settingInfo, type SettingName, type Settings } from '../sim/plant.ts';
import { SETTINGS } from '../sim/plantLayout.generated.ts';
import { isPresetId, PRESET_IDS } from '../sim/presets.ts';
import type { Integrator } from '../sim/run.ts';
import { MIN_RIDER_MASS_KG } from '../sim/settingRules.ts';

/** Choices by name as well as by number. */
const ENUM_NAMES: Partial<Record<SettingName, readonly string[]>> = {
  drive_mode: DRIVE_MODES,
  battery_chemistry: ['vrla', 'nmc', 'lifepo4'],
};
/** Counts the plant takes as whole numbers only (native/plant.c). */
const WHOLE_COUNTS = new Set<string>(['battery_series_cells', 'battery_parallel_strings', 'pas_level']);
const GROUP_TITLES: Record<string, string> = {
  run: 'Run',
  vehicle: 'Vehicle and environment',
  motor: 'Motor',
  controller: 'Controller',
  regen_chain: "The prototype's passive regeneration chain",
  battery: 'Battery',
  rider: 'Rider',
  integrator: 'Integrator',
  thesis: 'Thesis model only',
};

const modelsReading = (name: SettingName): string =>
  MODEL_IDS.filter((id) => modelReads(MODELS[id], name)).join(', ');

function settingHelp(): string {
  const groups = new Map<string, string[]>();
  for (const s of SETTINGS) {
    if (HAND_WRITTEN_OPTIONS[s.name]) continue;
    const names = ENUM_NAMES[s.name];
    const range = s.unit === 'bool' ? '0|1' : names ? `${names.join('|')} or ${s.min}–${s.max}` : `${s.min}–${s.max} ${s.unit === '1' ? '' : s.unit}`.trim();
    const line = `  --${optionOf(s.name).padEnd(28)} ${range}; default ${s.default} [${modelsReading(s.name)}]\n      ${s.description}`;
    const list = groups.get(s.group) ?? [];
    list.push(line);
    groups.set(s.group, list);
  }
  return [...groups].map(([g, lines]) => `${GROUP_TITLES[g] ?? g}:\n${lines.join('\n')}`).join('\n\n');
}

export const USAGE = `usage: npm run --silent sim -- --scenario ID [options]
       npm run --silent sim -- sweep --param NAME=VALUES ... [options]   (sweep --help; docs/sweeps.md)
       npm run --silent sim -- --route FILE [--model road] [--preset NAME] [options]
       npm run --silent sim -- --list [--json]

  --scenario ID            a thesis scenario from --list (its model is thesis unless --model says otherwise)
  --route FILE             the road: route JSON (ebike-route/1), GPX, GeoJSON or KML; the ride stops at its end.
                           Without --scenario the model is road with the prototype preset.
  --grade-csv FILE         road from CSV: distance_m,angle_rad or distance_m,grade_pct
  --stops-mi M,M,...       stop signs at these distances (mi); road model
  --model ${MODEL_IDS.join('|')}   thesis: as printed (weight in N inside bt); corrected: mass in kg;
                           road: drag, rider, motor, controller, battery (default with --route alone)
  --preset ${PRESET_IDS.join('|')}
                           the road model's bike (default prototype; --list shows them)
  --strategy S             regeneration strategy: off, always, stops, above-speed[:MPH], descent[:PCT],
                           speed-limit[:MPH[/MPH]], keypad:MI/MI/..., rule:FILE (docs/strategies.md)
  --json                   print one JSON object (the summary) instead of a table
  --csv FILE               write the time series (the model's columns) to FILE
  --csv-interval-s S       seconds between CSV rows (default 10)
  --rider-weight-n N       rider weight in newtons (the thesis's 700 N / 800 N) [thesis, corrected]
  --rider-mass-kg KG       rider mass; thesis: weight = KG × gravity; road: rider_mass_kg
  --gear G                 CVT ratio, 1.2 to 4.6
  --mode battery|regen|manual|open   open: relays open, no current
  --start-voltage-v V      thesis: the capacitor's voltage at reset; road: a rest voltage, turned into
                           start_soc on the pack's open-circuit curve
  --stop-below-v V         end the run below V (turns the lower limit on)
  --stop-above-v V         end the run above V (turns the upper limit on)
  --integrator fixed|adaptive   (default adaptive)
  --dt-s S                 fixed step length (default 0.05)

Every setting (docs/parameters.md), by its name with dashes; [the models that read it]:

${settingHelp()}
`;

export interface SimArgs {
  list: boolean;
  json: boolean;
  scenario?: string;
  model: ModelId;
  preset?: string;
  csv?: string;
  csvInterval_s: number;
  integrator: Integrator;
  dt_s: number;
  routeFile?: string;
  gradeCsvFile?: string;
  stops_mi?: number[];
  /** Road model: a rest voltage to start from, turned into start_soc on the pack's open-circuit curve. */
  startRestVoltage_v?: number;
  /** A regeneration strategy's text (src/sim/strategies), checked when the ride is built. */
  strategy?: string;
  /** Applied over the scenario's (or preset's) settings, in this order. */
  overrides: Settings;
}

type OptionSpec = { type: 'string' } | { type: 'boolean' };
const OPTIONS: Record<string, OptionSpec> = {
  list: { type: 'boolean' },
  json: { type: 'boolean' },
  help: { type: 'boolean' },
  scenario: { type: 'string' },
  preset: { type: 'string' },
  csv: { type: 'string' },
  'csv-interval-s': { type: 'string' },
  'rider-mass-kg': { type: 'string' },
  gear: { type: 'string' },
  mode: { type: 'string' },
  model: { type: 'string' },
  integrator: { type: 'string' },
  'dt-s': { type: 'string' },
  route: { type: 'string' },
  'grade-csv': { type: 'string' },
  'stops-mi': { type: 'string' },
  strategy: { type: 'string' },
  ...Object.fromEntries(SETTINGS.map((s) => [optionOf(s.name), { type: 'string' } as const])),
};

/** A value for a plant setting, checked against the range compiled into the plant. */
function setting(option: string, name: SettingName, value: number): number {
  const info = settingInfo(name);
  if (value < info.min || value > info.max) {
    const unit = info.unit === '1' || info.unit === 'bool' || info.unit === 'enum' ? '' : ` ${info.unit}`;
    throw new UsageError(`--${option}: ${value}${unit} is outside the allowed range ${info.min} to ${info.max}${unit} (${name})`);
  }
  if ((info.unit === 'enum' || info.unit === 'bool' || WHOLE_COUNTS.has(name)) && !Number.isInteger(value)) {
    throw new UsageError(`--${option}: ${value} is not a whole number (${name})`);
  }
  return value;
}

function choice<T extends string>(option: string, text: string, choices: readonly T[]): T {
  if (!(choices as readonly string[]).includes(text)) {
    throw new UsageError(`--${option}: "${text}" is not one of ${choices.join(', ')}`);
  }
  return text as T;
}

/** A setting's option value: a number, or for a choice its name. */
function settingValue(option: string, name: SettingName, text: string): number {
  const names = ENUM_NAMES[name];
  if (names && names.includes(text)) return names.indexOf(text);
  if (names && !/^[-+\d.]/.test(text.trim())) throw new UsageError(`--${option}: "${text}" is not one of ${names.join(', ')}`);
  return setting(option, name, parseNumber(option, text));
}

function needsModel(option: string, name: SettingName, model: ModelDescription): void {
  if (!modelReads(model, name)) {
    throw new UsageError(`--${option}: ${name} is not read by the ${model.id} model (read by: ${modelsReading(name)}); see --model`);
  }
}

export const GRAVITY_MPS2 = settingInfo('gravity_mps2').default;

function parseStops(text: string): number[] {
  const stops = text.split(',').map((t, i) => {
    const x = t.trim() === '' ? NaN : Number(t);
    if (!Number.isFinite(x) || x < 0) throw new UsageError(`--stops-mi: item ${i + 1} ("${t}") is not a distance ≥ 0 in miles`);
    return x;
  });
  return stops;
}

export function parseSimArgs(argv: string[]): SimArgs | 'help' {
  const parsed = parseStrictArgs(argv, OPTIONS);
  const v = parsed.values as Record<string, string | boolean | undefined>;
  if (v.help) return 'help';
  const str = (opt: string) => v[opt] as string | undefined;
  const num = (opt: string) => (str(opt) === undefined ? undefined : parseNumber(opt, str(opt)!));

  const modelText = str('model');
  if (modelText !== undefined && !isModelId(modelText)) choice('model', modelText, MODEL_IDS);
  const model = MODELS[(modelText as ModelId | undefined) ?? (str('scenario') !== undefined ? 'thesis' : DEFAULT_MODEL_ID)];
  const o: Settings = {};

  const preset = str('preset');
  if (preset !== undefined) {
    if (!isPresetId(preset)) choice('preset', preset, PRESET_IDS);
    if (model.id !== 'road') throw new UsageError(`--preset: presets are bikes for the road model, not ${model.id} (add --model road)`);
  }

  refuseBoth(v, 'rider-weight-n', 'rider-mass-kg');
  const mass = num('rider-mass-kg');
  if (mass !== undefined) {
    if (mass < 0) throw new UsageError(`--rider-mass-kg: ${mass} is negative`);
    if (model.id === 'road') o.rider_mass_kg = setting('rider-mass-kg', 'rider_mass_kg', mass);
    else {
      // The thesis variants read a weight; the refusal speaks of the mass the user gave, in kg, and its
      // lower end is the one checkSettingRules holds the weight to (MIN_RIDER_MASS_KG).
      const w = settingInfo('rider_weight_n');
      if (mass < MIN_RIDER_MASS_KG || mass * GRAVITY_MPS2 > w.max) {
        const maxKg = Math.floor((w.max / GRAVITY_MPS2) * 10) / 10;
        throw new UsageError(
          `--rider-mass-kg: ${mass} kg is outside the allowed range ${MIN_RIDER_MASS_KG} to ${maxKg} kg (the ${model.id} model reads the rider's weight, mass × ${GRAVITY_MPS2} m/s², at most ${w.max} N)`,
        );
      }
      o.rider_weight_n = setting('rider-mass-kg', 'rider_weight_n', mass * GRAVITY_MPS2);
    }
  }
  const gear = num('gear');
  if (gear !== undefined) o.gear_ratio = setting('gear', 'gear_ratio', gear);
  if (str('mode') !== undefined) o.drive_mode = DRIVE_MODES.indexOf(choice('mode', str('mode')!, DRIVE_MODES));

  let startRestVoltage_v: number | undefined;
  if (model.id === 'road' && v['start-voltage-v'] !== undefined) {
    refuseBoth(v, 'start-voltage-v', 'start-soc');
    startRestVoltage_v = setting('start-voltage-v', 'start_voltage_v', parseNumber('start-voltage-v', str('start-voltage-v')!));
  }

  // Every other setting, from the table, in table order.
  for (const [option, name] of settingOfOption) {
    if (HAND_WRITTEN_OPTIONS[name] || v[option] === undefined) continue;
    if (name === 'start_voltage_v' && startRestVoltage_v !== undefined) continue;
    needsModel(option, name, model);
    o[name] = settingValue(option, name, v[option] as string);
  }
  // A voltage limit given is a limit wanted.
  if (v['stop-below-v'] !== undefined && v['stop-below-on'] === undefined) o.stop_below_on = 1;
  if (v['stop-above-v'] !== undefined && v['stop-above-on'] === undefined) o.stop_above_on = 1;

  const dt = num('dt-s') ?? 0.05;
  if (!(dt > 0 && dt <= 5)) throw new UsageError(`--dt-s: ${dt} is outside the allowed range (0, 5] seconds`);
  const interval = str('csv-interval-s') === undefined ? 10 : parsePositive('csv-interval-s', str('csv-interval-s')!);
  if (v.route !== undefined && v['grade-csv'] !== undefined) {
    throw new UsageError('--route and --grade-csv: give one road or the other');
  }
  const stops = str('stops-mi') === undefined ? undefined : parseStops(str('stops-mi')!);
  if (stops && model.id !== 'road') throw new UsageError(`--stops-mi: stop signs are for the road model, not ${model.id} (add --model road)`);
  const args: SimArgs = {
    list: (v.list as boolean | undefined) ?? false,
    json: (v.json as boolean | undefined) ?? false,
    scenario: str('scenario'),
    model: model.id,
    ...(model.id === 'road' ? { preset: preset ?? 'prototype' } : {}),
    csv: str('csv'),
    csvInterval_s: interval,
    integrator: str('integrator') === undefined ? 'adaptive' : choice('integrator', str('integrator')!, ['fixed', 'adaptive'] as const),
    dt_s: dt,
    routeFile: str('route'),
    gradeCsvFile: str('grade-csv'),
    ...(stops ? { stops_mi: stops } : {}),
    ...(startRestVoltage_v !== undefined ? { startRestVoltage_v } : {}),
    ...(str('strategy') !== undefined ? { strategy: str('strategy') } : {}),
    overrides: o,
  };
  if (!args.list && args.scenario === undefined && args.routeFile === undefined && args.gradeCsvFile === undefined) {
    throw new UsageError('--scenario ID or --route FILE is required (see --list)');
  }
  return args;
}
