/**
 * Scenario-set files: a round trip keeps every set; a corrupt file, a file of another kind and
 * one from a newer format version are each refused whole with a message naming the problem;
 * an import never overwrites a set the user has. The difference table's percentages stop at
 * the near-zero thresholds it states.
 */
import { describe, expect, it } from 'vitest';
import { BUILT_IN_SETS } from '../src/sim/scenarioSets/builtIn.ts';
import { cellText, diffTable, METRICS, metricInfo } from '../src/sim/scenarioSets/diffTable.ts';
import { mergeSets, parseScenarioSets, SCENARIO_SETS_FORMAT, SCENARIO_SETS_VERSION, ScenarioSetError, serializeScenarioSets } from '../src/sim/scenarioSets/schema.ts';
import type { SweepMetrics } from '../src/sim/sweep/types.ts';

const file = (sets: unknown, version: unknown = 1, format: unknown = SCENARIO_SETS_FORMAT) => JSON.stringify({ format, version, sets });
const run = (extra: object = {}) => ({ label: 'a', scenario: 'thesis-s2-regen', ...extra });
const refusal = (text: string): ScenarioSetError => {
  try {
    parseScenarioSets(text);
  } catch (e) {
    expect(e).toBeInstanceOf(ScenarioSetError);
    return e as ScenarioSetError;
  }
  throw new Error('accepted');
};

describe('scenario-set files', () => {
  it('round-trip the built-in sets unchanged', () => {
    const text = serializeScenarioSets(BUILT_IN_SETS);
    expect(JSON.parse(text)).toMatchObject({ format: SCENARIO_SETS_FORMAT, version: SCENARIO_SETS_VERSION });
    expect(parseScenarioSets(text)).toEqual(BUILT_IN_SETS);
  });

  it('keep a road-model run with preset, strategy and settings', () => {
    const sets = [{ name: 'road', runs: [{ label: 'r', route: 'reconstructed-test-drive-1', model: 'road', preset: 'dd-500w-48v-regen', strategy: 'rule:mine', rules: { mine: 'grade < -1.5% and speed > 12 mph -> regen 8 A' }, settings: { rider_mass_kg: 80, gear_ratio: 2 } }] }];
    expect(parseScenarioSets(file(sets))).toEqual(sets);
  });

  it('refuse corrupt JSON, saying it is not JSON', () => {
    const e = refusal(file([{ name: 'x', runs: [run()] }]).slice(0, -3));
    expect(e.path).toBe('file');
    expect(e.message).toMatch(/not valid JSON/);
    expect(e.message).toMatch(/nothing was imported/);
  });

  it('refuse a file from a newer format version as such', () => {
    const e = refusal(file([{ name: 'x', runs: [run()] }], SCENARIO_SETS_VERSION + 1));
    expect(e.message).toContain(`version ${SCENARIO_SETS_VERSION + 1}`);
    expect(e.message).toMatch(/newer simulator/);
    expect(e.message).toContain(`up to ${SCENARIO_SETS_VERSION}`);
  });

  it('refuse versions that are not whole numbers from 1, and files of another kind', () => {
    for (const v of [0, 1.5, '1', null]) expect(refusal(file([], v)).path).toBe('version');
    expect(refusal(file([], 1, 'ebike-sweep-results')).message).toMatch(/not a scenario-set file/);
    expect(refusal('[1,2]').message).toMatch(/JSON object/);
  });

  it('name the path of the first bad value, all or nothing', () => {
    const good = { name: 'good', runs: [run()] };
    const cases: [unknown, string, RegExp][] = [
      [{ name: 'b', runs: [run({ settings: { gear_ratio: 9 } })] }, 'sets[1].runs[0].settings.gear_ratio', /outside 1.2 to 4.6/],
      [{ name: 'b', runs: [run({ settings: { warp_drive: 1 } })] }, 'sets[1].runs[0].settings.warp_drive', /not a plant setting/],
      [{ name: 'b', runs: [run({ settings: { gear_ratio: '2' } })] }, 'sets[1].runs[0].settings.gear_ratio', /not a finite number/],
      [{ name: 'b', runs: [run({ scenario: 'thesis-s9' })] }, 'sets[1].runs[0].scenario', /not a known scenario/],
      [{ name: 'b', runs: [run({ route: 'thesis-s2' })] }, 'sets[1].runs[0]', /both a scenario and a route/],
      [{ name: 'b', runs: [{ label: 'x' }] }, 'sets[1].runs[0]', /neither a scenario nor a route/],
      [{ name: 'b', runs: [run({ preset: 'moped' })] }, 'sets[1].runs[0].preset', /not a known preset/],
      [{ name: 'b', runs: [run({ model: 'magic' })] }, 'sets[1].runs[0].model', /not a known model/],
      [{ name: 'b', runs: [run({ colour: 'red' })] }, 'sets[1].runs[0].colour', /not a field of a run/],
      [{ name: 'b', runs: [run({ strategy: 'descent:abc' })] }, 'sets[1].runs[0].strategy', /"abc" is not a grade/],
      [{ name: 'b', runs: [run({ strategy: 'rule:mine' })] }, 'sets[1].runs[0].strategy', /names a rule the run does not give/],
      [{ name: 'b', runs: [run({ strategy: 'rule:mine', rules: { mine: 'speed > -> regen' } })] }, 'sets[1].runs[0].rules.mine', / at 1:9$/],
      [{ name: 'b', runs: [run({ strategy: 'rule:mine', rules: { mine: 'window.x > 1 -> regen' } })] }, 'sets[1].runs[0].rules.mine', / at 1:\d+$/],
      [{ name: '', runs: [run()] }, 'sets[1].name', /non-empty/],
      [{ name: 'b', runs: [] }, 'sets[1].runs', /at least one run/],
      [{ name: 'b', runs: Array.from({ length: 17 }, () => run()) }, 'sets[1].runs', /at most 16/],
    ];
    for (const [bad, path, message] of cases) {
      const e = refusal(file([good, bad]));
      expect(e.path).toBe(path);
      expect(e.message).toMatch(message);
      expect(e.message.startsWith(path)).toBe(true);
    }
  });

  it('merge an import without overwriting: a name already there gets a number', () => {
    const have = [{ name: 'A', runs: [run()] }, { name: 'A (2)', runs: [run()] }];
    const merged = mergeSets(have, [{ name: 'A', runs: [run({ label: 'new' })] }, { name: 'B', runs: [run()] }]);
    expect(merged.map((s) => s.name)).toEqual(['A', 'A (2)', 'A (3)', 'B']);
    expect(merged[0]).toBe(have[0]);
    expect(merged[2].runs[0].label).toBe('new');
  });
});

