/**
 * How each road test is ridden in the model: the prototype preset, the rider's choices the thesis states or
 * the project assumes (each with its reason), and the fitted parameters. Shared by `npm run calibrate`,
 * its report and the tests, so that they ride exactly the same thing.
 */
import { CALIBRATED_PROTOTYPE } from '../calibratedPrototype.ts';
import type { Settings } from '../plant.ts';
import { presetSettings } from '../presets.ts';
import type { RideRoad } from '../rideRoad.ts';
import type { Route } from '../routes.ts';
import { SETTINGS } from '../plantLayout.generated.ts';
import { MPS_PER_MPH } from '../units.ts';
import type { FitParameter } from './fit.ts';
import { ROAD_TEST_1_FACTS } from './roadTests.ts';

/**
 * The fitted parameters, and why these three. Not crr: with three observables it is degenerate with the
 * pack's loss (both only move the energy per mile, hence the distance) and with the drag area (both set the
 * descent speed), so it stays at the bicycle-tyre value of the settings table (0.0065). Not the capacity: the
 * pack is four B.B. Battery 12 V 10 Ah blocks, so it stays at their rated 10 A·h (20 h rate, Peukert 1.15).
 */
export const FIT_PARAMETERS: readonly FitParameter[] = [
  {
    name: 'cda_m2',
    initial: 0.55,
    min: 0.1,
    max: 3,
    unit: 'm²',
    why:
      'the maximum (21.7 mph) is reached coasting down the steepest descent above the rider\'s cruising speed, where ' +
      'gravity is balanced by drag (∝ v²) and rolling; drag decides it',
  },
  {
    name: 'rider_target_speed_mps',
    initial: 4.5,
    min: 2,
    max: 12,
    unit: 'm/s',
    why:
      'the cruising speed the rider held by easing off the throttle. At full throttle the preset rides test drive 1 at about ' +
      'twice the measured average (before the fit, below), and slowing it to 10.1 mph by drag or rolling alone would take a ' +
      'drag area or rolling coefficient many times any bicycle\'s; the 10.1 mph average is the rider\'s choice in city ' +
      'traffic, which the average then measures',
  },
  {
    name: 'battery_cell_rpol_ohm',
    initial: 0.001875,
    min: 0,
    max: 0.012,
    unit: 'Ω',
    why:
      'the one loss term, the pack\'s: test 1 ends at the controller\'s 43.6 V cut-off on the loaded terminal voltage, ' +
      'which the end-of-discharge knee (polarization resistance K/soc) brings down; K sets how far before empty that is, ' +
      'hence the distance. Nothing in the thesis measures it (the default is a fresh block\'s datasheet knee; the pack\'s ' +
      'age and rate are unknown), whereas the capacity is the blocks\' rating, the motor\'s no-load loss is measured ' +
      '(§4.3.2), and drivetrain and controller efficiencies would only rescale the energy per mile, not where the voltage gives out',
  },
];

/** The prototype preset before calibration: its fitted keys back at the settings table's defaults. */
export function uncalibratedPrototype(): Settings {
  const s = presetSettings('prototype');
  for (const p of FIT_PARAMETERS) s[p.name] = SETTINGS.find((x) => x.name === p.name)!.default;
  return s;
}

export const fitted = (values: readonly number[]): Settings =>
  Object.fromEntries(FIT_PARAMETERS.map((p, i) => [p.name, values[i]])) as Settings;

/** The calibrated prototype as committed (src/sim/calibratedPrototype.ts). */
export const calibratedPrototype = (): Settings => ({ ...uncalibratedPrototype(), ...CALIBRATED_PROTOTYPE });

const startAltitude = (route: Route): Settings => ({ start_altitude_m: route.points?.[0]?.elevation_m ?? 200 });

export interface Assumption {
  what: string;
  value: string;
  why: string;
}

/** Road test 1: battery only, no pedalling, no regeneration, to the low-voltage signal. */
export function test1Settings(route: Route, road: RideRoad): Settings {
  return {
    ...startAltitude(route),
    drive_mode: 0,
    rider_power_w: 0,
    rider_speed_limit_mps: 0,
    rider_stop_dwell_s: ROAD_TEST_1_FACTS.stood_still_s / Math.max(1, road.stops_m?.length ?? 0),
  };
}

