/**
 * The plant's models as data: which settings each reads, which outputs and series columns
 * mean something for it, and how to make one. Scheduler, run summary, CLI and dashboard
 * take a ModelDescription instead of importing the thesis plant's tables, so a model added
 * to native/plant.h needs one entry here.
 */
import { OUTPUTS, SERIES_COLUMNS, SETTINGS } from './plantLayout.generated.ts';
import { Plant, type OutputName, type SeriesColumn, type Settings } from './plant.ts';
import type { EbikeCore } from './wasm/ebikeCore.ts';

export const MODEL_IDS = ['thesis', 'corrected', 'road'] as const;
export type ModelId = (typeof MODEL_IDS)[number];

export type SettingInfo = (typeof SETTINGS)[number];

/** The dashboard's default: the one meant for real routes. */
export const DEFAULT_MODEL_ID: ModelId = 'road';

export interface ModelDescription {
  id: ModelId;
  /** The value of the model_variant setting. */
  variant: number;
  label: string;
  /** What it leaves out, shown beside its name. */
  caveat: string;
  /** The settings whose models mask includes this model, in table order. */
  settings: readonly SettingInfo[];
  outputs: readonly OutputName[];
  seriesColumns: readonly SeriesColumn[];
  /** A plant of this model: model_variant first, then the settings, then a reset. */
  create(core: EbikeCore, settings?: Settings): Plant;
}

/** The series the thesis variants recorded before the road model: time to drive mode. */
const THESIS_SERIES: readonly SeriesColumn[] = SERIES_COLUMNS.slice(0, SERIES_COLUMNS.indexOf('drive_mode') + 1);
/** Outputs from soc on exist for the road model only (native/plant.h lists them after events). */
const THESIS_OUTPUTS: readonly OutputName[] = OUTPUTS.slice(0, OUTPUTS.indexOf('soc'));

function describe(
  id: ModelId,
  variant: number,
  label: string,
  caveat: string,
  outputs: readonly OutputName[],
  seriesColumns: readonly SeriesColumn[],
): ModelDescription {
  const bit = 1 << variant;
  return {
    id,
    variant,
    label,
    caveat,
    settings: SETTINGS.filter((s) => (s.models & bit) !== 0),
    outputs,
    seriesColumns,
    create(core, settings = {}) {
      const plant = new Plant(core);
      try {
        // model_variant first: the road model's cross-field checks depend on which model reads the values.
        plant.set('model_variant', variant);
        const { model_variant: _ignored, ...rest } = settings;
        plant.setMany(rest);
        plant.reset();
        return plant;
      } catch (e) {
        plant.destroy();
        throw e;
      }
    },
  };
}

export const MODELS: Record<ModelId, ModelDescription> = {
  thesis: describe(
    'thesis',
    0,
    'Thesis (figures 4.15/4.16, as printed)',
    'no air drag, a constant pedal torque; α = 4.971 N·m/A and Re = 20 Ω as printed; the weight in N inside bt',
    THESIS_OUTPUTS,
    THESIS_SERIES,
  ),
  corrected: describe(
    'corrected',
    1,
    'Thesis, mass in kg',
    'no air drag, a constant pedal torque; α and Re as printed',
    THESIS_OUTPUTS,
    THESIS_SERIES,
  ),
  road: describe(
    'road',
    2,
    'Road (drag, rider, motor, controller, battery)',
    'no tyre slip, cornering or traffic; the hub motor is a DC machine and the battery one RC pair',
    OUTPUTS,
    SERIES_COLUMNS,
  ),
};

export function isModelId(id: string): id is ModelId {
  return (MODEL_IDS as readonly string[]).includes(id);
}

/** The model of this id; an unknown id is a RangeError naming the choices. */
export function modelById(id: string): ModelDescription {
  if (!isModelId(id)) throw new RangeError(`model: "${id}" is not one of ${MODEL_IDS.join(', ')}`);
  return MODELS[id];
}

/** The model of a model_variant value (a plant's own setting). */
export function modelOfVariant(variant: number): ModelDescription {
  const m = MODEL_IDS.map((id) => MODELS[id]).find((d) => d.variant === variant);
  if (!m) throw new RangeError(`model_variant: ${variant} is not one of ${MODEL_IDS.map((id) => MODELS[id].variant).join(', ')}`);
  return m;
}

/** A setting's name read by this model. */
export function modelReads(model: ModelDescription, name: string): boolean {
  return model.settings.some((s) => s.name === name);
}