const metrics = (m: Partial<SweepMetrics>): SweepMetrics => ({
  distance_mi: 10, time_s: 3600, energy_wh: 200, wh_per_mi: 20, regenerated_wh: 0, final_voltage_v: 40, stop_reason: 'voltage-low', ...m,
});

describe('the difference table', () => {
  it('gives Δ and % against the first run, in the shown units', () => {
    const rows = diffTable([
      { label: 'base', metrics: metrics({}) },
      { label: 'b', metrics: metrics({ distance_mi: 11, time_s: 3240, wh_per_mi: null }) },
    ]);
    const range = rows.find((r) => r.metric.key === 'distance_mi')!;
    expect(range.cells[0]).toEqual({ value: 10 });
    expect(range.cells[1].delta).toBeCloseTo(1, 12);
    expect(range.cells[1].percent).toBeCloseTo(10, 12);
    expect(cellText(range.cells[1], range.metric)).toBe('11.00 (+1.00, +10.0 %)');
    const time = rows.find((r) => r.metric.key === 'time_s')!;
    // 3600 s → 60 min, 3240 s → 54 min: −6 min, −10 %.
    expect(cellText(time.cells[1], time.metric)).toBe('54.0 (−6.0, −10.0 %)');
    const whmi = rows.find((r) => r.metric.key === 'wh_per_mi')!;
    expect(whmi.cells[1]).toEqual({ value: null });
    expect(cellText(whmi.cells[1], whmi.metric)).toBe('—');
  });

  it('shows a difference, not a percentage, against a near-zero baseline, at the stated threshold', () => {
    const regen = metricInfo('regenerated_wh');
    expect(regen.nearZero).toBe(5);
    const below = diffTable([{ label: 'a', metrics: metrics({ regenerated_wh: 0.06 }) }, { label: 'b', metrics: metrics({ regenerated_wh: 3.6 }) }], [regen])[0];
    expect(below.cells[1].percent).toBeUndefined();
    expect(below.cells[1].nearZero).toBe(true);
    expect(cellText(below.cells[1], regen)).toBe('3.6 (+3.5; baseline under 5 Wh: no %)');
    const at = diffTable([{ label: 'a', metrics: metrics({ regenerated_wh: 5 }) }, { label: 'b', metrics: metrics({ regenerated_wh: 6 }) }], [regen])[0];
    expect(at.cells[1].percent).toBeCloseTo(20, 12);
    // A negative baseline: the percentage is of its magnitude, so a rise reads as a rise.
    const volts = metricInfo('energy_wh');
    const neg = diffTable([{ label: 'a', metrics: metrics({ energy_wh: -50 }) }, { label: 'b', metrics: metrics({ energy_wh: -40 }) }], [volts])[0];
    expect(neg.cells[1].percent).toBeCloseTo(20, 12);
  });

  it('states a threshold for every metric', () => {
    for (const m of METRICS) expect(m.nearZero).toBeGreaterThan(0);
  });
});
