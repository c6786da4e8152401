/**
 * The sweep CLI's options, turned into a SweepSpec (src/sim/sweep/types.ts). Pure but for
 * reading rule files (through the readFile given), so the tests check every refusal directly.
 *
 *   --param NAME=LO:HI:STEP | NAME=A,B,C   a grid axis (repeat for more); NAME is a sim option
 *       (rider-mass-kg, gear, mode, cda-m2, ...) or preset, route, scenario, model, strategy,
 *       start-voltage-v. LO:HI:STEP is inclusive of HI when the steps land on it.
 *   --random N | --lhs N [--seed S]        sample N points instead: every LO:HI param is a range,
 *       every list param a fixed axis crossed with the sample
 *   --scenario ID, --route ID|FILE (a library route or a route file), --model M, --preset P, --strategy S: the base
 *   --set NAME=VALUE                       a base setting (repeat)
 *   --spec FILE                            the whole spec as JSON (then no --param)
 */
import type { SettingName } from '../sim/plant.ts';
import { parseStrategy, StrategyError } from '../sim/strategies/index.ts';
import type { SweepAxis, SweepPoint, SweepRange, SweepShard, SweepSpec, SweepValue } from '../sim/sweep/types.ts';
import { parseNumber, parsePositive, parseStrictArgs, refuseBoth, UsageError } from './cliArgs.ts';
import { optionOf, settingNamed } from './settingOptions.ts';

/** Grid steps beyond this many per axis are surely a typo. */
export const MAX_AXIS_VALUES = 10_000;

const SPECIAL_OPTIONS: Record<string, string> = {
  preset: 'preset',
  route: 'route',
  scenario: 'scenario',
  model: 'model',
  strategy: 'strategy',
  'start-voltage-v': 'start_rest_voltage_v',
};

export const SWEEP_USAGE = `usage: npm run --silent sim -- sweep --param NAME=VALUES ... [options]
       npm run --silent sim -- sweep merge [the same options] FILE.jsonl ...

  --param NAME=LO:HI:STEP   a grid axis from LO to HI by STEP (HI included when a step lands on it)
  --param NAME=A,B,C        a grid axis of these values (numbers or names)
                            NAME: any sim option (rider-mass-kg, gear, mode, cda-m2, battery-capacity-ah, ...)
                            or preset, route, scenario, model, strategy, start-voltage-v
  --random N | --lhs N      N random or Latin-hypercube points over the LO:HI params (no STEP);
                            list params are crossed with the sample
  --seed S                  the sample's seed (default 1)
  --scenario ID             base: a thesis scenario (its road; thesis model unless --model)
  --route ID|FILE           base: a library route id (public/routes), e.g. reconstructed-test-drive-1,
                            or a route file as sim --route reads it (GPX, GeoJSON, KML, route JSON: a path
                            with a / or that extension); a route axis takes either too
  --model thesis|corrected|road   --preset NAME   --strategy S   (base values; a --param overrides)
  --set NAME=VALUE          a base setting, by option or setting name (repeat)
  --spec FILE               read the whole sweep spec (JSON, docs/sweeps.md) instead
  --print-spec              print the spec as JSON and stop
  --shard I/N               run only points with index ≡ I−1 (mod N); shards together are the sweep
  --workers N               worker threads (default: the machine's cores)
  --timeout-ms MS           a point running longer fails (default 30000)
  --jsonl                   one JSON line a point as it finishes: {index, inputs, ok, metrics, summary}
                            (or {index, inputs, ok: false, error, field})
  --csv                     one CSV row a point, in index order, at the end
  merge FILE...             the shards' JSONL files checked against the plan (each point once, inputs
                            as planned) and printed as one JSONL in index order

Strategies: off, always, stops, above-speed[:MPH], descent[:PCT], speed-limit[:MPH[/MPH]],
keypad:MI/MI/..., rule:FILE (docs/strategies.md). Progress goes to stderr.
`;

export interface SweepArgs {
  spec: SweepSpec;
  shard?: SweepShard;
  workers?: number;
  jsonl: boolean;
  csv: boolean;
  printSpec: boolean;
  merge?: string[];
}

/** A name on the command line as a sweep input name. */
export function inputName(option: string, what: string): string {
  if (SPECIAL_OPTIONS[option]) return SPECIAL_OPTIONS[option];
  const setting = settingNamed(option);
  if (!setting) throw new UsageError(`${what}: "${option}" is not a sim option or setting (see sim --help)`);
  return setting;
}

