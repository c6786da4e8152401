/**
 * A range the low-voltage cut-off ended while the pack still had charge is flagged (src/sim/plausibility.ts,
 * cutoffChargeLeftFlag), with the numbers of the stop; a ride that ran the pack nearly empty, or reached the
 * route's end, is not. And a regeneration ride that never braked says why it regenerated nothing
 * (src/sim/rideNotes.ts). Real rides through the sweep's point runner, which tests/sweepEngine.test.ts shows
 * gives the CLI's summary to the bit; the tester's repro (test drive 2, prototype preset, 112.3 kg rider:
 * 3.170 mi since the speed rules hold exactly (2.125 mi on the 3 s rule), soc 0.68 at 43.6 V and 20 A on a
 * climb) is the first case.
 */
import { describe, expect, it } from 'vitest';
import { CUTOFF_CHARGE_LEFT_SOC, CUTOFF_FLAG_FIELD, cutoffChargeLeftFlag, plausibilityFlags } from '../src/sim/plausibility.ts';
import { noRegenNote, rideNotes, UNBRAKED_NOTE_MPS, unbrakedNote } from '../src/sim/rideNotes.ts';
import type { RunSummary } from '../src/sim/run.ts';
import { cutoffChargeLeftCount, cutoffChargeLeftText } from '../src/sim/sweep/cutoffCount.ts';
import { noRegenCount, noRegenText } from '../src/sim/sweep/noRegenCount.ts';
import { nodeRoads } from '../src/sim/sweep/nodePool.ts';
import { runSweepPoint } from '../src/sim/sweep/runPoint.ts';
import type { SweepBase, SweepOutcome, SweepSpec } from '../src/sim/sweep/types.ts';
import { core } from './helpers.ts';

function ride(base: SweepBase, settings: Record<string, number | string>): Extract<SweepOutcome, { ok: true }> {
  const spec: SweepSpec = { version: 1, base: { model: 'road', ...base }, sampling: { kind: 'grid', axes: Object.entries(settings).map(([name, v]) => ({ name, values: [v] })) } };
  const o = runSweepPoint(core, spec, { index: 0, inputs: settings }, nodeRoads(spec));
  if (!o.ok) throw new Error(o.error);
  return o;
}
const TD2 = { route: 'reconstructed-test-drive-2', preset: 'prototype' };
const cutoffFlag = (s: RunSummary) => plausibilityFlags(s).find((f) => f.field === CUTOFF_FLAG_FIELD);

