/**
 * The run kept for compare ("Keep run for compare"), kept across reloads in localStorage beside
 * the settings (src/ui/dashboardState.ts), so a reload mid-ride does not lose it (docs/app-shell.md,
 * "What a reload keeps").
 *
 * What is stored is what the run's record is made of, not the record: the plant's outputs by name
 * (the summary is rebuilt from them with summarizeOutputs, exactly as the live page builds it, so a
 * stored summary can never disagree with its own numbers), the settings it used, its mid-ride
 * changes, and its chart samples (at most MAX_KEPT_SAMPLES, the chart's own bound per trace).
 *
 * Limits: the stored text is at most MAX_KEPT_RUN_CHARS characters (samples are thinned further to
 * fit); a longer text, one that is not JSON, another format version, or a value that does not check
 * out is not restored: the page says so (`note`) and the text is set aside under UNREADABLE_KEY,
 * never overwritten. Parsing is O(text length).
 */
import { OUTPUTS, SETTINGS } from '../../sim/plantLayout.generated.ts';
import { summarizeOutputs, type Integrator } from '../../sim/run.ts';
import { MODELS, modelById, type ModelId } from '../bike/catalog.ts';
import type { Sample } from '../liveCharts.ts';
import type { RunRecord } from '../summaryView.ts';

export const KEPT_RUN_KEY = 'ebike-dashboard/kept-run';
export const UNREADABLE_KEY = 'ebike-dashboard/kept-run.unreadable';
export const KEPT_RUN_FORMAT = 'ebike-kept-run';
export const KEPT_RUN_VERSION = 1;
/** About 0.5 MB of UTF-16 in localStorage (its quota is a few MB per origin, shared with the route). */
export const MAX_KEPT_RUN_CHARS = 256 * 1024;
/** The live chart keeps at most this many points per trace (liveCharts.ts MAX_POINTS_PER_TRACE). */
export const MAX_KEPT_SAMPLES = 800;
const MAX_CHANGES = 2000;
const MAX_TEXT = 500;

export const SAMPLE_COLUMNS = ['time_s', 'distance_m', 'speed_mps', 'pedal_rpm', 'voltage_v', 'current_a', 'soc', 'motor_temp_c', 'rider_state'] as const satisfies readonly (keyof Sample)[];

export interface KeptRun {
  label: string;
  record: RunRecord;
  /** The run's chart samples, for the dashed overlay. */
  samples: Sample[];
  integrator: Integrator;
}

export interface LoadedKeptRun {
  kept?: KeptRun;
  /** Why a stored run was not restored, naming the problem; absent when there was none or it was restored. */
  note?: string;
}

const SETTING_NAMES = new Set<string>(SETTINGS.map((s) => s.name));

/** Every n-th sample, keeping the ends, so that at most max remain. */
function thin<T>(rows: T[], max: number): T[] {
  if (rows.length <= max) return rows;
  if (max < 2) return rows.slice(rows.length - max);
  const step = (rows.length - 1) / (max - 1);
  return Array.from({ length: max }, (_, k) => rows[Math.round(k * step)]);
}

function stored(k: KeptRun, samples: Sample[]): string {
  const r = k.record;
  return JSON.stringify({
    format: KEPT_RUN_FORMAT,
    version: KEPT_RUN_VERSION,
    label: k.label,
    model: r.model,
    integrator: k.integrator,
    preset: r.preset,
    route: r.route,
    outputs: Object.fromEntries(OUTPUTS.map((name, i) => [name, r.outputs[i]])),
    settings: r.settings,
    pending: r.pending,
    changes: r.changes,
    board: r.board === true,
    samples: { columns: SAMPLE_COLUMNS, rows: samples.map((s) => SAMPLE_COLUMNS.map((c) => s[c])) },
  });
}

/** The stored text, its samples thinned until it fits MAX_KEPT_RUN_CHARS; undefined when even none would not fit. */
export function serializeKeptRun(k: KeptRun): string | undefined {
  let samples = thin(k.samples, MAX_KEPT_SAMPLES);
  for (;;) {
    const text = stored(k, samples);
    if (text.length <= MAX_KEPT_RUN_CHARS) return text;
    if (samples.length === 0) return undefined;
    samples = thin(samples, Math.floor(samples.length / 2));
  }
}

const isObject = (v: unknown): v is Record<string, unknown> => typeof v === 'object' && v !== null && !Array.isArray(v);
const isText = (v: unknown): v is string => typeof v === 'string' && v.length <= MAX_TEXT;

class Refused extends Error {}
const refuse = (what: string): never => {
  throw new Refused(what);
};

function numbers(v: unknown, what: string): Record<string, number> {
  if (!isObject(v)) refuse(`${what} is not an object of numbers`);
  const out: Record<string, number> = {};
  for (const [name, x] of Object.entries(v as Record<string, unknown>)) {
    if (!SETTING_NAMES.has(name)) refuse(`${what}.${name} is not a setting of this simulator`);
    if (typeof x !== 'number' || !Number.isFinite(x)) refuse(`${what}.${name}: ${JSON.stringify(x)} is not a finite number`);
    out[name] = x as number;
  }
  return out;
}

