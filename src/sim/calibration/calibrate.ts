/**
 * The whole calibration: the fit to road test 1 on the reconstructed route, the refits on perturbed
 * reconstructions, the predictions of road tests 2 and 3 without refitting, and the regeneration study.
 * Returns plain data (docs/calibration.json); report.ts turns it into the validation report's section.
 */
import { loadLibraryRoute } from '../node/routeFiles.ts';
import type { Settings } from '../plant.ts';
import { roadOfRoute, type RideRoad } from '../rideRoad.ts';
import type { Route } from '../routes.ts';
import { M_PER_MILE, MPS_PER_MPH } from '../units.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';
import { fitRoadTest, gradient, propagate, type FitResult, type Observable } from './fit.ts';
import { rideOutcome, socAtOcv, withoutEnd, type RideOutcome } from './rideOutcome.ts';
import {
  ASSUMPTIONS,
  dwellOfTest1,
  FIT_PARAMETERS,
  fitted,
  TEST3_RIDER_POWER_W,
  test1Settings,
  test2Settings,
  test3Settings,
  uncalibratedPrototype,
  type Assumption,
} from './rides.ts';
import { ROAD_TEST_1, ROAD_TEST_1_FACTS, ROAD_TEST_2, ROAD_TEST_3 } from './roadTests.ts';
import { routeVariants, type RouteVariant } from './routeVariants.ts';
import { gradeFromElevation } from '../elevation/gradeFromElevation.ts';
import { MAX_ANGLE_RAD } from '../routes.ts';
import { SETTINGS } from '../plantLayout.generated.ts';

export const OBSERVABLES: readonly Observable<RideOutcome>[] = [
  // The cut-off came at 12 mi: over the first 12 mi the loaded voltage's lowest point is the 43.6 V signal. (The
  // distance to the cut-off itself moves in steps: the signal comes on a pull-away from a stop sign.)
  { name: 'lowest loaded voltage over the 12 mi (V)', measured: ROAD_TEST_1.cutoff_v.value, sigma: ROAD_TEST_1.cutoff_v.sigma, of: (o) => o.min_voltage_v },
  { name: 'moving average speed (mph)', measured: ROAD_TEST_1.moving_avg_mph.value, sigma: ROAD_TEST_1.moving_avg_mph.sigma, of: (o) => o.moving_avg_mph },
  { name: 'maximum speed (mph)', measured: ROAD_TEST_1.max_mph.value, sigma: ROAD_TEST_1.max_mph.sigma, of: (o) => o.max_mph },
];

export interface VariantFit {
  id: string;
  category: RouteVariant['category'];
  description: string;
  stops: number;
  values: number[];
  objective: number;
}

export interface Prediction {
  quantity: string;
  measured: number;
  predicted: number;
  /** From the fit's covariance alone. */
  sigma_fit: number;
  /** The same quantity on the variants (route or rider) named. */
  variants: { id: string; value: number }[];
}

export interface PredictedTest {
  id: string;
  /** What it would take: the rider power (W) held throughout with which the pack lasts the route (test 2). */
  rider_w_to_finish?: number | null;
  /** The rider model's peak power (torque falling linearly with cadence: T_max·ω_max/4) and the ride with it. */
  at_rider_peak?: { rider_w: number; distance_mi: number; rider_work_wh: number };
  route: string;
  settings: Settings;
  outcome: RideOutcome;
  predictions: Prediction[];
  variant_outcomes: { id: string; description: string; outcome: RideOutcome }[];
}

export interface RegenRow {
  route: string;
  behaviour: string;
  battery_mi: number;
  regen_mi: number;
  change_pct: number;
  regen_wh: number;
  /** Net battery energy of the battery-mode ride. */
  battery_mode_wh: number;
  /** Net battery energy of the regeneration-mode ride. */
  regen_mode_wh: number;
  battery_stop_reason: string;
  regen_stop_reason: string;
}

