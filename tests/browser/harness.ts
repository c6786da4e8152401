/**
 * Shared set-up for the Chromium tests: the app from the run's production build (or the Vite dev
 * server, for a file that imports /src/ modules into the page) on localhost, and Debian's
 * Chromium driven by playwright-core, with every request off localhost refused, as on
 * a machine without network. Browser test files are skipped where Chromium is missing,
 * except under CI, which installs it.
 */
import { existsSync } from 'node:fs';
import type { AddressInfo } from 'node:net';
import { fileURLToPath } from 'node:url';
import { chromium, type Browser, type BrowserContext, type Page } from 'playwright-core';
import { createServer, type ViteDevServer } from 'vite';
import { afterAll, beforeAll, inject } from 'vitest';

export const CHROMIUM = '/usr/bin/chromium';
export const root = fileURLToPath(new URL('../..', import.meta.url));
export const browserTestsEnabled = existsSync(CHROMIUM) || !!process.env.CI;

export interface BrowserHarness {
  base: string;
  browser: Browser;
  /** A fresh page on the app (path: what follows the origin), offline, with page errors collected. */
  openPage(options?: { context?: Browser | BrowserContext; path?: string; waitForReady?: boolean; initScript?: string }): Promise<{ page: Page; errors: string[] }>;
  close(): Promise<void>;
}

/** dev: the Vite dev server, for a test that imports /src/ modules into the page; else the run's production build. */
export async function startBrowserHarness(options: { dev?: boolean } = {}): Promise<BrowserHarness> {
  // The run's shared server (tests/browser/sharedServer.ts) when there is one; else one of this file's own.
  const built = options.dev ? '' : inject('browserBuiltBase');
  const shared = built || inject('browserBase');
  let server: ViteDevServer | undefined;
  if (!shared) {
    server = await createServer({ root, logLevel: 'error', server: { host: '127.0.0.1', port: 0, hmr: false } });
    await server.listen();
  }
  const base = shared || `http://127.0.0.1:${(server!.httpServer!.address() as AddressInfo).port}`;
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  return {
    base,
    browser,
    async openPage({ context = browser, path = '', waitForReady = true, initScript } = {}) {
      const page = await context.newPage({ viewport: { width: 1300, height: 1400 } });
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(e.message));
      await page.route('**/*', (route) => {
        const url = route.request().url();
        if (!url.startsWith(base)) return route.abort();
        // A build has no /src/ (its preview would answer with index.html): say which harness the file needs.
        if (built && new URL(url).pathname.startsWith('/src/')) {
          const why = `${new URL(url).pathname}: the production build serves no /src/ modules; a file that imports them into the page starts its harness with { dev: true }`;
          // In the page's errors, and on stderr for a test that fails first on the import itself.
          errors.push(why);
          console.warn(why);
          return route.fulfill({ status: 404, contentType: 'text/plain', body: 'not in the build' });
        }
        return route.continue();
      });
      if (initScript) await page.addInitScript(initScript);
      await page.goto(base + path);
      // Generous: on a two-core machine three browser files start servers and Chromium at once.
      if (waitForReady) await page.getByText('Ready').first().waitFor({ timeout: 60_000 });
      return { page, errors };
    },
    async close() {
      await browser.close();
      await server?.close();
    },
  };
}

export type AppView = 'ride' | 'explore' | 'board' | 'bondgraph';

/** Shows a view of the app shell by its tab, as a user would (src/ui/shell/nav.ts); nothing if it is shown. */
export async function showView(page: Page, view: AppView): Promise<void> {
  const tab = page.getByTestId(`nav-${view}`);
  if ((await tab.getAttribute('aria-current')) !== 'page') await tab.click();
}

/**
 * A harness for the enclosing describe: started before its tests and closed after them (the
 * beforeAll/afterAll pair every browser file wrote out). The object stands for the started
 * harness: read it inside the tests, not while the describe is collected.
 */
export function useBrowserHarness(options: { dev?: boolean } = {}): BrowserHarness {
  let started: BrowserHarness | undefined;
  beforeAll(async () => {
    started = await startBrowserHarness(options);
  });
  afterAll(async () => {
    await started?.close();
  });
  const now = (): BrowserHarness => {
    if (!started) throw new Error('the browser harness is used before its beforeAll has run');
    return started;
  };
  return {
    get base() {
      return now().base;
    },
    get browser() {
      return now().browser;
    },
    openPage: (options) => now().openPage(options),
    close: () => now().close(),
  };
}
