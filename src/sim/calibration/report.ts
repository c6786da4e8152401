/**
 * The road section of docs/validation.md, written from docs/calibration.json alone (so a test can check that
 * the committed section is the committed fit's), and the generated src/sim/calibratedPrototype.ts.
 * validate.ts keeps the section, between the markers, as it is.
 */
import { SETTINGS } from '../plantLayout.generated.ts';
import { MPS_PER_MPH } from '../units.ts';
import type { CalibrationJson, PredictedTest } from './calibrate.ts';

export const ROAD_BEGIN = '<!-- road-calibration:begin (written by npm run calibrate; npm run validate keeps it) -->';
export const ROAD_END = '<!-- road-calibration:end -->';

const f = (x: number, digits = 3): string => {
  if (!Number.isFinite(x)) return String(x);
  const a = Math.abs(x);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return x.toExponential(2);
  const t = x.toFixed(digits);
  return t.includes('.') ? t.replace(/\.?0+$/, '') : t;
};
/** A value with its σ, both to the σ's second significant digit. */
const pm = (v: number, s: number): string => {
  if (!(s > 0)) return f(v, 4);
  const d = Math.max(0, 1 - Math.floor(Math.log10(s)));
  // a σ far below the value's last shown digit: the quantity is set by an assumption, not by the fit
  if (d > 4) return `${f(v, 4)} ± ${s.toExponential(1)}`;
  return `${v.toFixed(d)} ± ${s.toFixed(d)}`;
};

function predictionTable(t: PredictedTest): string {
  const variantIds = t.variant_outcomes.map((v) => v.id);
  const head = `| quantity | measured | predicted ± σ (fit) | diff | ${variantIds.map((v) => `variant ${v}`).join(' | ')} |\n|---|---|---|---|${variantIds.map(() => '---|').join('')}`;
  const rows = t.predictions.map(
    (p) =>
      `| ${p.quantity} | ${f(p.measured)} | ${pm(p.predicted, p.sigma_fit)} | ${f((100 * (p.predicted - p.measured)) / p.measured, 1)} % | ${p.variants.map((v) => f(v.value, 2)).join(' | ')} |`,
  );
  return [head, ...rows].join('\n');
}