export interface CalibrationJson {
  format: 'ebike-calibration/1';
  generated_by: string;
  route: string;
  parameters: {
    name: string;
    unit: string;
    why: string;
    initial: number;
    fitted: number;
    sigma_fit: number;
    sigma_route: number;
    sigma_total: number;
    route_by_category: Record<string, number>;
  }[];
  correlation: number[][];
  residuals: FitResult<RideOutcome>['residuals'];
  objective: number;
  iterations: number;
  evaluations: number;
  observables: typeof ROAD_TEST_1;
  before_fit: RideOutcome;
  after_fit: RideOutcome;
  /** The fitted pack ridden with the cut-off on and the road going on: where the 43.6 V signal comes. */
  after_fit_to_cutoff: RideOutcome;
  /** The same ride stopped where the loaded voltage first comes within CUTOFF_NEAR_V of the cut-off: the
   * fitted ride touches 43.6 V only at its lowest point, so whether the plant's own (strictly below)
   * cut-off trips there turns on the fit's last digits, and this distance does not. */
  after_fit_near_cutoff: RideOutcome;
  /** Volts within which "at the cut-off" is read for after_fit_near_cutoff. */
  cutoff_near_v: number;
  test1_facts: typeof ROAD_TEST_1_FACTS & { stops: number; dwell_s: number };
  variants: VariantFit[];
  predictions: PredictedTest[];
  regeneration: RegenRow[];
  /** With the knee off (K = 0), the value of each other term alone that brings test 1 to 12 mi (the others at the
   * rated 10 A·h and the preset), and the distance with the knee off and the rated capacity. */
  loss_term_alternatives: { name: string; preset: number; needed: number; capacity_ah: number; knee_off_mi: number }[];
  assumptions: readonly Assumption[];
}

const base = (): Settings => uncalibratedPrototype();

/** 1 mV: far above what the fit leaves of the voltage residual (~1e-7 of its 0.3 V σ), far below σ. */
const CUTOFF_NEAR_V = 1e-3;

/** Test 1 as fitted: the first 12 mi with the cut-off off, so that its lowest loaded voltage can be read. */
export function test1Ride(core: EbikeCore, route: Route, variant: RouteVariant): (values: number[]) => RideOutcome {
  const settings = { ...base(), ...test1Settings(route, variant.road), stop_below_on: 0 };
  const road = { ...variant.road, length_m: ROAD_TEST_1.distance_mi.value * M_PER_MILE };
  return (values) => rideOutcome(core, { ...settings, ...fitted(values) }, road);
}

function fitOn(core: EbikeCore, route: Route, variant: RouteVariant, start?: number[]) {
  return fitRoadTest(FIT_PARAMETERS, OBSERVABLES, test1Ride(core, route, variant), start);
}

/** A quantity of a ride, predicted with the fitted values and with the fit's σ carried to it. */
function predict(
  fit: { values: number[]; sigma: number[]; correlation: number[][] },
  ride: (values: number[]) => RideOutcome,
  quantity: string,
  measured: number,
  of: (o: RideOutcome) => number,
  variants: { id: string; outcome: RideOutcome }[],
): Prediction {
  const g = gradient((v) => of(ride(v)), fit.values, FIT_PARAMETERS.map((p) => p.initial));
  return {
    quantity,
    measured,
    predicted: of(ride(fit.values)),
    sigma_fit: propagate(g, fit.sigma, fit.correlation),
    variants: variants.map((v) => ({ id: v.id, value: of(v.outcome) })),
  };
}

/** Test drive 2's rolling 1232 ft read instead as GPS noise: its ripple (about 800 m waves) smoothed away. */
function withRippleAsNoise(route: Route, road: RideRoad): RideRoad {
  const pts = route.points!;
  const grade = gradeFromElevation(
    { distance_m: pts.map((p) => p.distance_m), elevation_m: pts.map((p) => p.elevation_m as number) },
    MAX_ANGLE_RAD,
    { window_m: 1600 },
  ).grade;
  return { ...road, grade };
}

