/**
 * The Explore view's scenario sets in real Chromium, offline: a corrupt file and one from a
 * newer format version each give a clear message and change nothing (neither the sets the
 * page lists nor what it stored); a good file imports; a built-in set compares with the
 * difference table against the CLI-equivalent rides; and its HTML report, opened with every
 * request refused, shows every chart. Skipped where Chromium is missing, except under CI.
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { rideRun } from '../../src/sim/scenarioSets/rideRun.ts';
import { SCENARIO_SETS_FORMAT, SCENARIO_SETS_VERSION } from '../../src/sim/scenarioSets/schema.ts';
import { loadEbikeNode } from '../../src/sim/node/loadWasm.ts';
import { parseRouteText } from '../../src/sim/routes.ts';
import { browserTestsEnabled, root, startBrowserHarness, type BrowserHarness, showView } from './harness.ts';
import { openReportOffline } from './helpers/offlineReport.ts';

const KEY = 'ebike-explorer/scenario-sets';

async function openSets(page: Page): Promise<void> {
  await showView(page, 'explore');
  await page.getByTestId('explore-sets').evaluate((d) => ((d as HTMLDetailsElement).open = true));
  await page.getByTestId('sets-select').waitFor();
}

const setNames = (page: Page) => page.getByTestId('sets-select').locator('option').allTextContents();
const stored = (page: Page) => page.evaluate((k) => localStorage.getItem(k), KEY);

describe.runIf(browserTestsEnabled)('Explore: scenario sets in Chromium, offline', () => {
  let harness: BrowserHarness;
  const dir = mkdtempSync(join(tmpdir(), 'ebike-sets-'));
  const file = (name: string, text: string) => {
    const p = join(dir, name);
    writeFileSync(p, text);
    return p;
  };
  const goodSet = { name: 'Scenario 3, two riders', runs: [{ label: '600 N', scenario: 'thesis-s3-regen', model: 'thesis', settings: { rider_weight_n: 600 } }, { label: '900 N', scenario: 'thesis-s3-regen', model: 'thesis', settings: { rider_weight_n: 900 } }] };

  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
    rmSync(dir, { recursive: true, force: true });
  });

  it('refuses a corrupt file and a future-version file with a clear message, changing nothing', async () => {
    const { page, errors } = await harness.openPage();
    await openSets(page);
    // One set of the user's own first, so "nothing changed" covers stored sets too.
    await showView(page, 'explore');
    await page.getByTestId('sets-import').setInputFiles(file('good.json', JSON.stringify({ format: SCENARIO_SETS_FORMAT, version: 1, sets: [goodSet] })));
    await expect.poll(() => page.getByTestId('sets-message').innerText()).toContain('Imported 1 set');
    const names = await setNames(page);
    expect(names).toContain('Scenario 3, two riders');
    const before = await stored(page);
    expect(before).toContain('two riders');

    const corrupt = JSON.stringify({ format: SCENARIO_SETS_FORMAT, version: 1, sets: [{ ...goodSet, name: 'Half' }] }).slice(0, 80);
    await page.getByTestId('sets-import').setInputFiles(file('corrupt.json', corrupt));
    await expect.poll(() => page.getByTestId('sets-message').innerText()).toMatch(/^corrupt\.json was not imported: not valid JSON .*nothing was imported/);
    expect(await page.getByTestId('sets-message').getAttribute('class')).toContain('error');
    expect(await setNames(page)).toEqual(names);
    expect(await stored(page)).toBe(before);

    const future = JSON.stringify({ format: SCENARIO_SETS_FORMAT, version: SCENARIO_SETS_VERSION + 1, sets: [{ ...goodSet, name: 'From the future' }] });
    await page.getByTestId('sets-import').setInputFiles(file('future.json', future));
    await expect.poll(() => page.getByTestId('sets-message').innerText()).toContain(`future.json was not imported: this file is scenario-set format version ${SCENARIO_SETS_VERSION + 1}, written by a newer simulator`);
    expect(await setNames(page)).toEqual(names);
    expect(await stored(page)).toBe(before);

    // A bad value deep inside: named by its path, and still nothing taken.
    const bad = JSON.stringify({ format: SCENARIO_SETS_FORMAT, version: 1, sets: [goodSet, { name: 'Bad', runs: [{ label: 'x', scenario: 'thesis-s3-regen', settings: { gear_ratio: 9 } }] }] });
    await page.getByTestId('sets-import').setInputFiles(file('bad.json', bad));
    await expect.poll(() => page.getByTestId('sets-message').innerText()).toContain('sets[1].runs[0].settings.gear_ratio: 9 is outside 1.2 to 4.6');
    expect(await setNames(page)).toEqual(names);
    expect(await stored(page)).toBe(before);

    // Reloaded, the page still has exactly the good set.
    await page.reload();
    await page.getByText('Ready').first().waitFor({ timeout: 60_000 });
    await openSets(page);
    expect(await setNames(page)).toEqual(names);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('compares a built-in set against the same rides in Node, and its report opens offline with every chart', async () => {
    const { page, errors } = await harness.openPage();
    await openSets(page);
    await showView(page, 'explore');
    await page.getByTestId('sets-select').selectOption('Thesis scenario 3 (thesis model): battery mode against regeneration mode');
    await page.getByTestId('sets-compare').click();
    await page.getByTestId('sets-diff').locator('tr').nth(2).waitFor({ timeout: 60_000 });
    const cells = await page.getByTestId('sets-diff').locator('tr').evaluateAll((rows) => rows.map((r) => [...r.children].map((c) => c.textContent ?? '')));
    // The same rides in Node, as the CLI rides them.
    const core = loadEbikeNode();
    const route = parseRouteText(readFileSync(join(root, 'public/routes/thesis-s3.json'), 'utf8'), 'thesis-s3.json');
    const a = rideRun(core, { label: 'a', scenario: 'thesis-s3-battery', model: 'thesis' }, route).metrics;
    const b = rideRun(core, { label: 'b', scenario: 'thesis-s3-regen', model: 'thesis' }, route).metrics;
    const range = cells.find((r) => r[0].startsWith('range'))!;
    expect(range[1]).toBe(a.distance_mi.toFixed(2));
    const dr = b.distance_mi - a.distance_mi;
    expect(Math.abs(dr)).toBeGreaterThan(0.5);
    expect(range[2]).toBe(`${b.distance_mi.toFixed(2)} (${dr < 0 ? '−' : '+'}${Math.abs(dr).toFixed(2)}, ${dr < 0 ? '−' : '+'}${Math.abs((dr / a.distance_mi) * 100).toFixed(1)} %)`);
    // Both drain the pack from 50 V to 40 V, so the same energy over different distances.
    const perMile = cells.find((r) => r[0].startsWith('energy per distance'))!;
    const d = b.wh_per_mi! - a.wh_per_mi!;
    expect(Math.abs(d)).toBeGreaterThan(1);
    expect(perMile[2]).toBe(`${b.wh_per_mi!.toFixed(2)} (${d < 0 ? '−' : '+'}${Math.abs(d).toFixed(2)}, ${d < 0 ? '−' : '+'}${Math.abs((d / a.wh_per_mi!) * 100).toFixed(1)} %)`);
    await page.locator('[data-testid=sets-plot] .main-svg').first().waitFor();

    const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('sets-report').click()]);
    const html = readFileSync(await download.path(), 'utf8');
    const report = await openReportOffline(harness.browser, html, dir);
    expect(report.charts).toBe(1);
    expect(report.rendered).toBe(1);
    expect(report.blocked).toEqual([]);
    expect(report.errors).toEqual([]);
    expect(report.text).toContain('thesis-s3-regen');
    expect(report.text).toMatch(/plant \(wasm\) SHA-256\s*[0-9a-f]{64}/);
    expect(errors).toEqual([]);
    await page.close();
  });
});
