/**
 * Plausibility bounds: a number the page or the CLI shows must be physically possible, or be
 * flagged beside it with a one-line reason. The models are not changed by this: a run that
 * leaves these bounds is still reported exactly as it ran; the flag says why a reader should
 * not take that number as a bicycle's. Bounds, their sources and which are assumptions:
 * docs/plausibility.md.
 *
 *   speed        ≤ MAX_BICYCLE_SPEED_MPS   (27.8 m/s = 100 km/h)
 *   cadence      ≤ MAX_CADENCE_RPM         (200 rpm)
 *   pack voltage in [MIN_PACK_V, MAX_PACK_V] (18 V … 100 V)
 *   winding      ≤ MAX_WINDING_C           (150 °C)
 *   ride time    ≤ MAX_RIDE_DURATION_S     (24 h)
 *   a loss       ≥ −NEGATIVE_LOSS_TOLERANCE_WH (a loss is energy leaving the bike; below 0 it is not a loss)
 *   distance     a road ride ended by the low-voltage cut-off with soc > CUTOFF_CHARGE_LEFT_SOC (0.15) is the
 *                cut-off's range, not the pack's: the loaded voltage V_bus = OCV − v_rc − R·I sagged to
 *                stop_below_v under the current I while OCV(soc) was still well above it
 *
 * Each check is a pure function of the value (SI units), so the summary, the compare table, the
 * live readouts and the CLI's JSON all give the same reason for the same number.
 */
import type { RunSummary } from './run.ts';

/** 100 km/h: faster than road racing's fastest descents are ridden (assumption; docs/plausibility.md). */
export const MAX_BICYCLE_SPEED_MPS = 100 / 3.6;
/** Elite track sprinters peak near 200 rpm (assumption; docs/plausibility.md). */
export const MAX_CADENCE_RPM = 200;
/** E-bike packs: 24 V to 72 V nominal; a 20-cell Li-ion 72 V pack is 84 V full, a 24 V pack's cut-off about 20 V. */
export const MIN_PACK_V = 18;
export const MAX_PACK_V = 100;
/** The settings table's ceiling for motor_start_temp_c, under class F insulation's 155 °C. */
export const MAX_WINDING_C = 150;
/** A day: no rider pedals on without a stop for longer (assumption). */
export const MAX_RIDE_DURATION_S = 24 * 3600;
/** Half the last digit the summary shows (0.1 Wh): a loss that rounds to 0.0 is not flagged. */
export const NEGATIVE_LOSS_TOLERANCE_WH = 0.05;

/**
 * Above this charge left, a ride the low-voltage cut-off ended was ended by the sag under its load, not by
 * an empty pack. Below it the pack is near its end of discharge, where any load meets the cut-off: the road
 * model's VRLA knee (R0 + K/soc) is set so that a C/2 discharge reaches its end voltage at 5 % (docs/model.md,
 * "Battery"), the Li-ion curves fall steeply below 10 %, and the prototype's fitted pack on thesis scenario 2's
 * road meets 43.6 V at 10 % under only 2 A. 15 % clears those (assumption; docs/plausibility.md).
 */
export const CUTOFF_CHARGE_LEFT_SOC = 0.15;
/** A road steeper than this at the stop is called a climb (or a descent) in the reason. */
const CLIMB_GRADE_PCT = 1;

const kmh = (mps: number) => `${(mps * 3.6).toFixed(0)} km/h (${(mps / 0.44704).toFixed(0)} mph)`;

export function speedFlag(speed_mps: number): string | undefined {
  return Math.abs(speed_mps) > MAX_BICYCLE_SPEED_MPS
    ? `above ${kmh(MAX_BICYCLE_SPEED_MPS)}: faster than a bicycle is ridden (road racing's fastest descents, tucked on a racing bike, are reported near 100–130 km/h)`
    : undefined;
}

export function cadenceFlag(pedal_rpm: number): string | undefined {
  return Math.abs(pedal_rpm) > MAX_CADENCE_RPM
    ? `above ${MAX_CADENCE_RPM} rpm: faster than a person can pedal (track sprinters peak near 200 rpm; riders cruise at 60–100)`
    : undefined;
}

export function packVoltageFlag(voltage_v: number): string | undefined {
  if (voltage_v > MAX_PACK_V) return `above ${MAX_PACK_V} V: no e-bike pack is this high (24–72 V nominal; a 72 V Li-ion pack is 84 V full)`;
  if (voltage_v < MIN_PACK_V) return `below ${MIN_PACK_V} V: under any e-bike pack's cut-off (a 24 V pack stops near 20 V)`;
  return undefined;
}