export function roadSection(c: CalibrationJson): string {
  const [t2, t3] = c.predictions;
  const b = c.before_fit;
  const a = c.after_fit;
  const paramRows = c.parameters.map(
    (p) =>
      `| \`${p.name}\` (${p.unit}) | ${f(p.initial, 4)} | **${f(p.fitted, 4)}** | ${f(p.sigma_fit, 4)} | ${f(p.sigma_route, 4)} | ${Object.entries(p.route_by_category).map(([k, v]) => `${k} ${f(v, 4)}`).join(', ')} | **${pm(p.fitted, p.sigma_total)}** |`,
  );
  const resRows = c.residuals.map((r) => `| ${r.name} | ${f(r.measured)} | ${f(r.sigma)} | ${f(r.model, 3)} | ${f(r.weighted, 3)} |`);
  const varRows = c.variants.map((v) => `| ${v.id} | ${v.description} | ${v.values.map((x) => f(x, 4)).join(' | ')} | ${f(v.objective, 3)} |`);
  const corr = c.correlation.map((row, i) => `| \`${c.parameters[i].name}\` | ${row.map((x) => f(x, 3)).join(' | ')} |`);
  const regenRows = c.regeneration.map(
    (r) => `| ${r.route} | ${r.behaviour} | ${f(r.battery_mi, 2)} | ${f(r.battery_mode_wh, 1)} | ${f(r.regen_mode_wh, 1)} | ${f(r.regen_wh, 1)} | **${(Math.abs(r.change_pct) < 0.005 ? 0 : r.change_pct).toFixed(2)} %** |`,
  );
  const s3 = t3.outcome;
  const setting = (name: string) => (t2.settings as Record<string, number>)[name] ?? SETTINGS.find((x) => x.name === name)!.default;
  const m2 = setting('bike_mass_kg') + setting('rider_mass_kg') + setting('cargo_mass_kg');
  const vth_mph =
    (setting('wheel_radius_m') * (setting('boost_vin_min_v') + 2 * setting('rectifier_diode_drop_v'))) / setting('motor_ke_vs_per_rad') / MPS_PER_MPH;
  const cruise_mph = setting('rider_target_speed_mps') / MPS_PER_MPH;
  return `${ROAD_BEGIN}
## Road model: calibration on road test 1, predictions of road tests 2 and 3

Written by \`npm run calibrate\` (numbers in \`docs/calibration.json\`; the fitted values are the prototype preset's,
in \`src/sim/calibratedPrototype.ts\`). Every route here is a **reconstruction** from the figures the thesis states
(\`public/routes/reconstructed-test-drive-{1,2,3}.json\`, whose notes say what is stated and what is chosen), ridden
by the road model (\`model_variant\` 2) in wasm under Node with the adaptive integrator.

### The fit

Fitted by weighted least squares (ml-levenberg-marquardt 5.1.0, central-difference Jacobian, deterministic) to road
test 1 (§7.2.1, Table 7.1): battery only, no pedalling, from full (51.5 V) until the controller's 43.6 V low-voltage
signal at 12 mi (the fitted ride is those 12 mi with the cut-off off: their lowest loaded voltage must be 43.6 V), on the reconstructed route with its ${c.test1_facts.stops} reconstructed stop signs, standing
${f(c.test1_facts.dwell_s, 1)} s at each (the ${f(c.test1_facts.stood_still_s / 60, 2)} min that 78 min − 12 mi / 10.1 mph leaves,
over the stop count). Observables and their weights (σ; residual = (model − measured)/σ):

| observable | measured | σ | why this σ |
|---|---|---|---|
| lowest loaded voltage over the first 12 mi (V) | ${c.observables.cutoff_v.value} | ${c.observables.cutoff_v.sigma} | ${c.observables.cutoff_v.sigma_reason} |
| moving average speed (mph) | ${c.observables.moving_avg_mph.value} | ${c.observables.moving_avg_mph.sigma} | ${c.observables.moving_avg_mph.sigma_reason} |
| maximum speed (mph) | ${c.observables.max_mph.value} | ${c.observables.max_mph.sigma} | ${c.observables.max_mph.sigma_reason} |

The distance enters as where the voltage is read. The distance to the cut-off itself is not a usable residual: the
signal comes on a pull-away from a stop sign or a climb, at the current limit, so it moves in steps from one to the next
as the parameters change. The duration (78 min) is not a residual either: with the dwell taken from it, it repeats the
distance and the average. Fitted parameters, and why these:

${c.parameters.map((p) => `- \`${p.name}\`: ${p.why}.`).join('\n')}

The capacity is not fitted: the pack is four B.B. Battery 12 V 10 Ah blocks, kept at their rated 10 A·h. The
battery's loss term is fitted instead: the polarization resistance K of the end-of-discharge knee (R = R0 + K/soc,
Shepherd; Tremblay & Dessaint 2009), which sets at what state of charge the loaded pack reaches the cut-off. With the
knee off (K = 0) and the fitted drag and cruising speed, the rated pack carries test 1 to
${f(c.loss_term_alternatives[0]?.knee_off_mi ?? NaN, 1)} mi (to empty); ending it at 12 mi with one other term alone would take
${c.loss_term_alternatives.map((a) => `\`${a.name}\` = ${f(a.needed, 3)} (preset ${f(a.preset, 3)})`).join(' or ')}:
the capacity the previous calibration fitted, a no-load loss torque many times what the §4.3.2 no-load point measures,
or a controller wasting most of its power. A fitted K several times a fresh block's (the settings table's default
1.875 mΩ a cell) says the same as the small capacity did: the prototype used about three times the energy per mile
the model does, or its pack gave a third of its rating before the 43.6 V signal (old or cold blocks).

