/**
 * The sweep engine's contract: a sweep is a base ride plus a sampling (a grid, or a random or
 * Latin-hypercube sample) over named inputs; each point is one stateless job, run by a worker
 * to a summary. Everything here is plain data, so a spec travels through postMessage, a share
 * link, a JSON file or a shell pipe unchanged.
 *
 * Axis and range names are plant settings (docs/parameters.md: 'rider_mass_kg', 'gear_ratio',
 * 'cda_m2', 'battery_capacity_ah', ...) or one of SPECIAL_AXES. 'drive_mode' takes a mode's
 * name ('battery', 'regen', 'manual', 'open') or its number. docs/sweeps.md has the details.
 */
import type { PlausibilityFlag } from '../plausibility.ts';
import type { RideRoad } from '../rideRoad.ts';
import type { RouteInfo, RunSummary } from '../run.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';

export type SweepValue = number | string;

/** Inputs that are not plant settings. 'start_rest_voltage_v' is the CLI's --start-voltage-v for the road model. */
export const SPECIAL_AXES = ['preset', 'route', 'scenario', 'strategy', 'model', 'drive_mode', 'start_rest_voltage_v'] as const;
export type SpecialAxis = (typeof SPECIAL_AXES)[number];

/** A grid axis: a setting name (e.g. 'rider_mass_kg', 'gear_ratio', 'cda_m2'), or a SPECIAL_AXES name. */
export interface SweepAxis {
  name: string;
  values: SweepValue[];
}
/** A continuous range for random and Latin-hypercube sampling (uniform in [lo, hi]). */
export interface SweepRange {
  name: string;
  lo: number;
  hi: number;
}
export type SweepSampling =
  | { kind: 'grid'; axes: SweepAxis[] }
  | { kind: 'random' | 'lhs'; ranges: SweepRange[]; count: number; seed: number; fixed?: SweepAxis[] };

/**
 * What every point shares before its own inputs apply. scenario: a thesis scenario id (its road,
 * and for the road model its mode and gear); route: a library route id (public/routes) instead;
 * model: 'thesis' | 'corrected' | 'road' (default as the CLI: thesis with a scenario, else road);
 * preset: the road model's bike; strategy: a regeneration strategy (docs/sweeps.md).
 */
export interface SweepBase {
  scenario?: string;
  model?: string;
  preset?: string;
  route?: string;
  strategy?: string;
  settings?: Record<string, number>;
}

export interface SweepSpec {
  version: 1;
  base: SweepBase;
  sampling: SweepSampling;
  /** A job running longer than this is abandoned (its worker replaced) and reported failed. Default 30 000. */
  timeout_ms?: number;
  /** Sources of custom rules by name, for strategies 'rule:NAME' (workers read no files). */
  rules?: Record<string, string>;
}

export interface SweepPoint {
  index: number;
  inputs: Record<string, SweepValue>;
}

export interface SweepMetrics {
  distance_mi: number;
  time_s: number;
  /** Battery energy out minus in, Wh. */
  energy_wh: number;
  /** null where the ride went under 0.01 mi. */
  wh_per_mi: number | null;
  regenerated_wh: number;
  final_voltage_v: number;
  stop_reason: string;
}

export type SweepOutcome =
  | {
      index: number;
      inputs: Record<string, SweepValue>;
      ok: true;
      metrics: SweepMetrics;
      summary: RunSummary;
      /**
       * plausibilityFlags(summary) (src/sim/plausibility.ts): e.g. a range the low-voltage cut-off ended with
       * charge left. Every sweep point has it; outcomes made elsewhere (a scenario set's own rides) may not.
       */
      plausibility_flags?: PlausibilityFlag[];
    }
  | { index: number; inputs: Record<string, SweepValue>; ok: false; error: string; field?: string };

export interface SweepProgress {
  done: number;
  failed: number;
  total: number;
  elapsed_s: number;
  /** null until a run has finished. */
  eta_s: number | null;
}

export interface SweepShard {
  /** 1-based: shard i of n takes the points whose index ≡ i − 1 (mod n). */
  i: number;
  n: number;
}

/** A road a sweep rides, resolved by the pool's owner (files in Node, fetch in the page) before the jobs start. */
export interface SweepRoad {
  road: RideRoad;
  route: RouteInfo;
}
/** Keyed by library route id (scenario roads under their route id). */
export type SweepRoads = Record<string, SweepRoad>;

export interface SweepOptions {
  /** Default: the machine's cores (navigator.hardwareConcurrency / os.availableParallelism()), at most the points. */
  workers?: number;
  onResult?(o: SweepOutcome): void;
  onProgress?(p: SweepProgress): void;
  shard?: SweepShard;
  /**
   * Roads given instead of loaded, by route id (e.g. a route drawn or imported in the page, or
   * one another engine parsed: a points route's grade comes from the engine's Math.sin/atan2,
   * which differ in the last bit between engines). Route ids not given are loaded as usual.
   */
  roads?: SweepRoads;
}

export interface SweepHandle {
  /** Every outcome, in point order; resolves with those finished so far when cancelled. */
  done: Promise<SweepOutcome[]>;
  /** Terminates every worker at once (within 200 ms); idempotent. */
  cancel(): void;
}

export type PlanSweep = (spec: SweepSpec, shard?: SweepShard) => SweepPoint[];
export type RunSweepPoint = (core: EbikeCore, spec: SweepSpec, point: SweepPoint, roads: SweepRoads) => SweepOutcome;

export type StartSweep = (spec: SweepSpec, opts?: SweepOptions) => SweepHandle;
