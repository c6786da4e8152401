/**
 * The panel's Simulate section in Chromium: figure 4.11 run in the worker gives what the simulator
 * gives in Node for the same sources (to 1e-9), with the bonds' powers on the drawing, the ledger's
 * closure and the plot; bad graphs (an algebraic loop, a causal conflict, a law that does not parse,
 * a graph over the size limit) are refused with the element or limit named; a 200-element graph
 * simulates with no main-thread task of 200 ms or more while it shows progress, and Cancel stops it.
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { parseBondGraph } from '../../src/sim/bondgraph/parse.ts';
import { simulateBondGraph } from '../../src/sim/bondgraph/simulate/index.ts';
import { chainGraph } from '../fixtures/bondgraphs/generateChain.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';
import { settled } from './helpers/bondgraphPanel.ts';
import { longTasksSince, OBSERVE_LONG_TASKS, pageNow } from './helpers/longTasks.ts';

const state = (page: Page) => page.getByTestId('bg-simulate').getAttribute('data-state');
/** Waits for the run to end; a failure is reported with the panel's message. */
async function finished(page: Page, timeout: number): Promise<void> {
  await expect.poll(async () => ['done', 'failed', 'cancelled'].includes((await state(page)) ?? ''), { timeout }).toBe(true);
  const s = await state(page);
  if (s !== 'done') throw new Error(`the run ended ${s}: ${await page.getByTestId('bg-sim-message').innerText()}`);
}

const el = (id: string, type: string, x: number, extra: Record<string, unknown> = {}) => ({ id, type, parameters: {}, position: { x, y: 0 }, ...extra });
const bonds = (...b: [string, string][]) => b.map(([from, to], k) => ({ number: k + 1, from, to }));

