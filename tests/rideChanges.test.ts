/**
 * What the page says about a ride's settings, in the words and units of its fields (issue 12, items 3
 * and 4): a mid-ride change names the field and its choices ("Drive mode: battery → regeneration", not
 * "drive_mode 0 → 1"), numbers in the page's units; and a cross-field refusal speaks of the rider in the
 * lb the imperial field was typed in, not in kg.
 */
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { checkSettingRules } from '../src/sim/settingRules.ts';
import { changeText } from '../src/ui/ride/changeText.ts';
import { settingLabel, valueText } from '../src/ui/settingText.ts';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';
import { compareInputs, difference, notStarted, type RunRecord } from '../src/ui/summaryView.ts';
import { OUTPUTS } from '../src/sim/plantLayout.generated.ts';

const KG_PER_LB = 0.45359237;

describe('mid-ride changes as the summary lists them and the chart marks them', () => {
  it('a choice by its name, with the field label', () => {
    expect(changeText({ time_s: 72, name: 'drive_mode', from: 0, to: 1 }, 'imperial')).toEqual({
      entry: '1.2 min: Drive mode: battery → regeneration',
      mark: 'Drive mode → regeneration',
    });
    expect(changeText({ time_s: 6, name: 'drive_mode', from: 1, to: 3 }, 'si').mark).toBe('Drive mode → open circuit');
  });

  it('a number in the page units: kg on an SI page, lb on an imperial one; a ratio with no unit', () => {
    expect(changeText({ time_s: 0, name: 'rider_mass_kg', from: 80, to: 90 }, 'si').entry).toBe('0.0 min: Rider mass: 80 kg → 90 kg');
    const lb = (kg: number) => String(Number((kg / KG_PER_LB).toPrecision(6)));
    expect(changeText({ time_s: 0, name: 'rider_mass_kg', from: 80, to: 90 }, 'imperial').entry).toBe(`0.0 min: Rider mass: ${lb(80)} lb → ${lb(90)} lb`);
    expect(lb(80)).toBe('176.37');
    expect(valueText('gear_ratio', 2, 'imperial')).toBe('2');
  });

  it('a preset change keeps its names', () => {
    expect(changeText({ time_s: 120, name: 'preset', from: 'a', to: 'b' }, 'si').entry).toBe('2.0 min: Preset: a → b');
  });
});

describe('cross-field refusals in the field units', () => {
  const inPage = (system: 'si' | 'imperial') => (name: string, v: number) => valueText(name, v, system);

  it('a 1 lb rider on an imperial page is refused in lb, the least allowed in lb too', () => {
    const [v] = checkSettingRules(MODELS.road, { rider_mass_kg: KG_PER_LB }, inPage('imperial'));
    expect(v.field).toBe('rider_mass_kg');
    expect(v.message).toMatch(/^a rider of 1 lb: /);
    expect(v.message).toContain(`at least ${(1 / KG_PER_LB).toPrecision(6)} lb`);
    expect(v.message).not.toMatch(/\bkg\b/);
  });

  it('without a formatter the table units, as the CLI takes them', () => {
    expect(checkSettingRules(MODELS.road, { rider_mass_kg: 0 })[0].message).toMatch(/^a rider of 0 kg: .*at least 1 kg/);
    expect(checkSettingRules(MODELS.thesis, { start_voltage_v: 40, stop_below_v: 40, stop_below_on: 1 })[0].message).toMatch(/start voltage 40 V is at or below the stop voltage 40 V/);
  });
});

