/**
 * The page in real Chromium (Debian's, driven by playwright-core), fully offline:
 * it loads the wasm, runs thesis-s1-battery-70 and shows the CLI's numbers.
 * Skipped where Chromium is missing, except under CI, which installs it.
 */
import { existsSync } from 'node:fs';
import type { AddressInfo } from 'node:net';
import { fileURLToPath } from 'node:url';
import { chromium, type Browser } from 'playwright-core';
import { createServer, type ViteDevServer } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { runScenarioById } from '../helpers.ts';

const CHROMIUM = '/usr/bin/chromium';
const root = fileURLToPath(new URL('../..', import.meta.url));
const enabled = existsSync(CHROMIUM) || !!process.env.CI;

describe.runIf(enabled)('the page in Chromium', () => {
  let server: ViteDevServer;
  let browser: Browser;
  let base: string;

  beforeAll(async () => {
    server = await createServer({ root, logLevel: 'error', server: { host: '127.0.0.1', port: 0, hmr: false } });
    await server.listen();
    base = `http://127.0.0.1:${(server.httpServer!.address() as AddressInfo).port}`;
    browser = await chromium.launch({
      executablePath: CHROMIUM,
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    });
  });
  afterAll(async () => {
    await browser?.close();
    await server?.close();
  });

  it('loads offline, runs scenario 1 and shows the CLI summary', async () => {
    const page = await browser.newPage();
    const offsite: string[] = [];
    await page.route('**/*', (route) => {
      const url = route.request().url();
      if (url.startsWith(base)) return route.continue();
      offsite.push(url);
      return route.abort();
    });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(base);
    await page.getByText('Plant loaded').waitFor();
    await page.getByTestId('route-select').selectOption('thesis-s1-battery-70');
    await page.getByTestId('run').click();
    await page.getByText('ran in').waitFor();
    const summary = await page.getByTestId('summary').innerText();
    const cli = runScenarioById('thesis-s1-battery-70').summary;
    expect(summary).toContain(`${cli.distance_mi.toFixed(2)} mi`);
    expect(summary).toContain(`${cli.duration_min.toFixed(1)} min`);
    expect(summary).toContain(`${cli.mean_current_a.toFixed(3)} A`);
    expect(summary).toContain('voltage-low');
    expect(errors).toEqual([]);
    expect(offsite).toEqual([]);
    await page.close();
  });
});
