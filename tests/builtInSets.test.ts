/**
 * Every built-in scenario set shows the difference it promises. Each set's runs are ridden as
 * the page rides them (rideRun: the sweep engine's pointRide); what a set compares is read from
 * the runs' own resolved settings, not from its name: the settings in which its runs differ.
 * - runs differing only in a regeneration switch (drive_mode, ctrl_regen_on, regen_chain_on, or a
 *   strategy): the run with regeneration off regenerates exactly nothing (it cannot charge), every
 *   other run regenerates more than 1 Wh, and the runs' net energy per mile differ;
 * - runs differing only in the rider's weight: the heavier rider rides less far on the same pack.
 * A set comparing anything else fails here until this test is told what it should show.
 */
import { describe, expect, it } from 'vitest';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { BUILT_IN_SETS } from '../src/sim/scenarioSets/builtIn.ts';
import { rideRun, runRouteId, runSpec } from '../src/sim/scenarioSets/rideRun.ts';
import type { ScenarioRun } from '../src/sim/scenarioSets/schema.ts';
import { pointRide } from '../src/sim/sweep/pointRide.ts';
import { sweepRoadOfRoute } from '../src/sim/sweep/roads.ts';
import { core } from './helpers.ts';

const REGEN_SWITCHES = new Set(['drive_mode', 'ctrl_regen_on', 'regen_chain_on', 'strategy']);
const RIDER = new Set(['rider_weight_n', 'rider_mass_kg']);
const BATTERY_MODE = 0;

function resolved(run: ScenarioRun): Record<string, number | string> {
  const route = loadLibraryRoute(runRouteId(run));
  const ride = pointRide(core, runSpec(run), { index: 0, inputs: {} }, { [route.id]: sweepRoadOfRoute(route) });
  return { ...ride.settings, model: ride.model.id, strategy: run.strategy ?? '(the model\'s own)' } as Record<string, number | string>;
}

/** Regeneration is off in a run when its mode cannot charge, or the switches that would are off. */
function regenOff(s: Record<string, number | string>, strategy: string | undefined): boolean {
  if (strategy === 'off') return true;
  if (s.model !== 'road') return s.drive_mode === BATTERY_MODE;
  const chain = s.regen_chain_on === 1 && s.drive_mode !== BATTERY_MODE;
  return !chain && s.ctrl_regen_on !== 1;
}

describe('built-in scenario sets', () => {
  it.each(BUILT_IN_SETS.map((s) => [s.name, s] as const))('%s: its runs differ in what it compares', (_name, set) => {
    expect(set.runs.length).toBeGreaterThanOrEqual(2);
    const settings = set.runs.map(resolved);
    const differ = [...new Set(settings.flatMap((s) => Object.keys(s)))].filter((k) => settings.some((s) => s[k] !== settings[0][k]));
    expect(differ.length).toBeGreaterThan(0);
    const metrics = set.runs.map((run) => rideRun(core, run, loadLibraryRoute(runRouteId(run))).metrics);

    if (differ.every((k) => REGEN_SWITCHES.has(k))) {
      const off = set.runs.map((run, k) => regenOff(settings[k], run.strategy));
      expect(off.filter(Boolean)).toHaveLength(1);
      for (const [k, m] of metrics.entries()) {
        if (off[k]) expect(m.regenerated_wh).toBe(0);
        else expect(m.regenerated_wh).toBeGreaterThan(1);
      }
      const base = metrics[off.indexOf(true)];
      for (const m of metrics) if (m !== base) expect(Math.abs(m.wh_per_mi! - base.wh_per_mi!) / base.wh_per_mi!).toBeGreaterThan(0.005);
    } else if (differ.every((k) => RIDER.has(k))) {
      const weight = settings.map((s) => Number(s.rider_weight_n ?? s.rider_mass_kg));
      const order = [...metrics.keys()].sort((a, b) => weight[a] - weight[b]);
      for (let j = 1; j < order.length; j++) expect(metrics[order[j]].distance_mi).toBeLessThan(metrics[order[j - 1]].distance_mi - 0.5);
    } else {
      throw new Error(`${set.name}: its runs differ in ${differ.join(', ')}; say in this test what the set should show`);
    }
  });
});

describe('what the built-in sets say of the rides they avoid', () => {
  it('thesis scenario 2 unpedalled crawls up its first +2 % climb until the 40 V cut-off at 2.98 mi, short of the 3 mi descent', () => {
    const run: ScenarioRun = { label: 'unpedalled', scenario: 'thesis-s2-battery', model: 'thesis' };
    const { summary } = rideRun(core, run, loadLibraryRoute(runRouteId(run)));
    expect(summary.stop_reason).toBe('voltage-low');
    expect(summary.final_voltage_v).toBeCloseTo(40, 6);
    expect(summary.distance_mi).toBeGreaterThan(2.97);
    expect(summary.distance_mi).toBeLessThan(3);
    expect(summary.final_grade_rad).toBeCloseTo(0.02, 9);
    expect(summary.final_speed_mph).toBeLessThan(0.1);
    expect(summary.final_speed_mph).toBeGreaterThan(0);
    const set = BUILT_IN_SETS.find((s) => s.name.startsWith('Thesis scenario 2'))!;
    expect(set.description).toContain('40 V cut-off at 2.98 mi');
  });
});
