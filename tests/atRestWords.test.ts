/**
 * A bike at rest is worded by what holds it (src/ui/atRest.ts), the same in the status line, the summary's
 * "ended by" and the chart's rest mark, on real rides on library routes: a rider with nothing to push held
 * at rest after a stop sign, a throttle open on a pack too low to drive (a stall), a thesis bike with its
 * relays open (standing), a board's open relays (standing), a ride paused in a stop sign's dwell and one
 * that walked its climbs. "stalled" is said only of the stall.
 */
import { describe, expect, it } from 'vitest';
import { MODELS, type ModelDescription } from '../src/sim/models.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';
import type { Plant } from '../src/sim/plant.ts';
import { applyRoad, roadOfRoute } from '../src/sim/rideRoad.ts';
import { runToEnd, summarizeOutputs } from '../src/sim/run.ts';
import { rideSettings } from '../src/sim/sweep/rideSettings.ts';
import { RIDER_STATES, riderEvents } from '../src/ui/bike/riderState.ts';
import { rideStatusText } from '../src/ui/rideStatusText.ts';
import { endedByText, recordAtRest, type RunRecord } from '../src/ui/summaryView.ts';
import { core } from './helpers.ts';

function ride(model: ModelDescription, route: string, overrides: Record<string, number>, go: (p: Plant) => void = (p) => void runToEnd(p, { record_interval_s: 1 })) {
  const settings = model.id === 'road' ? rideSettings(model, 'prototype', undefined, overrides) : rideSettings(model, undefined, undefined, overrides);
  const plant = model.create(core, settings);
  try {
    applyRoad(plant, roadOfRoute(loadLibraryRoute(route)));
    go(plant);
    const outputs = plant.outputs.slice();
    const used = Object.fromEntries(SETTINGS.map((s) => [s.name, plant.get(s.name)]));
    const record: RunRecord = { summary: summarizeOutputs(outputs, model.variant, 'fixed'), outputs, model: model.id, route, settings: used, changes: [], road: model.id === 'road' };
    const series = plant.series();
    const c = (name: string) => series.columns.indexOf(name as never);
    const rows = Array.from({ length: series.rows }, (_, r) => ({
      time_s: series.data[r * series.columns.length + c('time_s')],
      distance_m: series.data[r * series.columns.length + c('distance_m')],
      rider_state: model.id === 'road' ? series.data[r * series.columns.length + c('rider_state')] : 0,
    }));
    const status = rideStatusText({ plantStatus: record.summary.stop_reason, playing: false, warp: 100, time_s: record.summary.duration_s, model: model.id, settings: used, soc: model.id === 'road' ? plant.read('soc') : undefined });
    return { record, marks: riderEvents(rows, 0).events, status };
  } finally {
    plant.destroy();
  }
}

const road = MODELS.road;

describe('a bike at rest, in words', () => {
  it('no rider power and no throttle: the stop signs are "stopped at a stop sign", and at rest after the last it is held, not stalled', () => {
    const { record, marks, status } = ride(road, 'reconstructed-test-drive-1', { rider_power_w: 0, throttle: 0, start_speed_mps: 5 });
    expect(record.summary.stop_reason).toBe('stalled');
    expect(recordAtRest(record).word).toBe('held');
    expect(endedByText(record)).toBe('not ended: held (nothing asks the bike to move (no rider power, no throttle), and the rider holds it at rest); a changed input sets it moving');
    expect(status).toMatch(/^Held at \d+:\d\d\.\d\d: nothing asks the bike to move \(no rider power, no throttle\), and the rider holds it at rest\. Change an input/);
    const stops = marks.filter((m) => m.kind === 'stop');
    expect(stops.length).toBe(record.summary.road!.stops_made);
    expect(stops.length).toBeGreaterThan(0);
    expect(new Set(marks.map((m) => m.label))).toEqual(new Set(['stopped at a stop sign', 'walking']));
    expect(marks.filter((m) => m.kind === 'walk').length).toBe(record.summary.road!.walks.count);
  });

  it('the throttle open on a pack too low to drive the motor: stalled, in the summary and the status line alike', () => {
    const { record, status } = ride(road, 'thesis-s1-flat', { start_soc: 0.02, stop_below_on: 0, rider_power_w: 0 });
    expect(record.summary.stop_reason).toBe('stalled');
    expect(record.settings.throttle).toBe(1);
    expect(recordAtRest(record).word).toBe('stalled');
    expect(endedByText(record)).toMatch(/^not ended: stalled \(the throttle is open, but the bike does not move from rest/);
    expect(status).toMatch(/^Stalled at .*: the throttle is open, but the bike does not move from rest/);
  });

  it('the thesis bike with its relays open stands: nothing drives it', () => {
    const { record, status } = ride(MODELS.thesis, 'thesis-s1-flat', { drive_mode: 3 });
    expect(record.summary.stop_reason).toBe('stalled');
    expect(endedByText(record)).toBe('not ended: standing (nothing drives the bike, and static friction holds it at rest); a changed input sets it moving');
    expect(status).toMatch(/^Standing at .*: nothing drives the bike/);
  });

  it("the board's open relays: standing, in the summary as on the status line", () => {
    const { record } = ride(road, 'thesis-s1-flat', { drive_mode: 3, rider_power_w: 0, start_speed_mps: 0 });
    expect(record.summary.stop_reason).toBe('stalled');
    expect(endedByText({ ...record, board: true })).toBe("not ended: standing (the board's relays have the drive off); a changed input sets it moving");
    expect(endedByText(record)).toMatch(/^not ended: held /);
  });

  it('paused in a stop sign\'s dwell the summary says so, not "running" or "stalled"', () => {
    const { record } = ride(road, 'reconstructed-test-drive-1', {}, (p) => {
      p.reset();
      p.record(1);
      for (let t = 1; p.read('rider_state') !== 2 && t < 2000; t += 1) p.advanceAdaptive(t);
    });
    expect(record.summary.stop_reason).toBe('running');
    expect(endedByText(record)).toBe(`not ended: ${RIDER_STATES[2]}`);
    expect(RIDER_STATES[2]).toBe('stopped at a stop sign');
  });

  it('a climb walked: the walks are marked "walking", and the ride ends at the route\'s end', () => {
    const { record, marks } = ride(road, 'reconstructed-test-drive-2', { rider_power_w: 40, throttle: 0 });
    expect(record.summary.stop_reason).toBe('distance');
    expect(endedByText(record)).toBe('distance');
    expect(marks.filter((m) => m.kind === 'walk').length).toBe(record.summary.road!.walks.count);
    expect(record.summary.road!.walks.count).toBeGreaterThan(0);
    expect(marks.every((m) => m.label !== 'stalled')).toBe(true);
  });
});
