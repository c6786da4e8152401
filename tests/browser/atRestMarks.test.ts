/**
 * In Chromium: a real ride on a library route that ends at rest with nothing asking the bike to move (test
 * drive 1, no rider power, no throttle) says "held" in the status line, the readout, the summary and one
 * chart mark, and its stop signs "stopped at a stop sign"; nothing on the page calls it "stalled"
 * (src/ui/atRest.ts; the same ride in Node: tests/atRestWords.test.ts).
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';

describe.runIf(browserTestsEnabled)('a bike at rest in Chromium', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('held, not stalled: status line, readout, summary and one chart mark agree', async () => {
    const state = { routeId: 'reconstructed-test-drive-1', model: 'road', preset: 'prototype', settings: { road: { rider_power_w: 0, throttle: 0, start_speed_mps: 5 } } };
    const context = await harness.browser.newContext();
    const { page, errors } = await harness.openPage({ context, initScript: `localStorage.setItem('ebike-dashboard/v2', ${JSON.stringify(JSON.stringify(state))})` });
    expect(await page.getByTestId('route-select').inputValue()).toBe('reconstructed-test-drive-1');
    await page.getByTestId('to-end').click();
    const status = page.locator('#status');
    await expect.poll(() => status.innerText(), { timeout: 60_000 }).toMatch(/^Held at \d+:\d\d\.\d\d: nothing asks the bike to move \(no rider power, no throttle\), and the rider holds it at rest\./);
    await expect.poll(() => page.getByTestId('readout-rider').innerText()).toBe('held');
    const endedBy = await page.evaluate(() => [...document.querySelectorAll('#summary tr')].find((tr) => (tr as HTMLTableRowElement).cells[0].textContent === 'ended by')?.querySelector('td')?.textContent);
    expect(endedBy).toBe('not ended: held (nothing asks the bike to move (no rider power, no throttle), and the rider holds it at rest); a changed input sets it moving');
    const labels = () => page.evaluate(() => ((document.getElementById('plot-live') as unknown as { layout?: { annotations?: { text: string }[] } }).layout?.annotations ?? []).map((a) => a.text));
    await expect.poll(labels).toContain('held');
    const marks = await labels();
    expect(marks.filter((t) => t === 'held')).toHaveLength(1);
    expect(marks).toContain('stopped at a stop sign');
    expect(new Set(marks).size).toBeLessThanOrEqual(3);
    for (const t of marks) expect(['held', 'stopped at a stop sign', 'walking']).toContain(t);
    expect(await page.locator('body').innerText()).not.toMatch(/\bstalled\b/i);
    expect(errors).toEqual([]);
    await context.close();
  });
});