describe('a ride the low-voltage cut-off ended with charge left', () => {
  const light = ride(TD2, { rider_mass_kg: 112.3 });
  const heavier = ride(TD2, { rider_mass_kg: 112.4 });

  it('the tester\'s repro (now 3.170 mi and 3.481 mi; 2.125 and 2.609 on the 3 s rule), both cut off by the sag with most of the charge left', () => {
    const s = light.summary;
    expect(s.distance_mi).toBeCloseTo(3.170, 3);
    expect(heavier.summary.distance_mi).toBeCloseTo(3.481, 3);
    expect(s.stop_reason).toBe('voltage-low');
    // Stopped at the preset's cut-off, drawing the controller's battery current limit, on a climb.
    expect(s.final_voltage_v).toBeCloseTo(s.settings!.stop_below_v, 9);
    expect(s.final_voltage_v).toBeCloseTo(43.6, 9);
    expect(s.final_current_a).toBeCloseTo(s.settings!.ctrl_batt_current_max_a, 9);
    expect(s.final_grade_rad).toBeGreaterThan(0.01);
    // Not empty: two thirds of the charge left, and the rest voltage well above the cut-off (the sag is the load's).
    expect(s.road!.final_soc).toBeGreaterThan(0.6);
    expect(s.road!.energy_left_wh).toBeGreaterThan(300);
    expect(s.road!.final_ocv_v - s.final_voltage_v).toBeGreaterThan(5);
  });

  it('is flagged at the distance with the stop\'s numbers, in the summary and in the sweep outcome', () => {
    const s = light.summary;
    const flag = cutoffFlag(s)!;
    expect(flag.value).toBe(s.distance_m);
    const grade_pct = Math.tan(s.final_grade_rad) * 100;
    expect(flag.reason).toBe(
      `ended by the low-voltage cut-off with ${(s.road!.final_soc * 100).toFixed(0)} % charge left: ` +
        `43.6 V under 20.0 A on a ${grade_pct.toFixed(1)} % climb (${s.road!.final_ocv_v.toFixed(1)} V at rest); ` +
        'the pack sagged under load on the climb; it is not empty: this range is the cut-off\'s, not the battery\'s',
    );
    expect(flag.reason).toContain('with 68 % charge left');
    expect(light.plausibility_flags).toEqual(plausibilityFlags(s));
    expect(cutoffFlag(heavier.summary)).toBeDefined();
    expect(cutoffChargeLeftCount([light, heavier])).toEqual({ flagged: 2, ok: 2 });
    expect(cutoffChargeLeftText([light, heavier])).toMatch(/^⚠ 2 of 2 points ended on the low-voltage cut-off with charge left/);
  });

  it('a ride that ran the pack nearly empty is not flagged (the dd-500w preset from 30 %, regeneration off and on; scenario 2 at 10 %)', () => {
    for (const regen of [0, 1]) {
      const s = ride({ route: 'reconstructed-test-drive-2', preset: 'dd-500w-48v-regen' }, { rider_mass_kg: 130, start_soc: 0.3, ctrl_regen_on: regen }).summary;
      expect(s.distance_mi).toBeCloseTo(regen ? 3.596 : 3.996, 3); // the tester's numbers
      expect(s.stop_reason).toBe('voltage-low');
      expect(s.road!.final_soc).toBeLessThan(0.05);
      expect(cutoffFlag(s)).toBeUndefined();
    }
    const s2 = ride({ scenario: 'thesis-s2-regen', preset: 'prototype' }, {}).summary;
    expect(s2.stop_reason).toBe('voltage-low');
    expect(s2.road!.final_soc).toBeLessThan(CUTOFF_CHARGE_LEFT_SOC);
    expect(cutoffFlag(s2)).toBeUndefined();
    expect(cutoffChargeLeftText([])).toBe('');
  });

  it('a ride that reaches the route\'s end is not flagged, nor a thesis ride (no state of charge)', () => {
    const s = ride(TD2, { rider_mass_kg: 112.3, max_distance_m: 1000 }).summary;
    expect(s.stop_reason).toBe('distance');
    expect(s.road!.final_soc).toBeGreaterThan(0.9);
    expect(cutoffFlag(s)).toBeUndefined();
    const thesis = ride({ scenario: 'thesis-s1-battery-70', model: 'thesis' }, {}).summary;
    expect(thesis.stop_reason).toBe('voltage-low');
    expect(cutoffFlag(thesis)).toBeUndefined();
  });

  it('the threshold: flagged just above it, not at it; on the flat and downhill the reason says so', () => {
    const at = (soc: number, grade_rad = 0) =>
      cutoffChargeLeftFlag({ stop_reason: 'voltage-low', final_voltage_v: 43.6, final_current_a: 12, final_grade_rad: grade_rad, road: { final_soc: soc, final_ocv_v: 49 } as RunSummary['road'] });
    expect(at(CUTOFF_CHARGE_LEFT_SOC)).toBeUndefined();
    expect(at(CUTOFF_CHARGE_LEFT_SOC + 1e-3)).toMatch(/^ended by the low-voltage cut-off with 15 % charge left: 43\.6 V under 12\.0 A on the flat \(49\.0 V at rest\); the pack sagged under load; it is not empty/);
    expect(at(0.5, -Math.atan(0.03))).toContain('on a 3.0 % descent');
  });
});

