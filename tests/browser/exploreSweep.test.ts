/**
 * Sweeps in the Explore view, in real Chromium, offline, on the sweep engine's worker pool:
 * - Cancel stops every worker within 200 ms of the click (measured in the page from the click
 *   to the last pool Worker's terminate(), counted by a wrapper round the Worker constructor)
 *   and no result arrives after it;
 * - a finished sweep's points equal the engine's runs of the same inputs in Node; a failed
 *   point is listed with its reason and the others run;
 * - hovering a point shows its inputs, clicking it picks it, and "Open in the ride" loads that
 *   run into the dashboard;
 * - the HTML report opens with every request refused and draws every chart;
 * - the share link reproduces the view, and a tampered one is refused with a message.
 * Skipped where Chromium is missing, except under CI.
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadRoadFile } from '../../src/sim/node/loadRoad.ts';
import { loadEbikeNode } from '../../src/sim/node/loadWasm.ts';
import { parseRouteText } from '../../src/sim/routes.ts';
import { sweepRoadOfRoute } from '../../src/sim/sweep/roads.ts';
import { runSweepPoint } from '../../src/sim/sweep/runPoint.ts';
import { planSweep } from '../../src/sim/sweep/plan.ts';
import type { SweepSpec } from '../../src/sim/sweep/types.ts';
import { browserTestsEnabled, root, startBrowserHarness, useBrowserHarness, type BrowserHarness, showView } from './harness.ts';
import { openReportOffline } from './helpers/offlineReport.ts';

/** Counts the pool's Workers (sweepWorker) alive, and when each was terminated; notes the Cancel click's time. */
const WORKER_PROBE = `(() => {
  const Orig = window.Worker;
  const probe = { created: 0, live: 0, terminatedAt: [], cancelAt: null };
  window.__poolProbe = probe;
  window.Worker = class extends Orig {
    constructor(url, opts) {
      super(url, opts);
      this.__pool = String(url).includes('sweepWorker');
      if (this.__pool) { probe.created++; probe.live++; }
    }
    terminate() {
      super.terminate();
      if (this.__pool && !this.__done) { this.__done = true; probe.live--; probe.terminatedAt.push(performance.now()); }
    }
  };
  document.addEventListener('click', (e) => {
    if (e.target instanceof Element && e.target.closest('[data-testid=explore-cancel]')) probe.cancelAt = performance.now();
  }, true);
})();`;

interface Probe { created: number; live: number; terminatedAt: number[]; cancelAt: number | null }
const probe = (page: Page) => page.evaluate(() => (window as unknown as { __poolProbe: Probe }).__poolProbe);

async function setParams(page: Page, rows: [string, string][]): Promise<void> {
  // Remove the form's own rows, then add ours.
  while (await page.locator('.explore-param button').count()) await page.locator('.explore-param button').first().click();
  for (const [k, [name, values]] of rows.entries()) {
    await page.getByTestId('explore-add-param').click();
    await page.getByTestId(`explore-param-name-${k}`).selectOption(name);
    await page.getByTestId(`explore-param-values-${k}`).fill(values);
  }
}

const statusText = (page: Page) => page.getByTestId('explore-status').innerText();