export function calibrate(core: EbikeCore, log: (line: string) => void = () => {}): CalibrationJson {
  const route1 = loadLibraryRoute('reconstructed-test-drive-1');
  const variants = routeVariants(route1);
  const nominal = variants[0];
  const before = rideOutcome(core, { ...base(), ...test1Settings(route1, nominal.road) }, withoutEnd(nominal.road));
  log(`before the fit: ${before.distance_mi.toFixed(2)} mi, ${before.moving_avg_mph.toFixed(2)} mph average, ${before.max_mph.toFixed(2)} mph max, stop ${before.stop_reason}`);
  const fit = fitOn(core, route1, nominal);
  log(`fit: ${FIT_PARAMETERS.map((p, i) => `${p.name} ${fit.values[i].toPrecision(5)} ± ${fit.sigma[i].toPrecision(2)}`).join(', ')}; Σr² ${fit.objective.toExponential(2)} in ${fit.iterations} iterations`);

  const variantFits: VariantFit[] = variants.slice(1).map((v) => {
    const f = fitOn(core, route1, v, fit.values);
    log(`  ${v.id}: ${f.values.map((x) => x.toPrecision(5)).join(', ')} (Σr² ${f.objective.toExponential(2)})`);
    return { id: v.id, category: v.category, description: v.description, stops: v.stops, values: f.values, objective: f.objective };
  });
  const categories = [...new Set(variantFits.map((v) => v.category))];
  const parameters = FIT_PARAMETERS.map((p, i) => {
    const byCat = Object.fromEntries(
      categories.map((c) => [c, Math.max(...variantFits.filter((v) => v.category === c).map((v) => Math.abs(v.values[i] - fit.values[i])))]),
    );
    const sigma_route = Math.sqrt(Object.values(byCat).reduce((s, d) => s + d * d, 0));
    return {
      name: p.name,
      unit: p.unit,
      why: p.why,
      initial: p.initial,
      fitted: fit.values[i],
      sigma_fit: fit.sigma[i],
      sigma_route,
      sigma_total: Math.hypot(fit.sigma[i], sigma_route),
      route_by_category: byCat,
    };
  });

  // ---- predictions, without refitting ----
  const settingsOf = (values: number[]): Settings => ({ ...base(), ...fitted(values) });
  const dwell_s = dwellOfTest1(nominal.stops);
  const route2 = loadLibraryRoute('reconstructed-test-drive-2');
  const road2 = roadOfRoute(route2);
  const ride2 = (values: number[], road = road2, power = 0) => rideOutcome(core, { ...settingsOf(values), ...test2Settings(route2, dwell_s, power) }, road);
  const v2 = [
    { id: 'ripple-as-noise', description: 'Table 7.2\'s extra up-and-down read as GPS noise: the ripple smoothed away (1600 m window)', outcome: ride2(fit.values, withRippleAsNoise(route2, road2)) },
    { id: 'pedalling-50w', description: '"sometimes, pedaling effort was applied": 50 W throughout', outcome: ride2(fit.values, road2, 50) },
  ];
  const out2 = ride2(fit.values);
  const p2 = (q: string, m: number, of: (o: RideOutcome) => number) => predict(fit, (v) => ride2(v), q, m, of, v2);
  const test2: PredictedTest = {
    id: 'road test 2',
    route: route2.id,
    settings: { ...settingsOf(fit.values), ...test2Settings(route2, dwell_s) },
    outcome: out2,
    predictions: [
      p2('distance (mi)', ROAD_TEST_2.distance_mi, (o) => o.distance_mi),
      p2('end voltage (V)', ROAD_TEST_2.end_voltage_v, (o) => o.final_voltage_v),
      p2('moving average speed (mph)', ROAD_TEST_2.moving_avg_mph, (o) => o.moving_avg_mph),
      p2('maximum speed (mph)', ROAD_TEST_2.max_mph, (o) => o.max_mph),
      p2('duration (min)', ROAD_TEST_2.duration_min, (o) => o.duration_min),
    ],
    variant_outcomes: v2,
    rider_w_to_finish: riderPowerToFinish((w) => ride2(fit.values, road2, w), route2.length_m!, riderPeak_w(settingsOf(fit.values))),
    at_rider_peak: (() => {
      const w = riderPeak_w(settingsOf(fit.values));
      const o = ride2(fit.values, road2, w);
      return { rider_w: w, distance_mi: o.distance_mi, rider_work_wh: o.rider_work_wh };
    })(),
  };
  log(`test 2: ${out2.distance_mi.toFixed(2)} mi, ${out2.final_voltage_v.toFixed(2)} V, ${out2.moving_avg_mph.toFixed(2)} mph, max ${out2.max_mph.toFixed(2)}, ${out2.stop_reason}`);

  const route3 = loadLibraryRoute('reconstructed-test-drive-3');
  const road3 = roadOfRoute(route3);
  const soc3 = (values: number[]) => socAtOcv(core, settingsOf(values), ROAD_TEST_3.start_voltage_v);
  const ride3 = (values: number[], power = TEST3_RIDER_POWER_W) =>
    rideOutcome(core, { ...settingsOf(values), ...test3Settings(route3, soc3(values), power) }, road3);
  const v3 = [
    ...[75, 150].map((w) => ({ id: `rider-${w}w`, description: `${w} W held`, outcome: ride3(fit.values, w) })),
    {
      id: 'no-cruising-speed',
      description: 'the rider does not ease off at test 1\'s cruising speed',
      outcome: rideOutcome(core, { ...settingsOf(fit.values), ...test3Settings(route3, soc3(fit.values)), rider_target_speed_mps: 0 }, road3),
    },
  ];
  const out3 = ride3(fit.values);
  const p3 = (q: string, m: number, of: (o: RideOutcome) => number) => predict(fit, (v) => ride3(v), q, m, of, v3);
  const test3: PredictedTest = {
    id: 'road test 3',
    route: route3.id,
    settings: { ...settingsOf(fit.values), ...test3Settings(route3, soc3(fit.values)) },
    outcome: out3,
    predictions: [
      p3('end voltage (V)', ROAD_TEST_3.end_voltage_v, (o) => o.final_voltage_v),
      p3('moving average speed (mph)', ROAD_TEST_3.moving_avg_mph, (o) => o.moving_avg_mph),
      p3('maximum speed (mph)', ROAD_TEST_3.max_mph, (o) => o.max_mph),
    ],
    variant_outcomes: v3,
  };
  log(`test 3: ${out3.final_voltage_v.toFixed(2)} V (OCV ${out3.final_ocv_v.toFixed(2)}), ${out3.moving_avg_mph.toFixed(2)} mph, max ${out3.max_mph.toFixed(2)}, ${out3.stop_reason}`);

  return {
    format: 'ebike-calibration/1',
    generated_by: 'npm run calibrate (src/cli/calibrate.ts)',
    route: route1.id,
    parameters,
    correlation: fit.correlation,
    residuals: fit.residuals,
    objective: fit.objective,
    iterations: fit.iterations,
    evaluations: fit.evaluations,
    observables: ROAD_TEST_1,
    before_fit: before,
    after_fit: fit.outcome,
    after_fit_to_cutoff: rideOutcome(core, { ...base(), ...test1Settings(route1, nominal.road), ...fitted(fit.values) }, withoutEnd(nominal.road)),
    after_fit_near_cutoff: rideOutcome(
      core,
      {
        ...base(),
        ...test1Settings(route1, nominal.road),
        ...fitted(fit.values),
        stop_below_v: ROAD_TEST_1_FACTS.cutoff_voltage_v + CUTOFF_NEAR_V,
      },
      withoutEnd(nominal.road),
    ),
    cutoff_near_v: CUTOFF_NEAR_V,
    test1_facts: { ...ROAD_TEST_1_FACTS, stops: nominal.stops, dwell_s },
    variants: variantFits,
    predictions: [test2, test3],
    regeneration: regenerationStudy(core, settingsOf(fit.values), dwell_s),
    loss_term_alternatives: lossTermAlternatives(core, route1, nominal, fit.values),
    assumptions: ASSUMPTIONS,
  };
}

