/**
 * The kept compare run across a reload (src/ui/state/keptRunStore.ts): a real ride's record comes back
 * with the same outputs to the bit and the same summary, and a damaged, foreign, old or oversized store
 * is refused with a sentence naming the problem, set aside, and never throws. The ride-progress note
 * (src/ui/state/rideProgressStore.ts) reads only its own version.
 */
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { OUTPUTS } from '../src/sim/plantLayout.generated.ts';
import { applyRoad, roadOfRoute, withStops } from '../src/sim/rideRoad.ts';
import { runToEnd, summarizeOutputs } from '../src/sim/run.ts';
import { rideSettings } from '../src/sim/sweep/rideSettings.ts';
import type { Sample } from '../src/ui/liveCharts.ts';
import {
  KEPT_RUN_FORMAT,
  KEPT_RUN_KEY,
  KEPT_RUN_VERSION,
  loadKeptRun,
  MAX_KEPT_RUN_CHARS,
  MAX_KEPT_SAMPLES,
  parseKeptRun,
  SAMPLE_COLUMNS,
  saveKeptRun,
  serializeKeptRun,
  UNREADABLE_KEY,
  type KeptRun,
} from '../src/ui/state/keptRunStore.ts';
import { parseRideProgress, RIDE_PROGRESS_KEY, rideProgressNote, saveRideProgress } from '../src/ui/state/rideProgressStore.ts';
import type { RunRecord } from '../src/ui/summaryView.ts';
import { UNITS } from '../src/ui/unitSystem.ts';
import { core } from './helpers.ts';

class MemoryStorage {
  readonly m = new Map<string, string>();
  getItem = (k: string) => this.m.get(k) ?? null;
  setItem = (k: string, v: string) => void this.m.set(k, v);
  removeItem = (k: string) => void this.m.delete(k);
}

/** Road model, prototype preset, scenario 1's flat road with two stop signs, to the end: as the page's "To the end" rides it. */
function realKeptRun(): KeptRun {
  const model = MODELS.road;
  const settings = rideSettings(model, 'prototype', undefined, {});
  const plant = model.create(core, settings);
  try {
    applyRoad(plant, withStops(roadOfRoute(loadLibraryRoute('thesis-s1-flat')), [800, 3000]));
    const { series } = runToEnd(plant, { record_interval_s: 2 });
    const idx = SAMPLE_COLUMNS.map((c) => series!.columns.indexOf(c as never));
    const samples = Array.from({ length: series!.rows }, (_, r) => Object.fromEntries(SAMPLE_COLUMNS.map((c, j) => [c, series!.data[r * series!.columns.length + idx[j]]])) as unknown as Sample);
    const outputs = plant.outputs.slice();
    const record: RunRecord = {
      summary: summarizeOutputs(outputs, model.variant, 'adaptive'),
      outputs,
      model: 'road',
      preset: 'Prototype (modified)',
      route: 'Thesis scenario 1: flat road',
      settings: { ...settings } as Record<string, number>,
      pending: { start_soc: 0.5 },
      changes: ['3.2 min: Drive mode: battery → regeneration'],
      road: true,
    };
    return { label: 'kept: road, Prototype (modified), battery', record, samples, integrator: 'adaptive' };
  } finally {
    plant.destroy();
  }
}

