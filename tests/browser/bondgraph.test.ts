/**
 * The bond-graph panel in real Chromium, offline: the causality walkthrough against the CLI's
 * derive output, live bond power against the dashboard's own voltage and current readouts (the
 * plant's outputs), the inspector against the graph file, MathML matrices against the CLI to 6
 * significant figures, the editor and import against the CLI's error messages, and graph text
 * rendered as text. Skipped where Chromium is missing, except under CI.
 */
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { buildRoadGraph, roadSettings } from '../../src/sim/bondgraph/roadGraph.ts';
import { MODELS } from '../../src/sim/models.ts';
import { loadEbikeNode } from '../../src/sim/node/loadWasm.ts';
import type { Settings } from '../../src/sim/plant.ts';
import { browserTestsEnabled, root, startBrowserHarness, type BrowserHarness, showView } from './harness.ts';

/** Why the committed wasm cannot run the road model yet, or undefined when it can. */
function roadNotBuilt(): string | undefined {
  try {
    const p = MODELS.road.create(loadEbikeNode(), {});
    p.advanceFixed(0.01, 1);
    p.destroy();
    return undefined;
  } catch (e) {
    return (e as Error).message;
  }
}
const roadMissing = roadNotBuilt();

interface CliDerive {
  log: { step: string; bond: number; element: string; explanation: string }[];
  causalStrokes: { bond: number; strokeAt: string }[];
  derivativeCausality: string[];
  states: string[];
  A: number[][];
  B: number[][];
}

function cli(file: string): Promise<{ code: number; out: string; err: string }> {
  return new Promise((resolve) => {
    execFile('npx', ['tsx', 'src/cli/bondgraph.ts', 'derive', file, '--json'], { cwd: root, encoding: 'utf8' }, (error, out, err) =>
      resolve({ code: error ? Number(error.code) : 0, out, err }),
    );
  });
}

/** The CLI's error without its "FILE: " prefix, which names a different file than the page does. */
const problemOf = (err: string, file: string) => err.trim().slice(file.length + 2);

const FIG415 = join(root, 'public/bondgraphs/fig4-15.json');
const fileGraph = JSON.parse(readFileSync(FIG415, 'utf8')) as { bonds: { number: number; from: string; to: string }[]; elements: { id: string; parameters: Record<string, number> }[] };

const strokes = (page: Page) => page.locator('[data-testid=bg-svg] [data-bond] .bg-causal-stroke');
const bonds = (page: Page) => page.locator('[data-testid=bg-svg] g[data-bond]');
const bond = (page: Page, k: number) => page.locator(`[data-testid=bg-svg] g[data-bond="${k}"]`);
const readout = async (page: Page, id: string) => Number((await page.getByTestId(id).innerText()).split(' ')[0]);
/** A MathML number's text ("−2.78676×10−7") as a number. */
const mathNumber = (t: string) => Number(t.replace(/\s/g, '').replace(/−/g, '-').replace(/×10(-?\d+)$/, 'e$1'));

