/**
 * A measured rest voltage as a state of charge, for the road model's start_soc: the pack's
 * open-circuit curve (plant_battery_ocv, with the plant's present chemistry and cell counts)
 * rises with the state of charge, so bisection finds the one soc whose OCV is the voltage.
 */
import type { Plant } from './plant.ts';

/** To 1e-12 in soc: far below any voltmeter's resolution. */
const SOC_TOL = 1e-12;

export function socForRestVoltage(plant: Plant, voltage_v: number): number {
  const empty = plant.batteryOcv(0);
  const full = plant.batteryOcv(1);
  if (!(voltage_v >= empty && voltage_v <= full)) {
    throw new RangeError(
      `start voltage ${voltage_v} V is outside this pack's open-circuit range ${empty.toFixed(2)} V (empty) to ${full.toFixed(2)} V (full)`,
    );
  }
  let lo = 0;
  let hi = 1;
  while (hi - lo > SOC_TOL) {
    const mid = (lo + hi) / 2;
    if (plant.batteryOcv(mid) < voltage_v) lo = mid;
    else hi = mid;
  }
  return (lo + hi) / 2;
}
