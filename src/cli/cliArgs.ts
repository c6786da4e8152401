/**
 * What every CLI here shares: strict option parsing (node:util) where a negative
 * number is a value, not an option, and number parsing and checks whose refusals
 * name the option. A UsageError means exit code 2.
 */
import { parseArgs, type ParseArgsConfig } from 'node:util';

export class UsageError extends Error {
  override name = 'UsageError';
}

type Options = NonNullable<ParseArgsConfig['options']>;

/** node:util's strict parse; positionals (a subcommand and its files) only where the command takes them. */
export function parseStrictArgs<T extends Options, P extends boolean = false>(argv: string[], options: T, { allowPositionals }: { allowPositionals?: P } = {}) {
  // "--gear -1" should reach the range check, not read as an option named "-1".
  const joined: string[] = [];
  for (let i = 0; i < argv.length; i++) {
    const next = argv[i + 1];
    const opt = options[argv[i].slice(2)];
    if (argv[i].startsWith('--') && opt?.type === 'string' && next !== undefined && /^-[\d.]|^-Inf/.test(next)) {
      joined.push(`${argv[i]}=${next}`);
      i++;
    } else joined.push(argv[i]);
  }
  try {
    return parseArgs({ args: joined, options, strict: true, allowPositionals: (allowPositionals ?? false) as P });
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
}

export function parseNumber(option: string, text: string): number {
  const value = text.trim() === '' ? NaN : Number(text);
  // A decimal comma is refused, not misread (Number("70,5") is NaN; a lenient parser would give 705).
  if (/^\s*[-+]?\d*,\d+\s*$/.test(text)) throw new UsageError(`--${option}: "${text}" is not a number: use a point for decimals, e.g. ${text.trim().replace(',', '.')}`);
  if (!Number.isFinite(value)) throw new UsageError(`--${option}: "${text}" is not a finite number`);
  return value;
}

/** A number that must be above 0, as --OPTION gave it. */
export function parsePositive(option: string, text: string): number {
  const value = parseNumber(option, text);
  if (!(value > 0)) throw new UsageError(`--${option}: ${value} must be positive`);
  return value;
}

/** Refuses two options that say the same thing in different ways, when both are given. */
export function refuseBoth(values: Record<string, unknown>, a: string, b: string): void {
  if (values[a] !== undefined && values[b] !== undefined) throw new UsageError(`--${a} and --${b}: give one or the other`);
}

/**
 * For commands whose only options are flags: --help (or -h) prints the usage and exits 0; an option the
 * command does not know is refused with the usage (exit 2) before the command writes anything.
 */
export function flagsOrHelp(argv: readonly string[], usage: string, flags: readonly string[], command: string): Set<string> {
  if (argv.includes('--help') || argv.includes('-h')) {
    process.stdout.write(usage.endsWith('\n') ? usage : `${usage}\n`);
    process.exit(0);
  }
  const unknown = argv.find((a) => !flags.includes(a));
  if (unknown !== undefined) {
    process.stderr.write(`${command}: unknown option ${unknown}\n${usage.endsWith('\n') ? usage : `${usage}\n`}`);
    process.exit(2);
  }
  return new Set(argv);
}