describe.runIf(browserTestsEnabled)('the bond-graph panel in Chromium, offline', () => {
  let harness: BrowserHarness;
  let derive: CliDerive;
  const dir = mkdtempSync(join(tmpdir(), 'ebike-bgview-'));

  beforeAll(async () => {
    harness = await startBrowserHarness();
    const r = await cli(FIG415);
    expect(r.code).toBe(0);
    derive = JSON.parse(r.out);
  });
  afterAll(async () => {
    await harness?.close();
    rmSync(dir, { recursive: true, force: true });
  });

  /** These tests are about the thesis plant's graphs: the thesis model, one choice away from the road model. */
  async function open(): Promise<{ page: Page; errors: string[] }> {
    const opened = await harness.openPage({ waitForReady: false });
    await opened.page.getByTestId('model-select').selectOption('thesis', { timeout: 60_000 });
    await opened.page.getByText('Ready').first().waitFor({ timeout: 60_000 });
    await showView(opened.page, 'bondgraph');
    await bonds(opened.page).first().waitFor({ timeout: 20_000 });
    await expect.poll(() => opened.page.getByTestId('bg-graph-select').inputValue()).toBe('fig4-15');
    return opened;
  }

  it('walks through the causality of figure 4.15 to the end: every bond stroked as the CLI assigns it', async () => {
    const { page, errors } = await open();
    expect(await bonds(page).count()).toBe(fileGraph.bonds.length);
    // It opens at step 1 (issue 12), not at the end: the first stroke and why it is there.
    await expect.poll(() => page.getByTestId('bg-walk-position').innerText()).toBe(`step 1 of ${derive.log.filter((e) => e.step !== 'storage-derivative' && e.step !== 'conflict').length}`);
    expect(await strokes(page).count()).toBe(1);
    expect(await bond(page, derive.log[0].bond).locator('.bg-causal-stroke').count()).toBe(1);
    expect(await page.getByTestId('bg-walk-log').innerText()).toContain(derive.log[0].explanation);
    await page.getByTestId('bg-walk-restart').click();
    expect(await strokes(page).count()).toBe(0);
    await page.getByTestId('bg-walk-next').click();
    expect(await strokes(page).count()).toBe(1);
    expect(await bond(page, derive.log[0].bond).locator('.bg-causal-stroke').count()).toBe(1);
    expect(await bond(page, derive.log[0].bond).getAttribute('class')).toContain('bg-current');
    expect(await page.getByTestId('bg-walk-log').innerText()).toContain(derive.log[0].explanation);
    expect(await page.locator('[data-derivative=true]').count()).toBe(0);

    await page.getByTestId('bg-walk-end').click();
    expect(await strokes(page).count()).toBe(fileGraph.bonds.length);
    for (const { bond: k, strokeAt } of derive.causalStrokes) {
      const g = bond(page, k);
      expect(await g.locator('.bg-causal-stroke').count(), `bond ${k}`).toBe(1);
      expect(await g.locator('.bg-causal-stroke').getAttribute('data-at')).toBe(strokeAt);
      // Drawn at the receiving element's end: nearer its glyph than the other end's.
      const near = await page.evaluate(
        ({ k, at }) => {
          const g = document.querySelector(`[data-testid=bg-svg] g[data-bond="${k}"]`)!;
          const c = (el: Element) => {
            const r = el.getBoundingClientRect();
            return { x: r.x + r.width / 2, y: r.y + r.height / 2 };
          };
          const s = c(g.querySelector('.bg-causal-stroke')!);
          const other = g.getAttribute('data-from') === at ? g.getAttribute('data-to')! : g.getAttribute('data-from')!;
          const d = (id: string) => {
            const p = c(document.querySelector(`[data-testid=bg-svg] [data-element="${id}"] rect`)!);
            return Math.hypot(p.x - s.x, p.y - s.y);
          };
          return d(at) < d(other);
        },
        { k, at: strokeAt },
      );
      expect(near, `bond ${k}'s stroke at ${strokeAt}`).toBe(true);
    }
    const last = derive.log[derive.log.length - 1];
    expect(await page.getByTestId('bg-walk-log').innerText()).toContain(last.explanation);
    const marked = await page.locator('[data-testid=bg-svg] [data-derivative=true]').evaluateAll((els) => els.map((e) => e.getAttribute('data-element')));
    expect(marked.sort()).toEqual([...derive.derivativeCausality].sort());
    expect(derive.derivativeCausality.sort()).toEqual(['I11', 'I7']);
    // The plain-words explanation of the derivative storages is the core's.
    const i7 = derive.log.find((s) => s.step === 'storage-derivative' && s.element === 'I7')!;
    await page.getByTestId('bg-walk-back').click();
    expect(await strokes(page).count()).toBe(fileGraph.bonds.length - 1);
    await page.getByTestId('bg-walk-restart').click();
    for (let k = 0; k < fileGraph.bonds.length && !(await page.getByTestId('bg-walk-log').innerText()).includes(i7.explanation); k++) {
      await page.getByTestId('bg-walk-next').click();
    }
    expect(await page.getByTestId('bg-walk-log').innerText()).toContain(i7.explanation);
    expect(await page.locator('[data-testid=bg-svg] [data-element=I7]').getAttribute('data-derivative')).toBe('true');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('typesets the state equations in MathML with the CLI’s A and B to 6 significant figures', async () => {
    const { page, errors } = await open();
    const eq = page.getByTestId('bg-equations');
    expect(await eq.locator('math').count()).toBeGreaterThan(2);
    for (const name of ['A', 'B'] as const) {
      const cells = await eq.locator(`[data-matrix=${name}]`).evaluateAll((els) => els.map((e) => ({ i: Number(e.getAttribute('data-row')), j: Number(e.getAttribute('data-col')), text: e.textContent! })));
      expect(cells.length).toBe(derive[name].length * derive[name][0].length);
      for (const c of cells) expect(mathNumber(c.text), `${name}[${c.i}][${c.j}] = ${c.text}`).toBe(Number(derive[name][c.i][c.j].toPrecision(6)));
    }
    expect(await page.getByTestId('bg-state-rows').locator('math').count()).toBe(derive.states.length);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('clicking an element opens the inspector with its law, its value and unit, and its ledger entry', async () => {
    const { page, errors } = await open();
    await page.locator('[data-testid=bg-svg] [data-element=R15]').click();
    const ins = page.getByTestId('bg-inspector');
    expect(await ins.getAttribute('data-element')).toBe('R15');
    expect((await ins.getByTestId('bg-law-general').textContent())!.replace(/\s/g, '')).toContain('e=R·f');
    const r15 = fileGraph.elements.find((e) => e.id === 'R15')!.parameters.resistance;
    expect((await ins.getByTestId('bg-law-numeric').textContent())!.replace(/\s/g, '')).toContain(`e15=${r15}·f15`);
    expect(await ins.getByTestId('bg-parameter-value').innerText()).toBe(String(r15));
    expect(await ins.getByTestId('bg-parameter-unit').innerText()).toBe('Ω');
    expect(await ins.getByTestId('bg-inspector-ledger').innerText()).toContain('re_loss_j');

    await page.locator('[data-testid=bg-svg] [data-element=I7]').click();
    expect(await ins.getAttribute('data-element')).toBe('I7');
    expect((await ins.getByTestId('bg-law-general').textContent())!.replace(/\s/g, '')).toContain('f=pI');
    expect(await ins.locator('[data-causality]').getAttribute('data-causality')).toBe('derivative');
    expect(await ins.innerText()).toContain(derive.log.find((s) => s.step === 'storage-derivative' && s.element === 'I7')!.explanation);
    expect(await ins.getByTestId('bg-inspector-ledger').innerText()).toContain('kinetic_change_j');

    await page.locator('[data-testid=bg-svg] [data-element=C16]').click();
    expect((await ins.getByTestId('bg-law-general').textContent())!.replace(/\s/g, '')).toContain('e=qC');
    expect(await ins.getByTestId('bg-inspector-ledger').innerText()).toMatch(/battery_out_j[\s\S]*battery_in_j/);
    await page.locator('[data-testid=bg-svg] [data-element=GY_alpha]').click();
    expect(await ins.getByTestId('bg-parameter-unit').innerText()).toBe('N·m/A');
    expect(await ins.getByTestId('bg-inspector-ledger').innerText()).toContain('Conserves power');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('units are honest: the thesis I7 is a weight in N, the gear ratio has no unit, and before any step the live values are "—"', async () => {
    const { page, errors } = await open();
    const ins = page.getByTestId('bg-inspector');
    await page.locator('[data-testid=bg-svg] [data-element=I7]').click();
    const weight_n = fileGraph.elements.find((e) => e.id === 'I7')!.parameters.inertance;
    expect(await ins.getByTestId('bg-parameter-value').innerText()).toBe(String(weight_n));
    expect(await ins.getByTestId('bg-parameter-unit').innerText()).toBe('N');
    // The mass it stands for: the thesis's 40.257 kg bike and 700 N rider.
    expect(await ins.getByTestId('bg-parameter-note').innerText()).toContain(`${(weight_n / 9.81).toFixed(2)} kg`);
    expect((weight_n / 9.81).toFixed(2)).toBe(((40.257 * 9.81 + 700) / 9.81).toFixed(2));
    await page.locator('[data-testid=bg-svg] [data-element=MTF_g]').click();
    expect(await ins.getByTestId('bg-parameter-value').innerText()).toBe('1.4');
    expect(await ins.getByTestId('bg-parameter-unit').innerText()).toBe('');
    expect(await ins.getByTestId('bg-parameter-dimensionless').innerText()).toContain('dimensionless');
    expect(await ins.getByTestId('bg-inspector-parameter').innerText()).not.toMatch(/1\.4\s+1\b/);

    // Before anything is pressed the plant's outputs are its algebra at rest (V/Re through R:Re):
    // the overlay shows "—", as the readouts do, and no power.
    await page.getByTestId('bg-svg').scrollIntoViewIfNeeded();
    expect(await page.getByTestId('readout-current').innerText()).toBe('—');
    await expect.poll(() => bond(page, 15).locator('.bg-bond-value').textContent()).toBe('—');
    expect(await bond(page, 15).getAttribute('data-power-w')).toBeNull();
    expect(await page.locator('[data-testid=bg-svg] [data-power-w]').count()).toBe(0);
    await expect.poll(() => page.locator('[data-testid=bg-live-table] tr[data-bond="15"][data-state=none] td').nth(3).innerText()).toBe('—');
    await page.locator('[data-testid=bg-svg] [data-element=R15]').click();
    expect(await ins.getByTestId('bg-inspector-ledger').innerText()).toContain('re_loss_j: —');
    // One step (Step sits in the Ride view): now the ride has state and every live bond has a value again.
    await showView(page, 'ride');
    await page.getByTestId('step').click();
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-svg').scrollIntoViewIfNeeded();
    await expect.poll(() => page.locator('[data-testid=bg-svg] [data-power-w]').count(), { timeout: 20_000 }).toBe(fileGraph.bonds.length);
    expect(await bond(page, 15).locator('.bg-bond-value').textContent()).toMatch(/^[\d.]+ W$/);
    expect(await page.locator('[data-testid=bg-live-table] tr[data-state=none]').count()).toBe(0);
    expect(errors).toEqual([]);
    await page.close();
  });

  /** Bond k's drawn power and sign agree with V·I from the dashboard's readouts (the plant's outputs). */
  async function expectBatteryBondMatchesReadouts(page: Page, k: number, sense: 1 | -1): Promise<number> {
    // The panel draws only while it is in view (its tab shown, and scrolled to).
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-svg').scrollIntoViewIfNeeded();
    await expect
      .poll(
        async () => {
          const g = bond(page, k);
          const p = Number(await g.getAttribute('data-power-w'));
          const sign = Number(await g.getAttribute('data-sign'));
          const v = await readout(page, 'readout-voltage');
          const i = await readout(page, 'readout-current');
          const vi = sense * v * i;
          // Readouts are rounded to 0.01 V and 0.001 A.
          return sign === Math.sign(vi) && Math.abs(p - vi) <= 0.006 * Math.abs(i) + 0.0006 * Math.abs(v);
        },
        { timeout: 10_000 },
      )
      .toBe(true);
    return Number(await bond(page, k).getAttribute('data-sign'));
  }

  it('live: the battery–motor bonds carry negative power while regenerating downhill and positive in battery mode on the flat', async () => {
    const { page, errors } = await open();
    // Battery mode (the default) on the flat scenario-1 road.
    await showView(page, 'ride');
    expect(await page.getByTestId('mode-select').inputValue()).toBe('0');
    expect(await page.getByTestId('route-select').inputValue()).toBe('thesis-s1-flat');
    await page.getByTestId('warp').selectOption('100');
    await page.getByTestId('run').click();
    await expect.poll(() => readout(page, 'readout-distance'), { timeout: 30_000 }).toBeGreaterThan(0.05);
    await page.getByTestId('pause').click();
    await showView(page, 'bondgraph');
    expect(await page.getByTestId('bg-live-status').getAttribute('data-live')).toBe('true');
    expect(await expectBatteryBondMatchesReadouts(page, 16, 1)).toBe(1);
    expect(Number(await bond(page, 14).getAttribute('data-sign'))).toBe(1);

    // Regeneration on scenario 3, which descends from 2 mi to 5 mi.
    await showView(page, 'ride');
    await page.getByTestId('route-select').selectOption('thesis-s3');
    await page.getByText('Ready').first().waitFor();
    await page.getByTestId('mode-select').selectOption('1');
    // 100×: the descent lasts several seconds of real time, so polling cannot overshoot it.
    await page.getByTestId('warp').selectOption('100');
    await page.getByTestId('run').click();
    await expect.poll(() => readout(page, 'readout-distance'), { timeout: 60_000, interval: 100 }).toBeGreaterThan(2.4);
    await page.getByTestId('pause').click();
    const at_mi = await readout(page, 'readout-distance');
    expect(at_mi > 2 && at_mi < 5, `paused at ${at_mi} mi, on the descent`).toBe(true);
    expect(await expectBatteryBondMatchesReadouts(page, 16, 1)).toBe(-1);
    expect(await readout(page, 'readout-current')).toBeLessThan(0);
    // The table shows the drawn values (4 significant figures).
    await expect
      .poll(async () => {
        await showView(page, 'bondgraph');
        const cell = await page.locator('[data-testid=bg-live-table] tr[data-bond="16"] td').nth(3).innerText();
        const drawn = Number(await bond(page, 16).getAttribute('data-power-w'));
        return Number(cell.replace('−', '-').replace(' W', '')) === Number(drawn.toPrecision(4));
      })
      .toBe(true);
    expect(Number(await bond(page, 14).getAttribute('data-sign'))).toBe(-1);
    // Thicker for more power: bonds 14 and 16 are drawn in the order of their |e·f|.
    const width = async (k: number) => parseFloat(await bond(page, k).locator('.bg-bond-line').evaluate((e) => getComputedStyle(e).strokeWidth));
    const p = async (k: number) => Math.abs(Number(await bond(page, k).getAttribute('data-power-w')));
    expect(Math.sign((await width(14)) - (await width(16)))).toBe(Math.sign((await p(14)) - (await p(16))));

    // The ledger's two bars balance, and regeneration shows as energy back into the battery.
    await page.getByTestId('bg-ledger').scrollIntoViewIfNeeded();
    await expect
      .poll(async () =>
        page.getByTestId('bg-ledger-plot').evaluate((el) => {
          const data = (el as unknown as { data: { y: number[]; meta: string }[] }).data;
          const sources = data.reduce((s, t) => s + t.y[0], 0);
          const sinks = data.reduce((s, t) => s + t.y[1], 0);
          const regen = data.find((t) => t.meta === 'battery_in_j')!.y[1];
          return sources > 1 && regen > 0 && Math.abs(sources - sinks) < 1e-6 * sources;
        }),
      )
      .toBe(true);

    // Figure 4.16 draws the electrical side charging: the same plant values, positive there.
    await page.getByTestId('bg-graph-select').selectOption('fig4-16');
    const fig416 = JSON.parse(readFileSync(join(root, 'public/bondgraphs/fig4-16.json'), 'utf8')) as typeof fileGraph;
    const sense = (k: number) => (fig416.bonds.find((b) => b.number === k)!.from === fileGraph.bonds.find((b) => b.number === k)!.from ? 1 : -1);
    expect(sense(16)).toBe(-1);
    expect(await expectBatteryBondMatchesReadouts(page, 16, sense(16))).toBe(1);

    await page.getByTestId('bg-graph-select').selectOption('fig4-11');
    expect(await page.getByTestId('bg-live-status').getAttribute('data-live')).toBe('false');
    expect(await page.getByTestId('bg-live-status').innerText()).toContain('not the running plant');
    expect(await page.locator('[data-testid=bg-svg] [data-sign]').count()).toBe(0);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('editor: removing a bond re-runs causality and names the element left without it; the edit persists', async () => {
    const { page, errors } = await open();
    await page.locator('[data-testid=bg-editor] > summary').click();
    await page.getByTestId('bg-remove-bond-15').click();
    expect(await bonds(page).count()).toBe(fileGraph.bonds.length - 1);
    const message = await page.getByTestId('bg-message').innerText();
    const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('bg-export').click()]);
    const exported = join(dir, 'edited.json');
    writeFileSync(exported, readFileSync(await download.path(), 'utf8'));
    const r = await cli(exported);
    expect(r.code).toBe(2);
    expect(message).toContain(problemOf(r.err, exported));
    expect(message).toContain('R15');
    expect(await page.locator('[data-testid=bg-svg] [data-element=R15]').getAttribute('class')).toContain('bg-problem');
    expect(await page.getByTestId('bg-graph-select').inputValue()).toBe('edited');

    await page.reload();
    await showView(page, 'ride');
    await page.getByTestId('model-select').selectOption('thesis', { timeout: 60_000 });
    await page.getByText('Ready').first().waitFor({ timeout: 20_000 });
    await expect.poll(() => bonds(page).count()).toBe(fileGraph.bonds.length - 1);
    await showView(page, 'bondgraph');
    expect(await page.getByTestId('bg-graph-select').inputValue()).toBe('edited');
    expect(await page.getByTestId('bg-message').innerText()).toContain(problemOf(r.err, exported));

    // Removing R15 as well leaves a valid graph: causality runs again and the equations come back.
    await page.locator('[data-testid=bg-editor] > summary').click();
    await page.getByTestId('bg-remove-element-R15').click();
    expect(await page.getByTestId('bg-message').innerText()).toMatch(/causality re-run/);
    // A new graph opens its walkthrough at step 1; at the end every remaining bond is stroked.
    expect(await strokes(page).count()).toBe(1);
    await page.getByTestId('bg-walk-end').click();
    expect(await strokes(page).count()).toBe(fileGraph.bonds.length - 1);
    await page.getByTestId('bg-revert').click();
    expect(await bonds(page).count()).toBe(fileGraph.bonds.length);
    expect(await page.getByTestId('bg-graph-select').inputValue()).toBe('fig4-15');
    expect(await page.locator('.bg-problem').count()).toBe(0);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('import: a malformed graph is refused with the parser’s message naming the problem; the current graph stays', async () => {
    const { page, errors } = await open();
    const bad = JSON.parse(readFileSync(FIG415, 'utf8'));
    bad.bonds[6].to = 'I_seven';
    const badFile = join(dir, 'dangling.json');
    writeFileSync(badFile, JSON.stringify(bad));
    const r = await cli(badFile);
    expect(r.code).toBe(2);
    await page.locator('[data-testid=bg-editor] > summary').click();
    await page.getByTestId('bg-import').setInputFiles(badFile);
    await expect.poll(() => page.getByTestId('bg-message').innerText()).toContain(problemOf(r.err, badFile));
    expect(await page.getByTestId('bg-message').innerText()).toMatch(/bond 7 .*I_seven.*unchanged/);
    expect(await page.getByTestId('bg-graph-select').inputValue()).toBe('fig4-15');
    expect(await bonds(page).count()).toBe(fileGraph.bonds.length);
    expect(await bond(page, 7).getAttribute('data-to')).toBe('I7');

    await page.getByTestId('bg-import').setInputFiles({ name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{ "elements": [') });
    await expect.poll(() => page.getByTestId('bg-message').innerText()).toMatch(/broken\.json: not valid JSON/);
    expect(await bonds(page).count()).toBe(fileGraph.bonds.length);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('renders text from a graph file as text, never as HTML', async () => {
    const { page, errors } = await open();
    const dialogs: string[] = [];
    page.on('dialog', (d) => {
      dialogs.push(d.message());
      void d.dismiss();
    });
    const payload = '<img src=x onerror=alert(1)>';
    const g = JSON.parse(readFileSync(join(root, 'public/bondgraphs/fig4-3.json'), 'utf8'));
    g.name = payload;
    g.notes = payload;
    g.elements.find((e: { id: string }) => e.id === 'I3').label = payload;
    await page.locator('[data-testid=bg-editor] > summary').click();
    await page.getByTestId('bg-import').setInputFiles({ name: 'hostile.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(g)) });
    // An import is analysed in the worker: 0.7 s at a load average of 12 on two cores, so not the poll's default 1 s.
    await expect.poll(() => page.getByTestId('bg-graph-select').inputValue(), { timeout: 30_000 }).toBe('edited');
    expect(await page.getByTestId('bg-notes').textContent()).toBe(payload);
    await page.locator('[data-testid=bg-svg] [data-element=I3]').click();
    expect(await page.getByTestId('bg-inspector-label').textContent()).toBe(payload);
    expect(await page.locator('[data-testid=bg-svg] [data-element=I3] > title').textContent()).toBe(`I3: ${payload}`);
    expect(await page.locator('[data-testid=bg-graph-select] option[value=edited]').textContent()).toBe(`Edited: ${payload}`);
    expect(await page.getByTestId('bondgraph-panel').locator('img').count()).toBe(0);
    expect(await page.locator('[onerror]').count()).toBe(0);
    expect(dialogs).toEqual([]);
    expect(errors).toEqual([]);
    await page.close();
  });

  it.skipIf(roadMissing !== undefined)(`a road ride: the road graph with exactly the elements that are on, live bonds, drag and brakes in the ledger${roadMissing ? ` (skipped: ${roadMissing})` : ''}`, async () => {
    const { page, errors } = await harness.openPage();
    // The road model is the dashboard's default: its graph is the live one.
    expect(await page.getByTestId('model-select').inputValue()).toBe('road');
    await showView(page, 'bondgraph');
    await expect.poll(() => page.getByTestId('bg-graph-select').inputValue()).toBe('road');
    await showView(page, 'ride');
    await page.getByTestId('units-select').selectOption('si');
    // Test drive 2 has stop signs (its first at 0.434 mi): the rider brakes for them.
    await page.getByTestId('route-select').selectOption('reconstructed-test-drive-2');
    await page.getByText('Ready').first().waitFor({ timeout: 30_000 });
    const field = async (name: string, value: string) => {
      // The Bike section's fields are in the Ride view; the checks after a change show the Bond graph again.
      await showView(page, 'ride');
      const f = page.locator(`[data-setting="${name}"]`).first();
      const group = f.locator('xpath=ancestor::details[1]');
      if ((await group.count()) && !(await group.evaluate((d) => (d as HTMLDetailsElement).open))) await group.locator('summary').first().click();
      if ((await f.evaluate((e) => e.tagName)) === 'SELECT') await f.selectOption(value);
      else {
        await f.fill(value);
        await f.dispatchEvent('change');
      }
    };
    // A pedalling rider, so the rider's elements are on.
    await field('rider_power_w', '120');
    /** The ride's settings as the Bike section shows them (SI, so in the settings' own units). */
    const shown = async (): Promise<Settings> =>
      Object.fromEntries(
        await page.locator('[data-setting]').evaluateAll((els) => els.map((e) => [e.getAttribute('data-setting')!, Number((e as HTMLInputElement).value)])),
      ) as Settings;
    await showView(page, 'bondgraph');
    const drawn = async () => (await page.locator('[data-testid=bg-svg] [data-element]').evaluateAll((els) => els.map((e) => e.getAttribute('data-element')!))).sort();
    const expected = async () => buildRoadGraph(roadSettings({ ...(await shown()), model_variant: 2 })).elements.map((e) => e.id).sort();
    await expect.poll(drawn, { timeout: 10_000 }).toContain('Se_rider');
    expect(await drawn()).toEqual(await expected());

    await showView(page, 'ride');
    await page.getByTestId('warp').selectOption('100');
    await page.getByTestId('run').click();
    // Past the first stop sign (0.434 mi = 0.70 km; the readout is in km).
    await expect.poll(() => readout(page, 'readout-distance'), { timeout: 60_000 }).toBeGreaterThan(0.8);
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-svg').scrollIntoViewIfNeeded();
    expect(await page.getByTestId('bg-live-status').getAttribute('data-live')).toBe('true');
    // Live bonds update: the drag bond carries power, and the drawn values change as the ride goes on.
    const snapshot = async () => ({ t: Number(await page.getByTestId('bg-live-status').getAttribute('data-time-s')), drag: Number(await bond(page, 30).getAttribute('data-power-w')) });
    await expect.poll(async () => (await snapshot()).drag, { timeout: 10_000 }).toBeGreaterThan(0);
    const first = await snapshot();
    await expect.poll(async () => (await snapshot()).t, { timeout: 10_000 }).toBeGreaterThan(first.t);
    expect(await bonds(page).count()).toBe((await page.locator('[data-testid=bg-svg] g[data-bond][data-power-w]').count()));
    await page.getByTestId('pause').click();

    // The ledger has the road terms, drag and brakes among them, and its bars balance.
    await page.getByTestId('bg-ledger').scrollIntoViewIfNeeded();
    await expect
      .poll(async () =>
        page.getByTestId('bg-ledger-plot').evaluate((el) => {
          const data = (el as unknown as { data: { y: number[]; meta: string }[] }).data;
          const part = (k: string) => data.find((t) => t.meta === k)?.y[1] ?? 0;
          const sources = data.reduce((s, t) => s + t.y[0], 0);
          const sinks = data.reduce((s, t) => s + t.y[1], 0);
          return part('drag_loss_j') > 0 && part('brake_loss_j') > 0 && Math.abs(sources - sinks) < 1e-6 * sources;
        }),
      { timeout: 10_000 })
      .toBe(true);
    expect(await page.getByTestId('bg-ledger').getAttribute('data-model')).toBe('road');
    // The inspector knows the road elements' units and ledger entries.
    await page.locator('[data-testid=bg-svg] [data-element=R_drag]').click();
    const ins = page.getByTestId('bg-inspector');
    expect(await ins.getByTestId('bg-parameter-unit').innerText()).toBe('N·s/m');
    await expect.poll(() => ins.getByTestId('bg-inspector-ledger').innerText()).toMatch(/drag_loss_j: [\d.]+ kJ/);
    await page.locator('[data-testid=bg-svg] [data-element=GY_ke]').click();
    expect(await ins.getByTestId('bg-parameter-unit').innerText()).toBe('N·m/A');
    expect(await ins.getByTestId('bg-inspector-ledger').innerText()).toContain('Conserves power');

    // An element switched off is no longer drawn.
    await field('rider_power_w', '0');
    await showView(page, 'bondgraph');
    await expect.poll(drawn, { timeout: 10_000 }).not.toContain('Se_rider');
    expect(await drawn()).toEqual(await expected());
    // The thesis plant's graphs are not live on a road ride; back on the thesis model figure 4.15 is.
    await page.getByTestId('bg-graph-select').selectOption('fig4-15');
    expect(await page.getByTestId('bg-live-status').innerText()).toContain('road model');
    await page.getByTestId('bg-graph-select').selectOption('road');
    await showView(page, 'ride');
    await page.getByTestId('model-select').selectOption('thesis');
    await showView(page, 'bondgraph');
    await expect.poll(() => page.getByTestId('bg-graph-select').inputValue(), { timeout: 20_000 }).toBe('fig4-15');
    expect(await page.getByTestId('bg-live-status').getAttribute('data-live')).toBe('true');
    expect(errors).toEqual([]);
    await page.close();
  });
});
