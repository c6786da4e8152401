/**
 * The summary and the compare table show the plausibility flags (src/sim/plausibility.ts, tested in
 * tests/plausibility.test.ts) beside the very number each flag is about: each line's field is a number of the
 * run's summary, and the line shows that number (in SI units here), so the flag cannot sit beside another.
 */
import { describe, expect, it } from 'vitest';
import { SUMMARY_LINES, type RunRecord } from '../src/ui/summaryView.ts';
import { UNITS } from '../src/ui/unitSystem.ts';
import { MODELS } from '../src/sim/models.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { CUTOFF_FLAG_FIELD, MAX_CADENCE_RPM, plausibilityFlags } from '../src/sim/plausibility.ts';
import { roadOfRoute } from '../src/sim/rideRoad.ts';
import { runModelRide } from '../src/sim/run.ts';
import { rideSettings } from '../src/sim/sweep/rideSettings.ts';
import { core } from './helpers.ts';

const at = (o: unknown, path: string) => path.split('.').reduce<unknown>((x, k) => (x as Record<string, unknown> | undefined)?.[k], o);

describe('summary flags', () => {
  const model = MODELS.road;
  const settings = rideSettings(model, 'prototype', undefined, { headwind_mps: -29.95, rider_target_speed_mps: 29.95 });
  const { summary } = runModelRide(core, model, settings, roadOfRoute(loadLibraryRoute('thesis-s3')));
  const record = { summary, road: true } as RunRecord;
  /** What each line shows as a number from the summary alone (the lines that read the plant's outputs are checked against the summary's copy). */
  const shown: Record<string, number> = {
    distance_m: summary.distance_m,
    duration_s: summary.duration_min * 60,
    final_voltage_v: summary.final_voltage_v,
    max_speed_mps: summary.max_speed_mps,
    max_pedal_rpm: summary.max_pedal_rpm,
  };

  it('every flagged line names a number of the summary, and shows that number', () => {
    const flagged = SUMMARY_LINES.filter((l) => l.field);
    expect(flagged.map((l) => l.label)).toEqual(['distance', 'time', 'final voltage', 'max speed', 'max cadence', 'hottest motor winding', 'air drag loss', 'friction brake loss']);
    for (const l of flagged) {
      const v = at(summary, l.field!);
      expect(typeof v === 'number' && Number.isFinite(v), l.field).toBe(true);
      if (l.field! in shown) {
        const value = l.value(record, UNITS.si)!;
        // SI shows the time in minutes and the distance in km.
        const si = l.field === 'duration_s' ? value * 60 : l.field === 'distance_m' ? value * 1000 : value;
        expect(si, l.label).toBeCloseTo(v as number, 9);
      }
    }
  });

  it('the tailwind ride\'s flags fall on lines the summary shows: max speed, time, air drag loss (and cadence where beyond a person\'s)', () => {
    const fields = new Set(SUMMARY_LINES.map((l) => l.field));
    const cadence = summary.max_pedal_rpm > MAX_CADENCE_RPM ? ['max_pedal_rpm'] : [];
    expect(plausibilityFlags(summary).map((f) => f.field).filter((f) => fields.has(f))).toEqual(['duration_s', 'max_speed_mps', ...cadence, 'energy_wh.drag']);
  });

  it('a ride the cut-off ended with charge left is flagged on the distance line, and the flag is the distance shown', () => {
    const cut = runModelRide(core, model, rideSettings(model, 'prototype', undefined, { rider_mass_kg: 112.3 }), roadOfRoute(loadLibraryRoute('reconstructed-test-drive-2'))).summary;
    const line = SUMMARY_LINES.find((l) => l.field === CUTOFF_FLAG_FIELD)!;
    expect(line.label).toBe('distance');
    const flag = plausibilityFlags(cut).find((f) => f.field === line.field)!;
    expect(flag.reason).toContain('this range is the cut-off\'s, not the battery\'s');
    expect(line.value({ summary: cut, road: true } as RunRecord, UNITS.si)! * 1000).toBeCloseTo(flag.value, 6);
  });
});
