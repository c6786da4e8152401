/** The sim CLI as scripts use it: JSON fields, CSV, --list, and refusals. */
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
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
});
