/**
 * npm run screenshots — the dashboard's main states, offline, into docs/screenshots/; then each
 * view of the app shell (Ride, Explore, Board, Bond graph) at a desktop (1400 × 900) and a phone
 * (390 × 844) size, a minute into a ride, as `<view>-desktop.png` and `<view>-phone.png`. Run by
 * hand, not in `npm test`.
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

/** A view of the app shell, by its tab (src/ui/shell/nav.ts). */
const showView = (page: Page, view: string) => page.getByTestId(`nav-${view}`).click();

async function toEnd(page: Page): Promise<void> {
  await page.getByTestId('to-end').click();
  await page.getByText('Ride ended').waitFor({ timeout: 60_000 });
  await page.waitForTimeout(400);
}

// 1. Scenario 3 on the road model with the prototype preset: battery only kept, then regeneration.
let page = await open(1300, 1500);
await page.getByTestId('route-select').selectOption('thesis-s3');
await page.getByText('Ready').first().waitFor();
// The rider brakes to 12 mph on the descent (it reaches about 14 mph), in both runs: braking is where regeneration happens.
await page.locator('[data-group=rider] summary').click();
await page.getByTestId('setting-rider_speed_limit_mps').fill('12');
await page.getByTestId('setting-rider_speed_limit_mps').dispatchEvent('change');
await page.locator('[data-group=rider] summary').click();
await toEnd(page);
await page.getByTestId('keep').click();
await page.getByTestId('mode-select').selectOption('1');
await page.getByTestId('reset').click();
await page.getByText('Ready').first().waitFor();
await toEnd(page);
await page.screenshot({ path: `${out}compare-regen-s3.png`, fullPage: true });

// 2. An imported GPX route.
page = await open(1300, 1500);
await page.getByTestId('route-import').setInputFiles(`${root}tests/fixtures/routes/hill-loop.gpx`);
await page.getByText('Imported from').waitFor();
await page.getByText('Ready').first().waitFor();
await page.getByTestId('warp').selectOption('100');
await page.getByTestId('run').click();
await page.waitForTimeout(4000);
// A short loop may already be over.
if (await page.getByTestId('pause').isEnabled()) await page.getByTestId('pause').click();
await page.screenshot({ path: `${out}imported-gpx-riding.png`, fullPage: true });

// 3. Phone width.
page = await open(390, 2400);
await page.screenshot({ path: `${out}phone.png`, fullPage: true });

// 3b. Test drive 1 with two stop signs placed on the profile, ridden to the end against distance.
page = await open(1300, 1500);
await page.getByTestId('route-select').selectOption('reconstructed-test-drive-1');
await page.getByText('Ready').first().waitFor();
await page.getByTestId('place-tool').selectOption('stop');
for (const x_mi of [2, 6.5]) {
  const p = await page.evaluate((x) => {
    const el = document.getElementById('plot-elevation') as unknown as HTMLElement & {
      _fullLayout: { xaxis: { l2p(v: number): number }; yaxis: { _length: number }; _size: { l: number; t: number } };
    };
    const box = el.getBoundingClientRect();
    const L = el._fullLayout;
    return { x: box.left + L._size.l + L.xaxis.l2p(x), y: box.top + L._size.t + L.yaxis._length / 2 };
  }, x_mi);
  await page.mouse.click(p.x, p.y);
  await page.getByText('Ready').first().waitFor();
}
await page.locator('#x-axis').selectOption('distance');
await toEnd(page);
await page.evaluate(() => window.scrollTo(0, 0));
// The top of the page: readouts, map, profile, charts and summary beside the Bike section.
await page.screenshot({ path: `${out}road-stop-signs.png` });

// 4. The bond-graph panel. Idle: no ride yet, the causality walkthrough stopped where I7 is forced
// into derivative causality, I7 inspected. Live: regenerating on scenario 3's descent, C16 inspected.
page = await open(1300, 1500);
// The thesis plant's graph, figure 4.15/4.16 with C16 the battery.
await page.getByTestId('model-select').selectOption('thesis');
await page.getByText('Ready').first().waitFor();
await showView(page, 'bondgraph');
const panel = page.getByTestId('bondgraph-panel');
await panel.locator('[data-testid=bg-svg] g[data-bond]').first().waitFor();
await page.getByTestId('bg-walk-restart').click();
for (let k = 0; k < 20 && !(await page.getByTestId('bg-walk-log').innerText()).includes('derivative causality'); k++) {
  await page.getByTestId('bg-walk-next').click();
}
await panel.locator('[data-element=I7]').click();
await panel.screenshot({ path: `${out}bondgraph-idle.png` });
await page.getByTestId('bg-walk-end').click();
await showView(page, 'ride');
await page.getByTestId('route-select').selectOption('thesis-s3');
await page.getByText('Ready').first().waitFor();
await page.getByTestId('mode-select').selectOption('1');
await page.getByTestId('warp').selectOption('1000');
await page.getByTestId('run').click();
await page.waitForFunction(() => Number(document.querySelector('[data-testid=readout-distance]')!.textContent!.split(' ')[0]) > 3, undefined, { timeout: 60_000 });
if (await page.getByTestId('pause').isEnabled()) await page.getByTestId('pause').click();
await showView(page, 'bondgraph');
await panel.locator('[data-element=C16]').click();
await page.waitForTimeout(600);
await panel.screenshot({ path: `${out}bondgraph-live.png` });

// 5. The board panel: the virtual board connected in POWER at gear 5, telemetry streaming, and
// the PID step response of the thesis's last gain set (Kp 32, Ki 0.002, Kd 4).
page = await open(1300, 1500);
const boardPanel = page.getByTestId('board-panel');
await page.getByTestId('warp').selectOption('10');
await showView(page, 'board');
await page.getByTestId('transport-virtual').check();
await page.getByTestId('board-connect').click();
await page.waitForFunction(() => document.querySelector('[data-testid=conn-badge]')?.textContent === 'connected', undefined, { timeout: 20_000 });
await page.getByTestId('run').click();
for (const key of ['2', '1', '5']) {
  await page.getByTestId(`key-${key}`).click();
  await page.waitForTimeout(400);
}
await page.getByTestId('pid-preset-p32i2d4').click();
await page.waitForFunction(() => Number(document.querySelector('[data-testid=board-telemetry-plot]')?.getAttribute('data-samples')) > 40, undefined, { timeout: 30_000 });
if (await page.getByTestId('pause').isEnabled()) await page.getByTestId('pause').click();
await page.mouse.move(0, 0);
await page.waitForTimeout(600);
await boardPanel.screenshot({ path: `${out}board-panel.png` });

// 6. Each view at both sizes, a minute into a ride at 100×.
for (const size of [{ name: 'desktop', width: 1400, height: 900 }, { name: 'phone', width: 390, height: 844 }]) {
  page = await open(size.width, size.height);
  await page.getByTestId('run').click();
  await page.waitForFunction(() => Number.parseFloat(document.querySelector('[data-testid=readout-time]')?.textContent ?? '') >= 1, undefined, { timeout: 60_000 });
  await page.getByTestId('pause').click();
  for (const view of ['ride', 'explore', 'board', 'bondgraph']) {
    await showView(page, view);
    // Charts redraw after the resize the shell sends; the bond graph draws its file.
    await page.waitForTimeout(view === 'bondgraph' ? 2500 : 1200);
    await page.screenshot({ path: `${out}${view}-${size.name}.png` });
  }
}

await browser.close();
await server.close();
console.log(`screenshots in ${out}`);