/** Speed the test-2 rider brakes to on descents (regeneration first): an assumption, not the measured maximum. */
export const TEST2_DESCENT_LIMIT_MPH = 15;
/** Dwell at each stop sign in the predictions: test drive 1's (its stood-still time over its stop count). */
export const dwellOfTest1 = (test1Stops: number) => ROAD_TEST_1_FACTS.stood_still_s / test1Stops;

export function test2Settings(route: Route, dwell_s: number, rider_power_w = 0): Settings {
  return {
    ...startAltitude(route),
    drive_mode: 1,
    rider_power_w,
    rider_speed_limit_mps: TEST2_DESCENT_LIMIT_MPH * MPS_PER_MPH,
    rider_stop_dwell_s: dwell_s,
  };
}

/** Test 3's effort: a moderate sustained effort for an everyday rider (75–150 W), the issue's example. */
export const TEST3_RIDER_POWER_W = 100;

export function test3Settings(route: Route, start_soc: number, rider_power_w = TEST3_RIDER_POWER_W): Settings {
  return {
    ...startAltitude(route),
    drive_mode: 2,
    rider_power_w,
    rider_shifts_cvt: 1,
    rider_speed_limit_mps: 0,
    start_soc,
    // the pack starts below the controller's cut-off, and charging must not end the ride
    stop_below_on: 0,
    stop_above_on: 0,
  };
}

export const ASSUMPTIONS: readonly Assumption[] = [
  { what: 'rider mass', value: '75 kg (settings table default)', why: 'the road tests do not state it; the thesis\'s riders are 700–800 N (71–82 kg)' },
  { what: 'weather', value: '20 °C, no wind', why: 'not stated for any test' },
  {
    what: 'time stood at each stop (all tests)',
    value: 'test 1\'s 6.7 min over its stop count',
    why: 'Table 7.1: 78 min − 12 mi / 10.1 mph; the apps average over moving time',
  },
  {
    what: 'distance until the pack gives out (test 1)',
    value: 'the road goes on flat past the reconstructed route\'s end',
    why: 'so that the distance is a smooth function of the parameters even when it passes the route\'s 12.1 mi',
  },
  {
    what: 'test 1 rider',
    value: 'no pedalling, no descent braking, throttle eased to hold the fitted cruising speed',
    why: '§7.2.1: "only battery power", "no manual power or regenerative braking"',
  },
  {
    what: 'the end of test 1',
    value: 'the 43.6 V cut-off on the terminal voltage under load (or the pack running empty, state of charge 0, if that came first)',
    why: '§7.2.1: the controller\'s low-voltage signal ended the ride; with the end-of-discharge knee the loaded voltage reaches it before empty',
  },
  {
    what: 'pack capacity',
    value: '10 A·h a string (B.B. Battery 12 V 10 Ah, 20 h rate), Peukert 1.15',
    why: 'the blocks\' rating; kept rather than fitted, so the fit puts the pack\'s unknown state (age, knee) into its loss term',
  },
  { what: 'the same rider in tests 2 and 3', value: 'test 1\'s fitted cruising speed', why: 'the thesis names one rider for the prototype' },
  {
    what: 'test 2 regeneration',
    value: `drive mode regeneration; brakes (regeneration first) at every stop sign and to ${TEST2_DESCENT_LIMIT_MPH} mph on descents; no pedalling`,
    why: '§7.2.2: regeneration at stop signals from the keypad and "charging mode" downhill; "sometimes" pedalling is left out (a 50 W variant shows its weight); the descent limit is an assumption, below the measured 16.9 mph maximum',
  },
  {
    what: 'test 3 rider',
    value: `${TEST3_RIDER_POWER_W} W held, shifting the CVT to stay at 60–90 rpm; charging mode; from the state of charge whose open-circuit voltage is 36.5 V`,
    why: '§7.2.3: "only manual power", charging mode, 36.5 V at the start; the effort is not stated (75 and 150 W variants)',
  },
];
