/**
 * Performance curves in the Explore view, in real Chromium, offline: the page's curves are the
 * sim's perfCurves of the same set-ups (the same wasm, so equal to the last bit), up to four
 * set-ups overlay and a fifth cannot be added, a bad set-up is refused by name, and the
 * dashboard's ride (this run and the kept one) is drawn on top as operating points whose
 * speeds and currents are the ride's own. Skipped where Chromium is missing, except under CI.
 */
import { readFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { perfCurveSets } from '../../src/sim/perfCurves.ts';
import { loadEbikeNode } from '../../src/sim/node/loadWasm.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness, showView } from './harness.ts';

const MPH = 0.44704;

interface Trace { name: string; x: number[]; y: number[]; yaxis: string; mode: string }
const traces = (page: Page) => page.getByTestId('curves-plot').evaluate((el) => (el as unknown as { data: Trace[] }).data.map((t) => ({ name: t.name, x: Array.from(t.x), y: Array.from(t.y), yaxis: t.yaxis, mode: t.mode })));

describe.runIf(browserTestsEnabled)('Explore: performance curves in Chromium, offline', () => {
  let harness: BrowserHarness;

  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('draws the sim\'s curves for up to four set-ups, with the ride\'s operating points on top', async () => {
    const { page, errors } = await harness.openPage();
    // A road-model ride to the end, kept, then this run again: both draw as operating points.
    await page.getByTestId('to-end').click();
    await expect.poll(() => page.locator('#status').innerText(), { timeout: 60_000 }).toMatch(/^Ride ended/);
    await page.getByTestId('keep').click();
    await showView(page, 'explore');
    await page.getByTestId('explore-curves').evaluate((d) => ((d as HTMLDetailsElement).open = true));
    await expect.poll(() => page.getByTestId('curves-plot').getAttribute('data-setups'), { timeout: 30_000 }).toBe('2');

    // Set-up 2 becomes a heavier rider into a headwind on the 750 W hub.
    await page.getByTestId('curves-preset-1').selectOption('hub-750w-52v');
    await page.getByTestId('curves-wind-1').fill('4');
    await page.getByTestId('curves-settings-1').fill('rider_mass_kg = 95');
    await page.getByTestId('curves-settings-1').dispatchEvent('change');
    await expect.poll(async () => (await traces(page)).some((t) => t.name.startsWith('prototype, flat') && t.y.length > 0) && (await page.getByTestId('curves-message').innerText()).includes('prototype, flat')).toBe(true);
    await page.waitForTimeout(300);
    const drawn = await traces(page);
    const expected = perfCurveSets(loadEbikeNode(), [
      { label: 'prototype, 3 % climb', preset: 'prototype', settings: {}, grade: 0.03, throttle: 1, headwind_mps: 0 },
      { label: 'prototype, flat', preset: 'hub-750w-52v', settings: { rider_mass_kg: 95 }, grade: 0, throttle: 1, headwind_mps: 4 },
    ], { v_min_mps: 0.25, v_max_mps: 30 * MPH, points: 120 });
    const check = (name: string, values: Float64Array, scale = 1) => {
      const t = drawn.find((d) => d.name === name)!;
      expect(t, name).toBeDefined();
      expect(t.y).toEqual(Array.from(values, (v) => v * scale));
    };
    for (const [k, c] of expected.entries()) {
      const label = c.setup.label!;
      const t = drawn.find((d) => d.name === label)!;
      expect(t.x).toEqual(Array.from(c.speed_mps, (v) => v / MPH));
      check(label, c.drive.battery_power_w);
      check(`${label}, load line`, c.drive.load_force_n);
      check(`${label}, motor thrust`, c.drive.motor_thrust_n);
      check(`${label}, system efficiency`, c.drive.system_efficiency, 100);
      check(`${label}, battery current`, c.drive.battery_current_a);
      if (c.steady.status === 'found') {
        const steady = drawn.filter((d) => d.name === `${label}, steady`);
        expect(steady).toHaveLength(4);
        expect(steady[0].x[0]).toBe(c.steady.speed_mps! / MPH);
      }
      expect(k).toBeLessThan(2);
    }
    expect(Array.from(expected[1].drive.load_force_n)).not.toEqual(Array.from(expected[0].drive.load_force_n));

    // The ride's operating points: this run and the kept one, speed in mph and current in A.
    const ride = drawn.filter((d) => d.name.startsWith('ride: ') && d.yaxis === 'y4');
    expect(ride.map((d) => d.name)).toEqual(['ride: this ride', 'ride: kept run']);
    expect(ride[0].x.length).toBeGreaterThan(30);
    expect(ride[1].x).toEqual(ride[0].x);
    // The same rows the dashboard's own CSV export has (one a simulated second), where the bike moves.
    await showView(page, 'ride');
    const [dl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-csv').click()]);
    const lines = readFileSync(await dl.path(), 'utf8').trim().split(/\r?\n/);
    const head = lines[0].split(',');
    const rows = lines.slice(1).map((l) => l.split(',').map(Number));
    const moving = rows.filter((r) => r[head.indexOf('speed_mps')] >= 0.1);
    const csvSpeed = moving.map((r) => r[head.indexOf('speed_mps')] / MPH);
    const csvCurrent = moving.map((r) => r[head.indexOf('current_a')]);
    // The CSV adds the ride's very last row; otherwise row for row.
    expect(ride[0].x.length === csvSpeed.length || ride[0].x.length === csvSpeed.length - 1).toBe(true);
    ride[0].x.forEach((v, i) => expect(v).toBeCloseTo(csvSpeed[i], 9));
    ride[0].y.forEach((v, i) => expect(v).toBeCloseTo(csvCurrent[i], 9));

    // Up to four set-ups, then no more; a bad one is refused by name.
    await showView(page, 'explore');
    await page.getByTestId('curves-add').click();
    await page.getByTestId('curves-add').click();
    await expect.poll(() => page.getByTestId('curves-plot').getAttribute('data-setups')).toBe('4');
    expect(await page.getByTestId('curves-add').isDisabled()).toBe(true);
    await page.getByTestId('curves-settings-2').fill('gear_ratio = 99');
    await page.getByTestId('curves-settings-2').dispatchEvent('change');
    await expect.poll(() => page.getByTestId('curves-message').innerText()).toMatch(/^set-up 3: gear_ratio: 99 is outside/);

    // An emptied field is refused, not read as 0 (a flat road); a top speed out of range is refused, not clamped to 80 mph.
    const change = async (id: string, v: string) => {
      await page.getByTestId(id).fill(v);
      await page.getByTestId(id).dispatchEvent('change');
    };
    await change('curves-settings-2', '');
    await change('curves-grade-0', '');
    await expect.poll(() => page.getByTestId('curves-message').innerText()).toBe('set-up 1: grade (empty) % is outside −30 to 30 %');
    await change('curves-grade-0', '3');
    for (const [v, text] of [['200', '200'], ['', '(empty)']]) {
      await change('curves-vmax', v);
      await expect.poll(() => page.getByTestId('curves-message').innerText()).toBe(`top speed ${text} mph is outside 5 to 80 mph`);
      expect(await page.getByTestId('curves-vmax').getAttribute('aria-invalid')).not.toBeNull();
    }
    await change('curves-vmax', '40');
    await expect.poll(() => page.getByTestId('curves-message').innerText()).toMatch(/^prototype, 3 % climb: steady at [\d.]+ mph/);
    expect(await page.getByTestId('curves-vmax').getAttribute('aria-invalid')).toBeNull();
    // The speed axis ends at the 40 mph asked for.
    const top = await page.evaluate(() => {
      const d = (document.querySelector('[data-testid=curves-plot]') as unknown as { data: { x: number[] }[] }).data;
      return Math.max(...d.flatMap((t) => t.x ?? []));
    });
    expect(top).toBeCloseTo(40, 6);
    expect(errors).toEqual([]);
    await page.close();
  });
});
