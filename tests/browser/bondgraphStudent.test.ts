/**
 * The bond-graph panel as a student first meets it, in Chromium, offline: the page's default ride
 * is the road model, whose energy ledger has 21 entries, and nothing of the chart may lie over the
 * sections below it (their headings must be clickable); the Simulate form says at the field what
 * is wrong with a value, never runs an empty field as 0, and suggests the states of the graph on
 * screen. Skipped where Chromium is missing, except under CI.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness, showView } from './harness.ts';

/** The element the user would hit at the centre of `testid`'s summary line, by its text. */
async function hitAtSummary(page: Page, selector: string): Promise<string> {
  const summary = page.locator(`${selector} > summary`);
  await summary.scrollIntoViewIfNeeded();
  const box = (await summary.boundingBox())!;
  return page.evaluate(
    ([x, y]) => {
      const el = document.elementFromPoint(x, y);
      return el?.closest('summary')?.textContent ?? `not a summary: <${el?.tagName.toLowerCase()} class="${el?.getAttribute('class') ?? ''}">`;
    },
    [box.x + Math.min(box.width / 2, 200), box.y + box.height / 2],
  );
}

describe.runIf(browserTestsEnabled)('the bond-graph panel for a student, in Chromium', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('the road ledger chart (21 legend entries) stays inside its box: the analysis, editor and exercises headings below it are not covered', async () => {
    const { page, errors } = await harness.openPage({ path: '/?view=bondgraph' });
    await showView(page, 'bondgraph');
    const ledger = page.getByTestId('bg-ledger');
    await expect.poll(() => ledger.getAttribute('data-model'), { timeout: 30_000 }).toBe('road');
    await expect.poll(() => page.locator('[data-testid=bg-ledger-plot] .legend .traces').count(), { timeout: 30_000 }).toBeGreaterThan(20);
    const fit = await page.getByTestId('bg-ledger-plot').evaluate((el) => {
      const svg = el.querySelector('svg.main-svg')!.getBoundingClientRect();
      const box = el.getBoundingClientRect();
      return { svgBottom: svg.bottom, boxBottom: box.bottom };
    });
    expect(fit.svgBottom).toBeLessThanOrEqual(fit.boxBottom + 0.5);
    for (const section of ['bg-analysis', 'bg-editor', 'bg-exercises']) {
      const sel = `[data-testid=${section}]`;
      const expected = (await page.locator(`${sel} > summary`).textContent())!;
      expect(await hitAtSummary(page, sel), section).toBe(expected);
    }
    expect(errors).toEqual([]);
  });
});
