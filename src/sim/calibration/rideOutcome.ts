/**
 * One road-model ride reduced to what a ride app reports (distance, moving average, maximum speed, duration)
 * plus the battery's side of it. The apps' "average speed" excludes time stood still, so the moving time is
 * the ride's time less the dwell at every stop sign made.
 */
import { MODELS } from '../models.ts';
import { outputId, STATUS, type OutputName, type PlantStatus, type Settings } from '../plant.ts';
import { applyRoad, type RideRoad } from '../rideRoad.ts';
import { J_PER_WH, mpsToMph, mToMi } from '../units.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';

export interface RideOutcome {
  stop_reason: PlantStatus;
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

/** The road as the ride apps measured it, or (no route end) going on flat until the cut-off. */
export function withoutEnd(road: RideRoad): RideRoad {
  const { length_m: _end, ...rest } = road;
  return rest;
}

export function rideOutcome(core: EbikeCore, settings: Settings, road: RideRoad): RideOutcome {
  const plant = MODELS.road.create(core, settings);
  try {
    applyRoad(plant, road);
    plant.reset();
    plant.advanceAdaptive();
    if (plant.status === 'numeric-error') throw new Error(`road model: ${plant.error()}`);
    const o = plant.outputs;
    const r = (name: OutputName) => o[outputId(name)];
    const duration_s = r('time_s');
    const moving_s = duration_s - r('stops_made') * plant.get('rider_stop_dwell_s');
    return {
      stop_reason: STATUS[r('status')],
      distance_mi: mToMi(r('distance_m')),
      duration_min: duration_s / 60,
      moving_min: moving_s / 60,
      moving_avg_mph: mpsToMph(r('distance_m') / moving_s),
      max_mph: mpsToMph(r('max_speed_mps')),
      final_voltage_v: r('voltage_v'),
      min_voltage_v: r('min_voltage_v'),
      final_ocv_v: r('battery_ocv_v'),
      start_soc: plant.get('start_soc'),
      final_soc: r('soc'),
      stops_made: r('stops_made'),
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
