/**
 * npm run validate — writes docs/validation.md: every value of Tables 5.1–5.3
 * and what the text says of the scenario-3 figures, beside this project's value
 * for both model variants, with the relative difference and, above 5 %, why.
 * `--stdout` prints the report instead (the tests compare it with the file).
 */
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { roadSectionOf, withRoadSection } from '../sim/calibration/report.ts';
import { flagsOrHelp } from './cliArgs.ts';
import { loadEbikeNode } from '../sim/node/loadWasm.ts';
import { loadLibraryRoute } from '../sim/node/routeFiles.ts';
import type { Settings } from '../sim/plant.ts';
import { runRide, type RunSummary } from '../sim/run.ts';
import { findScenario } from '../sim/scenarios.ts';
import { mpsToMph } from '../sim/units.ts';

const USAGE = `usage: npm run validate [-- --stdout]

Rides every thesis scenario (Tables 5.1-5.3, scenario 3's figures) with both the thesis and the corrected
variant and writes docs/validation.md beside the thesis's values (the road section is kept as written by
npm run calibrate).
  --stdout   print the report instead of writing the file
  --help     this text`;
const flags = flagsOrHelp(process.argv.slice(2), USAGE, ['--stdout'], 'validate');

const core = loadEbikeNode();

interface Ride {
  summary: RunSummary;
  /** Time averages over the ride, from a 1 s series. */
  mean_speed_mph: number;
  mean_pedal_rpm: number;
  min_current_a: number;
  max_current_a: number;
  max_voltage_v: number;
}

function ride(id: string, model: number, overrides: Settings = {}): Ride {
  const scenario = findScenario(id)!;
  const grade = loadLibraryRoute(scenario.routeId).grade;
  const r = runRide(core, { ...scenario.settings, model_variant: model, ...overrides }, grade, { record_interval_s: 1 });
  const s = r.series!;
  const col = (name: string) => s.columns.indexOf(name as never);
  const n = s.columns.length;
  let speed = 0, rpm = 0, imin = Infinity, imax = -Infinity, vmax = -Infinity;
  for (let k = 0; k < s.rows; k++) {
    const row = s.data.subarray(k * n, (k + 1) * n);
    // Trapezoids would matter only at the last, shorter interval; rows are 1 s apart.
    if (k > 0) {
      const dt = row[col('time_s')] - s.data[(k - 1) * n + col('time_s')];
      speed += dt * row[col('speed_mps')];
      rpm += dt * row[col('pedal_rpm')];
    }
    imin = Math.min(imin, row[col('current_a')]);
    imax = Math.max(imax, row[col('current_a')]);
    vmax = Math.max(vmax, row[col('voltage_v')]);
  }
  const T = r.summary.duration_s;
  return {
    summary: r.summary,
    mean_speed_mph: mpsToMph(speed / T),
    mean_pedal_rpm: rpm / T,
    min_current_a: imin,
    max_current_a: imax,
    max_voltage_v: vmax,
  };
}

const fmt = (x: number, digits = 3): string => {
  if (!Number.isFinite(x)) return String(x);
  const a = Math.abs(x);
  return a !== 0 && (a < 1e-3 || a >= 1e5) ? x.toExponential(2) : x.toFixed(digits).replace(/\.?0+$/, '') || '0';
};
const pct = (project: number, thesis: number): string => `${fmt((100 * (project - thesis)) / Math.abs(thesis), 1)} %`;

interface Row {
  quantity: string;
  thesis: number | string;
  /** Project values for the variants thesis and corrected. */
  values: [number, number];
  /** A comparable number for the thesis value, when it is a range or a bound. */
  compareTo?: number;
  /** compareTo is an axis bound: values on the right side of it agree. */
  bound?: 'max' | 'min';
  why?: string;
}

function table(rows: Row[]): string {
  const head = '| quantity | thesis | variant `thesis` | diff | variant `corrected` | diff | note |\n|---|---|---|---|---|---|---|';
  const lines = rows.map((r) => {
    const ref = typeof r.thesis === 'number' ? r.thesis : r.compareTo;
    const within = (v: number) => (r.bound === 'max' ? v <= ref! : v >= ref!);
    const d = r.values.map((v) => (ref === undefined ? '—' : r.bound && within(v) ? 'within' : pct(v, ref)));
    const big =
      ref !== undefined && r.values.some((v) => (r.bound ? !within(v) : Math.abs((v - ref) / ref) > 0.05));
    if (big && !r.why) throw new Error(`validation: "${r.quantity}" differs by more than 5 % and has no explanation`);
    return `| ${r.quantity} | ${r.thesis} | ${fmt(r.values[0])} | ${d[0]} | ${fmt(r.values[1])} | ${d[1]} | ${r.why ?? ''} |`;
  });
  return [head, ...lines].join('\n');
}