export function windingFlag(temp_c: number): string | undefined {
  return temp_c > MAX_WINDING_C
    ? `above ${MAX_WINDING_C} °C: beyond what a hub motor's winding insulation survives (class F 155 °C); the road model has no thermal derating, so a real controller would have cut the power before this`
    : undefined;
}

export function durationFlag(time_s: number): string | undefined {
  return time_s > MAX_RIDE_DURATION_S ? `over ${MAX_RIDE_DURATION_S / 3600} h: longer than a rider pedals without a stop (the model's rider never tires)` : undefined;
}

/** A loss below zero; drag gets its physical reading (a tailwind faster than the bike pushed it). */
export function lossFlag(loss: 'drag' | string, loss_wh: number): string | undefined {
  if (!(loss_wh < -NEGATIVE_LOSS_TOLERANCE_WH)) return undefined;
  const work = `${(-loss_wh).toFixed(1)} Wh`;
  return loss === 'drag'
    ? `negative: not a loss: a tailwind faster than the bike pushed it, doing ${work} of work on it`
    : `negative: a loss cannot be below 0 (${work} gained); a numeric artefact of the ledger`;
}

/** The summary field the cut-off-with-charge-left flag is on (the distance, i.e. the range). */
export const CUTOFF_FLAG_FIELD = 'distance_m';

/** A road ride stopped by the voltage cut-off with charge left: the reason, with the numbers at the stop. */
export function cutoffChargeLeftFlag(
  s: Pick<RunSummary, 'stop_reason' | 'final_voltage_v' | 'final_current_a' | 'final_grade_rad' | 'road'>,
): string | undefined {
  if (s.stop_reason !== 'voltage-low' || !s.road || !(s.road.final_soc > CUTOFF_CHARGE_LEFT_SOC)) return undefined;
  const grade_pct = Math.tan(s.final_grade_rad) * 100;
  const where =
    grade_pct >= CLIMB_GRADE_PCT ? `on a ${grade_pct.toFixed(1)} % climb` : grade_pct <= -CLIMB_GRADE_PCT ? `on a ${(-grade_pct).toFixed(1)} % descent` : 'on the flat';
  const rest = Number.isFinite(s.road.final_ocv_v) && s.road.final_ocv_v > 0 ? ` (${s.road.final_ocv_v.toFixed(1)} V at rest)` : '';
  const sagged = grade_pct >= CLIMB_GRADE_PCT ? 'the pack sagged under load on the climb' : 'the pack sagged under load';
  return (
    `ended by the low-voltage cut-off with ${(s.road.final_soc * 100).toFixed(0)} % charge left: ` +
    `${s.final_voltage_v.toFixed(1)} V under ${s.final_current_a.toFixed(1)} A ${where}${rest}; ` +
    `${sagged}; it is not empty: this range is the cut-off's, not the battery's`
  );
}

/** One number of a run's summary outside its bound: the summary's field (dotted path), its value, why. */
export interface PlausibilityFlag {
  field: string;
  value: number;
  reason: string;
}

/** The energy ledger's terms that are losses (energy leaving the bike), thesis and road. */
export const LOSS_TERMS = [
  're_loss', 'friction_rear', 'friction_front_hub', 'rolling_loss',
  'drag', 'brakes', 'drivetrain', 'motor_copper', 'motor_iron', 'controller', 'rectifier', 'converter', 'battery_internal',
] as const;

/** Every number of the summary outside its bound, in the summary's order. */
export function plausibilityFlags(s: RunSummary): PlausibilityFlag[] {
  const out: PlausibilityFlag[] = [];
  const check = (field: string, value: number | undefined, flag: (v: number) => string | undefined) => {
    if (value === undefined || !Number.isFinite(value)) return;
    const reason = flag(value);
    if (reason) out.push({ field, value, reason });
  };
  check(CUTOFF_FLAG_FIELD, s.distance_m, () => cutoffChargeLeftFlag(s));
  check('duration_s', s.duration_s, durationFlag);
  check('final_voltage_v', s.final_voltage_v, packVoltageFlag);
  check('max_speed_mps', s.max_speed_mps, speedFlag);
  check('max_pedal_rpm', s.max_pedal_rpm, cadenceFlag);
  for (const term of LOSS_TERMS) check(`energy_wh.${term}`, s.energy_wh[term], (v) => lossFlag(term, v));
  if (s.road) {
    check('road.min_voltage_v', s.road.min_voltage_v, packVoltageFlag);
    check('road.max_motor_temp_c', s.road.max_motor_temp_c, windingFlag);
  }
  return out;
}

/** The reason a summary field is flagged, or undefined. */
export const flagOfField = (flags: readonly PlausibilityFlag[], field: string): string | undefined => flags.find((f) => f.field === field)?.reason;