describe('the kept run across a reload', () => {
  const kept = realKeptRun();
  const text = serializeKeptRun(kept)!;
  const raw = JSON.parse(text);
  const refusal = (value: unknown) => parseKeptRun(typeof value === 'string' ? value : JSON.stringify(value));

  it('comes back as it went: every output to the bit, the same summary, settings, changes and samples (thinned to the chart\'s bound)', () => {
    expect(kept.record.summary.road!.stops_made).toBe(2);
    expect(kept.samples.length).toBeGreaterThan(MAX_KEPT_SAMPLES);
    const back = parseKeptRun(text).kept!;
    expect(Array.from(back.record.outputs)).toEqual(Array.from(kept.record.outputs));
    expect(back.record.summary).toEqual(kept.record.summary);
    expect(back.record.settings).toEqual(kept.record.settings);
    expect(back.record.pending).toEqual({ start_soc: 0.5 });
    expect(back.record.changes).toEqual(kept.record.changes);
    expect([back.label, back.record.preset, back.record.route, back.record.road, back.integrator]).toEqual([kept.label, kept.record.preset, kept.record.route, true, 'adaptive']);
    expect(back.samples.length).toBe(MAX_KEPT_SAMPLES);
    // The thinning keeps both ends of the ride.
    expect(back.samples[0]).toEqual(kept.samples[0]);
    expect(back.samples.at(-1)).toEqual(kept.samples.at(-1));
    expect(text.length).toBeLessThanOrEqual(MAX_KEPT_RUN_CHARS);
  });

  it('is stored under its key and read back by loadKeptRun', () => {
    const storage = new MemoryStorage();
    expect(saveKeptRun(kept, storage as unknown as Storage)).toBeUndefined();
    expect(storage.m.get(KEPT_RUN_KEY)).toBe(text);
    expect(loadKeptRun(storage as unknown as Storage).kept!.record.summary).toEqual(kept.record.summary);
    expect(loadKeptRun(new MemoryStorage() as unknown as Storage)).toEqual({});
  });

  it('a run whose text would pass the limit is thinned until it fits, and one that cannot fit is said, not stored', () => {
    const long = { ...kept, record: { ...kept.record, changes: Array.from({ length: 1500 }, (_, k) => `${k} min: a change named at some length, to fill the store ${'x'.repeat(80)}`) } };
    const fitted = serializeKeptRun(long)!;
    expect(fitted.length).toBeLessThanOrEqual(MAX_KEPT_RUN_CHARS);
    const back = parseKeptRun(fitted).kept!;
    expect(back.samples.length).toBeLessThan(MAX_KEPT_SAMPLES);
    expect(back.record.changes).toHaveLength(1500);
    const huge = { ...kept, record: { ...kept.record, changes: Array.from({ length: 2000 }, () => 'y'.repeat(400)) } };
    expect(serializeKeptRun(huge)).toBeUndefined();
    const storage = new MemoryStorage();
    expect(saveKeptRun(huge, storage as unknown as Storage)).toMatch(/too large to keep across a reload \(over 262144 characters\)/);
    expect(storage.m.size).toBe(0);
  });

  it('a full quota is said, not thrown', () => {
    const full = { getItem: () => null, setItem: () => { throw new DOMException('quota exceeded', 'QuotaExceededError'); }, removeItem: () => {} };
    expect(saveKeptRun(kept, full as unknown as Storage)).toMatch(/could not be stored for a reload \(quota exceeded\)/);
  });

  it('refuses damaged, foreign and old-version stores, naming the problem', () => {
    const cases: [unknown, RegExp][] = [
      [text.slice(0, 200), /not valid JSON/],
      ['null', /not a kept run/],
      [{ ...raw, format: 'ebike-explorer/scenario-sets' }, /not a kept run \(format "ebike-kept-run"\)/],
      [{ ...raw, version: 0 }, /saved in kept-run format version 0, and this page reads version 1/],
      [{ ...raw, version: KEPT_RUN_VERSION + 1 }, /format version 2/],
      [{ ...raw, version: undefined }, /format version undefined/],
      [{ ...raw, model: 'moped' }, /model "moped" is not one of/],
      [{ ...raw, integrator: 'euler' }, /integrator "euler"/],
      [{ ...raw, outputs: { ...raw.outputs, soc: undefined } }, /outputs\.soc: missing/],
      [{ ...raw, outputs: { ...raw.outputs, voltage_v: null } }, /outputs\.voltage_v: null is not a finite number/],
      [{ ...raw, outputs: { ...raw.outputs, distance_m: '12' } }, /outputs\.distance_m: "12"/],
      [{ ...raw, settings: { ...raw.settings, warp_drive: 1 } }, /settings\.warp_drive is not a setting/],
      [{ ...raw, settings: { ...raw.settings, gear_ratio: 'fast' } }, /settings\.gear_ratio: "fast"/],
      [{ ...raw, pending: [] }, /pending is not an object/],
      [{ ...raw, changes: [1] }, /changes is not a list/],
      [{ ...raw, label: 'x'.repeat(501) }, /label is not a short text/],
      [{ ...raw, samples: { ...raw.samples, columns: ['time_s'] } }, /samples\.columns is not time_s, distance_m/],
      [{ ...raw, samples: { ...raw.samples, rows: [[1, 2, 3]] } }, /samples\.rows\[0\] is not 9 finite numbers/],
      [{ ...raw, samples: { ...raw.samples, rows: Array.from({ length: MAX_KEPT_SAMPLES + 1 }, () => raw.samples.rows[0]) } }, /at most 800 rows/],
      [' '.repeat(MAX_KEPT_RUN_CHARS + 1), /over the limit of 262144/],
    ];
    for (const [value, why] of cases) {
      const r = refusal(value);
      expect(r.kept, String(why)).toBeUndefined();
      expect(r.note, String(why)).toMatch(/^The kept run from before the reload was not restored: /);
      expect(r.note, String(why)).toMatch(why);
    }
  });

  it('never throws on any cut of a valid store, and sets a refused text aside instead of overwriting it', () => {
    for (let n = 0; n < text.length; n += 997) expect(parseKeptRun(text.slice(0, n)).kept).toBeUndefined();
    const storage = new MemoryStorage();
    const damaged = text.slice(0, 5000);
    storage.setItem(KEPT_RUN_KEY, damaged);
    const loaded = loadKeptRun(storage as unknown as Storage);
    expect(loaded.kept).toBeUndefined();
    expect(loaded.note).toContain(`set aside under "${UNREADABLE_KEY}"`);
    expect(storage.m.get(UNREADABLE_KEY)).toBe(damaged);
    expect(storage.m.has(KEPT_RUN_KEY)).toBe(false);
    // Read once: the next load has nothing to refuse.
    expect(loadKeptRun(storage as unknown as Storage)).toEqual({});
  });

  it('every output the plant has is stored by name, so a layout with another order still reads', () => {
    expect(Object.keys(raw.outputs)).toEqual([...OUTPUTS]);
    const reordered = { ...raw, outputs: Object.fromEntries(Object.entries(raw.outputs).reverse()) };
    expect(Array.from(refusal(reordered).kept!.record.outputs)).toEqual(Array.from(kept.record.outputs));
    expect(raw.format).toBe(KEPT_RUN_FORMAT);
  });
});