describe('the compare table lists both runs\' inputs', () => {
  const run = (settings: Record<string, number>): RunRecord =>
    ({ summary: {} as RunRecord['summary'], outputs: new Float64Array(0), model: 'road', route: 'Flat', settings, changes: [], road: true }) as RunRecord;

  it('every setting either run used: the differing ones with both values, the rest once, none dropped', () => {
    const kept = run({ drive_mode: 0, pedal_torque_nm: 0, rider_mass_kg: 80, gear_ratio: 1.4 });
    const now = run({ drive_mode: 1, pedal_torque_nm: 0, rider_mass_kg: 80, gear_ratio: 2, cda_m2: 0.5 });
    const { differing, same } = compareInputs(kept, now, 'si');
    expect(differing).toEqual([
      [expect.stringMatching(/^Drive mode \(drive_mode\)$/), 'battery', 'regeneration'],
      [expect.stringContaining('(gear_ratio)'), '1.4', '2'],
      [expect.stringContaining('(cda_m2)'), 'not read', expect.stringMatching(/^0\.5\b/)],
    ]);
    // Pedal torque, the same in both, is still in the table (issue 12: the header omitted it).
    expect(same).toEqual([expect.stringMatching(/\(pedal_torque_nm\) = 0 N·m$/), expect.stringMatching(/^Rider mass \(rider_mass_kg\) = 80 kg$/)]);
    expect(differing.length + same.length).toBe(new Set([...Object.keys(kept.settings), ...Object.keys(now.settings)]).size);
  });

  it('in the page units', () => {
    const { same } = compareInputs(run({ rider_mass_kg: 80 }), run({ rider_mass_kg: 80 }), 'imperial');
    expect(same).toEqual(['Rider mass (rider_mass_kg) = 176.37 lb']);
  });

  it('a reset-time change made mid-ride is listed as pending beside the value the run started with, never as used', () => {
    const kept = run({ start_soc: 1, rider_mass_kg: 80 });
    const now = { ...run({ start_soc: 1, rider_mass_kg: 80 }), pending: { start_soc: 0.5 } };
    const { differing, same } = compareInputs(kept, now, 'si');
    // Both started full: not a difference between the runs.
    expect(differing).toEqual([]);
    expect(same[0]).toBe('State of charge at reset (start_soc) = 1 (pending in this run: 0.5 at the next reset, not used by it)');
    const other = compareInputs(run({ start_soc: 0.8, rider_mass_kg: 80 }), now, 'si').differing;
    expect(other).toEqual([[expect.stringContaining('(start_soc)'), '0.8', '1 (pending: 0.5 at the next reset; not used by this run)']]);
  });
});

describe('compare differences that round to zero', () => {
  it('carry no sign: 43.598 V against 43.600 V is 0.00 (0.0 %), not -0.00 (-0.0 %)', () => {
    expect(difference(43.6, 43.598, 2)).toBe('0.00 (0.0 %)');
    expect(difference(0.02, 0.017, 2)).toBe('0.00');
    // A real difference keeps its sign; its percentage, under 0.05 %, rounds to an unsigned 0.0.
    expect(difference(43.6, 43.59, 2)).toBe('-0.01 (0.0 %)');
    expect(difference(20.1, 6.1, 2)).toBe('-14.00 (-69.7 %)');
  });
});

describe('field labels the summary, compare table and fields share', () => {
  it('a name cut short by its parenthesis keeps its words; a measured value after the name is left off', () => {
    expect(settingLabel('ctrl_phase_current_max_a')).toBe('Motor (phase) current limit');
    expect(settingLabel('jf_kgm2')).toBe('Front-wheel inertia Jf');
    expect(settingLabel('tff_nm')).toBe('Front hub friction torque Tff');
    expect(settingLabel('gravity_mps2')).toBe('Gravity');
  });
  it('no label of the settings table ends in "=" or is empty', () => {
    for (const s of SETTINGS) expect(settingLabel(s.name), s.name).toMatch(/[^=\s]$/);
  });
});

describe('a ride that has not started', () => {
  const at = (time_s: number, stop_reason: string): RunRecord => {
    const outputs = new Float64Array(OUTPUTS.length);
    outputs[OUTPUTS.indexOf('time_s')] = time_s;
    // The start state of a climb too steep to ride: one walk, at walking speed.
    outputs[OUTPUTS.indexOf('walk_count')] = 1;
    return { summary: { stop_reason } as RunRecord['summary'], outputs, model: 'road', route: 'Hilly', settings: {}, changes: [], road: true };
  };
  it('has no statistics at t = 0 while running; one that ended at once, or has run, has', () => {
    expect(notStarted(at(0, 'running'))).toBe(true);
    expect(notStarted(at(0, 'voltage-low'))).toBe(false);
    expect(notStarted(at(0.5, 'running'))).toBe(false);
  });
});
