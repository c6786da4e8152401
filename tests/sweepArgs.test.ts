/** The sweep CLI's options as a spec (src/cli/sweepArgs.ts), and every refusal's message. */
import { describe, expect, it } from 'vitest';
import { UsageError } from '../src/cli/cliArgs.ts';
import { parseSweepArgs, rangeValues, singleRunArgs, type SweepArgs } from '../src/cli/sweepArgs.ts';

const files: Record<string, string> = { 'down.rule': 'grade < -1% -> regen' };
const read = (p: string) => {
  if (files[p] === undefined) throw new UsageError(`${p}: cannot read (ENOENT)`);
  return files[p];
};
const parse = (...argv: string[]) => parseSweepArgs(argv, read) as SweepArgs;
const refusal = (...argv: string[]) => {
  try {
    parseSweepArgs(argv, read);
  } catch (e) {
    expect(e).toBeInstanceOf(UsageError);
    return (e as Error).message;
  }
  throw new Error('accepted');
};

describe('sweep options', () => {
  it('LO:HI:STEP includes HI when a step lands on it, without rounding drift', () => {
    expect(rangeValues('x', '1.2:4.6:0.2')).toHaveLength(18);
    expect(rangeValues('x', '1.2:4.6:0.2').at(-1)).toBe(4.6);
    expect(rangeValues('x', '1.2:4.6:0.2')[3]).toBe(1.8);
    expect(rangeValues('x', '50:120:5')).toEqual(Array.from({ length: 15 }, (_, k) => 50 + 5 * k));
    expect(rangeValues('x', '0:1:0.3')).toEqual([0, 0.3, 0.6, 0.9]);
  });

  it('builds the issue’s example grid, option names as the single run spells them, reading rule files', () => {
    const a = parse('--param', 'rider-mass-kg=50:120:5', '--param', 'gear=1.2:4.6:0.2', '--param', 'strategy=off,stops,descent,rule:down.rule', '--scenario', 'thesis-s3-regen', '--jsonl');
    expect(a.jsonl).toBe(true);
    expect(a.spec.base).toEqual({ scenario: 'thesis-s3-regen' });
    expect(a.spec.sampling).toMatchObject({ kind: 'grid', axes: [{ name: 'rider_mass_kg' }, { name: 'gear_ratio' }, { name: 'strategy', values: ['off', 'stops', 'descent', 'rule:down.rule'] }] });
    expect(a.spec.rules).toEqual({ 'down.rule': 'grade < -1% -> regen' });
    const b = parse('--route', 'thesis-s3', '--param', 'mode=battery,regen', '--param', 'cda-m2=0.4,0.5', '--param', 'preset=prototype,hub-750w-52v', '--set', 'headwind-mps=2', '--shard', '2/5', '--workers', '3');
    expect(b.spec.sampling).toEqual({ kind: 'grid', axes: [{ name: 'drive_mode', values: ['battery', 'regen'] }, { name: 'cda_m2', values: [0.4, 0.5] }, { name: 'preset', values: ['prototype', 'hub-750w-52v'] }] });
    expect(b.spec.base.settings).toEqual({ headwind_mps: 2 });
    expect([b.shard, b.workers]).toEqual([{ i: 2, n: 5 }, 3]);
  });

  it('samples LO:HI params with --lhs or --random, crossing list params', () => {
    const a = parse('--route', 'thesis-s3', '--param', 'rider-mass-kg=50:120', '--param', 'strategy=off,always', '--lhs', '40', '--seed', '9');
    expect(a.spec.sampling).toEqual({ kind: 'lhs', count: 40, seed: 9, ranges: [{ name: 'rider_mass_kg', lo: 50, hi: 120 }], fixed: [{ name: 'strategy', values: ['off', 'always'] }] });
  });

  it('refuses what it cannot run, naming the option', () => {
    expect(refusal('--param', 'rider-mass-kg=50:60:5')).toMatch(/--scenario ID or --route ID/);
    expect(refusal('--route', 'x', '--param', 'wheelz=1,2')).toMatch(/"wheelz" is not a sim option or setting/);
    expect(refusal('--route', 'x', '--param', 'gear=1:2')).toMatch(/LO:HI without a STEP needs --random N or --lhs N/);
    expect(refusal('--route', 'x', '--param', 'gear=2:1:0.1')).toMatch(/1 is below 2/);
    expect(refusal('--route', 'x', '--param', 'gear=1:2:0')).toMatch(/step 0 must be positive/);
    expect(refusal('--route', 'x', '--param', 'gear=0:1e9:1')).toMatch(/at most 10000 an axis/);
    expect(refusal('--route', 'x', '--param', 'gear=1,2', '--param', 'gear=3')).toMatch(/"gear_ratio" is given twice/);
    expect(refusal('--route', 'x', '--param', 'gear=1', '--shard', '4/3')).toMatch(/--shard: "4\/3" is not I\/N/);
    expect(refusal('--route', 'x', '--param', 'strategy=rule:nope.rule')).toMatch(/nope.rule: cannot read/);
    expect(refusal('--route', 'x', '--param', 'strategy=often')).toMatch(/--param strategy: strategy: "often" is not one of/);
    expect(refusal('--route', 'x', '--param', 'gear=1', '--lhs', '0')).toMatch(/--lhs: "0" is not a whole number ≥ 1/);
    expect(refusal('--route', 'x', '--param', 'gear=1', 'extra')).toMatch(/unexpected "extra"/);
    expect(refusal('--route', 'x', '--param', 'gear=1', '--bogus')).toMatch(/Unknown option '--bogus'/);
    // A negative number after an option is its value (as in the sim CLI), so the check names what is wrong with it.
    expect(refusal('--route', 'x', '--param', 'gear=1', '--timeout-ms', '-5')).toBe('--timeout-ms: -5 must be positive');
    expect(refusal('--route', 'x', '--param', 'gear=1', '--workers', '-2')).toBe('--workers: "-2" is not a whole number ≥ 1');
  });

  it('gives the single-run options that reproduce a point', () => {
    const a = parse('--scenario', 'thesis-s3-regen', '--model', 'road', '--param', 'rider-mass-kg=70', '--param', 'strategy=stops', '--set', 'rider-speed-limit-mps=7');
    expect(singleRunArgs(a.spec, { index: 0, inputs: { rider_mass_kg: 70, strategy: 'stops', route: 'thesis-s2' } }, '/r/')).toEqual([
      '--rider-speed-limit-mps', '7', '--scenario', 'thesis-s3-regen', '--model', 'road', '--rider-mass-kg', '70', '--strategy', 'stops', '--route', '/r/thesis-s2.json',
    ]);
  });
});