function checkKept(raw: unknown): KeptRun {
  if (!isObject(raw) || raw.format !== KEPT_RUN_FORMAT) refuse(`it is not a kept run (format "${KEPT_RUN_FORMAT}")`);
  const s = raw as Record<string, unknown>;
  if (s.version !== KEPT_RUN_VERSION) {
    refuse(`it was saved in kept-run format version ${JSON.stringify(s.version)}, and this page reads version ${KEPT_RUN_VERSION}`);
  }
  if (!isText(s.label)) refuse('label is not a short text');
  if (!MODELS.some((m) => m.id === s.model)) refuse(`model ${JSON.stringify(s.model)} is not one of ${MODELS.map((m) => m.id).join(', ')}`);
  const model = modelById(s.model as ModelId);
  if (s.integrator !== 'fixed' && s.integrator !== 'adaptive') refuse(`integrator ${JSON.stringify(s.integrator)} is not fixed or adaptive`);
  if (s.preset !== undefined && !isText(s.preset)) refuse('preset is not a short text');
  if (!isText(s.route)) refuse('route is not a short text');
  if (!isObject(s.outputs)) refuse('outputs is not an object of numbers');
  const byName = s.outputs as Record<string, unknown>;
  const outputs = Float64Array.from(OUTPUTS, (name) => {
    const x = byName[name];
    // NaN is stored as null by JSON: the numeric core never emits one, so either is a damaged store.
    if (typeof x !== 'number' || !Number.isFinite(x)) refuse(`outputs.${name}: ${x === undefined ? 'missing' : `${JSON.stringify(x)} is not a finite number`}`);
    return x as number;
  });
  const settings = numbers(s.settings, 'settings');
  const pending = s.pending === undefined ? undefined : numbers(s.pending, 'pending');
  if (!Array.isArray(s.changes) || s.changes.length > MAX_CHANGES || !s.changes.every(isText)) refuse(`changes is not a list of at most ${MAX_CHANGES} short texts`);
  if (s.board !== undefined && typeof s.board !== 'boolean') refuse('board is not true or false');
  const sam = s.samples;
  if (!isObject(sam) || !Array.isArray(sam.columns) || sam.columns.join() !== SAMPLE_COLUMNS.join()) refuse(`samples.columns is not ${SAMPLE_COLUMNS.join(', ')}`);
  const rows = (sam as Record<string, unknown>).rows;
  if (!Array.isArray(rows) || rows.length > MAX_KEPT_SAMPLES) refuse(`samples.rows is not a list of at most ${MAX_KEPT_SAMPLES} rows`);
  const samples = (rows as unknown[]).map((row, k) => {
    if (!Array.isArray(row) || row.length !== SAMPLE_COLUMNS.length || !row.every((x) => typeof x === 'number' && Number.isFinite(x))) {
      refuse(`samples.rows[${k}] is not ${SAMPLE_COLUMNS.length} finite numbers`);
    }
    return Object.fromEntries(SAMPLE_COLUMNS.map((c, j) => [c, (row as number[])[j]])) as unknown as Sample;
  });
  const integrator = s.integrator as Integrator;
  const record: RunRecord = {
    summary: summarizeOutputs(outputs, model.variant, integrator),
    outputs,
    model: model.id,
    preset: s.preset as string | undefined,
    route: s.route as string,
    settings,
    pending,
    changes: (s.changes as string[]).slice(),
    road: model.id === 'road',
    board: s.board === true,
  };
  return { label: s.label as string, record, samples, integrator };
}

/** The stored text read back, or why it cannot be (a sentence the page shows). */
export function parseKeptRun(text: string): LoadedKeptRun {
  const why = (reason: string) => ({ note: `The kept run from before the reload was not restored: ${reason}.` });
  if (text.length > MAX_KEPT_RUN_CHARS) return why(`it is ${text.length} characters, over the limit of ${MAX_KEPT_RUN_CHARS}`);
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch (e) {
    return why(`it is not valid JSON (${(e as Error).message})`);
  }
  try {
    return { kept: checkKept(raw) };
  } catch (e) {
    if (e instanceof Refused) return why(e.message);
    throw e;
  }
}

/** Stores the kept run; returns a note when it could not be (too large, or the storage refused it). */
export function saveKeptRun(k: KeptRun, storage: Storage | undefined = globalThis.localStorage): string | undefined {
  const text = serializeKeptRun(k);
  if (text === undefined) return `The kept run is too large to keep across a reload (over ${MAX_KEPT_RUN_CHARS} characters); it is kept until the page closes.`;
  try {
    storage?.setItem(KEPT_RUN_KEY, text);
    return undefined;
  } catch (e) {
    return `The kept run could not be stored for a reload (${(e as Error).message}); it is kept until the page closes.`;
  }
}

/** The stored run, if there is one that checks out; one that does not is set aside under UNREADABLE_KEY, and said. */
export function loadKeptRun(storage: Storage | undefined = globalThis.localStorage): LoadedKeptRun {
  let text: string | null | undefined;
  try {
    text = storage?.getItem(KEPT_RUN_KEY);
  } catch {
    return { note: 'The kept run from before the reload could not be read (the browser refused the storage).' };
  }
  if (!text) return {};
  const loaded = parseKeptRun(text);
  if (!loaded.kept) {
    try {
      storage?.setItem(UNREADABLE_KEY, text);
      storage?.removeItem(KEPT_RUN_KEY);
      loaded.note += ` Its text is set aside under "${UNREADABLE_KEY}".`;
    } catch {
      // A full quota: the text stays where it is, and is read (and refused) again next time.
    }
  }
  return loaded;
}