/**
 * Why the knee: with it off (K = 0) and the fitted drag and cruising speed, find (bisection, distance falling as
 * the loss grows) the value of each other term alone that ends test 1 at 12 mi: the capacity (the previous
 * calibration's choice), the motor's no-load loss, the controller's efficiency.
 */
function lossTermAlternatives(core: EbikeCore, route: Route, nominal: RouteVariant, values: number[]) {
  const capacity_ah = 10;
  const s = { ...base(), ...test1Settings(route, nominal.road), ...fitted(values), battery_capacity_ah: capacity_ah, battery_cell_rpol_ohm: 0 };
  const road = withoutEnd(nominal.road);
  const terms: { name: 'battery_capacity_ah' | 'motor_loss_const_nm' | 'ctrl_efficiency'; lossy: number; lossless: number }[] = [
    { name: 'battery_capacity_ah', lossy: 0.5, lossless: capacity_ah },
    { name: 'motor_loss_const_nm', lossy: 10, lossless: s.motor_loss_const_nm ?? 0 },
    { name: 'ctrl_efficiency', lossy: 0.05, lossless: s.ctrl_efficiency ?? 1 },
  ];
  const lossless = rideOutcome(core, s, road).distance_mi;
  return terms.map((t) => {
    let good = t.lossless; // distance > 12 mi
    let bad = t.lossy; // distance < 12 mi
    if (lossless <= ROAD_TEST_1.distance_mi.value) return { name: t.name, preset: t.lossless, needed: t.lossless, capacity_ah, knee_off_mi: lossless };
    for (let k = 0; k < 30; k++) {
      const mid = (good + bad) / 2;
      if (rideOutcome(core, { ...s, [t.name]: mid }, road).distance_mi > ROAD_TEST_1.distance_mi.value) good = mid;
      else bad = mid;
    }
    return { name: t.name, preset: t.lossless, needed: (good + bad) / 2, capacity_ah, knee_off_mi: lossless };
  });
}

