/**
 * The dashboard in real Chromium (Debian's, driven by playwright-core), with every
 * request off localhost refused, as on a machine without network. Skipped where
 * Chromium is missing, except under CI, which installs it.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { cadenceFlag, MAX_BICYCLE_SPEED_MPS, MAX_CADENCE_RPM, MAX_PACK_V, packVoltageFlag } from '../../src/sim/plausibility.ts';
import { runScenarioById } from '../helpers.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';

describe.runIf(browserTestsEnabled)('the dashboard in Chromium, offline', () => {
  let harness: BrowserHarness;
  let browser: Browser;
  let base: string;

  beforeAll(async () => {
    harness = await startBrowserHarness();
    browser = harness.browser;
    base = harness.base;
  });
  afterAll(async () => {
    await harness?.close();
  });

  /** These tests check the thesis plant, one choice away from the road model (the default). */
  const openThesisPage = async (): Promise<{ page: Page; errors: string[] }> => {
    const opened = await harness.openPage({ waitForReady: false });
    await chooseThesis(opened.page);
    await opened.page.getByText('Ready').first().waitFor({ timeout: 60_000 });
    return opened;
  };

  const readAmps = async (page: Page) => Number((await page.getByTestId('readout-current').innerText()).split(' ')[0]);

  /** The thesis plant is one choice away from the road model, the default. */
  const chooseThesis = async (page: Page) => {
    await page.getByTestId('model-select').selectOption('thesis', { timeout: 60_000 });
    await expect.poll(() => page.getByTestId('model-caveat').innerText()).toContain('no air drag');
  };

  it('runs thesis scenario 1 to the end and shows the CLI summary', async () => {
    const { page, errors } = await openThesisPage();
    await page.getByTestId('route-select').selectOption('thesis-s1-flat');
    await page.getByText('Ready').first().waitFor();
    await page.getByTestId('to-end').click();
    await page.getByText('Ride ended').waitFor({ timeout: 20_000 });
    const summary = await page.getByTestId('summary').innerText();
    const cli = runScenarioById('thesis-s1-battery-70').summary;
    expect(summary).toContain(`${cli.distance_mi.toFixed(2)} mi`);
    expect(summary).toContain(`${cli.duration_min.toFixed(1)} min`);
    expect(summary).toContain(`${cli.energy_wh.battery_out.toFixed(1)} Wh`);
    expect(summary).toContain('voltage-low');
    await expect.poll(() => page.getByTestId('map').locator('xpath=..').innerText()).toContain('offline');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('flags a number no bicycle shows, beside it, in the summary and the compare table (scenario 3\'s cadence in battery mode)', async () => {
    const { page, errors } = await openThesisPage();
    await page.getByTestId('route-select').selectOption('thesis-s3');
    await page.getByText('Ready').first().waitFor();
    const toEnd = async () => {
      await page.getByTestId('to-end').click();
      await expect.poll(() => page.locator('#status').innerText(), { timeout: 60_000 }).toMatch(/^Ride ended/);
    };
    /** The summary's value cell of a line: its text, and whether it carries the flag. */
    const line = async (label: string) => {
      const cell = page.getByTestId('summary').locator('tr', { has: page.locator('th', { hasText: new RegExp(`^${label}$`) }) }).locator('td');
      return { text: await cell.innerText(), flagged: await cell.locator('[data-flag=true]').count() };
    };
    await toEnd();
    // The CLI's own run of the same ride (the page's thesis defaults are scenario 1's, on scenario 3's road).
    const cli = runScenarioById('thesis-s3-battery').summary;
    const cadence = await line('max cadence');
    expect(cli.max_pedal_rpm).toBeGreaterThan(MAX_CADENCE_RPM);
    expect(cadence.text).toBe(`${cli.max_pedal_rpm.toFixed(0)} rpm ⚠ ${cadenceFlag(cli.max_pedal_rpm)}`);
    expect(cadence.flagged).toBe(1);
    // Numbers inside their bounds carry none.
    for (const label of ['max speed', 'final voltage', 'time']) expect((await line(label)).flagged, label).toBe(0);

    // Regeneration holds the descent's speed, so its cadence is a person's: one run flagged, the other not.
    await page.getByTestId('keep').click();
    await page.getByTestId('mode-select').selectOption('1');
    await page.getByTestId('reset').click();
    await page.getByText('Ready').first().waitFor();
    await toEnd();
    const regen = runScenarioById('thesis-s3-regen').summary;
    expect(regen.max_pedal_rpm).toBeLessThan(MAX_CADENCE_RPM);
    const row = page.getByTestId('compare').locator('tr', { has: page.locator('th', { hasText: /^max cadence \(rpm\)$/ }) });
    const cells = row.locator('td');
    await expect.poll(() => cells.count(), { timeout: 20_000 }).toBe(3);
    expect(await cells.nth(0).innerText()).toBe(`${cli.max_pedal_rpm.toFixed(0)} ⚠ ${cadenceFlag(cli.max_pedal_rpm)}`);
    expect(await cells.nth(1).innerText()).toBe(regen.max_pedal_rpm.toFixed(0));
    expect(await row.locator('[data-flag=true]').count()).toBe(1);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('the tester\'s tailwind ride (headwind −67 mph, cruise 67 mph): speed, time and the negative drag "loss" are flagged in the summary, the cadence in its readout where beyond a person\'s', async () => {
    const { page, errors } = await harness.openPage();
    await page.getByTestId('route-select').selectOption('thesis-s3');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    for (const [group, name, value] of [['vehicle', 'headwind_mps', '-67'], ['rider', 'rider_target_speed_mps', '67']]) {
      const details = page.locator(`[data-group=${group}]`);
      if (!(await details.evaluate((d) => (d as HTMLDetailsElement).open))) await details.locator('summary').first().click();
      const field = page.getByTestId(`setting-${name}`);
      await field.fill(value);
      await field.dispatchEvent('change');
    }
    await page.getByTestId('to-end').click();
    await expect.poll(() => page.locator('#status').innerText(), { timeout: 60_000 }).toMatch(/^Ride ended/);
    const cell = (label: string) => page.getByTestId('summary').locator('tr', { has: page.locator('th', { hasText: new RegExp(`^${label}$`) }) }).locator('td');
    const speed = await cell('max speed').innerText();
    expect(Number(speed.split(' ')[0]) * 0.44704).toBeGreaterThan(MAX_BICYCLE_SPEED_MPS);
    expect(speed).toMatch(/^\d+\.\d\d mph ⚠ above 100 km\/h \(62 mph\): faster than a bicycle is ridden/);
    expect(await cell('time').innerText()).toMatch(/ min ⚠ over 24 h: /);
    const drag = await cell('air drag loss').innerText();
    const wh = -Number(drag.split(' ')[0]);
    expect(wh).toBeGreaterThan(0);
    expect(drag).toBe(`${(-wh).toFixed(1)} Wh ⚠ negative: not a loss: a tailwind faster than the bike pushed it, doing ${wh.toFixed(1)} Wh of work on it`);
    expect(await cell('friction brake loss').locator('[data-flag=true]').count()).toBe(0);
    // The ride ends cruising with the wind at a speed a bicycle can have: its readout is plain. The cadence
    // readout (the tester's 477 rpm) carries the ⚠ exactly when it is beyond a person's, the reason in its tooltip.
    const speedReadout = page.getByTestId('readout-speed');
    expect(Number((await speedReadout.innerText()).split(' ')[0]) * 0.44704).toBeLessThan(MAX_BICYCLE_SPEED_MPS);
    expect(await speedReadout.innerText()).toMatch(/^\d+\.\d\d mph$/);
    expect(await speedReadout.getAttribute('title')).toBeNull();
    const rpmReadout = page.getByTestId('readout-rpm');
    const rpm = parseFloat(await rpmReadout.innerText());
    // 0 on the freewheel reads "(not pedalling)" (road model, native/road_rider.h).
    const rpmText = await rpmReadout.innerText();
    expect(rpmText.includes(' (not pedalling)')).toBe(rpm === 0);
    expect(rpmText.replace(' (not pedalling)', '')).toBe(rpm > MAX_CADENCE_RPM ? `${rpm} rpm ⚠` : `${rpm} rpm`);
    expect(await rpmReadout.getAttribute('title')).toBe(rpm > MAX_CADENCE_RPM ? cadenceFlag(rpm)! : rpm === 0 ? 'Not pedalling: the cranks stand on the freewheel while the bike rolls on.' : null);
    // Whole, not cut to an ellipsis by its column.
    expect(await rpmReadout.evaluate((el) => el.scrollWidth <= el.clientWidth)).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a 1000-cell pack: the voltage readout and the summary\'s final voltage carry the ⚠ and the reason', async () => {
    const { page, errors } = await harness.openPage();
    await page.getByTestId('route-select').selectOption('thesis-s3');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    const details = page.locator('[data-group=battery]');
    if (!(await details.evaluate((d) => (d as HTMLDetailsElement).open))) await details.locator('summary').first().click();
    const cells = page.getByTestId('setting-battery_series_cells');
    await cells.fill('1000');
    await cells.dispatchEvent('change');
    await page.getByTestId('step').click();
    const readout = page.getByTestId('readout-voltage');
    await expect.poll(() => readout.innerText(), { timeout: 20_000 }).toMatch(/^\d+\.\d\d V ⚠$/);
    const volts = parseFloat(await readout.innerText());
    expect(volts).toBeGreaterThan(MAX_PACK_V);
    expect(await readout.getAttribute('title')).toBe(packVoltageFlag(volts));
    const final = page.getByTestId('summary').locator('tr', { has: page.locator('th', { hasText: /^final voltage$/ }) }).locator('td');
    await expect.poll(() => final.innerText(), { timeout: 20_000 }).toMatch(/^\d+\.\d\d V ⚠ above 100 V: no e-bike pack is this high/);
    // The other readouts stay plain: the speed and the motor are a bicycle's.
    expect(await page.getByTestId('readout-speed').getAttribute('title')).toBeNull();
    expect(errors).toEqual([]);
    await page.close();
  });

  it('switching to regeneration mid-ride on a descent reverses the current, and the change is marked and listed', async () => {
    const { page, errors } = await openThesisPage();
    await page.getByTestId('route-select').selectOption('thesis-s3');
    await page.getByText('Ready').first().waitFor();
    // 100×, not 1000×: the poll below must stop the ride on the descent even on a loaded machine
    // (at 1000× one slow poll let the bike run past its end at 5 mi).
    await page.getByTestId('warp').selectOption('100');
    await page.getByTestId('run').click();
    // Scenario 3 descends from 2 mi to 5 mi; battery mode cannot brake, so the current goes to 0.
    const miles = async () => Number((await page.getByTestId('readout-distance').innerText()).split(' ')[0]);
    await expect.poll(miles, { timeout: 60_000 }).toBeGreaterThan(2.3);
    await page.getByTestId('pause').click();
    expect(await miles()).toBeLessThan(4.5);
    expect(await readAmps(page)).toBe(0);
    await page.getByTestId('mode-select').selectOption('1');
    await page.getByTestId('run').click();
    await expect.poll(() => readAmps(page), { timeout: 10_000 }).toBeLessThan(-0.3);
    // The change is a mark on the charts and a line of the summary.
    await expect.poll(() => page.getByTestId('summary').innerText()).toMatch(/Drive mode: battery → regeneration/);
    // The charts draw their marks at their own pace (4 times a second, after the rows: src/ui/ride/rideView.ts),
    // so the mark can land after the summary's line: a wait for it, not a read.
    const marks = () => page.evaluate(() => ((document.getElementById('plot-live') as unknown as { layout: { shapes?: { x0: number }[] } }).layout.shapes ?? []).length);
    await expect.poll(marks, { timeout: 10_000 }).toBeGreaterThanOrEqual(1);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('imports a GPX file and shows its profile and route', async () => {
    const { page, errors } = await openThesisPage();
    await page.getByTestId('route-import').setInputFiles(fileURLToPath(new URL('../fixtures/routes/hill-loop.gpx', import.meta.url)));
    await expect.poll(() => page.locator('#route-info').innerText()).toContain('Imported from hill-loop.gpx');
    const points = await page.evaluate(() => {
      const el = document.getElementById('plot-elevation') as unknown as { data: { y: number[] }[] };
      return el.data[0].y.length;
    });
    expect(points).toBeGreaterThan(5);
    expect(await page.locator('.leaflet-overlay-pane path').count()).toBeGreaterThan(0);
    const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-geojson').click()]);
    const exported = JSON.parse(readFileSync(await download.path(), 'utf8'));
    expect(JSON.stringify(exported)).toContain('-81.593');
    const [csv] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-gpx').click()]);
    expect(readFileSync(await csv.path(), 'utf8')).toContain('<trkpt');
    // The manual fallback: drag a profile point 40 px up and see that point rise.
    await page.getByTestId('profile-edit').check();
    const before = await page.evaluate(() => {
      const el = document.getElementById('plot-elevation') as unknown as {
        data: { y: number[] }[];
        _fullLayout: { xaxis: { l2p(v: number): number }; yaxis: { l2p(v: number): number }; _size: { l: number; t: number } };
        getBoundingClientRect(): DOMRect;
        __x?: number[];
      };
      const data = el.data[0] as unknown as { x: number[]; y: number[] };
      const k = Math.floor(data.x.length / 2);
      const box = el.getBoundingClientRect();
      const L = el._fullLayout;
      return { k, y: data.y[k], px: box.left + L._size.l + L.xaxis.l2p(data.x[k]), py: box.top + L._size.t + L.yaxis.l2p(data.y[k]) };
    });
    await page.mouse.move(before.px, before.py);
    await page.mouse.down();
    await page.mouse.move(before.px, before.py - 40, { steps: 4 });
    await page.mouse.up();
    await expect
      .poll(() => page.evaluate((k) => (document.getElementById('plot-elevation') as unknown as { data: { y: number[] }[] }).data[0].y[k], before.k))
      .toBeGreaterThan(before.y + 1);
    const bad = await page.evaluate(async () => {
      const input = document.querySelector('[data-testid=route-import]') as HTMLInputElement;
      const dt = new DataTransfer();
      dt.items.add(new File(['not xml at all'], 'broken.gpx'));
      input.files = dt.files;
      input.dispatchEvent(new Event('change'));
      await new Promise((r) => setTimeout(r, 300));
      return document.getElementById('status')!.textContent;
    });
    expect(bad).toMatch(/broken\.gpx/);
    // The imported route is still there.
    expect(await page.locator('#route-info').innerText()).toContain('hill-loop.gpx');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('imports 200,000 GPX points without freezing the page', async () => {
    const { page, errors } = await openThesisPage();
    const pts: string[] = [];
    for (let k = 0; k < 200_000; k++) {
      pts.push(`<trkpt lat="${(41.5 + k * 1e-6).toFixed(7)}" lon="${(-81.6 + k * 1e-6).toFixed(7)}"><ele>${(200 + 10 * Math.sin(k / 5000)).toFixed(2)}</ele></trkpt>`);
    }
    const gpx = `<?xml version="1.0"?><gpx version="1.1" creator="test" xmlns="http://www.topografix.com/GPX/1/1"><trk><name>Big</name><trkseg>${pts.join('')}</trkseg></trk></gpx>`;
    await page.getByTestId('route-import').setInputFiles({ name: 'big.gpx', mimeType: 'application/gpx+xml', buffer: Buffer.from(gpx) });
    await expect.poll(() => page.locator('#route-info').innerText(), { timeout: 20_000 }).toContain('big.gpx');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    // Still responsive: a click is handled at once.
    const t0 = Date.now();
    await page.getByTestId('step').click();
    expect(Date.now() - t0).toBeLessThan(2000);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('draws a route by clicking waypoints, edits it by dragging one, and falls back to flat offline', async () => {
    const { page, errors } = await openThesisPage();
    const box = (await page.getByTestId('map').boundingBox())!;
    const at = (fx: number, fy: number) => ({ x: box.x + box.width * fx, y: box.y + box.height * fy });
    const routeLength = () =>
      page.evaluate(() => {
        const x = (document.getElementById('plot-elevation') as unknown as { data: { x: number[] }[] }).data[0].x;
        return x[x.length - 1];
      });
    // Away from the top-left corner, where Geoman's toolbar and its Finish/Cancel actions sit.
    await page.locator('.leaflet-pm-icon-polyline').locator('xpath=..').click();
    for (const [fx, fy] of [[0.5, 0.6], [0.7, 0.5], [0.8, 0.8], [0.8, 0.8]]) {
      const p = at(fx, fy);
      await page.mouse.move(p.x, p.y, { steps: 3 });
      await page.mouse.down();
      await page.mouse.up();
    }
    await expect.poll(() => page.locator('#route-info').innerText(), { timeout: 20_000 }).toContain('Drawn route');
    expect(await page.locator('#route-info').innerText()).toMatch(/flat for now/);
    expect(await page.getByTestId('route-select').inputValue()).toBe('custom');
    const drawn = await routeLength();
    // Edit mode: drag the last waypoint further out; the route gets longer.
    await page.locator('.leaflet-pm-icon-edit').locator('xpath=..').click();
    const end = at(0.8, 0.8);
    await page.mouse.move(end.x, end.y, { steps: 3 });
    await page.mouse.down();
    await page.mouse.move(end.x + 40, end.y + 30, { steps: 6 });
    await page.mouse.up();
    await expect.poll(routeLength, { timeout: 20_000 }).toBeGreaterThan(drawn * 1.05);
    expect(errors).toEqual([]);
    await page.close();
  });

  /** A page in a context of its own (its own localStorage, so a reload sees only this test's settings), offline, on the thesis model. */
  const thesisInOwnContext = async () => {
    const context = await browser.newContext();
    const page = await context.newPage();
    await page.route('**/*', (route) => (route.request().url().startsWith(base) ? route.continue() : route.abort()));
    await page.goto(base);
    await chooseThesis(page);
    await page.getByText('Ready').first().waitFor({ timeout: 60_000 });
    return { context, page };
  };

  it('keeps the settings across a reload', async () => {
    const { context, page } = await thesisInOwnContext();
    await page.getByTestId('route-select').selectOption('thesis-s2');
    await page.getByTestId('mode-select').selectOption('1');
    await page.getByTestId('gear-input').fill('2.2');
    await page.getByTestId('gear-input').dispatchEvent('change');
    // The thesis plant's rider is a weight in newtons (its 80 kg rider is 800 N).
    await page.getByTestId('mass-input').fill('800');
    await page.getByTestId('mass-input').dispatchEvent('change');
    await page.reload();
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    expect(await page.getByTestId('route-select').inputValue()).toBe('thesis-s2');
    expect(await page.getByTestId('model-select').inputValue()).toBe('thesis');
    expect(await page.getByTestId('mode-select').inputValue()).toBe('1');
    expect(await page.getByTestId('gear-input').inputValue()).toBe('2.2');
    expect(await page.getByTestId('mass-input').inputValue()).toBe('800');
    await context.close();
  });

  it('keeps what is being typed in a field when a route finishes loading and re-renders the section', async () => {
    const { context, page } = await thesisInOwnContext();
    const gear = page.getByTestId('gear-input');
    const info = page.locator('#route-info');
    const before = await info.innerText();
    await gear.fill('2.2');
    // The route changes under the typing, without taking the focus (a load that was already on its way).
    await page.evaluate(() => {
      const route = document.querySelector<HTMLSelectElement>('[data-testid=route-select]')!;
      route.value = 'thesis-s2';
      route.dispatchEvent(new Event('change'));
    });
    await expect.poll(() => info.innerText(), { timeout: 30_000 }).not.toBe(before);
    await page.getByText('Ready').first().waitFor({ timeout: 60_000 });
    expect(await gear.inputValue()).toBe('2.2');
    expect(await gear.evaluate((el) => el === document.activeElement)).toBe(true);
    await gear.press('Tab');
    await page.reload();
    await page.getByText('Ready').first().waitFor({ timeout: 60_000 });
    expect(await page.getByTestId('route-select').inputValue()).toBe('thesis-s2');
    expect(await page.getByTestId('gear-input').inputValue()).toBe('2.2');
    await context.close();
  });
});
