/**
 * The pid CLI's options, turned into a step-response config. Pure: no I/O, so
 * every refusal message can be tested directly.
 */
import { checkStepConfig, DEFAULT_DURATION_S, LoopInputError, type AdcBits, type StepConfig } from '../sim/actuatorLoop.ts';
import { parseNumber, parseStrictArgs, UsageError } from './cliArgs.ts';

export const PID_USAGE = `usage: npm run --silent pid -- [--kp KP] [--ki KI] [--kd KD] [options]

Chapter VII's CVT step response: the firmware PID (Appendix C) on the actuator model.
  --kp KP          proportional gain, integer (default 1: the thesis's open loop)
  --ki KI          integral gain, a multiple of 0.001 (default 0)
  --kd KD          derivative gain, integer (default 0)
  --adc-bits 8|10  position ADC resolution (default 8)
  --from N         start position in ADC counts (default 100)
  --to N           set point in ADC counts (default 150)
  --duration-s S   run length (default ${DEFAULT_DURATION_S})
  --json           print one JSON object instead of a table
  --csv FILE       write the response: time_s,setpoint_adc,adc,duty,direction,brake
`;

export interface PidArgs {
  config: StepConfig;
  json: boolean;
  csv?: string;
}

const OPTIONS = {
  kp: { type: 'string' },
  ki: { type: 'string' },
  kd: { type: 'string' },
  'adc-bits': { type: 'string' },
  from: { type: 'string' },
  to: { type: 'string' },
  'duration-s': { type: 'string' },
  json: { type: 'boolean' },
  csv: { type: 'string' },
  help: { type: 'boolean' },
} as const;

const OPTION_OF: Record<keyof StepConfig, string> = {
  kp: 'kp',
  ki: 'ki',
  kd: 'kd',
  adcBits: 'adc-bits',
  from_adc: 'from',
  to_adc: 'to',
  duration_s: 'duration-s',
  sumEMax: 'sum-e-max',
  quirks: 'quirks',
};

const number = (option: string, text: string | undefined, fallback: number): number =>
  text === undefined ? fallback : parseNumber(option, text);

export function parsePidArgs(argv: string[]): PidArgs | 'help' {
  const parsed = parseStrictArgs(argv, OPTIONS);
  const v = parsed.values;
  if (v.help) return 'help';
  if (v['adc-bits'] !== undefined && v['adc-bits'] !== '8' && v['adc-bits'] !== '10') {
    throw new UsageError(`--adc-bits: "${v['adc-bits']}" is not one of 8, 10`);
  }
  const config: StepConfig = {
    kp: number('kp', v.kp, 1),
    ki: number('ki', v.ki, 0),
    kd: number('kd', v.kd, 0),
    adcBits: Number(v['adc-bits'] ?? 8) as AdcBits,
    from_adc: number('from', v.from, 100),
    to_adc: number('to', v.to, 150),
    duration_s: number('duration-s', v['duration-s'], DEFAULT_DURATION_S),
  };
  try {
    checkStepConfig(config);
  } catch (e) {
    if (e instanceof LoopInputError) throw new UsageError(`--${OPTION_OF[e.field]}: ${e.message}`);
    throw e;
  }
  if (v.csv === '') throw new UsageError('--csv: needs a file name');
  return { config, json: v.json ?? false, csv: v.csv };
}
