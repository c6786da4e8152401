/**
 * The Content-Security-Policy (vite.csp.ts) enforced in Chromium: the dev server sends it
 * as a header and in a <meta>, the production build as a <meta> and dist/_headers, and a
 * `securitypolicyviolation` listener (plus Chromium's own console reports, which also
 * cover Workers) sees no violation while the whole app is used: a ride to the end, GPX,
 * KML and UTF-16 imports, a 5 MB route name, the virtual board, the bond-graph panel.
 * A control shows the listener does catch what the policy refuses.
 */
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import type { AddressInfo } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build, preview, type PreviewServer } from 'vite';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { CSP_HEADER, CSP_META } from '../../vite.csp.ts';
import { browserTestsEnabled, root, startBrowserHarness, type BrowserHarness, showView } from './harness.ts';
import { cspViolations, RECORD_CSP_VIOLATIONS, watchCspConsole } from './helpers/csp.ts';

const fixture = (name: string) => fileURLToPath(new URL(`../fixtures/routes/${name}`, import.meta.url));

function utf16le(text: string): Buffer {
  return Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(text, 'utf16le')]);
}

describe.runIf(browserTestsEnabled)('Content-Security-Policy in Chromium', () => {
  let harness: BrowserHarness;

  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('the dev server sends the policy as a header and in a meta, and the meta leaves out frame-ancestors', async () => {
    // The run's dev server (tests/browser/sharedServer.ts); the harness's pages load from the build.
    const devBase = inject('browserBase');
    expect(devBase).not.toBe('');
    const response = await fetch(`${devBase}/`);
    expect(response.headers.get('content-security-policy')).toBe(CSP_HEADER);
    expect(response.headers.get('x-frame-options')).toBe('DENY');
    expect(CSP_HEADER).toMatch(/^default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; /);
    expect(CSP_HEADER).toContain("object-src 'none'; base-uri 'none'");
    expect(CSP_HEADER).toContain("frame-ancestors 'none'");
    expect(CSP_HEADER).toContain("connect-src 'self' https://api.open-meteo.com;");
    expect(CSP_META).not.toContain('frame-ancestors');
    const html = await response.text();
    expect(html.indexOf('http-equiv="Content-Security-Policy"')).toBeLessThan(html.indexOf('<script'));
  });

  it('the control: what the policy refuses is refused and reported', async () => {
    const { page } = await harness.openPage({ initScript: RECORD_CSP_VIOLATIONS });
    // Playwright's own evaluate is exempt from the page's CSP; these run as the page's code would.
    await page.evaluate(() => {
      const inline = document.createElement('script');
      inline.textContent = 'window.__inlineRan = true';
      document.head.append(inline);
      setTimeout('window.__stringTimerRan = true' as unknown as () => void, 0);
    });
    await page.waitForTimeout(200);
    expect(await page.evaluate(() => [(window as unknown as Record<string, unknown>).__inlineRan, (window as unknown as Record<string, unknown>).__stringTimerRan])).toEqual([undefined, undefined]);
    await page.evaluate(() => {
      const img = new Image();
      img.src = 'https://tiles.example.com/1/2/3.png';
      document.body.append(img);
    });
    await expect.poll(() => cspViolations(page)).toEqual(expect.arrayContaining([expect.stringMatching(/^script-src-elem inline/), expect.stringMatching(/^script-src eval/), 'img-src https://tiles.example.com/1/2/3.png']));
    await page.close();
  });

  it('no violation while the whole app is used: ride, imports, a 5 MB name, the virtual board, the bond-graph panel', async () => {
    const { page, errors } = await harness.openPage({ initScript: RECORD_CSP_VIOLATIONS });
    const reports = watchCspConsole(page);

    // A ride to the end on the thesis plant.
    await page.getByTestId('model-select').selectOption('thesis');
    await page.getByTestId('route-select').selectOption('thesis-s1-flat');
    await page.getByText('Ready').first().waitFor({ timeout: 60_000 });
    await page.getByTestId('to-end').click();
    await page.getByText('Ride ended').waitFor({ timeout: 60_000 });

    // Imports: GPX, KML, UTF-16 with a BOM.
    await page.getByTestId('route-import').setInputFiles(fixture('hill-loop.gpx'));
    await expect.poll(() => page.locator('#route-info').innerText()).toContain('Imported from hill-loop.gpx');
    await page.getByTestId('route-import').setInputFiles(fixture('euclid.kml'));
    await expect.poll(() => page.locator('#route-info').innerText()).toContain('Imported from euclid.kml');
    const utf16 = readFileSync(fixture('euclid-1_1.gpx'), 'utf8').replace('encoding="UTF-8"', 'encoding="UTF-16"');
    await page.getByTestId('route-import').setInputFiles({ name: 'utf16.gpx', mimeType: 'application/gpx+xml', buffer: utf16le(utf16) });
    await expect.poll(() => page.locator('#route-info').innerText()).toContain('Imported from utf16.gpx');

    // A 5 MB name: shortened, the controls keep their width, the whole name on demand in a box that scrolls.
    const before = (await page.getByTestId('controls').boundingBox())!;
    const name = `Long ${'n'.repeat(5_000_000)} end`;
    const gpx = readFileSync(fixture('hill-loop.gpx'), 'utf8').replace(/<name>[^<]*<\/name>/g, `<name>${name}</name>`);
    await page.getByTestId('route-import').setInputFiles({ name: 'long.gpx', mimeType: 'application/gpx+xml', buffer: Buffer.from(gpx) });
    await expect.poll(() => page.locator('#route-info').innerText(), { timeout: 60_000 }).toContain('Imported from long.gpx');
    const shown = await page.locator('#route-info').innerText();
    expect(shown.length).toBeLessThan(400);
    expect(shown).toContain('show all 5,000,');
    expect(await page.locator('#status').innerText().then((t) => t.length)).toBeLessThan(400);
    const after = (await page.getByTestId('controls').boundingBox())!;
    expect(Math.abs(after.width - before.width)).toBeLessThan(2);
    await page.getByTestId('long-text-more').click();
    const whole = page.getByTestId('long-text-whole');
    expect(await whole.evaluate((el) => el.textContent)).toBe(name);
    const box = (await whole.boundingBox())!;
    expect(box.height).toBeLessThan(200);
    expect(Math.abs((await page.getByTestId('controls').boundingBox())!.width - before.width)).toBeLessThan(2);

    // The board panel with the virtual board.
    await showView(page, 'board');
    await page.getByTestId('transport-virtual').check();
    await page.getByTestId('board-connect').click();
    await expect.poll(() => page.getByTestId('conn-badge').textContent(), { timeout: 30_000 }).toBe('connected');
    await page.getByTestId('board-disconnect').click();

    // The bond-graph panel: the causality walk and the inspector.
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-walk-restart').click();
    await page.getByTestId('bg-walk-next').click();
    await page.getByTestId('bg-walk-end').click();
    await page.locator('[data-testid=bg-svg] [data-element]').first().click();
    await page.getByTestId('bg-inspector').waitFor();

    expect(await cspViolations(page)).toEqual([]);
    expect(reports).toEqual([]);
    expect(errors).toEqual([]);
    await page.close();
  });

  describe('the production build', () => {
    let server: PreviewServer | undefined;
    let out: string;
    let base: string;
    beforeAll(async () => {
      // The run's build when there is one (tests/browser/sharedServer.ts), else one of this file's own.
      if (inject('browserBuiltBase') && inject('browserBuiltDir')) {
        out = inject('browserBuiltDir');
        base = inject('browserBuiltBase');
        return;
      }
      out = mkdtempSync(join(tmpdir(), 'ebike-dist-'));
      await build({ root, logLevel: 'error', build: { outDir: out, emptyOutDir: true } });
      server = await preview({ root, logLevel: 'error', build: { outDir: out }, preview: { host: '127.0.0.1', port: 0 } });
      base = `http://127.0.0.1:${(server.httpServer.address() as AddressInfo).port}`;
    }, 240_000);
    afterAll(async () => {
      const own = server;
      if (!own) return;
      await new Promise<void>((resolve) => own.httpServer.close(() => resolve()));
      rmSync(out, { recursive: true, force: true });
    });

    it('carries the policy in a meta and in _headers, and runs and imports without a violation', async () => {
      const html = readFileSync(join(out, 'index.html'), 'utf8');
      const meta = /<meta http-equiv="Content-Security-Policy" content="([^"]*)"/.exec(html)?.[1].replace(/&#39;/g, "'");
      expect(meta).toBe(CSP_META);
      expect(html.indexOf('Content-Security-Policy')).toBeLessThan(html.indexOf('<script'));
      expect(html).not.toMatch(/<script(?![^>]*\bsrc=)[^>]*>/); // no inline script for the policy to allow
      expect(readFileSync(join(out, '_headers'), 'utf8')).toContain(`Content-Security-Policy: ${CSP_HEADER}`);

      const page = await harness.browser.newPage({ viewport: { width: 1300, height: 1400 } });
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(e.message));
      const reports = watchCspConsole(page);
      await page.route('**/*', (route) => (route.request().url().startsWith(base) ? route.continue() : route.abort()));
      await page.addInitScript(RECORD_CSP_VIOLATIONS);
      const response = await page.goto(`${base}/`);
      expect(response?.headers()['content-security-policy']).toBe(CSP_HEADER); // vite preview sends it too
      await page.getByText('Ready').first().waitFor({ timeout: 60_000 });
      await page.getByTestId('run').click();
      await page.waitForTimeout(1500);
      await page.getByTestId('pause').click();
      await page.getByTestId('route-import').setInputFiles(fixture('euclid.kml'));
      await expect.poll(() => page.locator('#route-info').innerText()).toContain('Imported from euclid.kml');
      expect(await cspViolations(page)).toEqual([]);
      expect(reports).toEqual([]);
      expect(errors).toEqual([]);
      await page.close();
    });
  });
});