describe('a regeneration ride that regenerated nothing', () => {
  it('scenario 2, road model, prototype: the rider never brakes (no speed limit, no stop signs), and the note says so', () => {
    const s = ride({ scenario: 'thesis-s2-regen', preset: 'prototype' }, {}).summary;
    expect(s.mode).toBe('regen');
    expect(s.energy_wh.regenerated).toBe(0);
    expect(s.energy_wh.brakes).toBe(0);
    expect(rideNotes(s)).toEqual([{ field: 'energy_wh.regenerated', note: noRegenNote(s) }]);
    expect(noRegenNote(s)).toMatch(/^no energy regenerated: regeneration acts when braking.*set a speed limit for descents or place stop signs$/);
  });

  it('with a speed limit on scenario 3\'s descents the rider brakes, regenerates, and no note is given; nor in battery mode', () => {
    const limited = ride({ scenario: 'thesis-s3-regen', preset: 'prototype' }, { rider_speed_limit_mps: 5 }).summary;
    expect(limited.energy_wh.regenerated!).toBeGreaterThan(0.05);
    expect(rideNotes(limited)).toEqual([]);
    const battery = ride({ scenario: 'thesis-s2-battery', preset: 'prototype' }, {}).summary;
    expect(battery.mode).toBe('battery');
    expect(rideNotes(battery)).toEqual([]);
  });

  it('a sweep counts its regeneration rides that regenerated nothing and gives the first one\'s reason; battery rides and rides that braked are not counted', () => {
    const never = ride({ scenario: 'thesis-s2-regen', preset: 'prototype' }, {});
    const battery = ride({ scenario: 'thesis-s2-battery', preset: 'prototype' }, {});
    const braked = ride({ scenario: 'thesis-s3-regen', preset: 'prototype' }, { rider_speed_limit_mps: 5 });
    const failed: SweepOutcome = { index: 3, inputs: {}, ok: false, error: 'refused' } as SweepOutcome;
    expect(noRegenCount([never, battery, braked, failed])).toEqual({ none: 1, regen: 2, first: noRegenNote(never.summary) });
    expect(noRegenText([never, battery, braked, failed])).toBe(
      '1 of 2 rides in regeneration mode regenerated nothing (the first: regeneration acts when braking, and this rider never braked ' +
        '(the rider brakes only to the speed limit on descents and for stop signs) — set a speed limit for descents or place stop signs).',
    );
    expect(noRegenText([battery, braked])).toBe('');
    expect(noRegenText([])).toBe('');
  });
});

describe('a ride that nothing slowed on its descents', () => {
  it('the Shaker route, prototype preset, no speed limit: above 45 km/h, and the note says why; with a limit, neither', () => {
    const free = ride({ route: 'reconstructed-shaker-to-downtown', preset: 'prototype' }, {}).summary;
    expect(free.settings!.rider_speed_limit_mps).toBe(0);
    expect(free.max_speed_mps).toBeGreaterThan(UNBRAKED_NOTE_MPS);
    expect(free.max_speed_mps * 3.6).toBeGreaterThan(45);
    expect(rideNotes(free)).toContainEqual({ field: 'max_speed_mps', note: unbrakedNote(free) });
    expect(unbrakedNote(free)).toMatch(/^above 45 km\/h \(28 mph\) with no speed limit set: .*set a speed limit for descents/);
    // No ⚠: a bicycle can go so fast (docs/plausibility.md's 100 km/h bound is the flag's).
    expect(plausibilityFlags(free).some((f) => f.field === 'max_speed_mps')).toBe(false);
    const held = ride({ route: 'reconstructed-shaker-to-downtown', preset: 'prototype' }, { rider_speed_limit_mps: 8 }).summary;
    expect(held.max_speed_mps).toBeLessThan(UNBRAKED_NOTE_MPS);
    expect(unbrakedNote(held)).toBeUndefined();
    // The thesis variants have no rider who could brake: no note.
    expect(unbrakedNote({ ...free, road: undefined })).toBeUndefined();
  });
});
