/**
 * Scenario sets: named sets of runs ("thesis scenario 3: battery mode against regeneration mode"),
 * kept in the page and exchanged as versioned JSON files. A run is what a sweep point is:
 * a base ride (scenario or route, model, preset, strategy) plus settings by name, so a set
 * is re-run, not stored as results: the same inputs give the same ride bit for bit.
 *
 * A file is read all or nothing: the first problem is reported with its path in the file
 * ("sets[1].runs[0].settings.gear_ratio: 9 is outside 1.2 to 4.6") and nothing is taken,
 * so an import never leaves half a file behind. A file from a newer format version is
 * refused as such, not guessed at. Older versions pass through MIGRATIONS, one step each.
 */
import { MODEL_IDS } from '../models.ts';
import { SETTINGS } from '../plantLayout.generated.ts';
import { PRESET_IDS } from '../presets.ts';
import { LIBRARY_ROUTES } from '../routeLibrary.ts';
import { SCENARIOS } from '../scenarios.ts';
import { parseRule } from '../rules/index.ts';
import { parseStrategy } from '../strategies/strategySpec.ts';
import type { SweepBase } from '../sweep/types.ts';

export const SCENARIO_SETS_FORMAT = 'ebike-scenario-sets';
export const SCENARIO_SETS_VERSION = 1;
/** Runs compared side by side at once (the issue's "up to four"). */
export const MAX_COMPARED_RUNS = 4;
/** Runs in one set; a set is a comparison, not a sweep (sweeps have their own page part). */
export const MAX_RUNS_PER_SET = 16;
export const MAX_SETS_PER_FILE = 200;
export const MAX_NAME_LENGTH = 120;
/** A bigger file is refused before it is parsed (a set file is a few kB). */
export const MAX_FILE_BYTES = 2_000_000;

export interface ScenarioRun extends SweepBase {
  label: string;
  /** Custom rules by name, for a strategy 'rule:NAME' (docs/rules.md). */
  rules?: Record<string, string>;
}

export interface ScenarioSet {
  name: string;
  description?: string;
  runs: ScenarioRun[];
}

export interface ScenarioSetsFile {
  format: typeof SCENARIO_SETS_FORMAT;
  version: typeof SCENARIO_SETS_VERSION;
  sets: ScenarioSet[];
}

export class ScenarioSetError extends Error {
  override name = 'ScenarioSetError';
  constructor(
    /** Where in the file: "sets[0].runs[1].preset", or "file" for the whole. */
    readonly path: string,
    message: string,
  ) {
    super(path === 'file' ? message : `${path}: ${message}`);
  }
}

/**
 * From version k to k + 1. Version 1 is the first; a version 2 adds its step here,
 * and every older file then reads as the current version.
 */
export const MIGRATIONS: Record<number, (file: Record<string, unknown>) => Record<string, unknown>> = {};

const SETTING = new Map(SETTINGS.map((s) => [s.name, s]));
const SCENARIO_IDS = new Set(SCENARIOS.map((s) => s.id));
const ROUTE_IDS = new Set<string>(LIBRARY_ROUTES.map((r) => r.id));

export const isObject = (v: unknown): v is Record<string, unknown> => typeof v === 'object' && v !== null && !Array.isArray(v);

function text(path: string, v: unknown, max = MAX_NAME_LENGTH): string {
  if (typeof v !== 'string' || v.trim() === '') throw new ScenarioSetError(path, 'must be a non-empty text');
  if (v.length > max) throw new ScenarioSetError(path, `is ${v.length} characters long; at most ${max}`);
  return v;
}

function oneOf(path: string, v: unknown, ids: Iterable<string>, what: string): string {
  const known = [...ids];
  if (typeof v !== 'string' || !known.includes(v)) throw new ScenarioSetError(path, `${JSON.stringify(v)} is not a known ${what} (${known.join(', ')})`);
  return v;
}

