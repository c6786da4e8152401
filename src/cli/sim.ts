/**
 * npm run --silent sim -- --scenario ID | --route FILE [--model M] [--preset P] [--json] [--csv FILE] [settings]
 * Exit codes: 0 done, 2 bad input (the message names the option or field), 1 failure.
 */
import { writeFileSync } from 'node:fs';
import { UsageError } from './cliArgs.ts';
import { tableNumber } from './tableNumber.ts';
import { optionOf, parseSimArgs, USAGE, type SimArgs } from './simArgs.ts';
import { checkSettingRules } from '../sim/settingRules.ts';
import { socForRestVoltage } from '../sim/battery.ts';
import { parseGradeCsv } from '../sim/gradeCsv.ts';
import { MODELS } from '../sim/models.ts';
import { loadRoadFile } from '../sim/node/loadRoad.ts';
import { loadEbikeNode } from '../sim/node/loadWasm.ts';
import { loadLibraryRoute, readRoadFile } from '../sim/node/routeFiles.ts';
import { PlantInputError, type Settings } from '../sim/plant.ts';
import { PRESETS, presetSettings } from '../sim/presets.ts';
import { roadOfRoute, withStops, type RideRoad } from '../sim/rideRoad.ts';
import { RouteFormatError } from '../sim/routes.ts';
import { runModelRide, stopReasonText, type RouteInfo } from '../sim/run.ts';
import { findScenario, SCENARIOS, type Scenario } from '../sim/scenarios.ts';
import { seriesToCsv } from '../sim/seriesCsv.ts';
import { miToM, mToMi } from '../sim/units.ts';
import type { EbikeCore } from '../sim/wasm/ebikeCore.ts';

/** With the road model, a thesis scenario gives its road and the rider's mode and gear; the bike is the preset's. */
const SCENARIO_SETTINGS_FOR_ROAD = ['drive_mode', 'gear_ratio'] as const;

function rideSettings(args: SimArgs, scenario: Scenario | undefined): Settings {
  if (args.model !== 'road') return { ...(scenario?.settings ?? {}), model_variant: MODELS[args.model].variant, ...args.overrides };
  const fromScenario = Object.fromEntries(
    SCENARIO_SETTINGS_FOR_ROAD.flatMap((k) => (scenario?.settings[k] !== undefined ? [[k, scenario.settings[k]]] : [])),
  );
  return { ...presetSettings(args.preset!), ...fromScenario, ...args.overrides };
}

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

/** The state of charge whose open-circuit voltage is this rest voltage, for the pack these settings describe. */
function startSoc(core: EbikeCore, settings: Settings, voltage_v: number): number {
  const plant = MODELS.road.create(core, settings);
  try {
    return socForRestVoltage(plant, voltage_v);
  } catch (e) {
    throw new UsageError(`--start-voltage-v: ${(e as Error).message}`);
  } finally {
    plant.destroy();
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
  const settings = rideSettings(args, scenario);
  if (args.startRestVoltage_v !== undefined) settings.start_soc = startSoc(core, settings, args.startRestVoltage_v);
  const [bad] = checkSettingRules(MODELS[args.model], settings);
  if (bad) throw new UsageError(`--${optionOf(bad.field as never)}: ${bad.message}`);
  const result = runModelRide(
    core,
    MODELS[args.model],
    settings,
    road,
    { integrator: args.integrator, dt_s: args.dt_s, record_interval_s: args.csv ? args.csvInterval_s : 0 },
    { ...(args.preset ? { preset: args.preset } : {}), ...(loaded.route ? { route: loaded.route } : {}) },
  );
  if (args.csv && result.series) writeFileSync(args.csv, seriesToCsv(result.series));
  const summary = {
    ...(scenario ? { scenario: scenario.id } : {}),
    ...result.summary,
    stop_reason_text: stopReasonText(result.summary),
  };
  if (args.json) {
    console.log(JSON.stringify(summary, null, 2));
  } else {
    for (const [key, value] of Object.entries(summary)) printEntry(key, value);
  }
  return 0;
}

function printEntry(key: string, value: unknown): void {
  if (Array.isArray(value)) {
    if (value.length === 0) console.log(`${key.padEnd(36)} (none)`);
    value.forEach((x, i) => console.log(`${`${key}[${i}]`.padEnd(36)} ${JSON.stringify(x)}`));
  } else if (typeof value === 'object' && value !== null) {
    for (const [k, x] of Object.entries(value)) printEntry(`${key}.${k}`, x);
  } else console.log(`${key.padEnd(36)} ${typeof value === 'number' ? tableNumber(value) : value}`);
}


try {
  process.exitCode = main(process.argv.slice(2));
} catch (e) {
  const known = e instanceof UsageError || e instanceof PlantInputError || e instanceof RouteFormatError;
  process.stderr.write(`sim: ${(e as Error).message}\n`);
  if (e instanceof UsageError) process.stderr.write('(npm run --silent sim -- --help lists the options)\n');
  process.exitCode = known ? 2 : 1;
}
