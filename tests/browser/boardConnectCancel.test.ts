/**
 * Connect and Disconnect as an owner presses them (Chromium, offline): Disconnect while the
 * browser's port chooser is still open (a requestPort that has not answered, as a headless or
 * blocked chooser leaves it) returns the panel to "not connected", and a port chosen after that
 * is not opened; turning the firmware off takes the virtual board away and the badge says why.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, showView, startBrowserHarness, type BrowserHarness } from './harness.ts';

const text = (page: Page, id: string) => page.getByTestId(id).innerText();
const badge = async (page: Page) => (await page.getByTestId('conn-badge').textContent()) ?? '';

/** A navigator.serial whose chooser answers only when the test says (window.__pickPort()), with a port that records opens. */
const SLOW_CHOOSER = `
  window.__opens = 0;
  const port = {
    async open() { window.__opens++; },
    async close() {},
    readable: null, writable: null,
    getInfo() { return {}; },
    addEventListener() {}, removeEventListener() {},
  };
  let pick;
  Object.defineProperty(navigator, 'serial', { value: {
    requestPort: () => new Promise((resolve) => { pick = () => resolve(port); }),
    getPorts: async () => [],
    addEventListener() {}, removeEventListener() {},
  } });
  window.__pickPort = () => pick && pick();
`;

describe.runIf(browserTestsEnabled)('connect and disconnect', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('Disconnect while the port chooser is open gives up on it; a port chosen later is not opened', async () => {
    const { page, errors } = await harness.openPage({ initScript: SLOW_CHOOSER });
    await showView(page, 'board');
    await page.getByTestId('transport-usb').check();
    await page.getByTestId('board-connect').click();
    expect(await badge(page)).toBe('connecting');
    expect(await text(page, 'conn-reason')).toBe('choose the port in the browser’s dialog');
    await page.getByTestId('board-disconnect').click();
    await expect.poll(() => badge(page)).toBe('not connected');
    expect(await page.getByTestId('board-connect').isEnabled()).toBe(true);
    expect(await page.getByTestId('transport-replay').isEnabled()).toBe(true);
    await page.evaluate(() => (window as unknown as { __pickPort(): void }).__pickPort());
    await page.waitForTimeout(500);
    expect(await page.evaluate(() => (window as unknown as { __opens: number }).__opens)).toBe(0);
    expect(await badge(page)).toBe('not connected');
    expect(await text(page, 'board-source')).toBe('no board connected');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('turning the firmware off takes the virtual board away, and the badge says why', async () => {
    const { page, errors } = await harness.openPage();
    await showView(page, 'board');
    await page.getByTestId('transport-virtual').check();
    await page.getByTestId('board-connect').click();
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('connected');
    await page.getByTestId('firmware-in-loop').uncheck();
    await expect.poll(() => badge(page)).toBe('not connected');
    expect(await text(page, 'conn-reason')).toBe("the virtual board was taken out of the ride (“Drive the bike from the board's firmware” is off)");
    expect(await text(page, 'board-source')).toBe('no board connected');
    expect(errors).toEqual([]);
    await page.close();
  });
});