Before the fit (the prototype preset at the settings table's defaults, full throttle): ${f(b.distance_mi, 2)} mi until the
pack gave out (stop: ${b.stop_reason}), ${f(b.moving_avg_mph, 2)} mph moving average, ${f(b.max_mph, 2)} mph maximum.

| parameter | start | fitted | σ fit | σ route | largest shift per reconstruction choice | fitted ± σ total |
|---|---|---|---|---|---|---|
${paramRows.join('\n')}

σ fit is the measurement σ carried through the Jacobian ((JᵀJ)⁻¹ of the weighted residuals; as many residuals as
parameters, so nothing is left to rescale it by). σ route is what the reconstruction contributes: the fit is
repeated on each perturbed reconstruction below, the largest shift within each kind of choice is taken, and the
kinds are added in quadrature; σ total = √(σ fit² + σ route²). Σr² = ${f(c.objective, 4)} after
${c.iterations} iterations (${c.evaluations} rides).

Residuals at the fit:

| observable | measured | σ | model | (model − measured)/σ |
|---|---|---|---|---|
${resRows.join('\n')}

At the fit the 12 mi last ${f(a.duration_min, 1)} min (measured 78 min); ridden on with the cut-off on, the loaded voltage
first comes within ${f(c.cutoff_near_v * 1000, 3)} mV of 43.6 V at ${f(c.after_fit_near_cutoff.distance_mi, 2)} mi (measured 12 mi, given to the whole mile;
the fitted 12 mi's lowest loaded voltage is ${Math.abs(a.min_voltage_v - c.observables.cutoff_v.value).toExponential(1)} V ${a.min_voltage_v >= c.observables.cutoff_v.value ? 'above' : 'below'} 43.6 V, against a σ of ${c.observables.cutoff_v.sigma} V), and the plant's own
cut-off, strictly below 43.6 V, comes at ${f(c.after_fit_to_cutoff.distance_mi, 2)} mi (stop: ${c.after_fit_to_cutoff.stop_reason});${Math.abs(c.after_fit_to_cutoff.distance_mi - c.observables.distance_mi.value) > 1 ? ` the fitted 12 mi only touch 43.6 V at their lowest point (a pull-away at the current limit), the plant stops strictly below it, and past the reconstructed route's end the road goes on flat without stop signs, so the signal next comes only there: the distance to the cut-off is a knife edge, which is why the fit reads the voltage;` : ''} the battery gave ${f(a.battery_out_wh, 1)} Wh; the motor's winding peaked at ${f(a.max_motor_temp_c, 1)} °C.

Correlation of the fitted parameters:

| | ${c.parameters.map((p) => `\`${p.name}\``).join(' | ')} |
|---|${c.parameters.map(() => '---|').join('')}
${corr.join('\n')}

Refits on perturbed reconstructions (start: the nominal fit):

| variant | what changes | ${c.parameters.map((p) => `\`${p.name}\``).join(' | ')} | Σr² |
|---|---|${c.parameters.map(() => '---|').join('')}---|
${varRows.join('\n')}

### Predictions, without refitting

**Road test 2** (§7.2.2, Table 7.2) on \`${t2.route}\`: the calibrated prototype in regeneration mode, braking
(regeneration first) at each stop sign and to the assumed descent limit, from full charge, to the route's end.

${predictionTable(t2)}

${t2.outcome.stop_reason === 'empty' || t2.outcome.stop_reason === 'voltage-low' ? `The prediction's figures are those of the ride until the pack gave out, at ${f(t2.outcome.distance_mi, 2)} mi (state of charge ${f(t2.outcome.final_soc, 3)}, ${t2.outcome.stop_reason === 'empty' ? 'empty' : 'where the loaded voltage at the current limit reaches 43.6 V'}): the end voltage there (the terminal voltage at that moment's load), not at 14.19 mi. ` : ''}Variants: ${t2.variant_outcomes.map((v) => `\`${v.id}\`: ${v.description}`).join('; ')}. The measured 2 h 18 min includes
${f(138 - (14.19 / 8.2) * 60, 1)} min not moving (138 min − 14.19 mi / 8.2 mph), far more than stop signs explain; the
prediction stands the test-1 dwell at each of the ${t2.outcome.stops_made} stops made, so its duration is expected short.
Regeneration returned ${f(t2.outcome.regen_energy_wh, 1)} Wh of the ${f(t2.outcome.battery_out_wh, 1)} Wh drawn. What it would
take to finish the route on this pack: ${t2.rider_w_to_finish == null ? `more than the rider model can give: at its peak (${f(t2.at_rider_peak?.rider_w ?? NaN, 0)} W, the crank torque falling from its maximum at rest to zero at the top cadence), asked for throughout, the rider put in ${f(t2.at_rider_peak?.rider_work_wh ?? NaN, 0)} Wh and the pack still gave out at ${f(t2.at_rider_peak?.distance_mi ?? NaN, 2)} mi, since below the cruising speed the throttle stays open on every climb` : `${t2.rider_w_to_finish} W of pedalling held throughout (bisection to 1 W)`}. Lifting the bike and rider (${f(m2, 1)} kg) up Table 7.2's 1232 ft takes
${f(m2, 1)} kg × 9.81 m/s² × 375.5 m = ${f((m2 * 9.81 * 1232 * 0.3048) / 3600, 1)} Wh, more than the pack gives before its knee reaches the cut-off (test 1 drew ${f(a.battery_out_wh, 1)} Wh
from it); test 2 as stated needed much pedalling, or its climbing is mostly GPS noise (the \`ripple-as-noise\`
variant), or a pack in better health than test 1's.

**Road test 3** (§7.2.3) on \`${t3.route}\`: charging mode, pedalling only, from the state of charge whose
open-circuit voltage is 36.5 V: ${s3.start_soc === 0 ? 'none, since 36.5 V is below the model\'s empty pack (1.95 V a cell, 46.8 V), so the ride starts empty (state of charge 0); a lead-acid pack reads 36.5 V only under load or when deeply discharged, which the one-RC model does not represent' : f(s3.start_soc, 3)}.

${predictionTable(t3)}

The end voltage is the terminal voltage at the route's end, while charging (open-circuit ${f(s3.final_ocv_v, 2)} V);
state of charge ${f(s3.start_soc, 3)} → ${f(s3.final_soc, 3)}; ${f(s3.battery_in_wh, 1)} Wh went into the pack from
${f(s3.rider_work_wh, 1)} Wh of pedalling. The thesis's 36.5 V → 50 V is a voltage read while or just after charging;
lead-acid's surface charge makes it read far above the open-circuit voltage of the charge actually stored.

### Regeneration, measured fairly

The calibrated prototype over each whole route (scenario 3: its first 8 mi, past the +2 % climb) from full charge,
no pedalling, the cut-off off so that both rides cover it; battery mode and regeneration mode with the same rider and
the same braking, so the only difference is where the braking energy goes (friction, or the passive rectifier–boost
chain into the pack). At a given usable energy the range goes as 1 / (net battery energy per mile), so the range
changes by E_battery / E_regeneration − 1. (Not the distance to the cut-off: with the knee, the 43.6 V signal comes on
a pull-away at the current limit, a knife edge that a Wh put back late moves by a whole stop-sign spacing or more.)

| route | rider | distance (mi) | net battery energy, battery mode (Wh) | net, regeneration mode (Wh) | regenerated (Wh) | range change |
|---|---|---|---|---|---|---|
${regenRows.join('\n')}

The largest gain here is ${f(Math.max(...c.regeneration.map((r) => r.change_pct)), 2)} %; the thesis claims regeneration adds "as much as 10 %"
and Table 5.3 gives 15 → 17 mi (+13 %) on scenario 2. The passive chain recovers little because it conducts only
above ${f(vth_mph, 1)} mph (eq. 6.1 with two diode drops) and the rider brakes rarely and briefly from a ${f(cruise_mph, 1)} mph cruise; regeneration never shortens the
range (tests/regenStudy.test.ts checks each row, and that the extra miles are paid by the energy regenerated). With the
passive chain no charge flows while the rectified generator voltage is below the boost converter's 10 V minimum
input (tests/regenStudy.test.ts).

### Assumptions

| what | value | why |
|---|---|---|
${c.assumptions.map((x) => `| ${x.what} | ${x.value} | ${x.why} |`).join('\n')}
${ROAD_END}
`;
}

