/**
 * In Chromium: the road model's default ride on test drive 2 (prototype preset, 75 kg rider) ends on the
 * low-voltage cut-off with about three quarters of its charge left; the Ride summary flags its distance with
 * the very reason the CLI gives (src/sim/plausibility.ts), and marks the "ended by" line.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { MODELS } from '../../src/sim/models.ts';
import { loadLibraryRoute } from '../../src/sim/node/routeFiles.ts';
import { CUTOFF_FLAG_FIELD, plausibilityFlags } from '../../src/sim/plausibility.ts';
import { roadOfRoute } from '../../src/sim/rideRoad.ts';
import { runModelRide } from '../../src/sim/run.ts';
import { rideSettings } from '../../src/sim/sweep/rideSettings.ts';
import { core } from '../helpers.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';

describe.runIf(browserTestsEnabled)('the cut-off with charge left in the Ride summary', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('test drive 2 to the end: the distance carries the CLI\'s flag, the stop reason a ⚠', async () => {
    const cli = runModelRide(core, MODELS.road, rideSettings(MODELS.road, 'prototype', undefined, {}), roadOfRoute(loadLibraryRoute('reconstructed-test-drive-2'))).summary;
    const flag = plausibilityFlags(cli).find((f) => f.field === CUTOFF_FLAG_FIELD)!;
    expect(flag.reason).toContain('this range is the cut-off\'s, not the battery\'s');
    const { page, errors } = await harness.openPage();
    await page.getByTestId('route-select').selectOption('reconstructed-test-drive-2');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    await page.getByTestId('to-end').click();
    await expect.poll(() => page.locator('#status').innerText(), { timeout: 60_000 }).toMatch(/^Ride ended/);
    const cell = (label: string) => page.getByTestId('summary').locator('tr', { has: page.locator('th', { hasText: new RegExp(`^${label}$`) }) }).locator('td');
    expect(await cell('distance').innerText()).toBe(`${cli.distance_mi.toFixed(2)} mi ⚠ ${flag.reason}`);
    expect(await cell('ended by').innerText()).toBe('voltage-low ⚠ the cut-off, not an empty pack: see distance');
    expect(errors).toEqual([]);
    await page.close();
  }, 120_000);
});
