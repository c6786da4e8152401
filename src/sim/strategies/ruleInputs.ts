/**
 * A rule's inputs (src/sim/rules RULE_INPUTS, all SI) from the plant's outputs at one instant:
 *   grade = tan θ;  power = V·I;  next_stop = distance to the next stop sign ahead (1e9: none);
 *   braking  = the brake is asked for: friction force > 0, or regeneration current > 0 outside
 *              pedal charging;
 *   stopping = braking, and within the stopping distance of the next sign at the rider's planned
 *              deceleration (v² ≥ 2·a_stop·d; the plant brakes for a sign exactly then).
 * The thesis variants have no brake, stop signs or winding temperature: braking, stopping 0,
 * next_stop 1e9, motor_temp the air's 25 °C.
 */
import { DRIVE_MODES, outputId, type OutputName } from '../plant.ts';

export const NO_STOP_M = 1e9;
const MANUAL = DRIVE_MODES.indexOf('manual');

export interface RuleInputContext {
  road: boolean;
  /** Stop signs along the route, m, increasing. */
  stops_m: readonly number[];
  stopDecel_mps2: number;
}

const at = (outputs: ArrayLike<number>, name: OutputName) => outputs[outputId(name)];

export function ruleInputs(outputs: ArrayLike<number>, ctx: RuleInputContext): Record<string, number> {
  const v = at(outputs, 'speed_mps');
  const x = at(outputs, 'distance_m');
  const voltage = at(outputs, 'voltage_v');
  const current = at(outputs, 'current_a');
  let next_stop = NO_STOP_M;
  let braking = 0;
  let stopping = 0;
  if (ctx.road) {
    for (const s of ctx.stops_m) {
      if (s >= x) {
        next_stop = s - x;
        break;
      }
    }
    braking = at(outputs, 'brake_force_n') > 0 || (at(outputs, 'drive_mode') !== MANUAL && at(outputs, 'regen_current_a') > 0) ? 1 : 0;
    stopping = braking && next_stop < NO_STOP_M && v * v >= 2 * ctx.stopDecel_mps2 * next_stop * (1 - 1e-9) ? 1 : 0;
  }
  return {
    speed: v,
    grade: Math.tan(at(outputs, 'grade_rad')),
    soc: at(outputs, 'soc'),
    voltage,
    current,
    power: voltage * current,
    distance: x,
    time: at(outputs, 'time_s'),
    elevation: at(outputs, 'elevation_m'),
    accel: at(outputs, 'accel_mps2'),
    motor_temp: ctx.road ? at(outputs, 'motor_temp_c') : 25,
    next_stop,
    braking,
    stopping,
  };
}
