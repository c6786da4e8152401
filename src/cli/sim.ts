/**
 * npm run --silent sim -- --scenario ID [--json] [--csv FILE] [overrides]
 * Exit codes: 0 done, 2 bad input (the message names the option or field), 1 failure.
 */
import { writeFileSync } from 'node:fs';
import { UsageError } from './cliArgs.ts';
import { parseSimArgs, USAGE } from './simArgs.ts';
import { parseGradeCsv } from '../sim/gradeCsv.ts';
import { loadEbikeNode } from '../sim/node/loadWasm.ts';
import { loadLibraryRoute, readRoadFile, readRouteFile } from '../sim/node/routeFiles.ts';
import { PlantInputError } from '../sim/plant.ts';
import { RouteFormatError } from '../sim/routes.ts';
import { runRide } from '../sim/run.ts';
import { findScenario, SCENARIOS } from '../sim/scenarios.ts';
import { seriesToCsv } from '../sim/seriesCsv.ts';

function main(argv: string[]): number {
  const args = parseSimArgs(argv);
  if (args === 'help') {
    process.stdout.write(USAGE);
    return 0;
  }
  if (args.list) {
    if (args.json) console.log(JSON.stringify(SCENARIOS.map(({ id, title, thesis }) => ({ id, title, thesis })), null, 2));
    else for (const s of SCENARIOS) console.log(`${s.id.padEnd(24)} ${s.title} (${s.thesis})`);
    return 0;
  }
  const scenario = findScenario(args.scenario!);
  if (!scenario) throw new UsageError(`--scenario: "${args.scenario}" is not a known scenario (see --list)`);
  const grade = args.routeFile
    ? readRouteFile(args.routeFile).grade
    : args.gradeCsvFile
      ? parseGradeCsv(readRoadFile(args.gradeCsvFile), args.gradeCsvFile)
      : loadLibraryRoute(scenario.routeId).grade;
  const result = runRide(loadEbikeNode(), { ...scenario.settings, ...args.overrides }, grade, {
    integrator: args.integrator,
    dt_s: args.dt_s,
    record_interval_s: args.csv ? args.csvInterval_s : 0,
  });
  if (args.csv && result.series) writeFileSync(args.csv, seriesToCsv(result.series));
  const summary = { scenario: scenario.id, ...result.summary };
  if (args.json) {
    console.log(JSON.stringify(summary, null, 2));
  } else {
    for (const [key, value] of Object.entries(summary)) {
      if (typeof value === 'object') {
        for (const [k, x] of Object.entries(value)) console.log(`${`${key}.${k}`.padEnd(28)} ${x}`);
      } else console.log(`${key.padEnd(28)} ${value}`);
    }
  }
  return 0;
}

try {
  process.exitCode = main(process.argv.slice(2));
} catch (e) {
  const known = e instanceof UsageError || e instanceof PlantInputError || e instanceof RouteFormatError;
  process.stderr.write(`sim: ${(e as Error).message}\n`);
  if (e instanceof UsageError) process.stderr.write('(npm run --silent sim -- --help lists the options)\n');
  process.exitCode = known ? 2 : 1;
}
