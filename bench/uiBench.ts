/**
 * npm run bench:ui — the dashboard in headless Chromium, from a production build
 * served on localhost. Prints:
 *   - frame times over a 60 s ride at 100× warp with every chart streaming (road model, six channels)
 *     (target: median ≥ 55 fps, no task over 50 ms);
 *   - navigation to interactive, cold (target < 1.5 s);
 *   - the gzipped size of the JavaScript shipped (target < 1.5 MB).
 *   - the same with the virtual board connected (firmware in the loop, every EB1 line decoded,
 *     shown and logged to IndexedDB) at 1000× warp, the heaviest stream the page takes;
 * A benchmark, not a test: nothing fails. BENCH_UI_SECONDS shortens the ride.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import type { AddressInfo } from 'node:net';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { build, preview } from 'vite';

const root = fileURLToPath(new URL('..', import.meta.url));
const seconds = Number(process.env.BENCH_UI_SECONDS ?? 60);

await build({ root, logLevel: 'error' });
const assets = `${root}dist/assets/`;
const jsFiles = readdirSync(assets).filter((f) => f.endsWith('.js'));
const gzBytes = jsFiles.reduce((sum, f) => sum + gzipSync(readFileSync(assets + f)).length, 0);

const server = await preview({ root, logLevel: 'error', preview: { host: '127.0.0.1', port: 0 } });
const base = `http://127.0.0.1:${(server.httpServer.address() as AddressInfo).port}`;
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const context = await browser.newContext({ viewport: { width: 1300, height: 1400 } });
const page = await context.newPage();
await page.route('**/*', (r) => (r.request().url().startsWith(base) ? r.continue() : r.abort()));
await page.addInitScript(() => {
  const w = window as unknown as { __longTasks: number[]; __ready?: number };
  w.__longTasks = [];
  new PerformanceObserver((list) => list.getEntries().forEach((e) => w.__longTasks.push(e.duration))).observe({ type: 'longtask', buffered: true });
  new MutationObserver(() => {
    if (w.__ready === undefined && document.getElementById('status')?.textContent?.startsWith('Ready')) w.__ready = performance.now();
  }).observe(document, { subtree: true, childList: true, characterData: true });
});
await page.goto(base);
await page.waitForFunction(() => (window as unknown as { __ready?: number }).__ready !== undefined, undefined, { timeout: 30_000 });
const tti_ms = await page.evaluate(() => (window as unknown as { __ready: number }).__ready);

// A string, not a function: tsx's name-keeping helpers do not exist inside the page.
const frameTimes = (s: number): Promise<number[]> =>
  page.evaluate(`new Promise((resolve) => {
    const times = [];
    const t0 = performance.now();
    function tick(t) {
      times.push(t);
      if (t - t0 < ${s * 1000}) requestAnimationFrame(tick);
      else resolve(times);
    }
    requestAnimationFrame(tick);
  })`);
// The road model (the default) with the 250 W preset: its ride on the flat lasts about 270 min,
// so it is still riding when the window ends (the prototype's pack is empty after about 90 min,
// and frames of a finished ride would flatter the result).
await page.getByTestId('preset-select').selectOption('geared-250w-36v');
await page.getByText('Ready').first().waitFor({ timeout: 30_000 });
await page.getByTestId('warp').selectOption('100');
await page.evaluate(() => ((window as unknown as { __longTasks: number[] }).__longTasks.length = 0));
await page.getByTestId('run').click();
const frames = await frameTimes(seconds);
const longTasks = await page.evaluate(() => (window as unknown as { __longTasks: number[] }).__longTasks);
const distance = await page.getByTestId('readout-distance').innerText();
const stillRiding = await page.getByTestId('pause').isEnabled();
if (stillRiding) await page.getByTestId('pause').click();