describe.runIf(browserTestsEnabled)('Explore: sweeps in Chromium, offline, on the worker pool', () => {
  let harness: BrowserHarness;
  const dir = mkdtempSync(join(tmpdir(), 'ebike-sweep-'));

  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
    rmSync(dir, { recursive: true, force: true });
  });

  it('stops every worker within 200 ms of Cancel, and nothing arrives after', async () => {
    const { page, errors } = await harness.openPage({ initScript: WORKER_PROBE });
    await showView(page, 'explore');
    await page.getByTestId('explore-ride').selectOption('scenario:thesis-s3-regen');
    // Big enough that it is still running when Cancel is clicked on an idle machine (a thesis ride is ~0.3 ms).
    const gears = Array.from({ length: 18 }, (_, k) => (1.2 + 0.2 * k).toFixed(1)).join(', ');
    await setParams(page, [['rider_weight_n', '500:1000:1'], ['drive_mode', 'battery, regen'], ['gear_ratio', gears]]);
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('18,036 runs');
    await page.getByTestId('explore-run').click();
    // Busy: the pool's workers are up and results are coming in.
    await expect.poll(async () => Number(await page.getByTestId('explore-progress').getAttribute('value')), { timeout: 60_000 }).toBeGreaterThanOrEqual(8);
    const before = await probe(page);
    expect(before.created).toBeGreaterThanOrEqual(1);
    expect(before.live).toBe(before.created);
    await page.getByTestId('explore-cancel').click();
    await expect.poll(async () => (await probe(page)).live, { timeout: 5_000 }).toBe(0);
    const after = await probe(page);
    const latency_ms = Math.max(...after.terminatedAt) - after.cancelAt!;
    console.log(`cancel: ${after.created} pool workers, all terminated ${latency_ms.toFixed(1)} ms after the click`);
    expect(after.terminatedAt).toHaveLength(after.created);
    expect(latency_ms).toBeLessThan(200);
    await expect.poll(() => statusText(page)).toMatch(/^Cancelled: \d+ of 18036 runs had finished/);
    const done = Number(/Cancelled: (\d+)/.exec(await statusText(page))![1]);
    expect(done).toBeLessThan(18036);
    const progress = await page.getByTestId('explore-progress').getAttribute('value');
    await page.waitForTimeout(600);
    expect(await page.getByTestId('explore-progress').getAttribute('value')).toBe(progress);
    expect((await probe(page)).created).toBe(after.created);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('refuses a typed value no point could ride at its field, runs a sweep whose points equal the engine\'s single runs, lists a failed point, and opens a clicked point in the ride', async () => {
    const { page, errors } = await harness.openPage();
    await showView(page, 'explore');
    // No sweep yet, so nothing to export: the buttons are not shown (they once were, and gave a CSV of no rows).
    for (const id of ['explore-csv', 'explore-json', 'explore-png', 'explore-report', 'explore-share']) expect(await page.getByTestId(id).isVisible()).toBe(false);
    await page.getByTestId('explore-ride').selectOption('scenario:thesis-s3-regen');
    // Values each point would refuse: named at the field with their position, and nothing can run.
    await setParams(page, [['gear_ratio', '1.4, 1.8, 9'], ['drive_mode', 'battery, regen']]);
    for (const [typed, shown] of [
      ['1.4, 1.8, 9', 'value 3 of 3 (9): gear_ratio: 9 is outside the allowed range 1.2 to 4.6'],
      ['abc, 1.8', 'value 1 of 2 (abc): gear_ratio: "abc" is not a number'],
      ['1.4, NaN', 'value 2 of 2 (NaN): gear_ratio: "NaN" is not a number'],
      ['1.4, 1.8, 1e308', 'value 3 of 3 (1e+308): gear_ratio: 1e+308 is outside the allowed range 1.2 to 4.6'],
    ]) {
      await page.getByTestId('explore-param-values-0').fill(typed);
      await expect.poll(() => page.getByTestId('explore-param-error-0').innerText()).toBe(shown);
      expect(await page.getByTestId('explore-param-values-0').getAttribute('aria-invalid')).toBe('true');
      expect(await page.getByTestId('explore-size').innerText()).toBe(`parameter 1 (gear_ratio): ${shown}`);
      expect(await page.getByTestId('explore-run').isDisabled()).toBe(true);
    }
    // A rider of 5 N is inside the table's range but no rider (settingRules.ts): that depends on the whole point, so those points fail alone.
    await setParams(page, [['rider_weight_n', '700, 800, 5'], ['drive_mode', 'battery, regen']]);
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('6 runs');
    expect(await page.getByTestId('explore-run').isDisabled()).toBe(false);
    await page.getByTestId('explore-run').click();
    await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/^Done: 6 runs in [\d.]+ s, 2 failed\./);
    const failures = await page.getByTestId('explore-failure-list').locator('li').allTextContents();
    expect(failures).toHaveLength(2);
    for (const f of failures) expect(f).toMatch(/rider_weight_n = 5.*rider_weight_n: a rider weighing 5 N/);

    // The CSV's numbers against the engine's runs of the same spec in Node.
    const spec: SweepSpec = { version: 1, base: { scenario: 'thesis-s3-regen', model: 'thesis' }, sampling: { kind: 'grid', axes: [{ name: 'rider_weight_n', values: [700, 800, 5] }, { name: 'drive_mode', values: ['battery', 'regen'] }] } };
    const core = loadEbikeNode();
    const roads = { 'thesis-s3': sweepRoadOfRoute(parseRouteText(readFileSync(join(root, 'public/routes/thesis-s3.json'), 'utf8'), 'thesis-s3')) };
    const expected = planSweep(spec).map((p) => runSweepPoint(core, spec, p, roads));
    expect(await page.getByTestId('explore-csv').isVisible()).toBe(true);
    const [csvDl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('explore-csv').click()]);
    const rows = readFileSync(await csvDl.path(), 'utf8').trim().split('\r\n').map((l) => l.split(','));
    expect(rows[0].slice(0, 5)).toEqual(['index', 'rider_weight_n', 'drive_mode', 'ok', 'distance_mi']);
    for (const o of expected) {
      const row = rows.find((r) => r[0] === String(o.index))!;
      expect(row[3]).toBe(String(o.ok));
      if (o.ok) {
        expect(Number(row[4])).toBe(o.metrics.distance_mi);
        expect(Number(row[6])).toBe(o.metrics.energy_wh);
      }
    }

    // Hover: a point's inputs. Lines of range against rider_weight_n, one per drive mode.
    await page.locator('[data-testid=explore-plot] .main-svg').first().waitFor();
    const point = page.locator('[data-testid=explore-plot] .scatterlayer .trace').first().locator('.points path').nth(1);
    // Plotly's drag layer takes the pointer: move the mouse to the point's centre, as a user does.
    await point.scrollIntoViewIfNeeded();
    const box = (await point.boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await expect.poll(() => page.locator('[data-testid=explore-plot] .hoverlayer').textContent()).toMatch(/rider_weight_n = 800[\s\S]*drive_mode = battery/);
    await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
    await expect.poll(() => page.getByTestId('explore-picked').innerText()).toMatch(/Run #2: rider_weight_n = 800, drive_mode = battery/);
    await page.getByTestId('explore-open-run').click();
    await expect.poll(() => page.locator('#status').innerText(), { timeout: 60_000 }).toMatch(/^Ready: Thesis scenario 3/);
    const saved = await page.evaluate(() => JSON.parse(localStorage.getItem('ebike-dashboard/v2')!));
    expect(saved.model).toBe('thesis');
    expect(saved.routeId).toBe('thesis-s3');
    expect(saved.settings.thesis.rider_weight_n).toBe(800);
    expect(saved.settings.thesis.drive_mode ?? 0).toBe(0);
    await showView(page, 'ride');
    expect(await page.getByTestId('model-select').inputValue()).toBe('thesis');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('rebuilds every row\'s setting list on a model change, switching rider_weight_n to rider_mass_kg and flagging a setting the model does not read', async () => {
    const { page, errors } = await harness.openPage();
    await showView(page, 'explore');
    const options = (k: number) => page.getByTestId(`explore-param-name-${k}`).locator('option').evaluateAll((os) => os.map((o) => (o as HTMLOptionElement).value));
    // The form's first sweep: rider_weight_n 500…1000 N and drive_mode on the thesis model.
    expect(await page.getByTestId('explore-param-name-0').inputValue()).toBe('rider_weight_n');
    await page.getByTestId('explore-ride').selectOption('route:reconstructed-test-drive-2');
    await page.getByTestId('explore-model').selectOption('road');
    expect(await page.getByTestId('explore-param-name-0').inputValue()).toBe('rider_mass_kg');
    const kg = (await page.getByTestId('explore-param-values-0').inputValue()).split(',').map(Number);
    expect(kg).toHaveLength(6);
    expect(Math.abs(kg[2] * 9.81 - 700)).toBeLessThan(0.01);
    expect(await page.getByTestId('explore-param-note-0').innerText()).toMatch(/rider_weight_n is not read by the road model: switched to rider_mass_kg/);
    expect(await page.getByTestId('explore-param-name-1').inputValue()).toBe('drive_mode');
    for (const k of [0, 1]) {
      const names = await options(k);
      expect(names).toContain('rider_mass_kg');
      expect(names).toContain('ctrl_regen_on');
      expect(names).not.toContain('rider_weight_n');
    }
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('12 runs');
    expect(await page.getByTestId('explore-run').isDisabled()).toBe(false);
    // A road-only setting, then back to the thesis model: flagged at its row, and nothing runs.
    await page.getByTestId('explore-param-name-1').selectOption('ctrl_regen_on');
    await page.getByTestId('explore-param-values-1').fill('0, 1');
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('12 runs');
    await page.getByTestId('explore-model').selectOption('thesis');
    expect(await page.getByTestId('explore-param-name-0').inputValue()).toBe('rider_mass_kg');
    expect(await options(0)).not.toContain('ctrl_regen_on');
    await expect.poll(() => page.getByTestId('explore-param-error-1').innerText()).toBe('ctrl_regen_on is not read by the thesis model: choose one of its settings');
    expect(await page.getByTestId('explore-run').isDisabled()).toBe(true);
    await page.getByTestId('explore-param-name-1').selectOption('drive_mode');
    await page.getByTestId('explore-param-values-1').fill('battery, regen');
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('12 runs');
    expect(await page.getByTestId('explore-run').isDisabled()).toBe(false);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('sweeps the ride\'s imported route: offered by its name once the ride has it, each point as the engine rides that file in Node; the share link, which cannot carry it, is refused', async () => {
    // Two hills 10 m high over 2.2 km (up to about 6 %): elevations that change the energy.
    const pts = Array.from({ length: 101 }, (_, k) => [41.5 + k * 0.0002, -81.6, 200 + 5 * Math.sin((k / 100) * 4 * Math.PI)]);
    const file = join(dir, 'two-hills.gpx');
    writeFileSync(file, `<?xml version="1.0"?><gpx version="1.1" xmlns="http://www.topografix.com/GPX/1/1"><trk><name>two hills</name><trkseg>${pts.map(([lat, lon, h]) => `<trkpt lat="${lat}" lon="${lon}"><ele>${h}</ele></trkpt>`).join('')}</trkseg></trk></gpx>`);
    const { page, errors } = await harness.openPage();
    await showView(page, 'explore');
    const rides = () => page.getByTestId('explore-ride').locator('option').allTextContents();
    expect((await rides()).filter((t) => /drawn or imported/.test(t))).toEqual([]);

    await showView(page, 'ride');
    await page.getByTestId('route-import').setInputFiles(file);
    await expect.poll(() => page.locator('#status').innerText(), { timeout: 60_000 }).toMatch(/^Ready: two hills/);
    await showView(page, 'explore');
    await page.getByTestId('explore-ride').focus();
    expect((await rides()).filter((t) => /drawn or imported/.test(t))).toEqual(['route: the ride\'s drawn or imported route (two hills)']);
    await page.getByTestId('explore-ride').selectOption('route:custom');
    await page.getByTestId('explore-model').selectOption('road');
    await setParams(page, [['rider_mass_kg', '60, 95']]);
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('2 runs');
    await page.getByTestId('explore-run').click();
    await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/^Done: 2 runs in [\d.]+ s, 0 failed\./);

    // The same file ridden by the engine in Node (sim --route FILE's road). The page's grade comes from
    // Chromium's Math.sin/atan2 (last-bit differences), which move the adaptive integrator's steps: measured
    // 3e-8 relative. 1e-6 is far below what another road would change (the flat file alone: percents).
    const loaded = loadRoadFile(file);
    const spec: SweepSpec = { version: 1, base: { route: 'custom', model: 'road', preset: 'prototype' }, sampling: { kind: 'grid', axes: [{ name: 'rider_mass_kg', values: [60, 95] }] } };
    const expected = planSweep(spec).map((p) => runSweepPoint(loadEbikeNode(), spec, p, { custom: { road: loaded.road, route: { id: 'custom', ...loaded.route } } }));
    const [csvDl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('explore-csv').click()]);
    const rows = readFileSync(await csvDl.path(), 'utf8').trim().split('\r\n').map((l) => l.split(','));
    expect(rows[0].slice(0, 6)).toEqual(['index', 'rider_mass_kg', 'ok', 'distance_mi', 'time_s', 'energy_wh']);
    for (const o of expected) {
      if (!o.ok) throw new Error(o.error);
      const row = rows[o.index + 1];
      expect(row[2]).toBe('true');
      for (const [k, v] of [[3, o.metrics.distance_mi], [4, o.metrics.time_s], [5, o.metrics.energy_wh]] as const) expect(Math.abs(Number(row[k]) - v) / v).toBeLessThan(1e-6);
      expect(o.summary.route).toMatchObject({ id: 'custom', name: 'two hills' });
    }
    // The whole file ridden (about 2.2 km), and the heavier rider needs more energy on its hills.
    expect(Number(rows[1][3]) * 1609.344).toBeGreaterThan(2200);
    expect(Number(rows[2][5])).toBeGreaterThan(Number(rows[1][5]));

    await page.getByTestId('explore-share').click();
    await expect.poll(() => statusText(page)).toMatch(/^This sweep rides the ride's drawn or imported route, which a link does not carry/);
    expect(page.url()).not.toMatch(/[?&]explore=/);

    // Back on a library route: the choice stays, marked, and is refused rather than swapped for another road.
    await showView(page, 'ride');
    await page.getByTestId('route-select').selectOption('thesis-s1-flat');
    await expect.poll(() => page.locator('#status').innerText(), { timeout: 60_000 }).toMatch(/^Ready: Thesis scenario 1/);
    await showView(page, 'explore');
    await page.getByTestId('explore-ride').focus();
    expect((await rides()).filter((t) => /drawn or imported/.test(t))).toEqual(['route: the ride\'s drawn or imported route (none now)']);
    await page.getByTestId('explore-param-values-0').fill('60, 95, 120');
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('the ride has no drawn or imported route now: draw or import one in the Ride view, or choose another ride');
    expect(await page.getByTestId('explore-run').isDisabled()).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('refuses a sample\'s runs or seed that is not a whole number at its field, and runs once it is (a seed of 1.5 once left the page at "Starting…" for good)', async () => {
    const { page, errors } = await harness.openPage();
    await showView(page, 'explore');
    await setParams(page, [['rider_weight_n', '500:1000']]);
    await page.getByTestId('explore-kind').selectOption('lhs');
    const type = async (id: 'explore-count' | 'explore-seed', v: string) => {
      await page.getByTestId(id).fill(v);
      await page.getByTestId(id).dispatchEvent('change');
    };
    await type('explore-count', '4');
    for (const [seed, shown] of [['1.5', 'seed: "1.5" is not a whole number (the same seed gives the same sample)'], ['', 'seed: "" is not a whole number (the same seed gives the same sample)']]) {
      await type('explore-seed', seed);
      await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe(shown);
      expect(await page.getByTestId('explore-seed').getAttribute('aria-invalid')).toBe('true');
      expect(await page.getByTestId('explore-run').isDisabled()).toBe(true);
    }
    await type('explore-seed', '7');
    await type('explore-count', '');
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('runs: "" is not a whole number ≥ 1');
    expect(await page.getByTestId('explore-count').getAttribute('aria-invalid')).toBe('true');
    await type('explore-count', '4');
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('4 runs');
    expect(await page.getByTestId('explore-seed').getAttribute('aria-invalid')).toBeNull();
    await page.getByTestId('explore-run').click();
    await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/^Done: 4 runs in [\d.]+ s, 0 failed\./);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('makes a report that opens offline with every chart, and a share link that reproduces the view', async () => {
    const { page, errors } = await harness.openPage();
    // The form's own first sweep: scenario 3 by rider weight, with and without regeneration.
    await showView(page, 'explore');
    await page.getByTestId('explore-run').click();
    await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/^Done: 12 runs/);
    await page.getByTestId('explore-chart').selectOption('heatmap');
    await page.locator('[data-testid=explore-plot] .heatmaplayer').waitFor();
    // A click on a heatmap cell picks that cell's run: the top-right cell is rider 1000 N with regeneration.
    await page.locator('[data-testid=explore-plot] .nsewdrag').first().scrollIntoViewIfNeeded();
    const cells = (await page.locator('[data-testid=explore-plot] .nsewdrag').first().boundingBox())!;
    await page.mouse.click(cells.x + cells.width * 0.97, cells.y + cells.height * 0.1);
    await expect.poll(() => page.getByTestId('explore-picked').innerText()).toMatch(/Run #11: rider_weight_n = 1000, drive_mode = regen/);

    const [dl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('explore-report').click()]);
    const html = readFileSync(await dl.path(), 'utf8');
    const report = await openReportOffline(harness.browser, html, dir);
    // The heatmap shown, the lines and the regeneration gain.
    expect(report.charts).toBe(3);
    expect(report.rendered).toBe(3);
    expect(report.blocked).toEqual([]);
    expect(report.errors).toEqual([]);
    expect(report.text).toContain('rider_weight_n');
    expect(report.text).toContain('500, 600, 700, 800, 900, 1000');
    expect(report.text).toMatch(/plant \(wasm\) SHA-256\s*[0-9a-f]{64}/);

    await page.context().grantPermissions(['clipboard-read', 'clipboard-write']).catch(() => undefined);
    await page.getByTestId('explore-share').click();
    // Beside the shell's ?view=explore (src/ui/shell/viewUrl.ts).
    await expect.poll(() => page.url()).toMatch(/[?&]explore=/);
    const url = page.url();
    const { page: again } = await harness.openPage({ path: url.slice(harness.base.length) });
    await expect.poll(() => statusText(again), { timeout: 60_000 }).toMatch(/^Done: 12 runs/);
    await showView(again, 'explore');
    expect(await again.getByTestId('explore-chart').inputValue()).toBe('heatmap');
    expect(await again.getByTestId('explore-x').inputValue()).toBe('rider_weight_n');
    await again.locator('[data-testid=explore-plot] .heatmaplayer').waitFor();
    await again.close();

    const tampered = url.replace(/explore=([A-Za-z0-9_-]{10})/, 'explore=$1zz');
    const { page: bad } = await harness.openPage({ path: tampered.slice(harness.base.length) });
    await expect.poll(() => statusText(bad)).toMatch(/^The share link was not used: /);
    await showView(bad, 'explore');
    expect(await bad.getByTestId('explore-size').innerText()).toBe('12 runs');
    await bad.close();
    expect(errors).toEqual([]);
    await page.close();
  });

  it('rides a custom rule as a strategy, and refuses a malformed one at its line and column', async () => {
    const { page, errors } = await harness.openPage();
    await showView(page, 'explore');
    await page.getByTestId('explore-ride').selectOption('route:thesis-s3');
    await page.getByTestId('explore-model').selectOption('road');
    await setParams(page, [['rider_mass_kg', '70, 90']]);
    await page.getByTestId('explore-strategy').fill('rule:mine');
    await page.getByTestId('explore-strategy').dispatchEvent('change');
    await expect.poll(() => page.getByTestId('explore-strategy-error').innerText()).toMatch(/write the rule under "Custom rule"/);
    expect(await page.getByTestId('explore-run').isDisabled()).toBe(true);
    await page.locator('.explore-rule summary').click();
    await page.getByTestId('explore-rule').fill('grade < -1.5% -> regen\nspeed > -> regen 8 A');
    await page.getByTestId('explore-rule').dispatchEvent('change');
    await expect.poll(() => page.getByTestId('explore-rule-error').innerText()).toMatch(/ at 2:9$/);
    expect(await page.getByTestId('explore-run').isDisabled()).toBe(true);
    await page.getByTestId('explore-rule').fill('grade < -1.5% and speed > 12 mph -> regen 8 A');
    await page.getByTestId('explore-rule').dispatchEvent('change');
    await expect.poll(() => page.getByTestId('explore-size').innerText()).toBe('2 runs');
    await page.getByTestId('explore-run').click();
    await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/^Done: 2 runs in [\d.]+ s, 0 failed\./);
    expect(errors).toEqual([]);
    await page.close();
  });

  describe('on the dev server: it imports /src/ modules into the page', () => {
    const dev = useBrowserHarness({ dev: true });

    it('mounts to the views\' contract: after dispose nothing is subscribed, no pool worker lives and the element is empty', async () => {
      const { page, errors } = await dev.openPage({ initScript: WORKER_PROBE });
      const before = await probe(page);
      // A string, so the test runner does not rewrite the page's dynamic import.
      const result = (await page.evaluate(`(async () => {
        const { mountExplorePanel } = await import('/src/ui/explore/panel.ts');
        let subscribed = 0;
        const bus = { observeSnapshots: () => (subscribed++, () => void subscribed--) };
        const el = document.createElement('section');
        document.body.append(el);
        const dispose = mountExplorePanel(el, { bus, keepButton: document.createElement('button') });
        const during = subscribed;
        const q = (id) => el.querySelector('[data-testid=' + id + ']');
        q('explore-curves').open = true;
        q('explore-run').click();
        const probe = window.__poolProbe;
        for (let k = 0; k < 600 && probe.live === 0; k++) await new Promise((r) => setTimeout(r, 50));
        const workersDuring = probe.live;
        dispose();
        return { during, after: subscribed, workersDuring, workersAfter: probe.live, children: el.childElementCount };
      })()`)) as { during: number; after: number; workersDuring: number; workersAfter: number; children: number };
      expect(before.live).toBe(0);
      expect(result.during).toBe(1);
      expect(result.workersDuring).toBeGreaterThan(0);
      expect(result).toMatchObject({ after: 0, workersAfter: 0, children: 0 });
      expect(errors).toEqual([]);
      await page.close();
    });
  });
});
