/**
 * Opens a saved HTML report as a user would open the file, in a context with no network:
 * every request the page makes is refused (and recorded), then waits for the report's own
 * "all charts rendered" mark and counts the charts that drew an SVG.
 */
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Browser } from 'playwright-core';

export async function openReportOffline(browser: Browser, html: string, dir: string) {
  const path = join(dir, `report-${Date.now()}.html`);
  writeFileSync(path, html);
  const context = await browser.newContext({ offline: true });
  const page = await context.newPage();
  const blocked: string[] = [];
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file://')) return route.continue();
    blocked.push(url);
    return route.abort();
  });
  await page.goto(`file://${path}`);
  await page.waitForSelector('body[data-charts-rendered]', { timeout: 60_000 });
  const charts = await page.locator('.report-chart').count();
  const rendered = await page.locator('.report-chart[data-rendered=true]:has(svg.main-svg)').count();
  const text = await page.locator('body').innerText();
  await context.close();
  return { charts, rendered, blocked, errors, text };
}