/** Strategies are the sweep engine's ('off', 'descent:2%', 'keypad:0.5/1.2', 'rule:NAME', ...), read by its own parser. */
function strategy(path: string, v: unknown): string {
  if (typeof v !== 'string' || v.length > 200) throw new ScenarioSetError(path, `${JSON.stringify(v)} is not a strategy`);
  try {
    parseStrategy(v);
  } catch (e) {
    throw new ScenarioSetError(path, (e as Error).message);
  }
  return v;
}

function checkSettings(path: string, v: unknown): Record<string, number> {
  if (!isObject(v)) throw new ScenarioSetError(path, 'must be an object of setting names and numbers');
  const out: Record<string, number> = {};
  for (const [name, value] of Object.entries(v)) {
    const row = SETTING.get(name as never);
    if (!row) throw new ScenarioSetError(`${path}.${name}`, 'is not a plant setting (docs/parameters.md)');
    if (typeof value !== 'number' || !Number.isFinite(value)) throw new ScenarioSetError(`${path}.${name}`, `${JSON.stringify(value)} is not a finite number`);
    if (value < row.min || value > row.max) throw new ScenarioSetError(`${path}.${name}`, `${value} is outside ${row.min} to ${row.max}${row.unit === '1' ? '' : ` ${row.unit}`}`);
    out[name] = value;
  }
  return out;
}

const BASE_FIELDS = ['scenario', 'route', 'model', 'preset', 'strategy', 'settings'];

/** A base ride as a run or a sweep has it (scenario or route, model, preset, strategy, settings). */
export function checkBase(path: string, v: Record<string, unknown>, needRoad = true): SweepBase {
  const base: SweepBase = {};
  if (v.scenario !== undefined) base.scenario = oneOf(`${path}.scenario`, v.scenario, SCENARIO_IDS, 'scenario');
  if (v.route !== undefined) base.route = oneOf(`${path}.route`, v.route, ROUTE_IDS, 'library route');
  if (needRoad && base.scenario === undefined && base.route === undefined) throw new ScenarioSetError(path, 'names neither a scenario nor a route');
  if (base.scenario !== undefined && base.route !== undefined) throw new ScenarioSetError(path, 'names both a scenario and a route; give one');
  if (v.model !== undefined) base.model = oneOf(`${path}.model`, v.model, MODEL_IDS, 'model');
  if (v.preset !== undefined) base.preset = oneOf(`${path}.preset`, v.preset, PRESET_IDS, 'preset');
  if (v.strategy !== undefined) base.strategy = strategy(`${path}.strategy`, v.strategy);
  if (v.settings !== undefined) base.settings = checkSettings(`${path}.settings`, v.settings);
  return base;
}

/** Custom rules by name, each parsed by the rule language (a RuleError gives its line and column). */
export function checkRules(path: string, v: unknown): Record<string, string> {
  if (!isObject(v)) throw new ScenarioSetError(path, 'must be an object of rule names and sources');
  const out: Record<string, string> = {};
  for (const [name, source] of Object.entries(v)) {
    if (!/^[a-z][\w-]{0,40}$/i.test(name)) throw new ScenarioSetError(`${path}.${name}`, 'is not a rule name (a letter, then letters, digits, _ or -)');
    if (typeof source !== 'string') throw new ScenarioSetError(`${path}.${name}`, 'must be the rule\'s source text');
    try {
      parseRule(source);
    } catch (e) {
      throw new ScenarioSetError(`${path}.${name}`, (e as Error).message);
    }
    out[name] = source;
  }
  return out;
}

function checkRun(path: string, v: unknown): ScenarioRun {
  if (!isObject(v)) throw new ScenarioSetError(path, 'must be an object { label, scenario | route, model, preset, strategy, settings, rules }');
  const run: ScenarioRun = { label: text(`${path}.label`, v.label), ...checkBase(path, v) };
  if (v.rules !== undefined) run.rules = checkRules(`${path}.rules`, v.rules);
  const rule = /^rule:(.*)$/.exec(run.strategy ?? '');
  if (rule && !(run.rules && Object.prototype.hasOwnProperty.call(run.rules, rule[1]))) throw new ScenarioSetError(`${path}.strategy`, `${run.strategy} names a rule the run does not give in rules`);
  const unknown = Object.keys(v).filter((k) => k !== 'label' && k !== 'rules' && !BASE_FIELDS.includes(k));
  if (unknown.length) throw new ScenarioSetError(`${path}.${unknown[0]}`, 'is not a field of a run');
  return run;
}

