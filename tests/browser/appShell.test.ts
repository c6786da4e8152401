/**
 * The app shell (issue 12, build 1) at a desktop and a phone size: each view is reached by its
 * tab and by its address (?view=…, other parameters kept, Back returns); a ride keeps running and
 * keeps its state while another view is shown; on a phone, Play, the readouts and the map are on
 * the first screen and Play and Pause work from there without scrolling, and stay on screen
 * (sticky) when the page is scrolled; a chart drawn while its view was hidden fits the phone
 * from the first frame the view is shown; the bond graph fits the width and zooms and pans by buttons,
 * wheel and drag; and a mounted app, disposed, leaves no bus observer, window or document
 * listener, interval, IntersectionObserver or Worker behind (its route work included: each app has
 * its own route worker and progress line, not a module's).
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, startBrowserHarness, useBrowserHarness, type BrowserHarness } from './harness.ts';

const VIEWPORTS = [
  { name: 'desktop 1400×900', width: 1400, height: 900 },
  { name: 'phone 390×844', width: 390, height: 844 },
] as const;

/** Each view, and something only it shows. */
const VIEWS = [
  { name: 'ride', mark: 'map' },
  { name: 'explore', mark: 'explore-status' },
  { name: 'board', mark: 'keypad' },
  { name: 'bondgraph', mark: 'bg-svg' },
] as const;
const CONTAINER: Record<string, string> = { ride: 'view-ride', explore: 'explore-panel', board: 'board-panel', bondgraph: 'bondgraph-panel' };

const viewParam = (page: Page) => new URL(page.url()).searchParams.get('view') ?? 'ride';
const minutes = async (page: Page) => Number.parseFloat(await page.getByTestId('readout-time').innerText());

async function expectShown(page: Page, view: string): Promise<void> {
  for (const v of VIEWS) {
    const visible = await page.getByTestId(CONTAINER[v.name]).isVisible();
    expect(visible, `${v.name} shown while ${view} is the view`).toBe(v.name === view);
  }
  await expect.poll(() => page.getByTestId(VIEWS.find((v) => v.name === view)!.mark).isVisible(), { timeout: 20_000 }).toBe(true);
  expect(await page.getByTestId(`nav-${view}`).getAttribute('aria-current')).toBe('page');
}

/** Inside the viewport as it stands, without scrolling. */
async function onScreen(page: Page, testid: string, height: number) {
  const box = (await page.getByTestId(testid).boundingBox())!;
  return box.y >= 0 && box.y + box.height <= height && box.x >= 0;
}