const both = (f: (model: number) => number): [number, number] => [f(0), f(1)];

function rides(id: string, overrides: Settings = {}): [Ride, Ride] {
  return [ride(id, 0, overrides), ride(id, 1, overrides)];
}

/** The constant pedal torque with which a scenario reaches a target distance (bisection). */
function torqueFor(id: string, model: number, target_mi: number): number | undefined {
  const dist = (t: number) => ride(id, model, { pedal_torque_nm: t }).summary.distance_mi;
  let lo = 0, hi = 30;
  if (dist(lo) >= target_mi) return 0;
  if (dist(hi) < target_mi) return undefined;
  for (let k = 0; k < 40; k++) {
    const mid = 0.5 * (lo + hi);
    if (dist(mid) < target_mi) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

const WHY = {
  distance51:
    'The model gives the table’s time and current but not its speed: 7.6 mph at 50 V would need α·ω > V, i.e. no IR drop in Re. At the steady 0.5 A the speed is (V − Re·i)/α·r, 6.0 mph at 50 V falling to 4.5 mph at 40 V, so the ride covers about three quarters of the table’s distance.',
  speed51:
    'Same cause: (V − Re·i)/α·r bounds the cruising speed at 6.0 mph (50 V) to 4.5 mph (40 V); the table’s upper figure exceeds the no-load speed V/α·r.',
  current52:
    'Table 5.2 prints 1.6 A for gear 1.2 and 2.8 A for gear 1.8, against its own text (−2.8 A goes with gear 1.2); it is compared here with the text’s pairing and sign.',
  distance52:
    'The text says 12 and 15 mi, the table 12 and 14. The steady charging current is (T/g − ΣT)/α, so the run lasts 8640 C over it; the distance then follows from (V − Re·i)/α·r, which the model gets from its own parameters.',
  rpm52:
    'Pedal speed is ω/g; the model’s ω at −2.8 A and 40–50 V is (V + Re·2.8)/α = 19.6–21.6 rad/s, i.e. 156–172 rpm at g = 1.2, so the thesis’s 150 rpm and 14 mph are not its own model’s steady state at these voltages.',
  corrected52:
    'The corrected variant launches about 10× faster (bt with a mass in kg), so less of the run is spent below cruising speed.',
  s23:
    'Scenarios 2 and 3 ran with an unspecified "Repeating Sequence Stair" pedal torque. With the stated assumption of no pedalling, the first +2 % climb needs 1.98 A of the motor, the speed falls to (V − 39.7 V)/α·r and the battery reaches 40 V on the climb; the thesis’s distances need pedalling (see the torques below).',
  s3stall:
    'Within the axis, but without pedalling the run ends on the +2 % climb after 5 mi, while the thesis’s axes run to 18 mi and 180 min: the same missing pedal input as in scenario 2.',
  s3speed:
    'Without aerodynamic drag nothing bounds the downhill speed in battery mode (the current cannot reverse to brake), so on the 3 mi descent the bike runs away; with bt about 10× too large, the thesis variant accelerates 10× more slowly.',
};

function report(): string {
  const s1 = { r70: rides('thesis-s1-battery-70'), r80: rides('thesis-s1-battery-80') };
  const m12 = rides('thesis-s1-manual-g1.2');
  const m18 = rides('thesis-s1-manual-g1.8');
  const s2 = { bat: rides('thesis-s2-battery'), reg: rides('thesis-s2-regen') };
  const s3 = { bat: rides('thesis-s3-battery'), reg: rides('thesis-s3-regen') };
  const v = (rs: [Ride, Ride], f: (r: Ride) => number): [number, number] => [f(rs[0]), f(rs[1])];

  const t51: Row[] = [
    { quantity: 'Rider 1 (700 N): distance (mi)', thesis: 31, values: v(s1.r70, (r) => r.summary.distance_mi), why: WHY.distance51 },
    { quantity: 'Rider 2 (800 N): distance (mi)', thesis: 28.8, values: v(s1.r80, (r) => r.summary.distance_mi), why: WHY.distance51 },
    { quantity: 'Rider 1: time to 40 V (min)', thesis: 277, values: v(s1.r70, (r) => r.summary.duration_min) },
    { quantity: 'Rider 2: time to 40 V (min)', thesis: 260, values: v(s1.r80, (r) => r.summary.duration_min) },
    { quantity: 'Rider 1: battery current (A), mean', thesis: 0.5, values: v(s1.r70, (r) => r.summary.mean_current_a) },
    { quantity: 'Rider 2: battery current (A), mean', thesis: 0.53, values: v(s1.r80, (r) => r.summary.mean_current_a) },
    { quantity: 'Rider 1: speed (mph), max after launch', thesis: '6 to 7.6', compareTo: 7.6, values: v(s1.r70, (r) => r.summary.max_speed_mph), why: WHY.speed51 },
    { quantity: 'Rider 1: speed (mph), min after launch', thesis: '6 to 7.6', compareTo: 6, values: v(s1.r70, (r) => r.summary.min_speed_mph), why: WHY.speed51 },
    { quantity: 'Rider 2: speed (mph), max after launch', thesis: '6 to 7.2', compareTo: 7.2, values: v(s1.r80, (r) => r.summary.max_speed_mph), why: WHY.speed51 },
    { quantity: 'Rider 2: speed (mph), min after launch', thesis: '6 to 7.2', compareTo: 6, values: v(s1.r80, (r) => r.summary.min_speed_mph), why: WHY.speed51 },
  ];

  const t52: Row[] = [
    { quantity: 'Gear 1.2: distance (mi)', thesis: 12, values: v(m12, (r) => r.summary.distance_mi), why: WHY.distance52 },
    { quantity: 'Gear 1.8: distance (mi), table', thesis: 14, values: v(m18, (r) => r.summary.distance_mi), why: WHY.distance52 },
    { quantity: 'Gear 1.8: distance (mi), text', thesis: 15, values: v(m18, (r) => r.summary.distance_mi), why: WHY.distance52 },
    { quantity: 'Gear 1.2: speed (mph), time average', thesis: 14, values: v(m12, (r) => r.mean_speed_mph), why: WHY.rpm52 },
    { quantity: 'Gear 1.8: speed (mph), time average', thesis: 11, values: v(m18, (r) => r.mean_speed_mph), why: WHY.rpm52 },
    { quantity: 'Gear 1.2: pedal rpm, time average', thesis: 150, values: v(m12, (r) => r.mean_pedal_rpm), why: WHY.rpm52 },
    { quantity: 'Gear 1.8: pedal rpm, time average', thesis: 75, values: v(m18, (r) => r.mean_pedal_rpm), why: WHY.rpm52 },
    { quantity: 'Gear 1.2: time 40 → 50 V (min)', thesis: 52, values: v(m12, (r) => r.summary.duration_min) },
    { quantity: 'Gear 1.8: time 40 → 50 V (min)', thesis: 88, values: v(m18, (r) => r.summary.duration_min), why: WHY.corrected52 },
    { quantity: 'Gear 1.2: current (A), mean; table prints 1.6', thesis: -2.8, values: v(m12, (r) => r.summary.mean_current_a), why: WHY.current52 },
    { quantity: 'Gear 1.8: current (A), mean; table prints 2.8', thesis: -1.6, values: v(m18, (r) => r.summary.mean_current_a), why: WHY.current52 },
  ];

  const t53: Row[] = [
    { quantity: 'Without regeneration: distance (mi)', thesis: 15, values: v(s2.bat, (r) => r.summary.distance_mi), why: WHY.s23 },
    { quantity: 'With regeneration: distance (mi)', thesis: 17, values: v(s2.reg, (r) => r.summary.distance_mi), why: WHY.s23 },
    { quantity: 'Without regeneration: discharge time (min)', thesis: 150, values: v(s2.bat, (r) => r.summary.duration_min), why: WHY.s23 },
    { quantity: 'With regeneration: discharge time (min)', thesis: 180, values: v(s2.reg, (r) => r.summary.duration_min), why: WHY.s23 },
    { quantity: 'Climb current (A), "high current (2A)" of §5.2.2', thesis: 2, values: v(s2.bat, (r) => r.max_current_a), why: 'The maximum includes the launch from rest at 50 V/Re = 2.49 A; on the climb itself the model draws 1.98 A.' },
  ];

  const t3: Row[] = [
    { quantity: 'Distance axis of fig. 5.21 (mi), upper bound', thesis: '≤ 18', compareTo: 18, bound: 'max', values: v(s3.reg, (r) => r.summary.distance_mi), why: WHY.s3stall },
    { quantity: 'Time axis of figs. 5.21–5.25 (min), upper bound', thesis: '≤ 180', compareTo: 180, bound: 'max', values: v(s3.reg, (r) => r.summary.duration_min), why: WHY.s3stall },
    { quantity: 'Speed axis of fig. 5.22 (mph), regeneration, upper bound', thesis: '≤ 12', compareTo: 12, bound: 'max', values: v(s3.reg, (r) => r.summary.max_speed_mph) },
    { quantity: 'Speed in battery mode (mph), max', thesis: '≤ 12 (fig. 5.22)', compareTo: 12, bound: 'max', values: v(s3.bat, (r) => r.summary.max_speed_mph), why: WHY.s3speed },
    { quantity: 'Pedal rpm axis of fig. 5.23, regeneration, upper bound', thesis: '≤ 100', compareTo: 100, bound: 'max', values: v(s3.reg, (r) => r.summary.max_pedal_rpm) },
    { quantity: 'Voltage axis of fig. 5.24 (V), regeneration, max', thesis: '≤ 52', compareTo: 52, bound: 'max', values: v(s3.reg, (r) => r.max_voltage_v) },
    { quantity: 'Current axis of fig. 5.25 (A), regeneration, min', thesis: '≥ −1', compareTo: -1, bound: 'min', values: v(s3.reg, (r) => r.min_current_a) },
    { quantity: 'Current axis of fig. 5.25 (A), regeneration, max', thesis: '≤ 2.5', compareTo: 2.5, bound: 'max', values: v(s3.reg, (r) => r.max_current_a) },
  ];

  const torque = (id: string, mi: number) => both((m) => torqueFor(id, m, mi) ?? NaN);
  const tq = {
    s2b: torque('thesis-s2-battery', 15),
    s2r: torque('thesis-s2-regen', 17),
  };
  const regenGain = both((m) => ride('thesis-s2-regen', m, { pedal_torque_nm: tq.s2b[m] }).summary.distance_mi / ride('thesis-s2-battery', m, { pedal_torque_nm: tq.s2b[m] }).summary.distance_mi);

  const at = (mi: number) => ride('thesis-s3-regen', 0, { max_distance_m: mi * 1609.344 }).summary;
  const [at2, at5] = [at(2), at(5)];
  const descentCurrent = -(at5.mean_current_a * at5.duration_s - at2.mean_current_a * at2.duration_s) / (at5.duration_s - at2.duration_s);

  return `# Validation against the thesis

Generated by \`npm run validate\` (src/cli/validate.ts) from the plant in \`public/wasm/ebike.wasm\`. Do not edit by hand.

Every value of Tables 5.1, 5.2 and 5.3, and what the text and axes of figures 5.21–5.25 say of scenario 3,
beside this project's value for both model variants (\`thesis\`: Appendix B.2's weight in N inside bt;
\`corrected\`: a mass in kg, see docs/model.md). "diff" is (project − thesis)/|thesis|. Every difference over
5 % carries its reason. Runs use the adaptive integrator (rtol 1e-10); miles are international miles
(1609.344 m) and speeds m/s ÷ 0.44704 (the thesis's Simulink gain 3.6/1.6 uses 1.6 km per mile, 0.6 % off).

## Table 5.1 — scenario 1, flat road, battery mode, gear 1.4

${table(t51)}

The model reproduces the duration and the current, which the parameters fix: the steady current is
(Tfr + Tff + r·Fh)/α = ${fmt((0.2806 + 0.58115 + 0.3345 * (40.257 * 9.81 + 700) * 0.0045) / 4.971, 4)} A for the 700 N rider, and going from 50 V to 40 V takes
Cb·10 V = 8640 C. The mean current is a little above the steady value because the launch from rest draws up
to 2.5 A.

## Table 5.2 — scenario 1, flat road, charging by pedalling 20 N·m, 40 V → 50 V

${table(t52)}

The rider is 700 N as the text says ("70kg rider weight"); figure 5.4 shows a constant 800 beside the
weight input, which would give ${fmt(ride('thesis-s1-manual-g1.2', 0, { rider_weight_n: 800 }).summary.mean_current_a)} A and ${fmt(ride('thesis-s1-manual-g1.2', 0, { rider_weight_n: 800 }).summary.duration_min)} min at gear 1.2 (variant thesis).

## Table 5.3 — scenario 2 profile (flat, +2 %, −2 %, +1.5 %, flat), gear 1.4, 700 N

${table(t53)}

### The pedal input of scenarios 2 and 3

The thesis drives scenarios 2 and 3 with a Simulink "Repeating Sequence Stair" pedal torque and never gives
its values. This project's scenarios assume **no pedalling (0 N·m)**, the constant drawn beside the pedal
input in figures 5.2 and 5.3. What the model then gives: on the first +2 % climb (from 2 mi) the motor must
supply (Tfr + Tff + r·M·(0.0045 + 0.02))/α = 1.98 A, the speed falls to (V − Re·1.98 A)/α·r ≈ (V − 39.7 V)/α·r,
i.e. well under 2 mph, and the battery reaches 40 V on the climb, at ${fmt(s2.bat[0].summary.distance_mi)} mi (variant thesis), with and without
regeneration alike, since there is no descent before it. Table 5.3's 15 and 17 mi cannot be reached this way.

A constant pedal torque that reproduces the table's distances, found by bisection:

| run | target | variant \`thesis\` | variant \`corrected\` |
|---|---|---|---|
| scenario 2, battery | 15 mi | ${fmt(tq.s2b[0])} N·m | ${fmt(tq.s2b[1])} N·m |
| scenario 2, regeneration | 17 mi | ${fmt(tq.s2r[0])} N·m | ${fmt(tq.s2r[1])} N·m |

Such small torques suffice because the range is a threshold effect: the +2 % climb needs 1.98 A, and a
fraction of a newton-metre decides whether the bike is over the top before the battery reaches 40 V; past it
the ride goes on for many miles. At the torque that gives 15 mi without regeneration, regeneration changes
the range by a factor of ${fmt(regenGain[0])} (thesis) and ${fmt(regenGain[1])} (corrected), where the thesis reports 17/15 = ${fmt(17 / 15)}.
The model penalises regeneration here because it has no aerodynamic drag: in battery mode the 3 mi descent
is stored as kinetic energy (in the thesis variant with a 10× exaggerated inertia) and carried up the next
climb without loss, whereas regeneration holds the speed near 10 mph and pays Re·i² on the way into the
battery. The drag element planned for the plant is what makes this comparison fair. Override the assumption
with \`--pedal-torque-nm\`.

## Scenario 3 (Appendix B.3: flat, −2 % from 2 to 5 mi, +2 % to 7 mi, flat), gear 1.4, 700 N

The thesis gives scenario 3 only as figures 5.21–5.26, whose curves are not in its text; their axes bound
the values the thesis found.

${table(t3)}

With regeneration the descent charges the battery: the voltage rises from ${fmt(at2.final_voltage_v)} V at 2 mi to
${fmt(at5.final_voltage_v)} V at 5 mi (variant thesis), with a mean charging current of ${fmt(descentCurrent)} A on the descent
(the steady value is (r·M·0.02 − ΣT)/α = 0.97 A), and the speed settles near (V + Re·0.97 A)/α·r ≈ 10 mph,
within figure 5.22's axis. The +2 % climb that follows stalls the bike as in scenario 2.

## Energy balance

For every run above, battery energy out − in plus pedal work equals the Re loss, the three friction and
rolling losses, ΔPE and ΔKE computed from the bond powers, to within a relative ${fmt(Math.max(...[s1.r70, s1.r80, m12, m18, s2.bat, s2.reg, s3.bat, s3.reg].flat().map((r) => r.summary.energy_balance_rel_error)))}.
`;
}

// The road section is npm run calibrate's (a fit that takes a while): kept as the file has it.
const path = fileURLToPath(new URL('../../docs/validation.md', import.meta.url));
const road = existsSync(path) ? roadSectionOf(readFileSync(path, 'utf8')) : '';
const text = road ? withRoadSection(report(), road) : report();
if (flags.has('--stdout')) process.stdout.write(text);
else {
  writeFileSync(path, text);
  console.log(`wrote ${path}`);
}
