/**
 * npm run --silent pid -- --kp KP --ki KI --kd KD [--adc-bits 8|10] [--from N --to N] [--json] [--csv FILE]
 * Exit codes: 0 done, 2 bad input (the message names the option), 1 failure.
 */
import { writeFileSync } from 'node:fs';
import { parsePidArgs, PID_USAGE } from './pidArgs.ts';
import { UsageError } from './cliArgs.ts';
import { ActuatorLoop, loopSeriesToCsv } from '../sim/actuatorLoop.ts';
import { loadEbikeNode } from '../sim/node/loadWasm.ts';

function main(argv: string[]): number {
  const args = parsePidArgs(argv);
  if (args === 'help') {
    process.stdout.write(PID_USAGE);
    return 0;
  }
  const c = args.config;
  const loop = new ActuatorLoop(loadEbikeNode(), c.duration_s);
  const { result, series } = loop.run(c, true);
  loop.destroy();
  if (args.csv) writeFileSync(args.csv, loopSeriesToCsv(series));
  const summary = {
    kp: c.kp,
    ki: c.ki,
    kd: c.kd,
    adc_bits: c.adcBits,
    from_adc: c.from_adc,
    to_adc: c.to_adc,
    duration_s: c.duration_s,
    control_period_s: loop.control_period_s,
    ...result,
  };
  if (args.json) console.log(JSON.stringify(summary, null, 2));
  else for (const [key, value] of Object.entries(summary)) console.log(`${key.padEnd(20)} ${value ?? '-'}`);
  return 0;
}

try {
  process.exitCode = main(process.argv.slice(2));
} catch (e) {
  process.stderr.write(`pid: ${(e as Error).message}\n`);
  if (e instanceof UsageError) process.stderr.write('(npm run --silent pid -- --help lists the options)\n');
  process.exitCode = e instanceof UsageError ? 2 : 1;
}
