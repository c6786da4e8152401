/**
 * One road-model ride reduced to what a ride app reports (distance, moving average, maximum speed, duration)
 * plus the battery's side of it.
 *
 * The battery's ride ends at the first of: the controller's low-voltage cut-off (the plant stops there), the
 * route's end, or the pack running empty (state of charge 0), found on a 1 s series and interpolated in the
 * state of charge so that it moves smoothly with the parameters. With the end-of-discharge knee
 * (battery_cell_rpol_ohm, road_battery.h) the loaded voltage reaches a lead-acid pack's cut-off before it is
 * empty; the empty pack remains for a knee set to 0 (then the motor stops and the rider walks).
 * The apps' "average speed" excludes time stood still, so the moving time is the time less the dwell at
 * each stop sign passed.
 */
import { MODELS } from '../models.ts';
import { outputId, STATUS, type OutputName, type PlantStatus, type Settings } from '../plant.ts';
import { applyRoad, type RideRoad } from '../rideRoad.ts';
import { J_PER_WH, mpsToMph, mToMi } from '../units.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';

export interface RideOutcome {
  /** 'empty' when the pack ran out before any stop the plant makes. */
  stop_reason: PlantStatus | 'empty';
  distance_mi: number;
  duration_min: number;
  moving_min: number;
  moving_avg_mph: number;
  max_mph: number;
  final_voltage_v: number;
  min_voltage_v: number;
  final_ocv_v: number;
  start_soc: number;
  final_soc: number;
  stops_made: number;
  walk_time_s: number;
  battery_out_wh: number;
  battery_in_wh: number;
  regen_energy_wh: number;
  rider_work_wh: number;
  max_motor_temp_c: number;
  energy_balance_rel_error: number;
}

/** The road as the ride apps measured it, or (no route end) going on flat until the pack gives out. */
export function withoutEnd(road: RideRoad): RideRoad {
  const { length_m: _end, ...rest } = road;
  return rest;
}

/** Long enough for any of the road tests, short enough that a dead pack's walk does not run on. */
const MAX_TIME_S = 5 * 3600;
const SERIES_INTERVAL_S = 1;
const EMPTY_SOC = 1e-6;

export function rideOutcome(core: EbikeCore, settings: Settings, road: RideRoad): RideOutcome {
  const plant = MODELS.road.create(core, { max_time_s: MAX_TIME_S, ...settings });
  try {
    applyRoad(plant, road);
    plant.reset();
    plant.record(SERIES_INTERVAL_S);
    plant.advanceAdaptive();
    if (plant.status === 'numeric-error') throw new Error(`road model: ${plant.error()}`);
    const o = plant.outputs;
    const r = (name: OutputName) => o[outputId(name)];
    const s = plant.series();
    const n = s.columns.length;
    const col = (name: string) => s.columns.indexOf(name as never);
    const [cT, cX, cV, cSoc, cU] = ['time_s', 'distance_m', 'speed_mps', 'soc', 'voltage_v'].map(col);
    const at = (k: number, c: number) => s.data[k * n + c];
    let end = s.rows - 1;
    let frac = 1; // the end lies frac of the way from row end−1 to row end
    let empty = false;
    for (let k = 1; k < s.rows; k++) {
      if (at(k, cSoc) <= EMPTY_SOC && at(k - 1, cSoc) > EMPTY_SOC) {
        end = k;
        frac = (at(k - 1, cSoc) - EMPTY_SOC) / (at(k - 1, cSoc) - at(k, cSoc));
        empty = true;
        break;
      }
    }
    const lerp = (c: number) => (end === 0 ? at(0, c) : at(end - 1, c) + frac * (at(end, c) - at(end - 1, c)));
    const x_m = empty ? lerp(cX) : r('distance_m');
    const t_s = empty ? lerp(cT) : r('time_s');
    let vmax = 0;
    let umin = Infinity;
    for (let k = 0; k < end; k++) {
      vmax = Math.max(vmax, at(k, cV));
      umin = Math.min(umin, at(k, cU));
    }
    vmax = empty ? Math.max(vmax, lerp(cV)) : Math.max(vmax, r('max_speed_mps'));
    const stopsPassed = empty ? (road.stops_m ?? []).filter((x) => x < x_m).length : r('stops_made');
    const moving_s = t_s - stopsPassed * plant.get('rider_stop_dwell_s');
    return {
      stop_reason: empty ? 'empty' : STATUS[r('status')],
      distance_mi: mToMi(x_m),
      duration_min: t_s / 60,
      moving_min: moving_s / 60,
      moving_avg_mph: mpsToMph(x_m / moving_s),
      max_mph: mpsToMph(vmax),
      final_voltage_v: empty ? lerp(cU) : r('voltage_v'),
      min_voltage_v: empty ? Math.min(umin, lerp(cU)) : r('min_voltage_v'),
      final_ocv_v: empty ? plant.batteryOcv(0) : r('battery_ocv_v'),
      start_soc: plant.get('start_soc'),
      final_soc: empty ? EMPTY_SOC : r('soc'),
      stops_made: stopsPassed,
      walk_time_s: r('walk_time_s'),
      battery_out_wh: r('battery_out_j') / J_PER_WH,
      battery_in_wh: r('battery_in_j') / J_PER_WH,
      regen_energy_wh: r('regen_energy_j') / J_PER_WH,
      rider_work_wh: r('pedal_work_j') / J_PER_WH,
      max_motor_temp_c: r('max_motor_temp_c'),
      energy_balance_rel_error: r('energy_balance_rel_error'),
    };
  } finally {
    plant.destroy();
  }
}

/** The state of charge whose open-circuit voltage is v (bisection on the model's own curve); 0 or 1 at the ends. */
export function socAtOcv(core: EbikeCore, settings: Settings, v: number): number {
  const plant = MODELS.road.create(core, settings);
  try {
    if (v <= plant.batteryOcv(0)) return 0;
    if (v >= plant.batteryOcv(1)) return 1;
    let lo = 0;
    let hi = 1;
    for (let k = 0; k < 60; k++) {
      const mid = (lo + hi) / 2;
      if (plant.batteryOcv(mid) < v) lo = mid;
      else hi = mid;
    }
    return (lo + hi) / 2;
  } finally {
    plant.destroy();
  }
}