// The virtual board at 1000×: 10,000 telemetry lines per wall second into the codec, the log view and IndexedDB.
const boardSeconds = Math.max(5, Math.round(seconds / 2));
await page.getByTestId('reset').click();
// The board is a view of its own (src/ui/shell): its tab first; the bar's Play and Pause work from there.
await page.getByTestId('nav-board').click();
await page.getByTestId('transport-virtual').check();
await page.getByTestId('board-connect').click();
await page.getByTestId('nav-ride').click();
await page.getByTestId('warp').selectOption('1000');
await page.getByTestId('nav-board').click();
await page.evaluate(() => ((window as unknown as { __longTasks: number[] }).__longTasks.length = 0));
await page.getByTestId('run').click();
await page.getByTestId('key-2').click();
const boardFrames = await frameTimes(boardSeconds);
const boardLongTasks = await page.evaluate(() => (window as unknown as { __longTasks: number[] }).__longTasks);
const boardLogLines = await page.getByTestId('board-log').evaluate((el) => el.children.length);
const boardStillRiding = await page.getByTestId('pause').isEnabled();
if (boardStillRiding) await page.getByTestId('pause').click();
await page.getByTestId('board-disconnect').click();

// A 200,000-point GPX: from choosing the file to the route and profile on screen.
const pts: string[] = [];
for (let k = 0; k < 200_000; k++) {
  pts.push(`<trkpt lat="${(41.5 + k * 1e-6).toFixed(7)}" lon="${(-81.6 + k * 1e-6).toFixed(7)}"><ele>${(200 + 10 * Math.sin(k / 5000)).toFixed(2)}</ele></trkpt>`);
}
const gpx = `<?xml version="1.0"?><gpx version="1.1" creator="bench" xmlns="http://www.topografix.com/GPX/1/1"><trk><name>Big</name><trkseg>${pts.join('')}</trkseg></trk></gpx>`;
const tImport0 = Date.now();
await page.getByTestId('route-import').setInputFiles({ name: 'big.gpx', mimeType: 'application/gpx+xml', buffer: Buffer.from(gpx) });
await page.waitForFunction(() => document.getElementById('route-info')?.dataset.importMs !== undefined, undefined, { timeout: 60_000 });
const importWall_ms = Date.now() - tImport0;
const import_ms = Number(await page.locator('#route-info').getAttribute('data-import-ms'));
await browser.close();
await server.close();

const sortedDts = (f: number[]) => f.slice(1).map((t, k) => t - f[k]).sort((a, b) => a - b);
const dts = sortedDts(frames);
const q = (p: number, d = dts) => d[Math.min(d.length - 1, Math.floor(p * d.length))];
const bdts = sortedDts(boardFrames);
const rows: [string, string][] = [
  [`frames over ${seconds} s at 100×, road model (ride reached ${distance}${stillRiding ? ', still riding' : ', ENDED inside the window'})`, String(dts.length)],
  ['median fps (target ≥ 55)', (1000 / q(0.5)).toFixed(1)],
  ['5th-percentile fps', (1000 / q(0.95)).toFixed(1)],
  ['longest frame', `${dts[dts.length - 1].toFixed(1)} ms`],
  ['long tasks > 50 ms (target 0)', `${longTasks.filter((d) => d > 50).length} (longest ${Math.max(0, ...longTasks).toFixed(0)} ms)`],
  [`virtual board in the loop at 1000×, ${boardSeconds} s${boardStillRiding ? '' : ' (the ride ENDED inside the window)'}: median fps`, (1000 / q(0.5, bdts)).toFixed(1)],
  ['  5th-percentile fps / longest frame', `${(1000 / q(0.95, bdts)).toFixed(1)} / ${bdts[bdts.length - 1].toFixed(1)} ms`],
  ['  long tasks > 50 ms', `${boardLongTasks.filter((d) => d > 50).length} (longest ${Math.max(0, ...boardLongTasks).toFixed(0)} ms; log view holds ${boardLogLines} rows)`],
  ['navigation to interactive, cold (target < 1.5 s)', `${(tti_ms / 1000).toFixed(3)} s`],
  [`JavaScript shipped, gzipped (${jsFiles.length} files, target < 1.5 MB)`, `${(gzBytes / 1024 / 1024).toFixed(3)} MB`],
  ['import of a 200,000-point GPX, in the page (target < 1 s)', `${(import_ms / 1000).toFixed(3)} s (${(importWall_ms / 1000).toFixed(1)} s with the 20 MB file upload)`],
];
const width = Math.max(...rows.map(([k]) => k.length));
for (const [k, v] of rows) console.log(`${k.padEnd(width)}  ${v}`);