/** LO:HI:STEP as its values: LO + k·STEP while ≤ HI (within a rounding ulp), each rounded to 12 significant digits. */
export function rangeValues(what: string, text: string): number[] {
  const [lo, hi, step] = text.split(':').map((t) => parseNumber(what, t));
  if (!(step > 0)) throw new UsageError(`--${what}: step ${step} must be positive`);
  if (hi < lo) throw new UsageError(`--${what}: ${hi} is below ${lo}`);
  const n = Math.floor((hi - lo) / step + 1e-9) + 1;
  if (n > MAX_AXIS_VALUES) throw new UsageError(`--${what}: ${n} values (at most ${MAX_AXIS_VALUES} an axis)`);
  return Array.from({ length: n }, (_, k) => Number((lo + k * step).toPrecision(12)));
}

function listValues(text: string): SweepValue[] {
  return text.split(',').map((t) => {
    const s = t.trim();
    return s !== '' && /^[-+]?(\d|\.\d)/.test(s) && Number.isFinite(Number(s)) ? Number(s) : s;
  });
}

type Param = { name: string; axis?: SweepAxis; range?: SweepRange };

/** NAME=VALUE split at the first "=", refused (as --OPTION's) where there is no NAME. */
function nameAndValue(option: string, text: string, shape: string): [string, string] {
  const eq = text.indexOf('=');
  if (eq <= 0) throw new UsageError(`--${option}: "${text}" is not ${shape}`);
  return [text.slice(0, eq).trim(), text.slice(eq + 1)];
}

/** A count of 1 or more, as --OPTION gave it. */
function wholeAtLeastOne(option: string, text: string): number {
  const n = Number(text);
  if (!Number.isInteger(n) || n < 1) throw new UsageError(`--${option}: "${text}" is not a whole number ≥ 1`);
  return n;
}

const OPTIONS = {
  help: { type: 'boolean' },
  param: { type: 'string', multiple: true },
  set: { type: 'string', multiple: true },
  random: { type: 'string' },
  lhs: { type: 'string' },
  seed: { type: 'string' },
  scenario: { type: 'string' },
  route: { type: 'string' },
  model: { type: 'string' },
  preset: { type: 'string' },
  strategy: { type: 'string' },
  spec: { type: 'string' },
  'print-spec': { type: 'boolean' },
  shard: { type: 'string' },
  workers: { type: 'string' },
  'timeout-ms': { type: 'string' },
  jsonl: { type: 'boolean' },
  csv: { type: 'boolean' },
} as const;

function parseParam(text: string): Param {
  const [option, rawValues] = nameAndValue('param', text, 'NAME=VALUES');
  const values = rawValues.trim();
  const name = inputName(option, '--param');
  const what = `param ${option}`;
  if (values === '') throw new UsageError(`--param ${option}: no values`);
  const parts = values.split(':');
  if (name !== 'strategy' && parts.length === 3) return { name, axis: { name, values: rangeValues(what, values) } };
  if (name !== 'strategy' && parts.length === 2) {
    const [lo, hi] = parts.map((t) => parseNumber(what, t));
    if (hi < lo) throw new UsageError(`--${what}: ${hi} is below ${lo}`);
    return { name, range: { name, lo, hi } };
  }
  return { name, axis: { name, values: listValues(values) } };
}

