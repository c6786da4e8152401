/**
 * Bond graphs at and over the size limits in real Chromium: importing a generated graph at the
 * element limit, importing one over it, and reloading with the largest graph saved, while a
 * PerformanceObserver records every 'longtask' of the main thread. No task during that work may
 * take 200 ms or more; the graph over the limit is refused with the limit named and the graph on
 * screen stays; a saved graph over a limit is dropped at start with the limit named. Graphs come
 * from tests/fixtures/bondgraphs/generateChain.ts.
 */
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { BOND_GRAPH_LIMITS } from '../../src/sim/bondgraph/limits.ts';
import { chainGraph } from '../fixtures/bondgraphs/generateChain.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness, showView } from './harness.ts';
import { settled } from './helpers/bondgraphPanel.ts';
import { clearLongTasks, longest, longTasksSince, OBSERVE_LONG_TASKS, pageNow } from './helpers/longTasks.ts';

const L = BOND_GRAPH_LIMITS;
const n = (x: number) => x.toLocaleString('en-US');

const elementsShown = (page: Page) => page.getByTestId('bondgraph-panel').getAttribute('data-graph-elements');
const message = (page: Page) => page.getByTestId('bg-message').innerText();

describe.runIf(browserTestsEnabled)('bond graphs at the limits in Chromium', () => {
  let harness: BrowserHarness;
  const atLimit = JSON.stringify(chainGraph(L.elements, { rigidEvery: 10, name: 'ladder at the limit' }), null, 2);
  const over = JSON.stringify(chainGraph(3000, { name: 'ladder over the limit' }), null, 2);

  const dir = mkdtempSync(join(tmpdir(), 'ebike-bglimits-'));
  const atLimitFile = join(dir, 'ladder-at-limit.json');
  const overFile = join(dir, 'ladder-3000.json');

  beforeAll(async () => {
    writeFileSync(atLimitFile, atLimit);
    writeFileSync(overFile, over);
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
    rmSync(dir, { recursive: true, force: true });
  });

  it(`imports a ${n(L.elements)}-element graph and refuses a 3,000-element one, no main-thread task over 200 ms; a reload with the graph saved is as quick`, async () => {
    const { page, errors } = await harness.openPage({ initScript: OBSERVE_LONG_TASKS });
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-svg').locator('[data-element]').first().waitFor({ timeout: 30_000 });
    await settled(page);
    await page.locator('[data-testid=bg-editor] > summary').click();

    const t0 = await pageNow(page);
    // Files by path: a buffer would be decoded by script in the page, a long task of the test's own.
    await page.getByTestId('bg-import').setInputFiles(atLimitFile);
    await expect.poll(() => elementsShown(page), { timeout: 30_000 }).toBe(String(L.elements));
    await settled(page);
    const importTasks = await longTasksSince(page, t0);
    expect(await message(page)).toBe('Imported ladder-at-limit.json.');
    expect(await page.locator('[data-testid=bg-svg] [data-element]').count()).toBe(L.elements);
    const doc = JSON.parse(atLimit) as ReturnType<typeof chainGraph>;
    expect(await page.locator('[data-testid=bg-svg] g[data-bond]').count()).toBe(doc.bonds.length);
    // Every bond has its causal stroke assigned (drawn step by step: the walkthrough opens at step 1;
    // the drawn strokes and the dependent inertias are checked at its end, after the timed windows).
    expect(await page.locator('[data-testid=bg-svg] g[data-bond][data-stroke-at]').count()).toBe(doc.bonds.length);
    const states = doc.elements.filter((e) => e.type === 'I' || e.type === 'C').length - doc.elements.filter((e) => e.id.startsWith('Ib_')).length;
    // The first 100 rows, then "Show more" adds the next.
    expect(await page.getByTestId('bg-state-rows').locator('math').count()).toBe(Math.min(states, 100));
    if (states > 100) {
      // A DOM click, not a pointer one at coordinates: rows still being added below would move the
      // button, and a pointer click could land on the editor's summary instead.
      await page.getByTestId('bg-rows-more').first().dispatchEvent('click');
      await expect.poll(() => page.getByTestId('bg-state-rows').locator('math').count()).toBe(Math.min(states, 200));
    }
    expect(await page.getByTestId('bg-state-sizes').innerText()).toContain(`A ${states}×${states}`);
    // The editor's tables show 50 rows a page.
    const rows = page.locator('[data-testid=bg-element-table] tr[data-element-row]');
    const editorOpen = await page.getByTestId('bg-editor').evaluate((d) => (d as HTMLDetailsElement).open);
    expect(editorOpen, `editor open; tables: ${await page.getByTestId('bg-element-table').count()}`).toBe(true);
    await expect.poll(() => rows.count()).toBe(50);
    expect(await page.getByTestId('bg-page-elements').innerText()).toBe(`elements 1–50 of ${L.elements}`);
    await page.getByTestId('bg-page-elements-next').dispatchEvent('click');
    await expect.poll(() => rows.first().getAttribute('data-element-row')).toBe(doc.elements[50].id);
    await settled(page);
    const editorTasks = await longTasksSince(page, t0);

    const t1 = await pageNow(page);
    await page.getByTestId('bg-import').setInputFiles(overFile);
    await expect.poll(() => message(page), { timeout: 30_000 }).toContain('Import failed');
    expect(await message(page)).toBe(`Import failed: ladder-3000.json: the graph has 3,000 elements; the limit is ${n(L.elements)} elements. The graph shown is unchanged.`);
    expect(await elementsShown(page)).toBe(String(L.elements));
    await settled(page);
    const refusalTasks = await longTasksSince(page, t1);

    // The reload: the edited graph at the limit comes back from localStorage through the worker.
    await clearLongTasks(page);
    await page.reload();
    await expect.poll(() => elementsShown(page), { timeout: 60_000 }).toBe(String(L.elements));
    await settled(page);
    expect(await page.getByTestId('bg-graph-select').inputValue()).toBe('edited');
    // From the panel's restore on (the page's own start-up before it is not the graph's work).
    const restoreAt = await page.evaluate(() => performance.getEntriesByName('bondgraph-restore')[0]?.startTime ?? 0);
    expect(restoreAt).toBeGreaterThan(0);
    const reloadTasks = await longTasksSince(page, restoreAt);

    console.log(
      `longest main-thread task: import ${longest(importTasks).toFixed(0)} ms, editor ${longest(editorTasks).toFixed(0)} ms, refusal ${longest(refusalTasks).toFixed(0)} ms, reload ${longest(reloadTasks).toFixed(0)} ms`,
    );
    expect(longest(importTasks)).toBeLessThan(200);
    expect(longest(editorTasks)).toBeLessThan(200);
    expect(longest(refusalTasks)).toBeLessThan(200);
    expect(longest(reloadTasks)).toBeLessThan(200);
    await page.getByTestId('bg-walk-end').click();
    expect(await page.locator('[data-testid=bg-svg] .bg-causal-stroke').count()).toBe(doc.bonds.length);
    expect(await page.locator('[data-testid=bg-svg] [data-derivative=true]').count()).toBe(doc.elements.filter((e) => e.id.startsWith('Ib_')).length);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('an analysis over 200 ms shows its progress and Cancel; Cancel keeps the graph shown, and the next import works', async () => {
    const { page, errors } = await harness.openPage();
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-svg').locator('[data-element]').first().waitFor({ timeout: 30_000 });
    const before = await elementsShown(page);
    // The worker's script is held back, so the analysis cannot finish within 200 ms: the module on
    // the dev server (bondGraphWorker.ts), the hashed chunk in a build (assets/bondGraphWorker-<hash>.js).
    let release!: () => void;
    const held = new Promise<void>((r) => (release = r));
    const WORKER_SCRIPT = /\/bondGraphWorker(-[\w-]+)?\.(ts|js)(\?|$)/;
    let heldRequests = 0;
    await page.route(WORKER_SCRIPT, async (route) => {
      heldRequests++;
      await held;
      await route.continue();
    });
    await page.locator('[data-testid=bg-editor] > summary').click();
    await page.getByTestId('bg-import').setInputFiles(atLimitFile);
    const bar = page.getByTestId('bg-progress');
    await bar.waitFor({ state: 'visible', timeout: 10_000 });
    // The premise: the analysis waits on the held script, not on its own size.
    expect(heldRequests).toBeGreaterThan(0);
    expect(await page.getByTestId('bg-progress-text').innerText()).toMatch(/^Analysing ladder-at-limit\.json: /);
    await page.getByTestId('bg-cancel').click();
    await expect.poll(() => message(page)).toMatch(/^Import cancelled: ladder-at-limit\.json: cancelled during [a-z ]+\. The graph shown is unchanged\.$/);
    expect(await bar.isVisible()).toBe(false);
    expect(await elementsShown(page)).toBe(before);
    release();
    await page.unroute(WORKER_SCRIPT);
    await page.getByTestId('bg-import').setInputFiles(atLimitFile);
    await expect.poll(() => elementsShown(page), { timeout: 30_000 }).toBe(String(L.elements));
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a saved graph over a limit is dropped at start, with the limit named; the panel starts on figure 4.15', async () => {
    const saved = JSON.stringify({ selected: 'edited', edited: { basedOn: 'fig4-15', doc: chainGraph(3000) } });
    const { page, errors } = await harness.openPage({
      waitForReady: false,
      initScript: `${OBSERVE_LONG_TASKS}; if (!sessionStorage.getItem('seeded')) { sessionStorage.setItem('seeded', '1'); localStorage.setItem('ebike-bondgraph/1', ${JSON.stringify(saved)}); }`,
    });
    await expect.poll(() => message(page), { timeout: 60_000 }).toContain('dropped');
    expect(await message(page)).toBe(
      `The saved edited graph: the graph has 3,000 elements; the limit is ${n(L.elements)} elements; it was dropped. The panel shows the default graph instead.`,
    );
    await showView(page, 'bondgraph');
    expect(await page.getByTestId('bg-graph-select').inputValue()).not.toBe('edited');
    expect(await page.locator('[data-testid=bg-graph-select] option[value=edited]').count()).toBe(0);
    // The bad state is gone from storage: the next start is clean.
    expect(await page.evaluate(() => JSON.parse(localStorage.getItem('ebike-bondgraph/1') ?? '{}').edited)).toBeUndefined();
    expect(errors).toEqual([]);
    await page.close();
  });
});
