/**
 * Every command answers --help without doing its work, refuses an option it does not know before writing
 * anything, prints tables a person can read, and speaks of the unit the user gave (issue 12, item 7).
 */
import { execFile } from 'node:child_process';
import { statSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { tableNumber } from '../src/cli/tableNumber.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const tsx = `${root}node_modules/.bin/tsx`;

function run(script: string, ...args: string[]): Promise<{ code: number; out: string; err: string }> {
  return new Promise((resolve) => {
    execFile(tsx, [`${root}src/cli/${script}.ts`, ...args], { cwd: root, encoding: 'utf8' }, (error, out, err) => {
      resolve({ code: error ? Number(error.code) : 0, out, err });
    });
  });
}

const mtime = (rel: string) => statSync(`${root}${rel}`).mtimeMs;

describe.concurrent('CLI --help and refusals', () => {
  it.each([
    ['sim', /usage: npm run --silent sim/],
    ['pid', /usage: npm run --silent pid/],
    ['bondgraph', /usage: npm run --silent bondgraph -- derive FILE/],
    ['validate', /usage: npm run validate/],
    ['calibrate', /usage: npm run calibrate/],
  ])('%s --help prints its usage, exit 0, and ends with a newline', async (script, usage) => {
    const r = await run(script, '--help');
    expect(r.code).toBe(0);
    expect(r.out).toMatch(usage);
    expect(r.out.endsWith('\n')).toBe(true);
    expect(r.err).toBe('');
  });

  it('bondgraph derive --help is derive\'s own help; bondgraph --help names every command', async () => {
    const derive = await run('bondgraph', 'derive', '--help');
    expect(derive.code).toBe(0);
    expect(derive.out).toMatch(/Assigns causality/);
    expect(derive.out).not.toMatch(/simulate FILE/);
    const all = await run('bondgraph', '--help');
    expect(all.out).toMatch(/derive --help/);
    expect(all.out).toMatch(/simulate FILE/);
    expect(all.out).toMatch(/export FILE/);
  });

  it.each([['validate'], ['calibrate']])('%s --help writes no file', async (script) => {
    const before = [mtime('docs/validation.md'), mtime('docs/calibration.json')];
    await run(script, '--help');
    expect([mtime('docs/validation.md'), mtime('docs/calibration.json')]).toEqual(before);
  });

  it.each([['validate'], ['calibrate']])('%s refuses an unknown option before doing anything', async (script) => {
    const before = mtime('docs/validation.md');
    const r = await run(script, '--bogus');
    expect(r.code).toBe(2);
    expect(r.err).toMatch(new RegExp(`${script}: unknown option --bogus`));
    expect(mtime('docs/validation.md')).toBe(before);
  });

  it('a rider mass out of range on the thesis model is refused in kg, not in newtons', async () => {
    const r = await run('sim', '--scenario', 'thesis-s1-battery-70', '--rider-mass-kg', '600');
    expect(r.code).toBe(2);
    // 5000 N / 9.81 m/s² = 509.68 kg, rounded down so the end shown is allowed; 1 kg the least (settingRules).
    expect(r.err).toMatch(/--rider-mass-kg: 600 kg is outside the allowed range 1 to 509\.6 kg/);
    expect(r.err).not.toMatch(/5886/);
  });

  it('a rider mass of 0 kg on the thesis model is refused under the option given, in kg, not as a weight in N', async () => {
    const r = await run('sim', '--scenario', 'thesis-s1-battery-70', '--rider-mass-kg', '0');
    expect(r.code).toBe(2);
    expect(r.err).toMatch(/^sim: --rider-mass-kg: 0 kg is outside the allowed range 1 to 509\.6 kg/);
    expect(r.err).not.toMatch(/--rider-weight-n|weighing 0 N/);
    expect(r.out).toBe('');
  });

  it('a decimal comma is refused with the point spelled out, not read as another number', async () => {
    const r = await run('sim', '--scenario', 'thesis-s1-battery-70', '--rider-mass-kg', '70,5');
    expect(r.code).toBe(2);
    expect(r.err).toMatch(/--rider-mass-kg: "70,5" is not a number: use a point for decimals, e\.g\. 70\.5/);
    expect(r.out).toBe('');
  });

  it('the table rounds to six figures and ends with a newline; --json keeps every digit', async () => {
    const [table, json] = await Promise.all([
      run('sim', '--scenario', 'thesis-s1-battery-70'),
      run('sim', '--scenario', 'thesis-s1-battery-70', '--json'),
    ]);
    const j = JSON.parse(json.out);
    const row = (key: string) => table.out.split('\n').find((l) => l.startsWith(`${key} `))!.slice(36).trim();
    expect(Number(row('distance_mi'))).toBeCloseTo(j.distance_mi, 3);
    expect(row('distance_mi')).toBe(String(Number(j.distance_mi.toPrecision(6))));
    for (const line of table.out.split('\n')) expect(line).not.toMatch(/\d\.\d{7,}/);
    expect(table.out.endsWith('\n')).toBe(true);
  });
});

describe('tableNumber', () => {
  it.each([
    [39.99999999999999, '40'],
    [24.30841644507726, '24.3084'],
    [3.3098121591434065e-12, '3.31e-12'],
    [143, '143'],
    [0, '0'],
    [-0.5137396035198761, '-0.51374'],
    [1234567.891, '1234570'],
  ])('%s → %s', (x, text) => expect(tableNumber(x)).toBe(text));
});
