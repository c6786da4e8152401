/**
 * Step advances the ride by one physics step, visibly: the time readout moves by dt
 * (0.05 s) each press, and the status line says how long a step is.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { DEFAULT_DT_S } from '../../src/sim/run.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';

describe.runIf(browserTestsEnabled)('the Step button', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('each press moves the ride time by one step and says how long a step is', async () => {
    const { page, errors } = await harness.openPage();
    const time = () => page.getByTestId('readout-time').innerText();
    const seconds = (text: string) => {
      const m = /^(\d+):(\d\d\.\d\d)$/.exec(text);
      if (!m) throw new Error(`time readout "${text}" is not min:ss.ss`);
      return 60 * Number(m[1]) + Number(m[2]);
    };
    expect(await time()).toBe('—');
    for (let k = 1; k <= 3; k++) {
      await page.getByTestId('step').click();
      await expect.poll(async () => (await time()) === '—' ? NaN : seconds(await time()), { timeout: 20_000 }).toBeCloseTo(k * DEFAULT_DT_S, 6);
      await expect.poll(() => page.locator('#status').innerText()).toBe(`Stepped to ${(await time())} (min:s): one step is ${DEFAULT_DT_S} s of riding. Play runs the steps continuously.`);
    }
    expect(errors).toEqual([]);
    await page.close();
  });
});
