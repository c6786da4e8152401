/**
 * The pid CLI and the wasm step-response loop: chapter VII's five gain sets settle
 * within 20 % of §7.1, wasm equals gcc's native build bit for bit, the CSV has the
 * documented columns, and bad input is refused naming the option.
 */
import { execFile, execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { ActuatorLoop, LOOP_COLUMNS, type StepConfig } from '../src/sim/actuatorLoop.ts';
import { core } from './helpers.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const tsx = `${root}node_modules/.bin/tsx`;
const nativeDir = `${root}native/`;
const host = `${nativeDir}build/loop_host`;

function pid(...args: string[]): Promise<{ code: number; out: string; err: string }> {
  return new Promise((resolve) => {
    execFile(tsx, [`${root}src/cli/pid.ts`, ...args], { cwd: root, encoding: 'utf8' }, (error, out, err) => {
      resolve({ code: error ? (typeof error.code === 'number' ? error.code : 1) : 0, out, err });
    });
  });
}

/** §7.1's gain sets; "open loop" is Appendix C with no gain (kp 1), as test_firmware.c runs it. */
const THESIS = [
  { name: 'open loop', kp: 1, ki: 0, kd: 0, thesis_s: 10 },
  { name: 'Kp 10', kp: 10, ki: 0, kd: 0, thesis_s: 2.4 },
  { name: 'Kp 20 Ki 0.01', kp: 20, ki: 0.01, kd: 0, thesis_s: 1.56 },
  { name: 'Kp 20 Ki 0.001 Kd 10', kp: 20, ki: 0.001, kd: 10, thesis_s: 1.9 },
  { name: 'Kp 32 Ki 0.002 Kd 4', kp: 32, ki: 0.002, kd: 4, thesis_s: 1.21 },
] as const;

function native(c: StepConfig): Map<string, number> {
  const args = [c.kp, Math.round(c.ki * 1000), c.kd, c.adcBits, c.from_adc, c.to_adc, c.duration_s ?? 30].map(String);
  const text = execFileSync(host, args, { encoding: 'utf8' });
  return new Map(text.trim().split('\n').map((l) => [l.split(' ')[0], Number(l.split(' ')[1])] as [string, number]));
}

const step = (g: { kp: number; ki: number; kd: number }): StepConfig => ({ ...g, adcBits: 8, from_adc: 100, to_adc: 150 });

let loop: ActuatorLoop;
beforeAll(() => {
  execFileSync('make', ['-s', '-C', nativeDir, 'build/loop_host'], { stdio: 'inherit' });
  loop = new ActuatorLoop(core);
});
afterAll(() => loop.destroy());

describe('step-response loop: wasm against native', () => {
  const cases: StepConfig[] = [
    ...THESIS.map(step),
    { kp: 20, ki: 0, kd: 0, adcBits: 10, from_adc: 400, to_adc: 600 },
    { kp: 10, ki: 0.005, kd: 2, adcBits: 8, from_adc: 200, to_adc: 60, duration_s: 12.5 },
  ];
  it.each(cases)('%o', (c) => {
    const { result } = loop.run(c, false);
    const n = native(c);
    expect(result.settling_time_s).toBe(n.get('settling_time_s'));
    expect(result.overshoot_pct).toBe(n.get('overshoot_pct'));
    expect(result.rise_time_s ?? -1).toBe(n.get('rise_time_s'));
    expect(result.final_adc).toBe(n.get('final_adc'));
    expect(result.peak_adc).toBe(n.get('peak_adc'));
    expect(result.samples).toBe(n.get('samples'));
  });

  it('runs again on the same buffers without drift', () => {
    const a = loop.run(step(THESIS[4]));
    const b = loop.run(step(THESIS[4]));
    expect(b.result).toEqual(a.result);
    expect(b.series.data).toEqual(a.series.data);
  });
});

describe.concurrent('pid CLI', () => {
  it.each(THESIS)('$name settles within 20 % of §7.1 and as the native build does', async (g) => {
    const r = await pid('--kp', String(g.kp), '--ki', String(g.ki), '--kd', String(g.kd), '--adc-bits', '8', '--from', '100', '--to', '150', '--json');
    expect(r.err).toBe('');
    expect(r.code).toBe(0);
    const j = JSON.parse(r.out);
    for (const key of ['settling_time_s', 'overshoot_pct', 'rise_time_s', 'final_adc']) expect(j).toHaveProperty(key);
    expect(Math.abs(j.settling_time_s / g.thesis_s - 1)).toBeLessThanOrEqual(0.2);
    expect(j.final_adc).toBe(150);
    const n = native(step(g));
    // JSON.stringify prints the shortest round-tripping text, so equality here is bit equality.
    expect(j.settling_time_s).toBe(n.get('settling_time_s'));
    expect(j.overshoot_pct).toBe(n.get('overshoot_pct'));
    expect(j.rise_time_s).toBe(n.get('rise_time_s'));
  });

  it('--csv writes the documented columns, one row per control period', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'ebike-pid-'));
    try {
      const file = join(dir, 'step.csv');
      const r = await pid('--kp', '32', '--ki', '0.002', '--kd', '4', '--csv', file, '--json');
      expect(r.code).toBe(0);
      const lines = readFileSync(file, 'utf8').trim().split('\n');
      expect(lines[0]).toBe('time_s,setpoint_adc,adc,duty,direction,brake');
      expect(lines[0].split(',')).toEqual([...LOOP_COLUMNS]);
      expect(lines.length - 1).toBe(JSON.parse(r.out).samples);
      const rows = lines.slice(1).map((l) => l.split(',').map(Number));
      expect(rows[0].slice(0, 3)).toEqual([0, 150, 100]);
      expect(rows[3][0]).toBe(0.15);
      expect(rows.every((row) => row.length === 6 && row.every(Number.isFinite))).toBe(true);
      expect(rows.at(-1)![2]).toBe(150);
      expect(rows.every(([, , , duty, dir, brake]) => duty >= 40 && duty <= 1023 && dir <= 1 && brake <= 1)).toBe(true);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it.each([
    [['--kp', 'ten'], '--kp'],
    [['--ki', ''], '--ki'],
    [['--ki', '0.0005'], '--ki'],
    [['--kd', '1.5'], '--kd'],
    [['--kp', '40000'], '--kp'],
    [['--adc-bits', '12'], '--adc-bits'],
    [['--from', '-1'], '--from'],
    [['--to', '256'], '--to'],
    [['--adc-bits', '10', '--to', '1024'], '--to'],
    [['--from', '100.5'], '--from'],
    [['--duration-s', '0'], '--duration-s'],
    [['--gain', '3'], 'gain'],
  ])('refuses %j naming %s', async (args, option) => {
    const r = await pid(...args);
    expect(r.code).toBe(2);
    expect(r.out).toBe('');
    expect(r.err).toMatch(new RegExp(`^pid: .*${option.replace(/-/g, '\\-')}`));
  });

  it('--help prints the usage', async () => {
    const r = await pid('--help');
    expect(r.code).toBe(0);
    expect(r.out).toContain('--adc-bits 8|10');
  });
});
