/**
 * Issue 12 as a newcomer meets it, at a desktop and a phone width: readouts say "—" until a ride has
 * state; a refused value keeps its message beside its field and blocks Play, Step and To the end (Play
 * in the bar from another view brings the Ride view back with that field focused); a physically
 * meaningless combination (a 0 lb rider, a start at the stop voltage) is refused at the field with the
 * reason, in the field's unit; while the board owns drive mode and gear their fields show the board's values and are
 * read-only; a mid-ride mode change is marked on the chart and listed in the summary in the field's words;
 * the compare table lists both runs' inputs, the differing ones side by side and the shared ones once.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness, showView } from './harness.ts';

const VIEWPORTS = [
  { name: 'desktop 1400×900', width: 1400, height: 900 },
  { name: 'phone 390×844', width: 390, height: 844 },
] as const;

const text = (page: Page, id: string) => page.getByTestId(id).innerText();
const status = (page: Page) => page.locator('#status').innerText();
const activeTestId = (page: Page) => page.evaluate(() => document.activeElement?.getAttribute('data-testid') ?? '');

describe.runIf(browserTestsEnabled)('first use in Chromium, offline', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  async function open(width: number, height: number) {
    const opened = await harness.openPage();
    await opened.page.setViewportSize({ width, height });
    return opened;
  }

  /** Types into a field as a person does, then leaves it (the change event commits or refuses it). */
  async function typeInto(page: Page, testId: string, value: string) {
    const field = page.getByTestId(testId);
    await field.scrollIntoViewIfNeeded();
    await field.click({ clickCount: 3 });
    await page.keyboard.press('Backspace');
    await page.keyboard.type(value);
    await page.keyboard.press('Tab');
  }

  describe.each(VIEWPORTS)('$name', ({ width, height }) => {
    it('readouts say — until the ride has state; a 0 lb rider is refused at the field, in lb, and blocks Play, Step and To the end, from any view', async () => {
      const { page, errors } = await open(width, height);
      for (const id of ['readout-speed', 'readout-current', 'readout-voltage', 'readout-power', 'readout-time']) {
        expect(await text(page, id), id).toBe('—');
      }
      // The imperial page's field is in lb, and so is its refusal (1 kg = 1 / 0.45359237 lb).
      expect(await page.locator('label[for=setting-rider_mass_kg]').innerText()).toBe('Rider mass (lb)');
      await typeInto(page, 'mass-input', '0');
      await expect.poll(() => text(page, 'error-rider_mass_kg')).toMatch(new RegExp(`^a rider of 0 lb: .*at least ${(1 / 0.45359237).toPrecision(6)} lb`));
      expect(await text(page, 'error-rider_mass_kg')).not.toMatch(/\bkg\b/);
      expect(await page.getByTestId('mass-input').getAttribute('aria-invalid')).toBe('true');
      // The message sits in the field's own block, beside it, and the field points to it.
      const described = await page.getByTestId('mass-input').getAttribute('aria-describedby');
      expect(described).toContain('setting-rider_mass_kg-error');
      expect(await page.locator('[data-setting-field=rider_mass_kg] [data-testid=error-rider_mass_kg]').count()).toBe(1);

      for (const button of ['run', 'step', 'to-end']) {
        await page.getByTestId('warp').focus();
        await page.getByTestId(button).scrollIntoViewIfNeeded();
        await page.getByTestId(button).click();
        await expect.poll(() => status(page)).toMatch(/Not started: fix “Rider mass \(lb\)” first/);
        expect(await activeTestId(page), `${button} moves focus to the bad field`).toBe('mass-input');
      }
      // Play in the bar from another view: the Ride view comes back with the bad field focused, its message beside it.
      await showView(page, 'bondgraph');
      expect(await page.getByTestId('mass-input').isVisible()).toBe(false);
      await page.getByTestId('run').click();
      await expect.poll(() => page.getByTestId('view-ride').isVisible()).toBe(true);
      expect(new URL(page.url()).searchParams.get('view')).toBeNull();
      expect(await activeTestId(page)).toBe('mass-input');
      expect(await page.getByTestId('error-rider_mass_kg').isVisible()).toBe(true);
      expect(await status(page)).toMatch(/Not started: fix “Rider mass \(lb\)” first/);
      await page.waitForTimeout(500);
      expect(await text(page, 'readout-time')).toBe('—');

      // Fixed, the ride loads and plays.
      await typeInto(page, 'mass-input', '80');
      await expect.poll(() => text(page, 'error-rider_mass_kg')).toBe('');
      expect(await page.getByTestId('mass-input').getAttribute('aria-invalid')).toBeNull();
      await page.getByText('Ready').first().waitFor({ timeout: 30_000 });
      await page.getByTestId('run').click();
      await expect.poll(async () => text(page, 'readout-time'), { timeout: 20_000 }).toMatch(/^\d+:\d\d\.\d\d$/);
      expect(errors).toEqual([]);
      await page.close();
    });

    it('a value that is not a number stays beside its field and blocks Play; the ride never uses it', async () => {
      const { page, errors } = await open(width, height);
      await typeInto(page, 'mass-input', '70,5');
      await expect.poll(() => text(page, 'error-rider_mass_kg')).toMatch(/"70,5" is not a number: use a point for decimals, e\.g\. 70\.5/);
      await page.getByTestId('to-end').scrollIntoViewIfNeeded();
      await page.getByTestId('to-end').click();
      await expect.poll(() => status(page)).toMatch(/Not started/);
      expect(await activeTestId(page)).toBe('mass-input');
      await page.waitForTimeout(500);
      expect(await text(page, 'readout-time')).toBe('—');
      expect(errors).toEqual([]);
      await page.close();
    });

    it('thesis model: a start at the stop voltage is refused at the start-voltage field with the reason', async () => {
      const { page, errors } = await open(width, height);
      await page.getByTestId('model-select').selectOption('thesis');
      await page.getByText('Ready').first().waitFor({ timeout: 30_000 });
      await typeInto(page, 'voltage-input', '40');
      await expect.poll(() => text(page, 'error-start_voltage_v')).toMatch(/at or below the stop voltage 40 V/);
      await page.getByTestId('run').scrollIntoViewIfNeeded();
      await page.getByTestId('run').click();
      const label = await page.locator('label[for=setting-start_voltage_v]').innerText();
      expect(label).toMatch(/\(V\)$/);
      await expect.poll(() => status(page)).toBe(`Not started: fix “${label}” first (its message is beside the field).`);
      expect(await activeTestId(page)).toBe('voltage-input');
      expect(errors).toEqual([]);
      await page.close();
    });

    it('the board owns drive mode and gear: their fields show its values, read-only with the reason', async () => {
      const { page, errors } = await open(width, height);
      await page.getByTestId('warp').selectOption('10');
      expect(await page.getByTestId('mode-select').isDisabled()).toBe(false);
      await showView(page, 'board');
      await page.getByTestId('transport-virtual').check();
      await page.getByTestId('board-connect').click();
      await expect.poll(() => page.getByTestId('conn-badge').textContent(), { timeout: 20_000 }).toBe('connected');
      expect(await page.getByTestId('firmware-in-loop').isChecked()).toBe(true);
      await showView(page, 'ride');
      await expect.poll(() => page.getByTestId('mode-select').isDisabled()).toBe(true);
      expect(await page.getByTestId('gear-input').isDisabled()).toBe(true);
      expect(await text(page, 'owner-drive_mode')).toMatch(/Set by the board: its relays choose the mode/);
      expect(await text(page, 'owner-gear_ratio')).toMatch(/Set by the board: its CVT actuator/);

      // The board powers up OFF (every relay open): the field says so, not "battery".
      await page.getByTestId('run').scrollIntoViewIfNeeded();
      await page.getByTestId('run').click();
      await expect.poll(() => page.getByTestId('mode-select').inputValue(), { timeout: 20_000 }).toBe('3');
      // Key 3 is REGEN on the main screen (LCD "1Gear 2Pwr 3Reg"): the field follows the board.
      await showView(page, 'board');
      await page.getByTestId('key-3').scrollIntoViewIfNeeded();
      await page.getByTestId('key-3').click();
      await showView(page, 'ride');
      await expect.poll(() => page.getByTestId('mode-select').inputValue(), { timeout: 20_000 }).toBe('1');
      await expect.poll(() => text(page, 'board-mode'), { timeout: 20_000 }).toBe('REGEN');
      const gear = Number(await page.getByTestId('gear-input').inputValue());
      expect(gear).toBeGreaterThanOrEqual(1.2);
      expect(gear).toBeLessThanOrEqual(4.6);

      // Handing the bike back to the page gives the fields back.
      await showView(page, 'board');
      await page.getByTestId('firmware-in-loop').uncheck();
      await showView(page, 'ride');
      await expect.poll(() => page.getByTestId('mode-select').isDisabled()).toBe(false);
      expect(await page.getByTestId('owner-drive_mode').isHidden()).toBe(true);
      expect(errors).toEqual([]);
      await page.close();
    });

    it('the compare table shows both runs\' inputs: model, route, the setting that differs, and the ones they share', async () => {
      const { page, errors } = await open(width, height);
      await page.getByTestId('route-select').selectOption('thesis-s3');
      await page.getByText('Ready').first().waitFor({ timeout: 30_000 });
      const toEnd = async () => {
        await page.getByTestId('to-end').scrollIntoViewIfNeeded();
        await page.getByTestId('to-end').click();
        await expect.poll(() => status(page), { timeout: 60_000 }).toMatch(/^Ride ended/);
      };
      await toEnd();
      await page.getByTestId('keep').click();
      await page.getByTestId('mode-select').selectOption('1');
      await page.getByTestId('reset').click();
      await page.getByText('Ready').first().waitFor({ timeout: 30_000 });
      await toEnd();
      const compare = page.getByTestId('compare');
      await expect.poll(() => compare.innerText(), { timeout: 20_000 }).toMatch(/Drive mode \(drive_mode\)\s+battery\s+regeneration\s+differs/);
      const rows = await compare.locator('tr').allInnerTexts();
      expect(rows.find((r) => r.startsWith('model'))).toMatch(/road\s+road\s+same/);
      expect(rows.find((r) => r.startsWith('route'))).toMatch(/scenario 3.*scenario 3.*same/is);
      // What the runs share is listed too, the rider's effort among it (issue 12: the header left out the pedal torque).
      expect(await page.getByTestId('compare-same').textContent()).toMatch(/\(rider_power_w\) = 0 W/);
      expect(await page.getByTestId('compare-same').textContent()).toMatch(/Rider mass \(rider_mass_kg\) = [\d.]+ lb/);
      expect(errors).toEqual([]);
      await page.close();
    }, 180_000);

    it('a mid-ride mode change is marked on the chart and listed in the summary', async () => {
      const { page, errors } = await open(width, height);
      await page.getByTestId('warp').selectOption('100');
      await page.getByTestId('run').click();
      await expect.poll(async () => Number((await text(page, 'readout-distance')).split(' ')[0]), { timeout: 30_000 }).toBeGreaterThan(0.2);
      await page.getByTestId('pause').click();
      await page.getByTestId('mode-select').scrollIntoViewIfNeeded();
      await page.getByTestId('mode-select').selectOption('1');
      await page.getByTestId('run').scrollIntoViewIfNeeded();
      await page.getByTestId('run').click();
      // Listed in the field's words, when it was made.
      await expect.poll(() => page.getByTestId('summary').innerText(), { timeout: 20_000 }).toMatch(/\d+\.\d min: Drive mode: battery → regeneration/);
      // The mode shown beside the model is the last one, and says so.
      expect(await page.getByTestId('summary').innerText()).toMatch(/model \/ mode at the end\s+road \/ regeneration\b/);
      await expect
        .poll(() => page.evaluate(() => ((document.getElementById('plot-live') as unknown as { layout?: { shapes?: unknown[] } }).layout?.shapes ?? []).length), { timeout: 20_000 })
        .toBeGreaterThanOrEqual(1);
      const labels = await page.evaluate(() => ((document.getElementById('plot-live') as unknown as { layout?: { annotations?: { text?: string }[] } }).layout?.annotations ?? []).map((a) => a.text ?? ''));
      expect(labels.some((t) => t.includes('Drive mode → regeneration')), labels.join(' | ')).toBe(true);
      expect(errors).toEqual([]);
      await page.close();
    });
  });
});
