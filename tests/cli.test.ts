/** The sim CLI as scripts use it: JSON fields, CSV, --list, and refusals. */
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { loadEbikeNode } from '../src/sim/node/loadWasm.ts';
import { loadLibraryRoute, ROUTES_DIR } from '../src/sim/node/routeFiles.ts';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';
import { haversine_m } from '../src/sim/routeImport/geodesy.ts';
import { cadenceFlag, durationFlag, MAX_BICYCLE_SPEED_MPS, MAX_CADENCE_RPM, speedFlag } from '../src/sim/plausibility.ts';
import { SCENARIOS } from '../src/sim/scenarios.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const dir = mkdtempSync(join(tmpdir(), 'ebike-cli-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

const tsx = `${root}node_modules/.bin/tsx`;

/** Runs the CLI as a script would; the tests run concurrently, each in its own process. */
function sim(...args: string[]): Promise<{ code: number; out: string; err: string }> {
  return new Promise((resolve) => {
    execFile(tsx, [`${root}src/cli/sim.ts`, ...args], { cwd: root, encoding: 'utf8' }, (error, out, err) => {
      resolve({ code: error ? Number(error.code) : 0, out, err });
    });
  });
}

describe.concurrent('sim CLI', () => {
  it('--json prints one object with the documented fields', async () => {
    const r = await sim('--scenario', 'thesis-s1-battery-70', '--json');
    expect(r.code).toBe(0);
    const j = JSON.parse(r.out);
    for (const key of [
      'scenario', 'model', 'distance_mi', 'duration_min', 'mean_current_a', 'final_voltage_v',
      'min_speed_mph', 'max_speed_mph', 'max_pedal_rpm', 'energy_balance_rel_error',
    ]) expect(j).toHaveProperty(key);
    expect(j.scenario).toBe('thesis-s1-battery-70');
    expect(j.model).toBe('thesis');
    expect(j.final_voltage_v).toBeCloseTo(40, 9);
    // A ride a person rode: nothing out of a bicycle's bounds.
    expect(j.plausibility_flags).toEqual([]);
  });

  it('options override the scenario, by the documented names', async () => {
    const base = JSON.parse((await sim('--scenario', 'thesis-s1-battery-70', '--json')).out);
    const heavier = JSON.parse((await sim('--scenario', 'thesis-s1-battery-70', '--json', '--rider-weight-n', '800')).out);
    const same80 = JSON.parse((await sim('--scenario', 'thesis-s1-battery-80', '--json')).out);
    expect(heavier.duration_min).toBe(same80.duration_min);
    expect(heavier.duration_min).toBeLessThan(base.duration_min);
    const kg = JSON.parse((await sim('--scenario', 'thesis-s1-battery-70', '--json', '--rider-mass-kg', String(800 / 9.81))).out);
    expect(kg.duration_min).toBeCloseTo(same80.duration_min, 9);
    const r = await sim(
      '--scenario', 'thesis-s1-battery-70', '--json', '--gear', '2', '--mode', 'regen', '--pedal-torque-nm', '5',
      '--start-voltage-v', '48', '--model', 'corrected', '--integrator', 'fixed', '--dt-s', '0.1',
    );
    expect(r.code).toBe(0);
    const j = JSON.parse(r.out);
    expect([j.model, j.mode, j.integrator]).toEqual(['corrected', 'regen', 'fixed']);
  });

  it('--csv writes the series at the chosen interval', async () => {
    const file = join(dir, 'ride.csv');
    const r = await sim('--scenario', 'thesis-s3-regen', '--csv', file, '--csv-interval-s', '30');
    expect(r.code).toBe(0);
    const lines = readFileSync(file, 'utf8').trim().split('\n');
    expect(lines[0]).toBe('time_s,distance_m,speed_mps,pedal_rpm,voltage_v,current_a,grade_rad,elevation_m,mode');
    expect(lines[1].split(',')[0]).toBe('0');
    expect(lines[2].split(',')[0]).toBe('30');
    expect(lines[2].split(',')[8]).toBe('regen');
    const last = lines[lines.length - 1].split(',').map(Number);
    expect(last[4]).toBeCloseTo(40, 9); // ends on the stop event, not on the grid
  });

  it('--list lists every scenario', async () => {
    const r = await sim('--list');
    expect(r.code).toBe(0);
    for (const s of SCENARIOS) expect(r.out).toContain(s.id);
  });

  const refusals: [string, string[], RegExp][] = [
    ['negative mass', ['--rider-mass-kg', '-70'], /--rider-mass-kg: -70 is negative/],
    ['NaN mass', ['--rider-mass-kg', 'NaN'], /--rider-mass-kg: "NaN" is not a finite number/],
    ['NaN weight', ['--rider-weight-n', 'abc'], /--rider-weight-n: "abc" is not a finite number/],
    ['gear above range', ['--gear', '4.7'], /--gear: 4.7 is outside the allowed range 1.2 to 4.6/],
    ['gear below range', ['--gear', '1'], /--gear: 1 is outside the allowed range 1.2 to 4.6/],
    ['unknown mode', ['--mode', 'turbo'], /--mode: "turbo" is not one of battery, regen, manual/],
    ['unknown model', ['--model', 'fancy'], /--model: "fancy" is not one of thesis, corrected/],
    ['unknown option', ['--warp', '3'], /Unknown option '--warp'/],
    ['bad dt', ['--dt-s', '0'], /--dt-s: 0 is outside the allowed range/],
  ];
  it.each(refusals)('refuses %s with a message naming it', async (_, extra, message) => {
    const r = await sim('--scenario', 'thesis-s1-battery-70', ...extra);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(message);
    expect(r.out).toBe('');
  });

  it('refuses an unknown scenario', async () => {
    const r = await sim('--scenario', 'thesis-s9', '--json');
    expect(r.code).toBe(2);
    expect(r.err).toMatch(/--scenario: "thesis-s9" is not a known scenario/);
  });

  it.each([
    ['csv with a bad line', 'grade.csv', 'distance_m,angle_rad\n0,0\n100,zero\n', /grade.csv: line 3 is not two numbers/],
    ['csv without the header', 'nohead.csv', '0,0\n100,0.01\n', /line 1 must be the header/],
    ['csv going backwards', 'back.csv', 'distance_m,grade_pct\n0,0\n100,1\n50,1\n', /distance decreases at point 2/],
    ['csv too steep', 'steep.csv', 'distance_m,angle_rad\n0,0.9\n', /point 0 has angle 0.9 rad/],
  ])('refuses a grade %s', async (_, name, text, message) => {
    const file = join(dir, name);
    writeFileSync(file, text);
    const r = await sim('--scenario', 'thesis-s1-battery-70', '--grade-csv', file);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(message);
  });

  it.each([
    ['not JSON', '{"format": "ebike-route/1",', /not valid JSON/],
    ['a wrong format tag', '{"format": "gpx"}', /"format" must be "ebike-route\/1"/],
    ['a string in the distances', JSON.stringify({ format: 'ebike-route/1', grade: { distance_unit: 'm', distance: [0, 'x'], angle_rad: [0, 0] } }), /grade.distance\[1\] is not a finite number/],
  ])('refuses a route file with %s', async (_, text, message) => {
    const file = join(dir, `route-${_.replace(/\W+/g, '-')}.json`);
    writeFileSync(file, text);
    const r = await sim('--scenario', 'thesis-s1-battery-70', '--route', file);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(message);
  });

  it('a good grade CSV drives the run (a 1 % climb costs range)', async () => {
    const file = join(dir, 'climb.csv');
    writeFileSync(file, 'distance_m,grade_pct\n0,0\n1000,0\n1000,1\n');
    const flat = JSON.parse((await sim('--scenario', 'thesis-s1-battery-70', '--json')).out);
    const r = await sim('--scenario', 'thesis-s1-battery-70', '--json', '--grade-csv', file);
    expect(r.code).toBe(0);
    expect(JSON.parse(r.out).distance_mi).toBeLessThan(flat.distance_mi);
  });

  it('--help lists every setting as an option, with its range and meaning, by group', async () => {
    const r = await sim('--help');
    expect(r.code).toBe(0);
    for (const name of ['cda_m2', 'motor_ke_vs_per_rad', 'battery_series_cells', 'rider_power_w', 'boost_vin_min_v']) {
      const info = SETTINGS.find((x) => x.name === name)!;
      const line = r.out.split('\n').findIndex((l) => l.includes(`--${name.replace(/_/g, '-')} `));
      expect(line, name).toBeGreaterThan(0);
      expect(r.out.split('\n')[line]).toContain(`${info.min}–${info.max}`);
      expect(r.out.split('\n')[line + 1]).toContain(info.description);
    }
    for (const title of ['Motor:', 'Battery:', 'Rider:', "The prototype's passive regeneration chain:"]) expect(r.out).toContain(title);
  });

  const shaker = `${ROUTES_DIR}reconstructed-shaker-to-downtown.json`;
  const roadRefusals: [string, string[], RegExp][] = [
    ['a negative CdA', ['--cda-m2', '-0.1'], /--cda-m2: -0.1 m² is outside the allowed range 0 to 3 m² \(cda_m2\)/],
    ['a pack of 0 cells', ['--battery-series-cells', '0'], /--battery-series-cells: 0 is outside the allowed range 1 to 1000/],
    ['an efficiency above 1', ['--ctrl-efficiency', '1.2'], /--ctrl-efficiency: 1.2 is outside the allowed range 0.01 to 1/],
    ['a capacity of 0', ['--battery-capacity-ah', '0'], /--battery-capacity-ah: 0 A·h is outside the allowed range 0.01 to 1000 A·h/],
    ['half an assist level', ['--pas-level', '2.5'], /--pas-level: 2.5 is not a whole number \(pas_level\)/],
    ['an unknown chemistry', ['--battery-chemistry', 'plutonium'], /--battery-chemistry: "plutonium" is not one of vrla, nmc, lifepo4/],
    ['an unknown preset', ['--preset', 'moped'], /--preset: "moped" is not one of prototype, geared-250w-36v/],
    ['a thesis-only setting', ['--pedal-torque-nm', '10'], /--pedal-torque-nm: pedal_torque_nm is not read by the road model/],
    ['a bad stop list', ['--stops-mi', '1,x'], /--stops-mi: item 2 \("x"\) is not a distance/],
    ['a stop past the end', ['--stops-mi', '1,40'], /--stops-mi: 40 mi is beyond the route's end \(9\.0\d* mi\)/],
  ];
  it.each(roadRefusals)('road: refuses %s, naming the option and its range', async (_, extra, message) => {
    const r = await sim('--route', shaker, '--json', ...extra);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(message);
    expect(r.out).toBe('');
  });

  it.each([
    ['a road setting for the thesis model', ['--scenario', 'thesis-s1-battery-70', '--cda-m2', '0.5'], /--cda-m2: cda_m2 is not read by the thesis model \(read by: road\)/],
    ['a preset for the thesis model', ['--scenario', 'thesis-s1-battery-70', '--preset', 'prototype'], /--preset: presets are bikes for the road model, not thesis/],
    ['neither scenario nor route', ['--json'], /--scenario ID or --route FILE is required/],
  ])('refuses %s', async (_, args, message) => {
    const r = await sim(...args);
    expect(r.code).toBe(2);
    expect(r.err).toMatch(message);
  });

  /** The route's length from its own points, summed here independently of the route loader. */
  const lengthOf = (id: string): number => {
    const pts = loadLibraryRoute(id).points!;
    let d = 0;
    for (let k = 1; k < pts.length; k++) d += haversine_m(pts[k - 1].lat_deg, pts[k - 1].lon_deg, pts[k].lat_deg, pts[k].lon_deg);
    return d;
  };

  it('--route stops at the route end: the thesis on the 9.0 mi Shaker route no longer rides on to 35.7 mi', async () => {
    const r = await sim('--scenario', 'thesis-s1-battery-70', '--route', shaker, '--json');
    expect(r.code).toBe(0);
    const j = JSON.parse(r.out);
    expect(j.stop_reason).toBe('distance');
    expect(j.stop_reason_text).toMatch(/route end/);
    expect(j.distance_m).toBeCloseTo(lengthOf('reconstructed-shaker-to-downtown'), 6);
    expect(j.route).toMatchObject({ id: 'reconstructed-shaker-to-downtown' });
    expect(Object.keys(j.settings).sort()).toEqual(MODELS.thesis.settings.map((x) => x.name).sort());
  });

  /** A straight 2 km line due north (0.018 ° of latitude), climbing 10 m, in three formats. */
  const lat = [41.5, 41.509, 41.518];
  const lon = -81.6;
  const ele = [200, 205, 210];
  const length_m = haversine_m(lat[0], lon, lat[2], lon);
  const files: [string, string][] = [
    ['line.gpx', `<?xml version="1.0"?><gpx version="1.1" creator="t" xmlns="http://www.topografix.com/GPX/1/1"><trk><name>line</name><trkseg>${lat.map((la, i) => `<trkpt lat="${la}" lon="${lon}"><ele>${ele[i]}</ele></trkpt>`).join('')}</trkseg></trk></gpx>`],
    ['line.geojson', JSON.stringify({ type: 'Feature', properties: { name: 'line' }, geometry: { type: 'LineString', coordinates: lat.map((la, i) => [lon, la, ele[i]]) } })],
    ['line.kml', `<?xml version="1.0"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document><Placemark><name>line</name><LineString><coordinates>${lat.map((la, i) => `${lon},${la},${ele[i]}`).join(' ')}</coordinates></LineString></Placemark></Document></kml>`],
  ];
  it.each(files)('--route reads %s and the ride ends at its end', async (name, text) => {
    const file = join(dir, name);
    writeFileSync(file, text);
    const r = await sim('--model', 'thesis', '--route', file, '--json');
    expect(r.code, r.err).toBe(0);
    const j = JSON.parse(r.out);
    expect(j.stop_reason).toBe('distance');
    expect(j.distance_m).toBeCloseTo(length_m, 6);
    expect(j.route.name).toBe('line');
    expect(j.energy_wh.potential_change).toBeGreaterThan(0);
  });

  it('a GPX with no elevations gets one note: taken as flat, and how to give it elevations', async () => {
    const file = join(dir, 'no-ele.gpx');
    writeFileSync(file, files[0][1].replace(/<ele>[^<]*<\/ele>/g, ''));
    const r = await sim('--model', 'thesis', '--route', file, '--json');
    expect(r.code, r.err).toBe(0);
    expect(r.err).toBe(
      `sim: note: ${file}: no point has an elevation, so the route is taken as flat (grade 0 everywhere). ` +
        'To ride its hills, give the points elevations: <ele> in GPX, a third coordinate in GeoJSON or KML, ' +
        'or import the file on the dashboard (it fetches elevations) and save it with "Route as GPX".\n',
    );
    const j = JSON.parse(r.out);
    expect(j.stop_reason).toBe('distance');
    expect(j.distance_m).toBeCloseTo(length_m, 6);
    expect(j.energy_wh.potential_change).toBe(0);
  });
});

/** The road model end to end, once the wasm carries it (model_variant 2 answers errors before). */
function roadModelBuilt(): boolean {
  const core = loadEbikeNode();
  try {
    const p = MODELS.road.create(core);
    try {
      p.setGradeTable([0], [0]);
      p.set('max_time_s', 1);
      return p.advanceFixed(0.05, 40) !== 'numeric-error' && p.read('time_s') > 0;
    } finally {
      p.destroy();
    }
  } catch {
    return false;
  }
}

describe.skipIf(!roadModelBuilt()).concurrent('sim CLI, road model (skipped while the committed wasm has no road model)', () => {
  const shaker = `${ROUTES_DIR}reconstructed-shaker-to-downtown.json`;

  it('--json lists the numbers no bicycle shows, each with its reason: a 30 m/s tailwind and cruise, a 1000-cell pack', async () => {
    const r = await sim('--route', `${ROUTES_DIR}thesis-s3.json`, '--json', '--headwind-mps', '-29.95', '--rider-target-speed-mps', '29.95');
    expect(r.code, r.err).toBe(0);
    const j = JSON.parse(r.out);
    expect(j.max_speed_mps).toBeGreaterThan(MAX_BICYCLE_SPEED_MPS);
    expect(j.energy_wh.drag).toBeLessThan(0);
    expect(j.plausibility_flags).toEqual([
      { field: 'duration_s', value: j.duration_s, reason: durationFlag(j.duration_s) },
      { field: 'max_speed_mps', value: j.max_speed_mps, reason: speedFlag(j.max_speed_mps) },
      ...(j.max_pedal_rpm > MAX_CADENCE_RPM ? [{ field: 'max_pedal_rpm', value: j.max_pedal_rpm, reason: cadenceFlag(j.max_pedal_rpm) }] : []),
      { field: 'energy_wh.drag', value: j.energy_wh.drag, reason: `negative: not a loss: a tailwind faster than the bike pushed it, doing ${(-j.energy_wh.drag).toFixed(1)} Wh of work on it` },
    ]);
    // The text output: one line a flag, the value rounded as the table's numbers are.
    const text = await sim('--route', `${ROUTES_DIR}thesis-s3.json`, '--headwind-mps', '-29.95', '--rider-target-speed-mps', '29.95');
    const lines = text.out.split('\n').filter((l) => l.startsWith('plausibility_flags'));
    expect(lines.map((l) => l.slice(37))).toEqual(j.plausibility_flags.map((f: { field: string; value: number; reason: string }) => `${f.field} = ${Number(f.value.toPrecision(6))} ⚠ ${f.reason}`));
    const pack = JSON.parse((await sim('--route', `${ROUTES_DIR}thesis-s3.json`, '--json', '--battery-series-cells', '1000', '--max-time-s', '600')).out);
    expect(pack.plausibility_flags.filter((f: { field: string }) => f.field.endsWith('voltage_v'))).toEqual([
      { field: 'final_voltage_v', value: pack.final_voltage_v, reason: 'above 100 V: no e-bike pack is this high (24–72 V nominal; a 72 V Li-ion pack is 84 V full)' },
      { field: 'road.min_voltage_v', value: pack.road.min_voltage_v, reason: 'above 100 V: no e-bike pack is this high (24–72 V nominal; a 72 V Li-ion pack is 84 V full)' },
    ]);
  });

  it('a ride the cut-off ended with charge left (the tester\'s 112.3 kg on test drive 2): the flag at the distance, in the JSON and as a text line', async () => {
    const args = ['--route', `${ROUTES_DIR}reconstructed-test-drive-2.json`, '--rider-mass-kg', '112.3'];
    const r = await sim(...args, '--json');
    expect(r.code, r.err).toBe(0);
    const j = JSON.parse(r.out);
    expect(j.distance_mi).toBeCloseTo(3.170, 3);
    expect([j.stop_reason, j.final_voltage_v, j.final_current_a]).toEqual(['voltage-low', expect.closeTo(43.6, 9), expect.closeTo(20, 9)]);
    const grade = (Math.tan(j.final_grade_rad) * 100).toFixed(1);
    const reason =
      `ended by the low-voltage cut-off with ${(j.road.final_soc * 100).toFixed(0)} % charge left: 43.6 V under 20.0 A on a ${grade} % climb ` +
      `(${j.road.final_ocv_v.toFixed(1)} V at rest); the pack sagged under load on the climb; it is not empty: this range is the cut-off's, not the battery's`;
    expect(j.road.final_soc).toBeGreaterThan(0.6);
    expect(j.plausibility_flags).toEqual([{ field: 'distance_m', value: j.distance_m, reason }]);
    // Ridden this far (past 2.125 mi since the hold is exact) it meets a descent past 45 km/h unbraked: that note, no other.
    expect(j.summary_notes.map((n: { field: string }) => n.field)).toEqual(['max_speed_mps']);
    const text = await sim(...args);
    expect(text.out.split('\n')).toContain(`${'plausibility_flags[0]'.padEnd(36)} distance_m = ${Number(j.distance_m.toPrecision(6))} ⚠ ${reason}`);
  });

  it('a regeneration ride that never braked says why it regenerated nothing (scenario 2, road model, a note, not a flag)', async () => {
    const r = await sim('--scenario', 'thesis-s2-regen', '--model', 'road', '--preset', 'prototype');
    expect(r.code, r.err).toBe(0);
    const line = r.out.split('\n').find((l) => l.startsWith('summary_notes[0]'))!;
    expect(line).toMatch(/ energy_wh\.regenerated: no energy regenerated: regeneration acts when braking.*set a speed limit for descents or place stop signs$/);
    expect(line).not.toContain('⚠');
  });

  it('--route alone rides the road model with the prototype preset to the route end, recording every setting', async () => {
    const r = await sim('--route', shaker, '--json');
    expect(r.code, r.err).toBe(0);
    const j = JSON.parse(r.out);
    expect([j.model, j.preset, j.stop_reason]).toEqual(['road', 'prototype', 'distance']);
    expect(j.distance_mi).toBeCloseTo(9.0, 0);
    expect(Object.keys(j.settings).sort()).toEqual(MODELS.road.settings.map((x) => x.name).sort());
    expect(j.settings.stop_below_v).toBe(43.6);
    for (const k of ['drag', 'brakes', 'motor_copper', 'motor_iron', 'controller', 'battery_internal', 'walking', 'regenerated']) {
      expect(j.energy_wh, k).toHaveProperty(k);
    }
    expect(j.energy_wh.drag).toBeGreaterThan(0);
    expect(Math.abs(j.energy_balance_rel_error)).toBeLessThan(1e-9);
    expect(j.road.final_soc).toBeLessThan(1);
    expect(j.road.min_voltage_v).toBeLessThanOrEqual(j.final_voltage_v);
  });

  it('options set the road settings by name; --rider-mass-kg sets rider_mass_kg; a higher CdA costs time', async () => {
    const base = JSON.parse((await sim('--route', shaker, '--json')).out);
    const r = await sim('--route', shaker, '--json', '--cda-m2', '0.8', '--rider-mass-kg', '90', '--battery-chemistry', 'nmc', '--preset', 'dd-500w-48v-regen');
    expect(r.code, r.err).toBe(0);
    const j = JSON.parse(r.out);
    expect([j.settings.cda_m2, j.settings.rider_mass_kg, j.settings.battery_chemistry, j.preset]).toEqual([0.8, 90, 1, 'dd-500w-48v-regen']);
    expect(j.settings.ctrl_regen_on).toBe(1);
    const slow = JSON.parse((await sim('--route', shaker, '--json', '--cda-m2', '1.2')).out);
    expect(slow.duration_s).toBeGreaterThan(base.duration_s);
  });

  it('--stops-mi adds stop signs the rider stops at', async () => {
    const r = await sim('--route', shaker, '--json', '--stops-mi', '1,2.5,4');
    expect(r.code, r.err).toBe(0);
    expect(JSON.parse(r.out).road.stops_made).toBe(3);
  });

  it('--csv writes all the road columns', async () => {
    const file = join(dir, 'road.csv');
    const r = await sim('--route', shaker, '--csv', file, '--csv-interval-s', '60');
    expect(r.code, r.err).toBe(0);
    const header = readFileSync(file, 'utf8').split('\n')[0];
    expect(header).toBe(MODELS.road.seriesColumns.map((c) => (c === 'drive_mode' ? 'mode' : c)).join(','));
  });

  it('--start-voltage-v on the road is a rest voltage: start_soc from the pack curve, refused outside it', async () => {
    const r = await sim('--route', shaker, '--json', '--start-voltage-v', '50');
    expect(r.code, r.err).toBe(0);
    const soc = JSON.parse(r.out).settings.start_soc;
    expect(soc).toBeGreaterThan(0);
    expect(soc).toBeLessThan(1);
    const bad = await sim('--route', shaker, '--json', '--start-voltage-v', '60');
    expect(bad.code).toBe(2);
    expect(bad.err).toMatch(/--start-voltage-v: start voltage 60 V is outside this pack's open-circuit range/);
  });
});
