/**
 * What a reload keeps, in Chromium (docs/app-shell.md, "What a reload keeps"): the settings and route as
 * before, now also the run kept for compare (its summary in the compare table and its dashed chart traces),
 * and a note saying where the ride had got and that it starts again at its start. A damaged or
 * other-version store is refused with a visible note and the page works on.
 */
import type { BrowserContext, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { KEPT_RUN_KEY } from '../../src/ui/state/keptRunStore.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';

describe.runIf(browserTestsEnabled)('a reload in Chromium', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  const ready = (page: Page) => page.getByText('Ready').first().waitFor({ timeout: 60_000 });
  const rows = (page: Page, id: string) => page.getByTestId(id).locator('tr').evaluateAll((trs) => trs.map((r) => [...r.children].map((c) => c.textContent ?? '')));
  const keptTraces = (page: Page) =>
    page.getByTestId('plot-live').evaluate((el) => ((el as HTMLElement & { data?: { name?: string; x: unknown[] }[] }).data ?? []).filter((t) => t.name?.includes('kept:')).map((t) => t.x.length));
  const reload = async (page: Page) => {
    await page.reload();
    await ready(page);
  };

  it('keeps the kept run with its summary and chart, and says the ride starts again at its start', async () => {
    const context: BrowserContext = await harness.browser.newContext();
    const { page, errors } = await harness.openPage({ context });
    await page.getByTestId('route-select').selectOption('thesis-s2');
    await ready(page);
    await page.getByTestId('mode-select').selectOption('1');
    await ready(page);
    await page.getByTestId('to-end').click();
    await page.getByText('Ride ended').first().waitFor({ timeout: 60_000 });
    const summary = Object.fromEntries((await rows(page, 'summary')).map(([k, v]) => [k, v]));
    await page.getByTestId('keep').click();
    await expect.poll(() => keptTraces(page)).not.toEqual([]);
    const keptHeader = (await rows(page, 'compare'))[0][1];
    expect(keptHeader).toMatch(/^kept: road, /);
    // A new ride, some steps in: the reload cuts it short.
    await page.getByTestId('reset').click();
    await ready(page);
    const status = page.getByText('Stepped to').first();
    let stepped = '';
    for (let k = 0; k < 3; k++) {
      await page.getByTestId('step').click();
      const before = stepped;
      await expect.poll(async () => (stepped = (await status.count()) ? await status.innerText() : '')).not.toBe(before);
    }

    await reload(page);
    expect(await page.getByTestId('route-select').inputValue()).toBe('thesis-s2');
    expect(await page.getByTestId('model-select').inputValue()).toBe('road');
    expect(await page.getByTestId('mode-select').inputValue()).toBe('1');
    const notes = await page.getByTestId('reload-notes').innerText();
    expect(notes).toContain(`Restored after the reload: the run kept for compare (${keptHeader}).`);
    // The time the last Step reached, as the page said it, and where it leaves the ride now.
    const at = /Stepped to (\S+) \(min:s\)/.exec(stepped)![1];
    expect(notes).toContain(`was at ${at} (min:s)`);
    expect(notes).toContain('A reload does not resume a ride: it starts again at its start, with your settings.');
    expect(await page.getByTestId('reload-notes').getAttribute('class')).not.toContain('error');
    // The compare table has the kept run's own numbers, as its summary showed them before the reload.
    await expect.poll(async () => (await rows(page, 'compare'))[0]?.[1]).toBe(keptHeader);
    const compare = Object.fromEntries((await rows(page, 'compare')).map((r) => [r[0], r[1]]));
    expect(compare['ended by']).toBe(summary['ended by']);
    expect(`${compare['distance (mi)']} mi`).toBe(summary.distance);
    expect(`${compare['energy out of the battery (Wh)']} Wh`).toBe(summary['energy out of the battery']);
    expect(`${compare['state of charge at the end (%)']} %`).toBe(summary['state of charge at the end']);
    await expect.poll(() => keptTraces(page)).not.toEqual([]);
    expect((await keptTraces(page)).every((n) => n > 10)).toBe(true);
    // The new ride is at its start.
    expect(Object.fromEntries((await rows(page, 'summary')).map(([k, v]) => [k, v]))['ended by']).toMatch(/^not started/);

    // A second reload: the note about the cut ride is gone (the new ride never left its start); the kept run stays.
    await reload(page);
    expect(await page.getByTestId('reload-notes').innerText()).not.toContain('Before the reload');
    expect(await page.getByTestId('reload-notes').innerText()).toContain('Restored after the reload');
    expect(errors).toEqual([]);
    await context.close();
  });

  it('a damaged or other-version store is refused with a visible note, set aside, and the page works on', async () => {
    const context: BrowserContext = await harness.browser.newContext();
    const { page, errors } = await harness.openPage({ context });
    for (const [text, why] of [
      ['{"format":"ebike-kept-run","version":0,"label":"old"}', 'it was saved in kept-run format version 0, and this page reads version 1'],
      ['{"format":"ebike-kept-run","vers', 'it is not valid JSON'],
    ] as const) {
      await page.evaluate(([key, value]) => localStorage.setItem(key, value), [KEPT_RUN_KEY, text]);
      await reload(page);
      const note = page.getByTestId('reload-notes');
      expect(await note.innerText()).toContain(`The kept run from before the reload was not restored: ${why}`);
      expect(await note.getAttribute('class')).toContain('error');
      expect(await page.evaluate(() => localStorage.getItem('ebike-dashboard/kept-run.unreadable'))).toBe(text);
      expect((await rows(page, 'compare'))[0][0]).toBe('Keep a run, then ride again to compare.');
    }
    // And the page rides on.
    await page.getByTestId('step').click();
    await page.getByText('Stepped to').first().waitFor();
    expect(errors).toEqual([]);
    await context.close();
  });
});
