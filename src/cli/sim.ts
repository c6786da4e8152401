/**
 * npm run --silent sim -- --scenario ID | --route FILE [--model M] [--preset P] [--strategy S] [--json] [--csv FILE] [settings]
 * npm run --silent sim -- sweep ... (sweep.ts)
 * Exit codes: 0 done, 2 bad input (the message names the option or field), 1 failure.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { UsageError } from './cliArgs.ts';
import { tableNumber } from './tableNumber.ts';
import { sweepMain } from './sweep.ts';
import { SweepSpecError } from '../sim/sweep/plan.ts';
import { parseSimArgs, USAGE, type SimArgs } from './simArgs.ts';
import { optionOf } from './settingOptions.ts';
import { checkSettingRules } from '../sim/settingRules.ts';
import { parseGradeCsv } from '../sim/gradeCsv.ts';
import { MODELS } from '../sim/models.ts';
import { loadRoadFile } from '../sim/node/loadRoad.ts';
import { loadEbikeNode } from '../sim/node/loadWasm.ts';
import { loadLibraryRoute, readRoadFile } from '../sim/node/routeFiles.ts';
import { PlantInputError, type Settings } from '../sim/plant.ts';
import { PRESETS, type PresetId } from '../sim/presets.ts';
import { rideSettings, startSocForRestVoltage } from '../sim/sweep/rideSettings.ts';
import { roadOfRoute, withStops, type RideRoad } from '../sim/rideRoad.ts';
import { RouteFormatError } from '../sim/routes.ts';
import { plausibilityFlags } from '../sim/plausibility.ts';
import { rideNotes } from '../sim/rideNotes.ts';
import { stopReasonText, type RouteInfo } from '../sim/run.ts';
import { parseStrategy, runStrategyRide, StrategyError, strategyPlan, type StrategyPlan } from '../sim/strategies/index.ts';
import type { ModelDescription } from '../sim/models.ts';
import { findScenario, SCENARIOS, type Scenario } from '../sim/scenarios.ts';
import { seriesToCsv } from '../sim/seriesCsv.ts';
import { miToM, mToMi } from '../sim/units.ts';
import type { EbikeCore } from '../sim/wasm/ebikeCore.ts';


function rideRoad(args: SimArgs, scenario: Scenario | undefined): { road: RideRoad; route?: RouteInfo; notes: string[] } {
  if (args.routeFile) return loadRoadFile(args.routeFile);
  if (args.gradeCsvFile) {
    return { road: { grade: parseGradeCsv(readRoadFile(args.gradeCsvFile), args.gradeCsvFile) }, route: { name: args.gradeCsvFile }, notes: [] };
  }
  const route = loadLibraryRoute(scenario!.routeId);
  return {
    road: roadOfRoute(route),
    route: { id: route.id, name: route.name, ...(route.length_m !== undefined ? { length_m: route.length_m } : {}) },
    notes: [],
  };
}

function startSoc(core: EbikeCore, settings: Settings, voltage_v: number): number {
  try {
    return startSocForRestVoltage(core, settings, voltage_v);
  } catch (e) {
    throw new UsageError(`--start-voltage-v: ${(e as Error).message}`);
  }
}

/** A strategy named on the command line; rule:FILE reads the rule from FILE. */
function cliStrategyPlan(text: string, model: ModelDescription): StrategyPlan {
  const choice = parseStrategy(text);
  const rules = choice.kind === 'rule' ? { [choice.name]: readRuleFile(choice.name) } : {};
  return strategyPlan(choice, model, rules);
}