describe('the ride progress a reload reports', () => {
  it('round-trips, is cleared by a ride at its start, and reads nothing else', () => {
    const storage = new MemoryStorage();
    saveRideProgress({ routeName: 'Thesis scenario 2', time_s: 754.5, distance_m: 4828.032 }, storage as unknown as Storage);
    const back = parseRideProgress(storage.m.get(RIDE_PROGRESS_KEY))!;
    expect(back).toEqual({ routeName: 'Thesis scenario 2', time_s: 754.5, distance_m: 4828.032 });
    // 4828.032 m is 3 mi exactly.
    expect(rideProgressNote(back, UNITS.imperial)).toBe(
      'Before the reload the ride on Thesis scenario 2 was at 12:34.50 (min:s), 3.00 mi. A reload does not resume a ride: it starts again at its start, with your settings.',
    );
    saveRideProgress({ routeName: 'Thesis scenario 2', time_s: 0, distance_m: 0 }, storage as unknown as Storage);
    expect(storage.m.has(RIDE_PROGRESS_KEY)).toBe(false);
    for (const bad of ['{', 'null', '{"version":2,"routeName":"r","time_s":1,"distance_m":1}', '{"version":1,"routeName":"r","time_s":null,"distance_m":1}', '{"version":1,"routeName":"r","time_s":5,"distance_m":-1}']) {
      expect(parseRideProgress(bad), bad).toBeUndefined();
    }
  });
});