/** Peak of the rider model's power: torque falling linearly from T_max at rest to 0 at the top cadence. */
function riderPeak_w(s: Settings): number {
  const def = (name: 'rider_torque_max_nm' | 'rider_cadence_max_rpm') => s[name] ?? SETTINGS.find((x) => x.name === name)!.default;
  return (def('rider_torque_max_nm') * ((def('rider_cadence_max_rpm') * Math.PI) / 30)) / 4;
}

/** The least rider power (W, to 1 W) with which the pack lasts to the route's end; null if not at `max_w`. */
function riderPowerToFinish(ride: (w: number) => RideOutcome, length_m: number, max_w: number): number | null {
  const finishes = (w: number) => ride(w).distance_mi * 1609.344 >= length_m - 1;
  if (finishes(0)) return 0;
  if (!finishes(max_w)) return null;
  let lo = 0;
  let hi = max_w;
  while (hi - lo > 1) {
    const mid = Math.round((lo + hi) / 2);
    if (finishes(mid)) hi = mid;
    else lo = mid;
  }
  return hi;
}

/** Range to the cut-off in battery and regeneration mode, the same rider and braking in both. */
export function regenerationStudy(core: EbikeCore, settings: Settings, dwell_s: number): RegenRow[] {
  const limit = 15 * MPS_PER_MPH;
  const cruise = settings.rider_target_speed_mps ?? 0;
  const holds = `brakes to the cruising speed (${(cruise / MPS_PER_MPH).toFixed(1)} mph) on descents`;
  const cases: { route: string; behaviour: string; extra: Settings }[] = [
    { route: 'thesis-s3', behaviour: 'descents unbraked (no stop signs on this profile)', extra: { rider_speed_limit_mps: 0 } },
    { route: 'thesis-s3', behaviour: 'brakes to 15 mph on descents', extra: { rider_speed_limit_mps: limit } },
    { route: 'thesis-s3', behaviour: holds, extra: { rider_speed_limit_mps: cruise } },
    { route: 'reconstructed-test-drive-1', behaviour: 'stops at the stop signs, descents unbraked (as ridden in test 1)', extra: { rider_speed_limit_mps: 0 } },
    { route: 'reconstructed-test-drive-1', behaviour: 'stops at the stop signs, brakes to 15 mph on descents', extra: { rider_speed_limit_mps: limit } },
    { route: 'reconstructed-test-drive-1', behaviour: `stops at the stop signs, ${holds}`, extra: { rider_speed_limit_mps: cruise } },
  ];
  return cases.map((c) => {
    const route = loadLibraryRoute(c.route);
    // The whole route (scenario 3: its first 8 mi, past the +2 % climb), the cut-off off so that both rides
    // cover it: the range at a given usable energy goes as 1 / (net battery energy per mile). Not the distance
    // to the cut-off: that comes on a pull-away at the current limit, a knife edge that one Wh moves by miles.
    const road = { ...roadOfRoute(route), length_m: route.length_m ?? 8 * M_PER_MILE };
    const s = { ...settings, start_altitude_m: route.points?.[0]?.elevation_m ?? 200, rider_power_w: 0, rider_stop_dwell_s: dwell_s, stop_below_on: 0, ...c.extra };
    const bat = rideOutcome(core, { ...s, drive_mode: 0 }, road);
    const reg = rideOutcome(core, { ...s, drive_mode: 1 }, road);
    const netBat = bat.battery_out_wh - bat.battery_in_wh;
    const netReg = reg.battery_out_wh - reg.battery_in_wh;
    return {
      route: c.route,
      behaviour: c.behaviour,
      battery_mi: bat.distance_mi,
      regen_mi: reg.distance_mi,
      change_pct: 100 * (netBat / netReg - 1),
      regen_wh: reg.regen_energy_wh,
      battery_mode_wh: netBat,
      regen_mode_wh: netReg,
      battery_stop_reason: bat.stop_reason,
      regen_stop_reason: reg.stop_reason,
    };
  });
}
