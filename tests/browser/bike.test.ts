/**
 * The Bike section and the road features in Chromium: every road setting as a field
 * with its unit and range, a bad value refused at its field, the road model riding
 * the reconstructed test drive 1, a stop sign placed on the profile, and all of it
 * across a reload.
 */
import { readFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { MODELS } from '../../src/sim/models.ts';
import { M_PER_MILE } from '../../src/sim/units.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';

/** Set by the page, not shown as fields: the model selector and the route's end. */
const PAGE_OWNED = ['model_variant', 'max_distance_m'];

describe.runIf(browserTestsEnabled)('the Bike section in Chromium', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  const number = async (page: Page, testid: string) => Number((await page.getByTestId(testid).innerText()).split(' ')[0]);

  it('lists every road setting with its unit and range (SI: the table itself; m/s as km/h)', async () => {
    const { page, errors } = await harness.openPage();
    // A route with map geometry: the wind then has a direction against its heading.
    await page.getByTestId('route-select').selectOption('reconstructed-test-drive-1');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    await page.getByTestId('units-select').selectOption('si');
    expect(await page.getByTestId('model-select').inputValue()).toBe('road');
    expect(await page.getByTestId('preset-select').inputValue()).toBe('prototype');
    const fields = await page.evaluate(() =>
      [...document.querySelectorAll<HTMLInputElement | HTMLSelectElement>('[data-setting]')].map((el) => ({
        name: el.dataset.setting!,
        tag: el.tagName,
        min: el.dataset.min ?? null,
        max: el.dataset.max ?? null,
        label: document.querySelector(`label[for="${el.id}"]`)?.textContent ?? '',
        hint: document.getElementById(`${el.id}-hint`)?.textContent ?? '',
      })),
    );
    const byName = new Map(fields.map((f) => [f.name, f]));
    const expected = MODELS.road.settings.filter((s) => !PAGE_OWNED.includes(s.name));
    expect(fields.length).toBe(expected.length);
    for (const s of expected) {
      const f = byName.get(s.name);
      expect(f, s.name).toBeDefined();
      if (s.unit === 'enum' || s.unit === 'bool') {
        expect(f!.tag).toBe('SELECT');
        continue;
      }
      const k = s.unit === 'm/s' ? 3.6 : 1;
      const unit = s.unit === 'm/s' ? 'km/h' : s.unit;
      expect(Number(f!.min), s.name).toBeCloseTo(s.min * k, 4);
      expect(Math.abs(Number(f!.max) - s.max * k), s.name).toBeLessThanOrEqual(1e-5 * Math.abs(s.max * k));
      if (unit !== '1') expect(f!.label, s.name).toContain(`(${unit})`);
      expect(f!.hint, s.name).toMatch(/ to .* · default /);
    }
    // Imperial: the rider's mass in pounds.
    await page.getByTestId('units-select').selectOption('imperial');
    await expect.poll(() => page.locator('label[for="setting-rider_mass_kg"]').innerText()).toContain('(lb)');
    expect(Number(await page.getByTestId('mass-input').inputValue())).toBeCloseTo(75 / 0.45359237, 2);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('refuses a bad value at its field, naming it, and the ride keeps the old value', async () => {
    const { page, errors } = await harness.openPage();
    const gear = page.getByTestId('gear-input');
    await gear.fill('9');
    await gear.dispatchEvent('change');
    const message = page.getByTestId('error-gear_ratio');
    await expect.poll(() => message.innerText()).toContain('gear_ratio');
    expect(await message.innerText()).toContain('1.2 to 4.6');
    expect(await gear.getAttribute('aria-invalid')).toBe('true');
    const stored = () => page.evaluate(() => JSON.parse(localStorage.getItem('ebike-dashboard/v2') ?? '{}').settings?.road?.gear_ratio);
    expect(await stored()).toBeUndefined();
    // A good value clears the message and is kept.
    await gear.fill('2.5');
    await gear.dispatchEvent('change');
    await expect.poll(() => message.innerText()).toBe('');
    expect(await gear.getAttribute('aria-invalid')).toBeNull();
    await expect.poll(stored).toBe(2.5);
    expect(errors).toEqual([]);
    await page.close();
  });

  /** Clicks the elevation profile at this distance (mi, the imperial page's axis). */
  async function clickProfileAt(page: Page, x_mi: number): Promise<void> {
    await page.getByTestId('plot-elevation').scrollIntoViewIfNeeded();
    const p = await page.evaluate((x) => {
      const el = document.getElementById('plot-elevation') as unknown as HTMLElement & {
        _fullLayout: { xaxis: { l2p(v: number): number }; yaxis: { _length: number }; _size: { l: number; t: number } };
      };
      const box = el.getBoundingClientRect();
      const L = el._fullLayout;
      return { x: box.left + L._size.l + L.xaxis.l2p(x), y: box.top + L._size.t + L.yaxis._length / 2 };
    }, x_mi);
    await page.mouse.click(p.x, p.y);
  }

  it('road + prototype on test drive 1: the charge and motor temperature readouts move as it plays', async () => {
    const { page, errors } = await harness.openPage();
    await page.getByTestId('route-select').selectOption('reconstructed-test-drive-1');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    // Before the first step the readouts have nothing to say; one step gives the ride's state.
    expect(await page.getByTestId('readout-soc').innerText()).toBe('—');
    await page.getByTestId('step').click();
    await expect.poll(() => page.getByTestId('readout-soc').innerText()).toMatch(/%$/);
    const soc0 = await number(page, 'readout-soc');
    const temp0 = await number(page, 'readout-motor-temp');
    await page.getByTestId('warp').selectOption('1000');
    await page.getByTestId('run').click();
    await expect.poll(() => number(page, 'readout-distance'), { timeout: 60_000 }).toBeGreaterThan(1);
    // While it rides: the route has 20 stop signs, so a pause can fall on one, where the speed is 0.
    await expect.poll(() => number(page, 'readout-speed'), { timeout: 20_000 }).toBeGreaterThan(0);
    await page.getByTestId('pause').click();
    expect(await number(page, 'readout-soc')).toBeLessThan(soc0);
    expect(await number(page, 'readout-motor-temp')).toBeGreaterThan(temp0);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a stop sign placed on the profile makes the bike stop there', async () => {
    // The route file has stop signs of its own: this one goes midway along the longest stretch between them.
    const file = JSON.parse(readFileSync(new URL('../../public/routes/reconstructed-test-drive-1.json', import.meta.url), 'utf8'));
    const scale = { m: 1, km: 1000, mi: M_PER_MILE, ft: 0.3048 }[file.stops?.distance_unit as string] ?? 1;
    const own_m: number[] = (file.stops?.distance ?? []).map((d: number) => d * scale);
    const bounds = [0, ...own_m, 12 * M_PER_MILE];
    let at_m = 0, gap = 0;
    for (let k = 1; k < bounds.length; k++) if (bounds[k] - bounds[k - 1] > gap) [gap, at_m] = [bounds[k] - bounds[k - 1], (bounds[k] + bounds[k - 1]) / 2];
    const { page, errors } = await harness.openPage();
    await page.getByTestId('route-select').selectOption('reconstructed-test-drive-1');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    await page.getByTestId('place-tool').selectOption('stop');
    await clickProfileAt(page, at_m / M_PER_MILE);
    const stop_m = Number(await page.getByTestId('stop-list').locator('li').first().getAttribute('data-stop-m'));
    // Within a few pixels of the click.
    expect(Math.abs(stop_m - at_m)).toBeLessThan(0.05 * M_PER_MILE);
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    await page.locator('#x-axis').selectOption('distance');
    await page.getByTestId('to-end').click();
    await page.getByText('Ride ended').waitFor({ timeout: 60_000 });
    const trace = await page.evaluate(() => {
      const d = (document.getElementById('plot-live') as unknown as { data: { x: number[]; y: number[] }[] }).data[0];
      return { x: Array.from(d.x), y: Array.from(d.y) };
    });
    const near = trace.x.map((x, k) => ({ x, v: trace.y[k] })).filter((p) => Math.abs(p.x * M_PER_MILE - stop_m) < 30);
    expect(near.length).toBeGreaterThan(0);
    expect(Math.min(...near.map((p) => p.v))).toBeLessThan(0.5);
    // Before the stop the bike was moving.
    const before = trace.x.map((x, k) => ({ x, v: trace.y[k] })).filter((p) => p.x * M_PER_MILE > stop_m - 800 && p.x * M_PER_MILE < stop_m - 300);
    expect(Math.max(...before.map((p) => p.v))).toBeGreaterThan(5);
    // The route file's own stop signs, and the one placed here.
    const own = own_m.length;
    expect(await page.getByTestId('summary').innerText()).toMatch(new RegExp(`stop signs stopped at\\s+${own + 1}\\b`));
    expect(errors).toEqual([]);
    await page.close();
  });

  it('model, preset, an edited value, a stop sign and the wind survive a reload', async () => {
    const context = await harness.browser.newContext();
    const { page } = await harness.openPage({ context });
    await page.getByTestId('route-select').selectOption('thesis-s3');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    await page.getByTestId('preset-select').selectOption('dd-500w-48v-regen');
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    await page.locator('[data-group=vehicle] summary').click();
    const cda = page.getByTestId('setting-cda_m2');
    await cda.fill('0.42');
    await cda.dispatchEvent('change');
    await expect.poll(() => page.getByTestId('preset-state').getAttribute('data-modified')).toBe('true');
    const wind = page.getByTestId('setting-headwind_mps');
    await wind.fill('5');
    await wind.dispatchEvent('change');
    await page.getByTestId('place-tool').selectOption('stop');
    await clickProfileAt(page, 3);
    await expect.poll(() => page.getByTestId('stop-list').locator('li').count()).toBe(1);
    const stopText = await page.getByTestId('stop-list').innerText();
    await page.reload();
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    expect(await page.getByTestId('route-select').inputValue()).toBe('thesis-s3');
    expect(await page.getByTestId('model-select').inputValue()).toBe('road');
    expect(await page.getByTestId('preset-select').inputValue()).toBe('dd-500w-48v-regen');
    expect(await page.getByTestId('preset-state').getAttribute('data-modified')).toBe('true');
    // The open group stays open in this page only; after a reload the field is read closed.
    expect(await page.getByTestId('setting-cda_m2').inputValue()).toBe('0.42');
    expect(await page.getByTestId('setting-headwind_mps').inputValue()).toBe('5');
    expect(await page.getByTestId('stop-list').innerText()).toBe(stopText);
    // The thesis, one choice away, and back: the road edits are still there.
    await page.getByTestId('model-select').selectOption('thesis');
    await expect.poll(() => page.getByTestId('model-caveat').innerText()).toContain('no air drag, a constant pedal torque');
    await page.getByTestId('model-select').selectOption('road');
    await expect.poll(() => page.getByTestId('setting-cda_m2').inputValue()).toBe('0.42');
    await context.close();
  });
});