export function checkScenarioSet(path: string, v: unknown): ScenarioSet {
  if (!isObject(v)) throw new ScenarioSetError(path, 'must be an object { name, runs }');
  const set: ScenarioSet = { name: text(`${path}.name`, v.name), runs: [] };
  if (v.description !== undefined) set.description = text(`${path}.description`, v.description, 2000);
  if (!Array.isArray(v.runs) || v.runs.length === 0) throw new ScenarioSetError(`${path}.runs`, 'must be a list of at least one run');
  if (v.runs.length > MAX_RUNS_PER_SET) throw new ScenarioSetError(`${path}.runs`, `has ${v.runs.length} runs; at most ${MAX_RUNS_PER_SET}`);
  set.runs = v.runs.map((r, k) => checkRun(`${path}.runs[${k}]`, r));
  return set;
}

/** The file's version after migration, or the reason it cannot be read. */
function migrate(file: Record<string, unknown>): Record<string, unknown> {
  const version = file.version;
  if (typeof version !== 'number' || !Number.isInteger(version) || version < 1) {
    throw new ScenarioSetError('version', `${JSON.stringify(version)} is not a format version (a whole number from 1)`);
  }
  if (version > SCENARIO_SETS_VERSION) {
    throw new ScenarioSetError(
      'file',
      `this file is scenario-set format version ${version}, written by a newer simulator; this page reads versions up to ${SCENARIO_SETS_VERSION}. Nothing was imported.`,
    );
  }
  let out = file;
  for (let v = version; v < SCENARIO_SETS_VERSION; v++) out = { ...MIGRATIONS[v](out), version: v + 1 };
  return out;
}

/** A checked file, or a ScenarioSetError naming the first problem. */
export function parseScenarioSets(textIn: string): ScenarioSet[] {
  if (textIn.length > MAX_FILE_BYTES) throw new ScenarioSetError('file', `the file is ${textIn.length} bytes; a scenario-set file is at most ${MAX_FILE_BYTES}`);
  let raw: unknown;
  try {
    raw = JSON.parse(textIn);
  } catch (e) {
    throw new ScenarioSetError('file', `not valid JSON (${(e as Error).message}); nothing was imported`);
  }
  if (!isObject(raw)) throw new ScenarioSetError('file', 'a scenario-set file is a JSON object { format, version, sets }');
  if (raw.format !== SCENARIO_SETS_FORMAT) {
    throw new ScenarioSetError('format', `${JSON.stringify(raw.format)} is not "${SCENARIO_SETS_FORMAT}": this is not a scenario-set file`);
  }
  const file = migrate(raw);
  if (!Array.isArray(file.sets)) throw new ScenarioSetError('sets', 'must be a list of sets');
  if (file.sets.length > MAX_SETS_PER_FILE) throw new ScenarioSetError('sets', `has ${file.sets.length} sets; at most ${MAX_SETS_PER_FILE}`);
  return file.sets.map((s, k) => checkScenarioSet(`sets[${k}]`, s));
}

export function serializeScenarioSets(sets: readonly ScenarioSet[]): string {
  const file: ScenarioSetsFile = { format: SCENARIO_SETS_FORMAT, version: SCENARIO_SETS_VERSION, sets: sets.map((s) => structuredClone(s)) };
  return `${JSON.stringify(file, null, 2)}\n`;
}

/**
 * The library after an import: new names are added; a name already there gets " (2)",
 * " (3)", ... so nothing the user had is overwritten.
 */
export function mergeSets(have: readonly ScenarioSet[], incoming: readonly ScenarioSet[]): ScenarioSet[] {
  const names = new Set(have.map((s) => s.name));
  const out = [...have];
  for (const s of incoming) {
    let name = s.name;
    for (let k = 2; names.has(name); k++) name = `${s.name} (${k})`;
    names.add(name);
    out.push({ ...s, name });
  }
  return out;
}