/** Replaces the road section of a report (or appends it) and returns the new text. */
export function withRoadSection(report: string, section: string): string {
  const i = report.indexOf(ROAD_BEGIN);
  const j = report.indexOf(ROAD_END);
  if (i >= 0 && j > i) return report.slice(0, i) + section + report.slice(j + ROAD_END.length + 1);
  return `${report.replace(/\n*$/, '\n')}\n${section}`;
}

/** The road section of a report, verbatim, or '' when it has none. */
export function roadSectionOf(report: string): string {
  const i = report.indexOf(ROAD_BEGIN);
  const j = report.indexOf(ROAD_END);
  return i >= 0 && j > i ? report.slice(i, j + ROAD_END.length + 1) : '';
}

export function calibratedPrototypeSource(c: CalibrationJson): string {
  const lines = c.parameters.map((p) => `  ${p.name}: ${p.fitted}, // ± ${p.sigma_total.toPrecision(2)} ${p.unit}`);
  return `/**
 * The prototype preset's fitted values (road test 1). Generated by \`npm run calibrate\` from
 * docs/calibration.json; do not edit by hand (docs/validation.md has the fit and its uncertainty).
 */
import type { Settings } from './plant.ts';

export const CALIBRATED_PROTOTYPE: Settings = {
${lines.join('\n')}
};
`;
}
