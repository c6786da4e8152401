/**
 * A ride as the scheduler is given it (possibly through postMessage, so untyped until checked):
 * the settings by name, the model, the road and what the summary should record. Every refusal
 * is a SchedulerInputError naming the field.
 */
import { isModelId, MODEL_IDS, modelOfVariant, MODELS, type ModelDescription, type ModelId } from './models.ts';
import { SETTINGS } from './plantLayout.generated.ts';
import type { SettingName, Settings } from './plant.ts';
import type { RideRoad } from './rideRoad.ts';
import { checkGradeTable, type GradeTable } from './routes.ts';
import type { RouteInfo } from './run.ts';
import { SchedulerInputError } from './schedulerInputError.ts';

/**
 * A ride: plant settings by name (docs/parameters.md) and the road. model picks the model
 * (default: the one settings.model_variant names); preset and route are recorded in the summary.
 */
export interface RideSpec extends RideRoad {
  settings: Settings;
  model?: ModelId;
  preset?: string;
  route?: RouteInfo;
}

const settingNames = new Set<string>(SETTINGS.map((s) => s.name));

export function finiteArray(field: string, value: unknown): number[] {
  if (!Array.isArray(value)) throw new SchedulerInputError(field, `${field} must be an array of numbers`);
  value.forEach((v, i) => {
    if (typeof v !== 'number' || !Number.isFinite(v)) {
      throw new SchedulerInputError(field, `${field}[${i}] is not a finite number (${JSON.stringify(v)})`);
    }
  });
  return value as number[];
}

/** Values arrive from postMessage untyped; the plant would coerce a string, so refuse it here. */
export function settingEntries(settings: unknown): [SettingName, number][] {
  if (typeof settings !== 'object' || settings === null || Array.isArray(settings)) {
    throw new SchedulerInputError('settings', 'settings must be an object of setting names and numbers');
  }
  return Object.entries(settings).map(([name, value]) => {
    if (!settingNames.has(name)) throw new SchedulerInputError(name, `unknown setting "${name}"`);
    if (typeof value !== 'number') {
      throw new SchedulerInputError(name, `${name}: ${JSON.stringify(value)} is not a number`);
    }
    return [name as SettingName, value];
  });
}

function optionalArray(field: string, value: unknown): number[] | undefined {
  return value === undefined ? undefined : finiteArray(field, value).slice();
}

/** The road beyond the grade, as it may arrive from postMessage. */
function checkRoad(ride: RideSpec, grade: GradeTable): RideRoad {
  const road: RideRoad = { grade };
  if (ride.length_m !== undefined) {
    if (typeof ride.length_m !== 'number' || !(ride.length_m > 0) || !Number.isFinite(ride.length_m)) {
      throw new SchedulerInputError('length_m', `length_m: ${JSON.stringify(ride.length_m)} is not a positive finite distance`);
    }
    road.length_m = ride.length_m;
  }
  for (const key of ['heading', 'surface'] as const) {
    const t = ride[key] as Record<string, unknown> | undefined;
    if (t === undefined) continue;
    if (typeof t !== 'object' || t === null) throw new SchedulerInputError(key, `${key} must be an object of arrays`);
    const y = key === 'heading' ? 'heading_rad' : 'crr';
    const x = optionalArray(`${key}.distance_m`, t.distance_m) ?? [];
    const v = optionalArray(`${key}.${y}`, t[y]) ?? [];
    if (x.length !== v.length) throw new SchedulerInputError(key, `${key}: ${x.length} distances but ${v.length} values`);
    if (key === 'heading') road.heading = { distance_m: x, heading_rad: v };
    else road.surface = { distance_m: x, crr: v };
  }
  const stops = optionalArray('stops_m', ride.stops_m);
  if (stops) road.stops_m = stops;
  return road;
}

/** Which of the road's tables a plant refusal is about (its message starts with the table's name). */
export function roadField(message: string): string {
  if (message.startsWith('surface')) return 'surface';
  if (message.startsWith('heading')) return 'heading';
  if (message.startsWith('stops')) return 'stops_m';
  return 'grade';
}

export function resolveModel(ride: RideSpec, settings: [SettingName, number][]): ModelDescription {
  if (ride.model !== undefined) {
    if (typeof ride.model !== 'string' || !isModelId(ride.model)) {
      throw new SchedulerInputError('model', `model: ${JSON.stringify(ride.model)} is not one of ${MODEL_IDS.join(', ')}`);
    }
    return MODELS[ride.model];
  }
  const variant = settings.find(([name]) => name === 'model_variant')?.[1] ?? 0;
  try {
    return modelOfVariant(variant);
  } catch (e) {
    throw new SchedulerInputError('model_variant', (e as Error).message);
  }
}

/** The checked ride: its model, its settings in the order given, and its road. */
export interface CheckedRide {
  model: ModelDescription;
  settings: [SettingName, number][];
  road: RideRoad;
  preset?: string;
  route?: RouteInfo;
}

export function checkRideSpec(ride: RideSpec): CheckedRide {
  if (typeof ride !== 'object' || ride === null || typeof ride.grade !== 'object' || ride.grade === null) {
    throw new SchedulerInputError('grade', 'a ride needs settings and a grade table { distance_m, angle_rad }');
  }
  const grade = {
    distance_m: finiteArray('grade.distance_m', ride.grade.distance_m).slice(),
    angle_rad: finiteArray('grade.angle_rad', ride.grade.angle_rad).slice(),
  };
  checkGradeTable(grade, 'grade');
  const road = checkRoad(ride, grade);
  const settings = settingEntries(ride.settings);
  const model = resolveModel(ride, settings);
  if (ride.preset !== undefined && typeof ride.preset !== 'string') {
    throw new SchedulerInputError('preset', `preset: ${JSON.stringify(ride.preset)} is not a name`);
  }
  return {
    model,
    settings,
    road,
    ...(ride.preset !== undefined ? { preset: ride.preset } : {}),
    ...(ride.route !== undefined ? { route: { ...ride.route } } : {}),
  };
}
