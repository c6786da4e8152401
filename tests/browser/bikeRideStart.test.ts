/**
 * The Bike section's fields against the ride they set, in Chromium: a value outside its range is
 * refused and stays refused across a redraw (never snapped to the end); a range end typed back in
 * rounded mph is the end; a reset-time setting (start charge, start speed) changed before the ride
 * starts is the ride's start, and changed mid-ride waits for Reset ride, said at its field and in the
 * summary; and a ride that starts on a climb too steep to ride shows no walk before it runs.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';

const STORE = 'ebike-dashboard/v2';

describe.runIf(browserTestsEnabled)('Bike fields and the ride they start', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  const openGroups = (page: Page) => page.evaluate(() => document.querySelectorAll<HTMLDetailsElement>('details.settings-group').forEach((d) => (d.open = true)));
  const stored = (page: Page, name: string) => page.evaluate(([key, n]) => JSON.parse(localStorage.getItem(key) ?? '{}').settings?.road?.[n], [STORE, name]);
  async function type(page: Page, name: string, text: string): Promise<void> {
    const input = page.locator(`#setting-${name}`);
    await input.fill(text);
    await input.dispatchEvent('change');
  }
  const readout = async (page: Page, id: string) => Number((await page.getByTestId(`readout-${id}`).innerText()).split(' ')[0]);
  /** The summary's rows as label → text. */
  const summary = (page: Page) =>
    page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#summary tr')].map((tr) => [(tr as HTMLTableRowElement).cells[0].textContent ?? '', (tr as HTMLTableRowElement).cells[1]?.textContent ?? ''])));
  const settingsUsed = (page: Page) => page.getByTestId('settings-used').first().textContent();
  const chartLabels = (page: Page) =>
    page.evaluate(() => ((document.getElementById('plot-live') as unknown as { layout?: { annotations?: { text: string }[] } }).layout?.annotations ?? []).map((a) => a.text));
  async function testDrive1(page: Page): Promise<void> {
    await page.getByTestId('route-select').selectOption('reconstructed-test-drive-1');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    await openGroups(page);
  }

  it('an out-of-range value is refused, not snapped, and keeps its text and message across a redraw; a rounded mph end typed back is the end', async () => {
    const { page, errors } = await harness.openPage();
    await testDrive1(page);
    await type(page, 'battery_capacity_ah', '0');
    const error = page.getByTestId('error-battery_capacity_ah');
    await expect.poll(() => error.innerText()).toBe('Capacity of one string at its rated rate (battery_capacity_ah): 0 is outside 0.01 to 1000 A·h; the ride keeps the old value');
    expect(await stored(page, 'battery_capacity_ah')).toBeUndefined();
    // A redraw of the whole section (another route loads) shows the refused text again, not the old 10.
    await page.getByTestId('route-select').selectOption('thesis-s1-flat');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    await openGroups(page);
    expect(await page.locator('#setting-battery_capacity_ah').inputValue()).toBe('0');
    expect(await error.innerText()).toContain('0 is outside 0.01 to 1000 A·h');
    expect(await page.locator('#setting-battery_capacity_ah').getAttribute('aria-invalid')).toBe('true');
    // Nothing starts while it stands.
    await page.getByTestId('to-end').click();
    await expect.poll(() => page.locator('#status').innerText()).toMatch(/^Not started: fix “Capacity of one string/);
    await type(page, 'battery_capacity_ah', '12');
    await expect.poll(() => error.innerText()).toBe('');
    expect(await stored(page, 'battery_capacity_ah')).toBe(12);
    // The plant's own check (native/road.c: the cadence band's lower edge below its upper one): the text stays too.
    await type(page, 'rider_cadence_lo_rpm', '95');
    await expect.poll(() => page.getByTestId('error-rider_cadence_lo_rpm').innerText()).toBe('rider_cadence_lo_rpm: 95 rpm must be below rider_cadence_hi_rpm (90 rpm); the ride keeps the old value');
    expect(await page.locator('#setting-rider_cadence_lo_rpm').inputValue()).toBe('95');
    expect(await stored(page, 'rider_cadence_lo_rpm')).toBeUndefined();
    await type(page, 'rider_cadence_lo_rpm', '70');
    await expect.poll(() => page.getByTestId('error-rider_cadence_lo_rpm').innerText()).toBe('');
    expect(await stored(page, 'rider_cadence_lo_rpm')).toBe(70);
    // End time -5 s: refused (it was kept in the field while the ride used 0 s).
    await type(page, 'max_time_s', '-5');
    await expect.poll(() => page.getByTestId('error-max_time_s').innerText()).toContain('-5 is outside 0 to 1.000e+9 s');
    await type(page, 'max_time_s', '1e6');
    // 50 m/s (111.8468 mph) reads 111.8 mph in the hint: typed back it is 50 m/s; a figure past the end is refused.
    expect(await page.getByTestId('hint-start_speed_mps').innerText()).toMatch(/^-111\.8 to 111\.8 mph/);
    await type(page, 'start_speed_mps', '111.848');
    await expect.poll(() => page.getByTestId('error-start_speed_mps').innerText()).toContain('111.848 is outside -111.8 to 111.8 mph');
    await type(page, 'start_speed_mps', '111.8');
    await expect.poll(() => stored(page, 'start_speed_mps')).toBe(50);
    expect(await page.getByTestId('error-start_speed_mps').innerText()).toBe('');
    // the field then shows the end the ride gets, to six digits
    expect(await page.locator('#setting-start_speed_mps').inputValue()).toBe('111.847');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('start charge and start speed set before the ride are its start; changed mid-ride they wait for Reset ride, said at the field and in the summary', async () => {
    const { page, errors } = await harness.openPage();
    await testDrive1(page);
    await type(page, 'start_soc', '0.5');
    await type(page, 'start_speed_mps', '20');
    // Each reset the ride afresh (before it started): its summary is the new ride's.
    await expect.poll(() => settingsUsed(page), { timeout: 20_000 }).toContain('(start_speed_mps) = 20 mph');
    await expect.poll(() => page.locator('#status').innerText()).toMatch(/^Ready/);
    await page.getByTestId('step').click();
    await expect.poll(() => page.getByTestId('readout-soc').innerText()).toMatch(/%$/);
    // One step from 50 % at 20 mph (the tester's To the end ended at 69.2 %, the default ride's charge).
    expect(await readout(page, 'soc')).toBeCloseTo(50, 0);
    expect(await readout(page, 'speed')).toBeGreaterThan(15);
    await expect.poll(() => settingsUsed(page)).toContain('(start_soc) = 0.5;');
    expect(await settingsUsed(page)).toContain('(start_speed_mps) = 20 mph');
    // Mid-ride: not an error, a note; the ride keeps 50 %.
    await type(page, 'start_soc', '0.8');
    const note = page.getByTestId('note-start_soc');
    await expect.poll(() => note.innerText()).toBe('Applies at the next reset (Reset ride): this ride started with 0.5; 0.8 from the next reset.');
    expect(await page.getByTestId('error-start_soc').innerText()).toBe('');
    expect(await page.locator('#setting-start_soc').getAttribute('aria-invalid')).toBeNull();
    await expect.poll(async () => (await summary(page))['pending until the next reset']).toBe('State of charge at reset (start_soc) = 0.8');
    expect(await settingsUsed(page)).toContain('(start_soc) = 0.5 (pending: 0.8 at the next reset; not used by this run)');
    expect((await summary(page))['changed mid-ride']).toBe('nothing');
    await page.getByTestId('step').click();
    await expect.poll(() => page.locator('#status').innerText()).not.toBe('Loading the ride…');
    expect(await readout(page, 'soc')).toBeLessThan(50.1);
    // Reset ride takes it.
    await page.getByTestId('reset').click();
    await expect.poll(() => note.isHidden()).toBe(true);
    await expect.poll(() => settingsUsed(page), { timeout: 20_000 }).toContain('(start_soc) = 0.8;');
    await expect.poll(() => page.locator('#status').innerText()).toMatch(/^Ready/);
    await page.getByTestId('step').click();
    await expect.poll(() => readout(page, 'soc')).toBeCloseTo(80, 0);
    expect(Object.keys(await summary(page))).not.toContain('pending until the next reset');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a route that starts on a climb too steep to ride: no walk and no statistics before the ride runs; the walk once it does', async () => {
    // 200 m straight north climbing 25 %, then 1 km flat.
    const M_PER_DEG_LAT = 111_320;
    const points = Array.from({ length: 121 }, (_, k) => {
      const x_m = k * 10;
      return { lat: 41.48 + x_m / M_PER_DEG_LAT, ele: 200 + 0.25 * Math.min(x_m, 200) };
    });
    const gpx = `<?xml version="1.0" encoding="UTF-8"?>\n<gpx version="1.1" creator="test" xmlns="http://www.topografix.com/GPX/1/1"><trk><name>Steep start</name><trkseg>\n${points
      .map((p) => `<trkpt lat="${p.lat.toFixed(6)}" lon="-81.574000"><ele>${p.ele.toFixed(1)}</ele></trkpt>`)
      .join('\n')}\n</trkseg></trk></gpx>`;
    const { page, errors } = await harness.openPage();
    await page.getByTestId('route-import').setInputFiles({ name: 'steep-start.gpx', mimeType: 'application/gpx+xml', buffer: Buffer.from(gpx) });
    await expect.poll(() => page.locator('#status').innerText(), { timeout: 30_000 }).toMatch(/^Ready: Steep start/);
    await expect.poll(async () => (await summary(page))['ended by']).toBe('not started: press Play, Step or To the end');
    const before = await summary(page);
    expect(before.walks).toBeUndefined();
    expect(before['max speed']).toBeUndefined();
    expect(await page.getByTestId('readout-rider').innerText()).toBe('—');
    expect(await chartLabels(page)).not.toContain('walking');
    await page.getByTestId('step').click();
    await expect.poll(() => page.getByTestId('readout-rider').innerText()).toBe('walking');
    await expect.poll(async () => (await summary(page)).walks).toBe('1');
    expect((await summary(page))['ended by']).toBe('not ended: walking');
    await expect.poll(() => chartLabels(page)).toContain('walking');
    expect((await chartLabels(page)).filter((t) => t === 'walking')).toHaveLength(1);
    expect(errors).toEqual([]);
    await page.close();
  });
});