export function parseSweepArgs(argv: string[], readFile: (path: string) => string): SweepArgs | 'help' {
  const parsed = parseStrictArgs(argv, OPTIONS, { allowPositionals: true });
  const v = parsed.values;
  if (v.help) return 'help';
  let merge: string[] | undefined;
  if (parsed.positionals.length > 0) {
    if (parsed.positionals[0] !== 'merge') throw new UsageError(`sweep: unexpected "${parsed.positionals[0]}" (options start with --; merge FILE... merges shards)`);
    merge = parsed.positionals.slice(1);
    if (merge.length === 0) throw new UsageError('sweep merge: give the shards\' JSONL files');
  }
  const rules: Record<string, string> = {};
  const strategyRules = (s: SweepValue) => {
    if (typeof s !== 'string') throw new UsageError(`--param strategy: ${s} is not a strategy name`);
    try {
      const c = parseStrategy(s);
      if (c.kind === 'rule' && rules[c.name] === undefined) rules[c.name] = readFile(c.name);
    } catch (e) {
      if (e instanceof StrategyError) throw new UsageError(`--param strategy: ${e.message}`);
      throw e;
    }
  };

  let spec: SweepSpec;
  if (v.spec !== undefined) {
    if (v.param?.length) throw new UsageError('--spec and --param: give the sweep one way');
    try {
      spec = JSON.parse(readFile(v.spec)) as SweepSpec;
    } catch (e) {
      if (e instanceof UsageError) throw e;
      throw new UsageError(`--spec ${v.spec}: not JSON (${(e as Error).message})`);
    }
  } else {
    const params = (v.param ?? []).map(parseParam);
    if (params.length === 0) throw new UsageError('sweep: give at least one --param NAME=VALUES (or --spec FILE)');
    const seen = new Set<string>();
    for (const p of params) {
      if (seen.has(p.name)) throw new UsageError(`--param: "${p.name}" is given twice`);
      seen.add(p.name);
    }
    const sample = v.random !== undefined ? 'random' : v.lhs !== undefined ? 'lhs' : undefined;
    refuseBoth(v, 'random', 'lhs');
    const settings: Record<string, number> = {};
    for (const s of v.set ?? []) {
      const [option, value] = nameAndValue('set', s, 'NAME=VALUE');
      const name = inputName(option, '--set');
      settings[name] = parseNumber(`set ${name}`, value);
    }
    const base = {
      ...(v.scenario !== undefined ? { scenario: v.scenario } : {}),
      ...(v.route !== undefined ? { route: v.route } : {}),
      ...(v.model !== undefined ? { model: v.model } : {}),
      ...(v.preset !== undefined ? { preset: v.preset } : {}),
      ...(v.strategy !== undefined ? { strategy: v.strategy } : {}),
      ...(Object.keys(settings).length ? { settings } : {}),
    };
    if (base.scenario === undefined && base.route === undefined && !seen.has('scenario') && !seen.has('route')) {
      throw new UsageError('sweep: give --scenario ID or --route ID|FILE (or sweep one of them with --param)');
    }
    if (sample) {
      const count = wholeAtLeastOne(sample, (v.random ?? v.lhs)!);
      const seed = v.seed === undefined ? 1 : Number(v.seed);
      if (!Number.isInteger(seed)) throw new UsageError(`--seed: "${v.seed}" is not a whole number`);
      const ranges = params.flatMap((p) => (p.range ? [p.range] : []));
      if (ranges.length === 0) throw new UsageError(`--${sample}: give at least one --param NAME=LO:HI to sample`);
      const fixed = params.flatMap((p) => (p.axis ? [p.axis] : []));
      spec = { version: 1, base, sampling: { kind: sample, ranges, count, seed, ...(fixed.length ? { fixed } : {}) } };
    } else {
      const ranged = params.find((p) => p.range);
      if (ranged) throw new UsageError(`--param ${ranged.name}: LO:HI without a STEP needs --random N or --lhs N`);
      spec = { version: 1, base, sampling: { kind: 'grid', axes: params.map((p) => p.axis!) } };
    }
    if (base.strategy !== undefined) strategyRules(base.strategy);
    for (const p of params) if (p.name === 'strategy') p.axis!.values.forEach(strategyRules);
    if (Object.keys(rules).length) spec.rules = rules;
  }
  if (v['timeout-ms'] !== undefined) spec.timeout_ms = parsePositive('timeout-ms', v['timeout-ms']);
  let shard: SweepShard | undefined;
  if (v.shard !== undefined) {
    const m = /^(\d+)\/(\d+)$/.exec(v.shard.trim());
    const i = m ? Number(m[1]) : NaN;
    const n = m ? Number(m[2]) : NaN;
    if (!m || n < 1 || i < 1 || i > n) throw new UsageError(`--shard: "${v.shard}" is not I/N with 1 ≤ I ≤ N`);
    shard = { i, n };
  }
  const workers = v.workers === undefined ? undefined : wholeAtLeastOne('workers', v.workers);
  return {
    spec,
    ...(shard ? { shard } : {}),
    ...(workers !== undefined ? { workers } : {}),
    jsonl: v.jsonl ?? false,
    csv: v.csv ?? false,
    printSpec: v['print-spec'] ?? false,
    ...(merge ? { merge } : {}),
  };
}

/** A route named by a path (a / or a route file's extension) rather than a library id: the sweep reads the file. */
export const isRouteFilePath = (v: string): boolean => /[\\/]/.test(v) || /\.(gpx|kml|geojson|json)$/i.test(v);

/** The single-run options that ride this point exactly as the sweep does (docs/sweeps.md: reproducing a point). */
export function singleRunArgs(spec: SweepSpec, point: SweepPoint, routesDir: string): string[] {
  const all: Record<string, SweepValue> = { ...(spec.base.settings ?? {}) };
  for (const k of ['scenario', 'route', 'model', 'preset', 'strategy'] as const) if (spec.base[k] !== undefined) all[k] = spec.base[k]!;
  Object.assign(all, point.inputs);
  const args: string[] = [];
  for (const [name, value] of Object.entries(all)) {
    const v = String(value);
    if (name === 'route') args.push('--route', isRouteFilePath(v) ? v : `${routesDir}${v}.json`);
    else if (name === 'start_rest_voltage_v') args.push('--start-voltage-v', v);
    else if (['scenario', 'model', 'preset', 'strategy'].includes(name)) args.push(`--${name}`, v);
    else args.push(`--${optionOf(name as SettingName)}`, v);
  }
  return args;
}