describe.runIf(browserTestsEnabled)('the app shell in Chromium, offline', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  async function open(width: number, height: number, path = '') {
    const context = await harness.browser.newContext({ viewport: { width, height } });
    const opened = await harness.openPage({ context, path });
    return { ...opened, context };
  }

  for (const vp of VIEWPORTS) {
    it(`reaches each view by its tab and by its address, at ${vp.name}`, async () => {
      const { page, errors, context } = await open(vp.width, vp.height, '/?x=1');
      await expectShown(page, 'ride');
      for (const v of [...VIEWS.slice(1), VIEWS[0]]) {
        await page.getByTestId(`nav-${v.name}`).click();
        expect(viewParam(page)).toBe(v.name);
        // The page's other parameters stay (?tiles=, a sweep link's).
        expect(new URL(page.url()).searchParams.get('x')).toBe('1');
        await expectShown(page, v.name);
        // No view is wider than the screen (a fieldset is min-content wide by default: a long option pushed the Explore form to 551 px on a phone).
        expect(await page.evaluate(() => document.documentElement.scrollWidth), `${v.name} is no wider than the viewport`).toBeLessThanOrEqual(vp.width);
      }
      // Back: the view before (bond graph), and Forward again.
      await page.goBack();
      await expectShown(page, 'bondgraph');
      await page.goForward();
      await expectShown(page, 'ride');
      for (const v of VIEWS) {
        const { page: direct } = await harness.openPage({ context, path: v.name === 'ride' ? '/' : `/?view=${v.name}` });
        await expectShown(direct, v.name);
        await direct.close();
      }
      // An unknown view is the Ride view, not an empty page.
      const { page: unknown } = await harness.openPage({ context, path: '/?view=nonsense' });
      await expectShown(unknown, 'ride');
      expect(errors).toEqual([]);
      await context.close();
    }, 180_000);

    it(`keeps the ride running and its state across views, at ${vp.name}`, async () => {
      const { page, errors, context } = await open(vp.width, vp.height);
      await page.getByTestId('run').click();
      await expect.poll(() => minutes(page), { timeout: 30_000 }).toBeGreaterThan(0);
      await page.getByTestId('nav-board').click();
      const atSwitch = await minutes(page);
      // The ride goes on while the board is shown (the bar's readouts are the ride's).
      await expect.poll(() => minutes(page), { timeout: 30_000 }).toBeGreaterThan(atSwitch + 0.2);
      await page.getByTestId('nav-bondgraph').click();
      await page.getByTestId('pause').click();
      const paused = await minutes(page);
      await page.getByTestId('nav-ride').click();
      // Not reset: the time stands where it was paused, and the chart holds the ride so far.
      expect(await minutes(page)).toBe(paused);
      expect(await page.locator('#status').innerText()).toMatch(/^Paused at/);
      const points = await page.evaluate(() => {
        const data = (document.querySelector('[data-testid=plot-live]') as unknown as { data?: { x: unknown[] }[] }).data ?? [];
        return data[0]?.x.length ?? 0;
      });
      expect(points).toBeGreaterThan(5);
      expect(errors).toEqual([]);
      await context.close();
    }, 120_000);
  }

  it('puts Play, the readouts and the map on a phone’s first screen, and Play and Pause work from there', async () => {
    const { page, errors, context } = await open(390, 844);
    for (const id of ['run', 'pause', 'readout-speed', 'readout-time', 'map']) expect(await onScreen(page, id, 844), id).toBe(true);
    expect(await page.evaluate(() => scrollY)).toBe(0);
    // A click where the button is, as a finger would: no scrolling into view first.
    const play = (await page.getByTestId('run').boundingBox())!;
    await page.mouse.click(play.x + play.width / 2, play.y + play.height / 2);
    await expect.poll(() => minutes(page), { timeout: 30_000 }).toBeGreaterThan(0);
    expect(await page.evaluate(() => scrollY)).toBe(0);
    // Scrolled down to the settings, the bar is still at the top, and Pause works from it.
    await page.evaluate(() => scrollTo(0, 1500));
    expect(await page.evaluate(() => scrollY)).toBeGreaterThan(1000);
    expect(await onScreen(page, 'pause', 844)).toBe(true);
    const pause = (await page.getByTestId('pause').boundingBox())!;
    await page.mouse.click(pause.x + pause.width / 2, pause.y + pause.height / 2);
    await expect.poll(() => page.locator('#status').innerText(), { timeout: 10_000 }).toMatch(/^Paused at/);
    // The bar is the same on every view: Play from the bond graph.
    await page.getByTestId('nav-bondgraph').click();
    expect(await onScreen(page, 'run', 844)).toBe(true);
    const before = await minutes(page);
    await page.getByTestId('run').click();
    await expect.poll(() => minutes(page), { timeout: 30_000 }).toBeGreaterThan(before);
    expect(errors).toEqual([]);
    await context.close();
  }, 120_000);

  it('a chart drawn while its view was hidden fits a phone the moment the view is shown', async () => {
    const { page, errors, context } = await open(390, 844);
    // The Board's step-response chart is drawn once the ride is ready, on the hidden Board view: no box
    // to measure, so Plotly's default 700 px (the Board view was 717 px wide until Plotly's own resize, 100 ms on).
    await page.locator('[data-testid=pid-plot] svg.main-svg').first().waitFor({ state: 'attached', timeout: 30_000 });
    expect(Number(await page.locator('[data-testid=pid-plot] svg.main-svg').first().getAttribute('width'))).toBeGreaterThan(390);
    for (const v of [...VIEWS.slice(1), VIEWS[0]]) {
      // Clicked and measured in one task: what the first frame after the click paints.
      const shown = await page.evaluate((name) => {
        (document.querySelector(`[data-testid=nav-${name}]`) as HTMLElement).click();
        const charts = [...document.querySelectorAll<HTMLElement>('.js-plotly-plot')]
          .filter((el) => el.clientWidth > 0 && el.querySelector('svg.main-svg'))
          .map((el) => ({ chart: el.dataset.testid ?? el.className, box_px: el.clientWidth, drawn_px: Number(el.querySelector('svg.main-svg')!.getAttribute('width')) }));
        return { pageWidth_px: document.documentElement.scrollWidth, charts };
      }, v.name);
      expect(viewParam(page)).toBe(v.name);
      expect(shown.pageWidth_px, `${v.name} view: ${JSON.stringify(shown.charts)}`).toBeLessThanOrEqual(390);
      for (const c of shown.charts) expect(Math.abs(c.drawn_px - c.box_px), `${v.name} view, ${c.chart}: drawn ${c.drawn_px} px in a ${c.box_px} px box`).toBeLessThan(1);
      if (v.name === 'board') expect(shown.charts.map((c) => c.chart)).toContain('pid-plot');
    }
    expect(errors).toEqual([]);
    await context.close();
  }, 120_000);

  for (const vp of VIEWPORTS) {
    it(`fits the bond graph to the width and zooms and pans it, at ${vp.name}`, async () => {
      const { page, errors, context } = await open(vp.width, vp.height, '/?view=bondgraph');
      const svg = page.getByTestId('bg-svg');
      await page.locator('[data-testid=bg-svg][data-complete]').waitFor({ timeout: 30_000 });
      const viewBox = async () => (await svg.getAttribute('viewBox'))!.split(' ').map(Number);
      const zoom = async () => Number(await svg.getAttribute('data-zoom'));
      const full = await viewBox();
      const box = (await svg.boundingBox())!;
      const diagram = (await page.locator('.bg-diagram', { has: svg }).boundingBox())!;
      // The whole graph, no wider than its box on the page, and its box within the page's width.
      expect(await zoom()).toBe(1);
      expect(box.width).toBeLessThanOrEqual(diagram.width);
      expect(box.x + box.width).toBeLessThanOrEqual(vp.width);
      expect(box.height / box.width).toBeCloseTo(full[3] / full[2], 2);
      await page.getByTestId('bg-zoom-in').click();
      expect(await zoom()).toBeCloseTo(1.5, 3);
      const zoomed = await viewBox();
      expect(zoomed[2]).toBeCloseTo(full[2] / 1.5, 0);
      // Pan by button: a fifth of what is on screen.
      await page.getByTestId('bg-pan-right').click();
      expect((await viewBox())[0] - zoomed[0]).toBeCloseTo(zoomed[2] * 0.2, 0);
      await page.getByTestId('bg-zoom-fit').click();
      expect(await viewBox()).toEqual(full);
      // The wheel zooms about the pointer.
      const b = (await svg.boundingBox())!;
      await page.mouse.move(b.x + b.width * 0.25, b.y + b.height * 0.5);
      await page.mouse.wheel(0, -300);
      await expect.poll(zoom).toBeGreaterThan(1.5);
      // A drag pans: the graph follows the pointer (the view moves the other way).
      const beforeDrag = await viewBox();
      await page.mouse.move(b.x + b.width * 0.5, b.y + b.height * 0.5);
      await page.mouse.down();
      await page.mouse.move(b.x + b.width * 0.4, b.y + b.height * 0.5, { steps: 5 });
      await page.mouse.up();
      expect((await viewBox())[0]).toBeGreaterThan(beforeDrag[0]);
      // The keyboard: 0 in the drawing fits it again.
      await svg.locator('[data-element]').first().focus();
      await page.keyboard.press('0');
      expect(await zoom()).toBe(1);
      expect(errors).toEqual([]);
      await context.close();
    }, 120_000);
  }

  describe('on the dev server: it imports /src/ modules into the page', () => {
    const dev = useBrowserHarness({ dev: true });

    it('leaves nothing subscribed after a mounted app is disposed', async () => {
      const context = await dev.browser.newContext({ viewport: { width: 1400, height: 900 } });
      const { page, errors } = await dev.openPage({ context });
      await page.evaluate(() => {
        // Every window and document listener, interval and IntersectionObserver started from here on.
        const live = new Set<string>();
        const ids = new WeakMap<object, number>();
        let next = 0;
        const key = (target: EventTarget, type: string, fn: unknown, options?: boolean | AddEventListenerOptions) => {
          if (!ids.has(fn as object)) ids.set(fn as object, next++);
          const capture = typeof options === 'boolean' ? options : !!options?.capture;
          return `${target === window ? 'window' : 'document'} ${type} ${ids.get(fn as object)} ${capture}`;
        };
        const add = EventTarget.prototype.addEventListener;
        const remove = EventTarget.prototype.removeEventListener;
        EventTarget.prototype.addEventListener = function (this: EventTarget, type: string, fn: EventListenerOrEventListenerObject | null, options?: boolean | AddEventListenerOptions) {
          const once = typeof options === 'object' && (options.once || options.signal);
          if ((this === window || this === document) && fn && !once) live.add(key(this, type, fn, options));
          return add.call(this, type, fn, options);
        };
        EventTarget.prototype.removeEventListener = function (this: EventTarget, type: string, fn: EventListenerOrEventListenerObject | null, options?: boolean | EventListenerOptions) {
          if ((this === window || this === document) && fn) live.delete(key(this, type, fn, options));
          return remove.call(this, type, fn, options);
        };
        const intervals = new Set<number>();
        const setI = window.setInterval.bind(window);
        const clearI = window.clearInterval.bind(window);
        window.setInterval = ((fn: TimerHandler, ms?: number, ...rest: unknown[]) => {
          const id = setI(fn, ms, ...rest);
          intervals.add(id);
          return id;
        }) as typeof setInterval;
        window.clearInterval = ((id?: number) => {
          if (id !== undefined) intervals.delete(id);
          clearI(id);
        }) as typeof clearInterval;
        let observing = 0;
        const observe = IntersectionObserver.prototype.observe;
        const disconnect = IntersectionObserver.prototype.disconnect;
        const watched = new WeakSet<IntersectionObserver>();
        IntersectionObserver.prototype.observe = function (this: IntersectionObserver, el: Element) {
          if (!watched.has(this)) observing++;
          watched.add(this);
          return observe.call(this, el);
        };
        IntersectionObserver.prototype.disconnect = function (this: IntersectionObserver) {
          if (watched.has(this)) observing--;
          watched.delete(this);
          return disconnect.call(this);
        };
        // Every Worker started from here on, until it is terminated.
        const workers = new Set<Worker>();
        const BaseWorker = window.Worker;
        window.Worker = class extends BaseWorker {
          constructor(url: string | URL, options?: WorkerOptions) {
            super(url, options);
            workers.add(this);
          }
          override terminate() {
            workers.delete(this);
            super.terminate();
          }
        };
        (window as unknown as { __probe: object }).__probe = { live, intervals, observing: () => observing, workers };
      });
      // A string, so the test runner does not rewrite the page's dynamic import.
      await page.evaluate("import('/src/ui/shell/app.ts').then((m) => { window.__shell = m; })");
      const result = await page.evaluate(async () => {
        type Probe = { live: Set<string>; intervals: Set<number>; observing: () => number; workers: Set<Worker> };
        const { live, intervals, observing: observers, workers } = (window as unknown as { __probe: Probe }).__probe;
        const { mountApp } = (window as unknown as { __shell: typeof import('../../src/ui/shell/app.ts') }).__shell;
        const root = document.createElement('div');
        document.body.append(root);
        const app = mountApp(root);
        const until = async (ok: () => boolean) => {
          for (let k = 0; k < 600 && !ok(); k++) await new Promise((r) => setTimeout(r, 100));
          return ok();
        };
        const ready = await until(() => app.bus.lastLine.text.startsWith('Ready') && !!root.querySelector('[data-testid=bg-svg][data-complete]'));
        const mounted = {
          bus: app.bus.listenerCount(), listeners: live.size, intervals: intervals.size, observers: observers(), workers: workers.size,
          // The app's own route work shows its progress in its own bar (not in the first app's).
          routeProgress: root.querySelectorAll('[data-testid=ride-bar] [data-testid=route-progress]').length,
        };
        app.dispose();
        return { ready, mounted, disposed: { bus: app.bus.listenerCount(), listeners: [...live], intervals: intervals.size, observers: observers(), workers: workers.size, children: root.childElementCount } };
      });
      expect(result.ready).toBe(true);
      // Mounted, the views observe the bus and the page (else the counts below would prove nothing).
      expect(result.mounted.bus).toBeGreaterThanOrEqual(8);
      expect(result.mounted.listeners).toBeGreaterThan(0);
      expect(result.mounted.observers).toBeGreaterThan(0);
      // Its own ride worker and route worker at least (the route one was the page's, shared, before).
      expect(result.mounted.workers).toBeGreaterThanOrEqual(2);
      expect(result.mounted.routeProgress).toBe(1);
      expect(result.disposed).toEqual({ bus: 0, listeners: [], intervals: 0, observers: 0, workers: 0, children: 0 });
      expect(errors).toEqual([]);
      await context.close();
    }, 120_000);
  });
});
