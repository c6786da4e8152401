/**
 * The sim CLI's options, turned into plant settings and run options. Pure: no
 * I/O, so the tests can check every refusal message directly.
 */
import { parseNumber, parseStrictArgs, UsageError } from './cliArgs.ts';
import { DRIVE_MODES, MODEL_VARIANTS, settingInfo, type SettingName, type Settings } from '../sim/plant.ts';
import type { Integrator } from '../sim/run.ts';


export const USAGE = `usage: npm run --silent sim -- --scenario ID [options]
       npm run --silent sim -- --list [--json]

  --scenario ID            a scenario from --list
  --json                   print one JSON object (the summary) instead of a table
  --csv FILE               write the time series to FILE
  --csv-interval-s S       seconds between CSV rows (default 10)
  --rider-weight-n N       rider weight in newtons (the thesis's 700 N / 800 N)
  --rider-mass-kg KG       rider mass in kilograms (weight = KG × gravity)
  --gear G                 CVT ratio, 1.2 to 4.6
  --mode battery|regen|manual|open   open: relays open, no current
  --pedal-torque-nm T      pedal torque
  --start-voltage-v V      battery voltage at the start
  --stop-below-v V         end the run below V (turns the lower limit on)
  --stop-above-v V         end the run above V (turns the upper limit on)
  --max-time-s S           end the run at this time
  --max-distance-m M       end the run at this distance
  --model thesis|corrected bt with the weight in N (thesis) or the mass in kg
  --integrator fixed|adaptive   (default adaptive)
  --dt-s S                 fixed step length (default 0.05)
  --rtol R                 adaptive relative tolerance (default 1e-10)
  --route FILE             road from a route file (ebike-route/1 JSON)
  --grade-csv FILE         road from CSV: distance_m,angle_rad or distance_m,grade_pct
`;

export interface SimArgs {
  list: boolean;
  json: boolean;
  scenario?: string;
  csv?: string;
  csvInterval_s: number;
  integrator: Integrator;
  dt_s: number;
  routeFile?: string;
  gradeCsvFile?: string;
  /** Applied over the scenario's settings, in this order. */
  overrides: Settings;
}

const OPTIONS = {
  list: { type: 'boolean' },
  json: { type: 'boolean' },
  help: { type: 'boolean' },
  scenario: { type: 'string' },
  csv: { type: 'string' },
  'csv-interval-s': { type: 'string' },
  'rider-weight-n': { type: 'string' },
  'rider-mass-kg': { type: 'string' },
  gear: { type: 'string' },
  mode: { type: 'string' },
  'pedal-torque-nm': { type: 'string' },
  'start-voltage-v': { type: 'string' },
  'stop-below-v': { type: 'string' },
  'stop-above-v': { type: 'string' },
  'max-time-s': { type: 'string' },
  'max-distance-m': { type: 'string' },
  model: { type: 'string' },
  integrator: { type: 'string' },
  'dt-s': { type: 'string' },
  rtol: { type: 'string' },
  route: { type: 'string' },
  'grade-csv': { type: 'string' },
} as const;

const number = parseNumber;

/** A value for a plant setting, checked against the range compiled into the plant. */
function setting(option: string, name: SettingName, value: number): number {
  const info = settingInfo(name);
  if (value < info.min || value > info.max) {
    throw new UsageError(`--${option}: ${value} is outside the allowed range ${info.min} to ${info.max} (${name})`);
  }
  return value;
}

function choice<T extends string>(option: string, text: string, choices: readonly T[]): T {
  if (!(choices as readonly string[]).includes(text)) {
    throw new UsageError(`--${option}: "${text}" is not one of ${choices.join(', ')}`);
  }
  return text as T;
}

export const GRAVITY_MPS2 = settingInfo('gravity_mps2').default;

export function parseSimArgs(argv: string[]): SimArgs | 'help' {
  const parsed = parseStrictArgs(argv, OPTIONS);
  const v = parsed.values;
  if (v.help) return 'help';
  const o: Settings = {};
  const num = (opt: keyof typeof OPTIONS) => (v[opt] === undefined ? undefined : number(opt, v[opt] as string));

  if (v['rider-weight-n'] !== undefined && v['rider-mass-kg'] !== undefined) {
    throw new UsageError('--rider-weight-n and --rider-mass-kg: give one or the other');
  }
  const weight = num('rider-weight-n');
  if (weight !== undefined) o.rider_weight_n = setting('rider-weight-n', 'rider_weight_n', weight);
  const mass = num('rider-mass-kg');
  if (mass !== undefined) {
    if (mass < 0) throw new UsageError(`--rider-mass-kg: ${mass} is negative`);
    o.rider_weight_n = setting('rider-mass-kg', 'rider_weight_n', mass * GRAVITY_MPS2);
  }
  const gear = num('gear');
  if (gear !== undefined) o.gear_ratio = setting('gear', 'gear_ratio', gear);
  if (v.mode !== undefined) o.drive_mode = DRIVE_MODES.indexOf(choice('mode', v.mode, DRIVE_MODES));
  const torque = num('pedal-torque-nm');
  if (torque !== undefined) o.pedal_torque_nm = setting('pedal-torque-nm', 'pedal_torque_nm', torque);
  const start = num('start-voltage-v');
  if (start !== undefined) o.start_voltage_v = setting('start-voltage-v', 'start_voltage_v', start);
  const below = num('stop-below-v');
  if (below !== undefined) Object.assign(o, { stop_below_on: 1, stop_below_v: setting('stop-below-v', 'stop_below_v', below) });
  const above = num('stop-above-v');
  if (above !== undefined) Object.assign(o, { stop_above_on: 1, stop_above_v: setting('stop-above-v', 'stop_above_v', above) });
  const tmax = num('max-time-s');
  if (tmax !== undefined) o.max_time_s = setting('max-time-s', 'max_time_s', tmax);
  const xmax = num('max-distance-m');
  if (xmax !== undefined) o.max_distance_m = setting('max-distance-m', 'max_distance_m', xmax);
  if (v.model !== undefined) o.model_variant = MODEL_VARIANTS.indexOf(choice('model', v.model, MODEL_VARIANTS));
  const rtol = num('rtol');
  if (rtol !== undefined) o.rtol = setting('rtol', 'rtol', rtol);

  const dt = num('dt-s') ?? 0.05;
  if (!(dt > 0 && dt <= 5)) throw new UsageError(`--dt-s: ${dt} is outside the allowed range (0, 5] seconds`);
  const interval = num('csv-interval-s') ?? 10;
  if (!(interval > 0)) throw new UsageError(`--csv-interval-s: ${interval} must be positive`);
  if (v.route !== undefined && v['grade-csv'] !== undefined) {
    throw new UsageError('--route and --grade-csv: give one road or the other');
  }
  const args: SimArgs = {
    list: v.list ?? false,
    json: v.json ?? false,
    scenario: v.scenario,
    csv: v.csv,
    csvInterval_s: interval,
    integrator: v.integrator === undefined ? 'adaptive' : choice('integrator', v.integrator, ['fixed', 'adaptive'] as const),
    dt_s: dt,
    routeFile: v.route,
    gradeCsvFile: v['grade-csv'],
    overrides: o,
  };
  if (!args.list && args.scenario === undefined) throw new UsageError('--scenario ID is required (see --list)');
  return args;
}