export function readRuleFile(path: string): string {
  try {
    return readFileSync(path, 'utf8');
  } catch (e) {
    throw new UsageError(`--strategy rule:${path}: cannot read the rule file (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
}

function list(json: boolean): void {
  if (json) {
    console.log(JSON.stringify(SCENARIOS.map(({ id, title, thesis }) => ({ id, title, thesis })), null, 2));
    return;
  }
  for (const s of SCENARIOS) console.log(`${s.id.padEnd(24)} ${s.title} (${s.thesis})`);
  console.log('\npresets (--model road --preset NAME):');
  for (const p of PRESETS) console.log(`${p.id.padEnd(24)} ${p.label}`);
}

function main(argv: string[]): number {
  const args = parseSimArgs(argv);
  if (args === 'help') {
    process.stdout.write(USAGE);
    return 0;
  }
  if (args.list) {
    list(args.json);
    return 0;
  }
  const scenario = args.scenario === undefined ? undefined : findScenario(args.scenario);
  if (args.scenario !== undefined && !scenario) {
    throw new UsageError(`--scenario: "${args.scenario}" is not a known scenario (see --list)`);
  }
  const loaded = rideRoad(args, scenario);
  let road = loaded.road;
  if (args.stops_mi) {
    const stops_m = args.stops_mi.map(miToM);
    const beyond = road.length_m === undefined ? -1 : stops_m.findIndex((x) => x > road.length_m!);
    if (beyond >= 0) {
      throw new UsageError(`--stops-mi: ${args.stops_mi[beyond]} mi is beyond the route's end (${mToMi(road.length_m!).toFixed(3)} mi)`);
    }
    road = withStops(road, stops_m);
  }
  for (const note of loaded.notes) process.stderr.write(`sim: note: ${note}\n`);
  const core = loadEbikeNode();
  const settings = rideSettings(MODELS[args.model], args.preset as PresetId | undefined, scenario, args.overrides);
  if (args.startRestVoltage_v !== undefined) settings.start_soc = startSoc(core, settings, args.startRestVoltage_v);
  const [bad] = checkSettingRules(MODELS[args.model], settings);
  if (bad) throw new UsageError(`--${optionOf(bad.field as never)}: ${bad.message}`);
  const plan = args.strategy === undefined ? undefined : cliStrategyPlan(args.strategy, MODELS[args.model]);
  const result = runStrategyRide(
    core,
    MODELS[args.model],
    settings,
    road,
    plan,
    { integrator: args.integrator, dt_s: args.dt_s, record_interval_s: args.csv ? args.csvInterval_s : 0 },
    { ...(args.preset ? { preset: args.preset } : {}), ...(loaded.route ? { route: loaded.route } : {}) },
  );
  if (args.csv && result.series) writeFileSync(args.csv, seriesToCsv(result.series));
  const summary = {
    ...(scenario ? { scenario: scenario.id } : {}),
    ...(args.strategy !== undefined ? { strategy: args.strategy } : {}),
    ...result.summary,
    stop_reason_text: stopReasonText(result.summary),
    // Numbers a bicycle cannot show, each with its reason (src/sim/plausibility.ts, docs/plausibility.md).
    plausibility_flags: plausibilityFlags(result.summary),
    // Numbers that are right but read as a fault without their reason (src/sim/rideNotes.ts).
    summary_notes: rideNotes(result.summary),
  };
  if (args.json) {
    console.log(JSON.stringify(summary, null, 2));
  } else {
    // A flag reads as a line, its value rounded as the table rounds numbers.
    const flags = summary.plausibility_flags.map((f) => `${f.field} = ${tableNumber(f.value)} ⚠ ${f.reason}`);
    const notes = summary.summary_notes.map((n) => `${n.field}: ${n.note}`);
    for (const [key, value] of Object.entries({ ...summary, plausibility_flags: flags, summary_notes: notes })) printEntry(key, value);
  }
  return 0;
}

function printEntry(key: string, value: unknown): void {
  if (Array.isArray(value)) {
    if (value.length === 0) console.log(`${key.padEnd(36)} (none)`);
    value.forEach((x, i) => console.log(`${`${key}[${i}]`.padEnd(36)} ${typeof x === 'string' ? x : JSON.stringify(x)}`));
  } else if (typeof value === 'object' && value !== null) {
    for (const [k, x] of Object.entries(value)) printEntry(`${key}.${k}`, x);
  } else console.log(`${key.padEnd(36)} ${typeof value === 'number' ? tableNumber(value) : value}`);
}

function fail(e: unknown, help: string): void {
  const known =
    e instanceof UsageError || e instanceof PlantInputError || e instanceof RouteFormatError || e instanceof StrategyError || e instanceof SweepSpecError;
  process.stderr.write(`sim: ${(e as Error).message}\n`);
  if (e instanceof UsageError) process.stderr.write(`(npm run --silent sim -- ${help} lists the options)\n`);
  process.exitCode = known ? 2 : 1;
}

const argv = process.argv.slice(2);
if (argv[0] === 'sweep') {
  sweepMain(argv.slice(1)).then(
    (code) => (process.exitCode = code),
    (e: unknown) => fail(e, 'sweep --help'),
  );
} else {
  try {
    process.exitCode = main(argv);
  } catch (e) {
    fail(e, '--help');
  }
}