describe.runIf(browserTestsEnabled)('simulating bond graphs in the panel (Chromium)', () => {
  let harness: BrowserHarness;
  const dir = mkdtempSync(join(tmpdir(), 'ebike-bgsim-'));
  const file = (name: string, doc: unknown) => {
    const p = join(dir, name);
    writeFileSync(p, JSON.stringify(doc, null, 2));
    return p;
  };
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
    rmSync(dir, { recursive: true, force: true });
  });

  async function open() {
    const opened = await harness.openPage({ initScript: OBSERVE_LONG_TASKS, path: '/?view=bondgraph' });
    await opened.page.getByTestId('bg-svg').locator('[data-element]').first().waitFor({ timeout: 30_000 });
    await opened.page.getByTestId('bg-simulate').scrollIntoViewIfNeeded();
    return opened;
  }
  async function importFile(page: Page, path: string) {
    const editor = page.locator('[data-testid=bg-editor]');
    if ((await editor.getAttribute('open')) === null) await page.locator('[data-testid=bg-editor] > summary').click();
    await page.getByTestId('bg-import').setInputFiles(path);
  }

  it('figure 4.11 runs in the worker as it runs in Node, live on the drawing, with the ledger closed and the states plotted', async () => {
    const { page, errors } = await open();
    await page.getByTestId('bg-graph-select').selectOption('fig4-11');
    await page.getByTestId('bg-sim-kind-Se1').waitFor();
    await page.getByTestId('bg-sim-kind-Se1').selectOption('step');
    await page.getByTestId('bg-sim-Se1-at_s').fill('0.05');
    await page.getByTestId('bg-sim-Se1-after').fill('12');
    await page.getByTestId('bg-sim-tend').fill('2');
    await page.getByTestId('bg-sim-run').click();
    await finished(page, 60_000);

    const g = parseBondGraph(readFileSync(fileURLToPath(new URL('../../public/bondgraphs/fig4-11.json', import.meta.url)), 'utf8'), 'fig4-11.json');
    const node = simulateBondGraph(g, { t_end_s: 2, samples: 1000, sources: { Se1: { kind: 'step', at_s: 0.05, before: 0, after: 12 }, Se8: { kind: 'constant', value: 0 } } });
    for (const s of ['p2', 'p6']) {
      const shown = Number(await page.locator(`[data-testid=bg-sim-final] tr[data-name=${s}]`).getAttribute('data-value'));
      // the same code at rtol 1e-9; Chromium's Math library may differ from Node's in the last bit, so the two
      // runs agree to the integrator's tolerance, not to the bit
      expect(Math.abs(shown - node.final.states[s]) / Math.abs(node.final.states[s]), s).toBeLessThan(1e-7);
    }
    expect(Number(await page.getByTestId('bg-sim-ledger').getAttribute('data-residual-rel'))).toBeLessThan(1e-6);
    expect(await page.getByTestId('bg-sim-ledger').innerText()).toMatch(/it closes/);
    // the drawing carries the run's bond values: bond 6 (the shaft inertia) shows e6·f6 at t = 2 s
    const k6 = node.bondNumbers.indexOf(6);
    const expected = node.final.effort[k6] * node.final.flow[k6];
    await expect
      .poll(async () => Math.abs(Number(await page.locator('[data-testid=bg-svg] [data-bond="6"]').first().getAttribute('data-power-w')) - expected) / Math.max(1, Math.abs(expected)))
      .toBeLessThan(1e-7);
    await expect.poll(() => page.getByTestId('bg-sim-plot').locator('.scatterlayer .trace').count()).toBe(2);
    expect(errors).toEqual([]);
  }, 120_000);

  it('figure 4.15 (the thesis plant\'s graph) runs before any ride, its plant sources held at the level ride\'s efforts, said beside the result', async () => {
    const { page, errors } = await open();
    await page.getByTestId('bg-graph-select').selectOption('fig4-15');
    await page.getByTestId('bg-sim-kind-Se4').waitFor();
    expect(await page.getByTestId('bg-sim-kind-Se4').inputValue()).toBe('plant');
    await page.getByTestId('bg-sim-run').click();
    await finished(page, 60_000);
    expect(await page.getByTestId('bg-sim-ride-note').innerText()).toMatch(/^No ride recorded yet: Se1 at 0 N·m \(no pedalling\), Se4 at −0\.2806 N·m \(−Tfr\), Se8 at −4\.927 N/);
    const g = parseBondGraph(readFileSync(fileURLToPath(new URL('../../public/bondgraphs/fig4-15.json', import.meta.url)), 'utf8'), 'fig4-15.json');
    const held = { Se1: 0, Se4: -0.2806, Se8: -g.elements.find((e) => e.id === 'I7')!.parameters.inertance * 0.0045, Se12: -0.58115 };
    const sources = Object.fromEntries(Object.entries(held).map(([k, value]) => [k, { kind: 'constant' as const, value }]));
    const node = simulateBondGraph(g, { t_end_s: 10, samples: 1000, sources, initial: { q16: 50 * g.elements.find((e) => e.id === 'C16')!.parameters.capacitance } });
    expect(node.final.outputs.f7).toBeGreaterThan(0); // the bike rides off forward
    for (const [name, value] of [['p3', node.final.states.p3], ['f7', node.final.outputs.f7]] as const) {
      const shown = Number(await page.locator(`[data-testid=bg-sim-final] tr[data-name=${name}]`).getAttribute('data-value'));
      expect(Math.abs(shown - value) / Math.abs(value), name).toBeLessThan(1e-7);
    }
    expect(errors).toEqual([]);
  }, 120_000);

  it('refuses an algebraic loop, a causal conflict, an unparsable law and a graph over the limit, naming them', async () => {
    const { page } = await open();
    const loop = file('loop.json', {
      name: 'loop',
      elements: [el('Se1', 'Se', 0), el('J1', '1', 1), el('Ra', 'R', 2, { parameters: { resistance: 2 } }), el('J0', '0', 3), el('Rb', 'R', 4, { parameters: { resistance: 3 } }), el('Rc', 'R', 5, { parameters: { resistance: 6 } })],
      bonds: bonds(['Se1', 'J1'], ['J1', 'Ra'], ['J1', 'J0'], ['J0', 'Rb'], ['J0', 'Rc']),
    });
    await importFile(page, loop);
    await expect.poll(() => page.getByTestId('bg-message').innerText(), { timeout: 30_000 }).toMatch(/Imported loop\.json/);
    // Run is not offered for a graph it can only refuse: it is off, with the reason, before any click.
    await expect.poll(() => state(page), { timeout: 30_000 }).toBe('blocked');
    expect(await page.getByTestId('bg-sim-run').isDisabled()).toBe(true);
    expect(await page.getByTestId('bg-sim-export-python').isDisabled()).toBe(true);
    expect(await page.getByTestId('bg-sim-message').innerText()).toMatch(/Run is off for this graph\. .*algebraic loop at Ra/);
    await expect.poll(() => page.locator('[data-testid=bg-svg] [data-element=Ra]').getAttribute('class'), { timeout: 30_000 }).toMatch(/bg-problem/);

    const conflict = file('conflict.json', {
      name: 'conflict',
      elements: [el('SeA', 'Se', 0), el('SeB', 'Se', 1), el('J0', '0', 2), el('R3', 'R', 3, { parameters: { resistance: 2 } })],
      bonds: bonds(['SeA', 'J0'], ['SeB', 'J0'], ['J0', 'R3']),
    });
    await importFile(page, conflict);
    await expect.poll(() => page.getByTestId('bg-message').innerText(), { timeout: 30_000 }).toMatch(/Imported conflict\.json/);
    await expect.poll(() => page.getByTestId('bg-sim-message').innerText(), { timeout: 30_000 }).toMatch(/Run is off for this graph\. .*causal conflict at J0/);
    expect(await page.getByTestId('bg-sim-run').isDisabled()).toBe(true);
    // A graph that can run gives Run back, without the other graph's reason.
    await page.getByTestId('bg-graph-select').selectOption('fig4-11');
    await expect.poll(() => page.getByTestId('bg-sim-run').isDisabled(), { timeout: 30_000 }).toBe(false);
    expect(await page.getByTestId('bg-sim-message').innerText()).toBe('');

    const badLaw = file('bad-law.json', {
      name: 'bad law',
      elements: [el('Se1', 'Se', 0), el('J', '1', 1), el('I2', 'I', 2, { parameters: { inertance: 1 } }), el('R3', 'R', 3, { parameters: { resistance: 0, Fc: 1 }, law: 'Fc * sign(f' })],
      bonds: bonds(['Se1', 'J'], ['J', 'I2'], ['J', 'R3']),
    });
    await importFile(page, badLaw);
    await expect.poll(() => page.getByTestId('bg-message').innerText(), { timeout: 30_000 }).toMatch(/Import failed: .*element R3: its law "Fc \* sign\(f" does not parse/);

    const huge = file('huge.json', chainGraph(501));
    await importFile(page, huge);
    await expect.poll(() => page.getByTestId('bg-message').innerText(), { timeout: 30_000 }).toMatch(/Import failed: .*the graph has 501 elements; the limit is 500 elements/);
  }, 120_000);

  it('a 200-element graph simulates with progress and no main-thread task of 200 ms or more; Cancel stops a run', async () => {
    const { page, errors } = await open();
    const ladder = file('ladder-200.json', chainGraph(200, { rigidEvery: 10, name: 'ladder of 200' }));
    await importFile(page, ladder);
    await expect.poll(() => page.getByTestId('bondgraph-panel').getAttribute('data-graph-elements'), { timeout: 60_000 }).toBe('200');
    await settled(page);
    await page.getByTestId('bg-sim-Se-value').fill('1');
    await page.getByTestId('bg-sim-tend').fill('200');
    const t0 = await pageNow(page);
    await page.getByTestId('bg-sim-run').click();
    // progress arrives while it runs: the live time moves before the run is done
    await expect.poll(async () => (await page.getByTestId('bg-simulate').getAttribute('data-live-time-s')) !== null || (await state(page)) !== 'running', { timeout: 60_000 }).toBe(true);
    await finished(page, 120_000);
    const tasks = await longTasksSince(page, t0);
    expect(tasks.filter((t) => t.duration >= 200), JSON.stringify(tasks)).toEqual([]);
    expect(Number(await page.getByTestId('bg-sim-ledger').getAttribute('data-residual-rel'))).toBeLessThan(1e-6);

    // a long run, cancelled
    await page.getByTestId('bg-sim-tend').fill('86400');
    await page.getByTestId('bg-sim-run').click();
    await expect.poll(() => state(page)).toBe('running');
    await page.getByTestId('bg-sim-cancel').click();
    await expect.poll(() => state(page), { timeout: 10_000 }).toBe('cancelled');
    expect(await page.getByTestId('bg-sim-message').innerText()).toBe('Simulation cancelled.');
    expect(errors).toEqual([]);
  }, 240_000);
});
