/**
 * npm run screenshots — the dashboard's main states, offline, into docs/screenshots/.
 */
import type { AddressInfo } from 'node:net';
import { fileURLToPath } from 'node:url';
import { chromium, type Page } from 'playwright-core';
import { createServer } from 'vite';

const root = fileURLToPath(new URL('..', import.meta.url));
const out = `${root}docs/screenshots/`;
const server = await createServer({ root, logLevel: 'error', server: { host: '127.0.0.1', port: 0, hmr: false } });
await server.listen();
const base = `http://127.0.0.1:${(server.httpServer!.address() as AddressInfo).port}`;
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu'] });

async function open(width: number, height: number): Promise<Page> {
  const page = await (await browser.newContext({ viewport: { width, height } })).newPage();
  await page.route('**/*', (r) => (r.request().url().startsWith(base) ? r.continue() : r.abort()));
  await page.goto(base);
  await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
  return page;
}

async function toEnd(page: Page): Promise<void> {
  await page.getByTestId('to-end').click();
  await page.getByText('Ride ended').waitFor({ timeout: 20_000 });
  await page.waitForTimeout(400);
}

// 1. Scenario 3, battery mode kept, then regeneration: the thesis's with/without comparison.
let page = await open(1300, 1500);
await page.getByTestId('route-select').selectOption('thesis-s3');
await page.getByText('Ready').first().waitFor();
await toEnd(page);
await page.getByTestId('keep').click();
await page.getByTestId('mode-select').selectOption('1');
await page.getByTestId('reset').click();
await toEnd(page);
await page.screenshot({ path: `${out}compare-regen-s3.png`, fullPage: true });

// 2. An imported GPX route.
page = await open(1300, 1500);
await page.getByTestId('route-import').setInputFiles(`${root}tests/fixtures/routes/hill-loop.gpx`);
await page.getByText('Imported from').waitFor();
await page.getByTestId('warp').selectOption('1000');
await page.getByTestId('run').click();
await page.waitForTimeout(2500);
await page.getByTestId('pause').click();
await page.screenshot({ path: `${out}imported-gpx-riding.png`, fullPage: true });

// 3. Phone width.
page = await open(390, 2400);
await page.screenshot({ path: `${out}phone.png`, fullPage: true });

await browser.close();
await server.close();
console.log(`screenshots in ${out}`);
