/**
 * The bond-graph panel as a student first meets it, in Chromium, offline: the page's default ride
 * is the road model, whose energy ledger has 21 entries, and nothing of the chart may lie over the
 * sections below it (their headings must be clickable); the Simulate form says at the field what
 * is wrong with a value, never runs an empty field as 0 or "12,5" as 125, and suggests the states
 * of the graph on screen; a run's results go when another graph is shown or the next run fails.
 * Skipped where Chromium is missing, except under CI.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { CALIBRATED_PROTOTYPE } from '../../src/sim/calibratedPrototype.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness, showView } from './harness.ts';

/** The element the user would hit at the centre of `testid`'s summary line, by its text. */
async function hitAtSummary(page: Page, selector: string): Promise<string> {
  const summary = page.locator(`${selector} > summary`);
  await summary.scrollIntoViewIfNeeded();
  const box = (await summary.boundingBox())!;
  return page.evaluate(
    ([x, y]) => {
      const el = document.elementFromPoint(x, y);
      return el?.closest('summary')?.textContent ?? `not a summary: <${el?.tagName.toLowerCase()} class="${el?.getAttribute('class') ?? ''}">`;
    },
    [box.x + Math.min(box.width / 2, 200), box.y + box.height / 2],
  );
}

describe.runIf(browserTestsEnabled)('the bond-graph panel for a student, in Chromium', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('the road ledger chart (21 legend entries) stays inside its box: the analysis, editor and exercises headings below it are not covered', async () => {
    const { page, errors } = await harness.openPage({ path: '/?view=bondgraph' });
    await showView(page, 'bondgraph');
    const ledger = page.getByTestId('bg-ledger');
    await expect.poll(() => ledger.getAttribute('data-model'), { timeout: 30_000 }).toBe('road');
    await expect.poll(() => page.locator('[data-testid=bg-ledger-plot] .legend .traces').count(), { timeout: 30_000 }).toBeGreaterThan(20);
    const fit = await page.getByTestId('bg-ledger-plot').evaluate((el) => {
      const svg = el.querySelector('svg.main-svg')!.getBoundingClientRect();
      const box = el.getBoundingClientRect();
      return { svgBottom: svg.bottom, boxBottom: box.bottom };
    });
    expect(fit.svgBottom).toBeLessThanOrEqual(fit.boxBottom + 0.5);
    for (const section of ['bg-analysis', 'bg-editor', 'bg-exercises']) {
      const sel = `[data-testid=${section}]`;
      const expected = (await page.locator(`${sel} > summary`).textContent())!;
      expect(await hitAtSummary(page, sel), section).toBe(expected);
    }
    expect(errors).toEqual([]);
  });

  it('Simulate on figure 4.11: the hint names p2, p6; an emptied value is refused at its field, not run as 0 V; the 12 V run ends at ω = α·V/(RA·Rb + α²)', async () => {
    const { page, errors } = await harness.openPage({ path: '/?view=bondgraph' });
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-graph-select').selectOption('fig4-11');
    const initial = page.getByTestId('bg-sim-initial');
    await expect.poll(() => initial.getAttribute('placeholder'), { timeout: 30_000 }).toBe('p2=0, p6=0');
    const vin = page.getByTestId('bg-sim-Se1-value');
    await page.getByTestId('bg-sim-tend').fill('1');
    await vin.fill('');
    await page.getByTestId('bg-sim-run').click();
    const message = page.getByTestId('bg-sim-message');
    expect(await message.innerText()).toBe('Source Se1, value: empty (give a number; an empty field is not taken as 0)');
    expect(await vin.getAttribute('aria-invalid')).toBe('true');
    expect(await vin.getAttribute('aria-describedby')).toBe(await message.getAttribute('id'));
    expect(await vin.evaluate((el) => el === document.activeElement)).toBe(true);
    expect(await page.getByTestId('bg-simulate').getAttribute('data-state')).toBe('refused');
    // A decimal comma: a number input would have run 125 V; the text is read whole and refused.
    await vin.pressSequentially('12,5');
    expect(await vin.getAttribute('aria-invalid')).toBeNull();
    expect(await vin.inputValue()).toBe('12,5');
    await page.getByTestId('bg-sim-run').click();
    expect(await message.innerText()).toBe('Source Se1, value: "12,5" is not a number: use a point for decimals, e.g. 12.5, and no thousands separator');
    expect(await vin.getAttribute('aria-invalid')).toBe('true');
    await vin.fill('1e400');
    await page.getByTestId('bg-sim-run').click();
    expect(await message.innerText()).toBe('Source Se1, value: "1e400" is not a finite number');
    // A name that is not a state: the example is this graph's.
    await vin.fill('12');
    await initial.fill('omega=3');
    await page.getByTestId('bg-sim-run').click();
    expect(await message.innerText()).toBe('Initial states: "omega=3" is not NAME=number (e.g. p2=0)');
    expect(await initial.getAttribute('aria-invalid')).toBe('true');
    expect(await vin.getAttribute('aria-invalid')).toBeNull();
    await initial.fill('');
    await page.getByTestId('bg-sim-run').click();
    await expect.poll(() => page.getByTestId('bg-simulate').getAttribute('data-state'), { timeout: 30_000 }).toBe('done');
    expect(await message.innerText()).toBe('');
    expect(await initial.getAttribute('aria-invalid')).toBeNull();
    // After 12 mechanical time constants (τ = 0.0811 s) the shaft is at its steady speed.
    const [alpha, RA, Rb] = [4.971, 20.0853, 0.01];
    const f6 = Number(await page.locator('[data-testid=bg-sim-final] tr[data-name="f6"]').getAttribute('data-value'));
    expect(f6 / ((alpha * 12) / (RA * Rb + alpha ** 2))).toBeCloseTo(1, 5);
    // A run that fails says so beside the bar, not "starting…".
    await initial.fill('p2=1e308, p6=1e308');
    await page.getByTestId('bg-sim-run').click();
    await expect.poll(() => page.getByTestId('bg-simulate').getAttribute('data-state'), { timeout: 30_000 }).toBe('failed');
    expect(await page.getByTestId('bg-sim-progress').innerText()).toBe('failed');
    expect(await message.innerText()).toMatch(/not finite/);
    expect(errors).toEqual([]);
  });

  it('Simulate: another graph starts blank, and a graph Simulate cannot run shows no final values of the run before it, and no Run', async () => {
    const { page, errors } = await harness.openPage({ path: '/?view=bondgraph' });
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-graph-select').selectOption('fig4-11');
    await expect.poll(() => page.getByTestId('bg-sim-initial').getAttribute('placeholder'), { timeout: 30_000 }).toBe('p2=0, p6=0');
    await page.getByTestId('bg-sim-Se1-value').fill('12');
    await page.getByTestId('bg-sim-tend').fill('1');
    await page.getByTestId('bg-sim-run').click();
    const sim = page.getByTestId('bg-simulate');
    await expect.poll(() => sim.getAttribute('data-state'), { timeout: 30_000 }).toBe('done');
    const finals = page.locator('[data-testid=bg-sim-final] tr[data-name]');
    expect(await finals.evaluateAll((rows) => rows.map((r) => (r as HTMLElement).dataset.name))).toContain('p6');
    // The road model's graph: R_0 closes an algebraic loop, which a run refuses (docs/bondgraph.md).
    await page.getByTestId('bg-graph-select').selectOption('road');
    await expect.poll(() => page.getByTestId('bg-sim-initial').getAttribute('placeholder'), { timeout: 30_000 }).toBe('q5=0, p25=0');
    expect(await finals.count()).toBe(0);
    expect(await page.getByTestId('bg-sim-ledger').innerText()).toBe('');
    expect(await page.locator('[data-testid=bg-sim-plot] .main-svg').count()).toBe(0);
    // A run it can only refuse is not offered: Run is off, with the reason, before any click.
    await expect.poll(() => sim.getAttribute('data-state'), { timeout: 30_000 }).toBe('blocked');
    expect(await page.getByTestId('bg-sim-run').isDisabled()).toBe(true);
    expect(await page.getByTestId('bg-sim-message').innerText()).toMatch(/Run is off for this graph\. .*algebraic loop at R_0/);
    expect(await finals.count()).toBe(0);
    expect(await page.getByTestId('bg-sim-ledger').innerText()).toBe('');
    expect(errors).toEqual([]);
  });

  it('figure 4.15: its symbolic transfer function (minutes of mathjs) is stopped at the time limit with the reason, and does not hold up the state equations in symbols', async () => {
    const { page, errors } = await harness.openPage({ path: '/?view=bondgraph' });
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-graph-select').selectOption('fig4-15');
    await expect.poll(() => page.getByTestId('bg-sim-initial').getAttribute('placeholder'), { timeout: 30_000 }).toBe('p3=0, q16=0');
    await page.locator('[data-testid=bg-analysis] > summary').click();
    const tf = page.getByTestId('bg-tf');
    // The numeric form at once, with Δ(0) = det A = 0 exactly (transfer.ts's round-off rule).
    await expect.poll(() => tf.textContent(), { timeout: 30_000 }).toMatch(/0\.0100819/);
    expect(await tf.textContent()).not.toMatch(/10\s*−\s*20/);
    const sym = page.getByTestId('bg-tf-symbolic');
    expect(await sym.innerText()).toBe('Symbolic transfer function: deriving in the background…');
    // The symbols section has a worker of its own: ready in seconds (a few on a loaded machine), not after
    // the transfer function's minutes (tests/bondgraphSymbolicClient.test.ts holds the channels apart exactly).
    await page.getByTestId('bg-symbolic').locator('summary').click();
    await expect.poll(() => page.getByTestId('bg-symbolic').getAttribute('data-ready'), { timeout: 60_000 }).toBe('true');
    await expect
      .poll(() => sym.innerText(), { timeout: 60_000 })
      .toBe('No symbolic transfer function: mathjs did not finish simplifying within 20 s, so it was stopped (the numeric form is exact without it)');
    expect(errors).toEqual([]);
  });

  it('road ride: the inspector of R_drag says its live e/f is not the secant R, and by how much: about v/5, (½ρCdA·v²/v)/(½ρCdA·5 m/s)', async () => {
    const { page, errors } = await harness.openPage({ path: '/?view=bondgraph' });
    await showView(page, 'bondgraph');
    await expect.poll(() => page.getByTestId('bg-ledger').getAttribute('data-model'), { timeout: 30_000 }).toBe('road');
    await page.getByRole('button', { name: 'Play' }).first().click();
    await expect.poll(async () => Number((await page.locator('[data-testid=bg-svg] g[data-bond="30"]').getAttribute('data-flow')) ?? 0), { timeout: 30_000 }).toBeGreaterThan(1);
    await page.getByRole('button', { name: 'Pause' }).first().click();
    await page.locator('[data-testid=bg-svg] [data-element="R_drag"]').click();
    const note = page.getByTestId('bg-inspector-secant');
    await expect.poll(() => note.getAttribute('data-ratio'), { timeout: 10_000 }).not.toBeNull();
    const R = Number(await page.getByTestId('bg-parameter-value').innerText());
    const live = page.locator('[data-testid=bg-inspector-live] p[data-bond="30"]');
    const [, e, v] = /e = ([\d.]+) N, f = ([\d.]+) m\/s/.exec(await live.innerText())!.map(Number);
    const ratio = Number(await note.getAttribute('data-ratio'));
    // The live line's own numbers (4 significant figures), and not the secant.
    expect(ratio / (e / v)).toBeCloseTo(1, 3);
    expect(Math.abs(ratio - R) / R).toBeGreaterThan(0.01);
    // No wind by default, so e/f = ½ρCdA·v against R = ½ρCdA·5 m/s: about v/5 (the plant's ρ follows the
    // altitude and temperature settings, air_density_auto; the secant uses air_density_kgm3: 2 % apart).
    expect(ratio / R / (v / 5)).toBeGreaterThan(0.9);
    expect(ratio / R / (v / 5)).toBeLessThan(1.1);
    // R is the secant at 5 m/s of the calibrated prototype's drag: ½·1.204 kg/m³·CdA·5 m/s (1.4314 at CdA 0.4755).
    const secant = (0.5 * 1.204 * CALIBRATED_PROTOTYPE.cda_m2! * 5).toFixed(4).replace('.', '\\.');
    expect(await note.innerText()).toMatch(new RegExp(`^Live \\|e/f\\| = [\\d.]+, not R = ${secant}: this element's law is nonlinear, and R is its secant`));
    expect(errors).toEqual([]);
  });

  it('the editor refuses "20,5" Ω at its field (a number input read it as 205 Ω) and keeps RA; "25" gives A11 = −RA/LA = −2500', async () => {
    const { page, errors } = await harness.openPage({ path: '/?view=bondgraph' });
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-graph-select').selectOption('fig4-11');
    const rows = page.getByTestId('bg-state-rows');
    // ṗ2 = −(RA/LA)·p2 − (α/J)·p6 + e1 with RA = 20.0853 Ω, LA = 0.01 H.
    await expect.poll(() => rows.innerText(), { timeout: 30_000 }).toMatch(/−\s*2008\.53\s*·\s*𝑝\s*2/u);
    await page.locator('[data-testid=bg-editor] > summary').click();
    const ra = page.getByTestId('bg-param-R3');
    await ra.fill('20,5');
    await ra.press('Tab');
    const message = page.getByTestId('bg-message');
    await expect.poll(() => message.innerText()).toBe('Resistance of R3: "20,5" is not a number: use a point for decimals, e.g. 20.5, and no thousands separator; the graph keeps its value.');
    expect(await ra.getAttribute('aria-invalid')).toBe('true');
    expect(await ra.inputValue()).toBe('20,5');
    expect(await rows.innerText()).toMatch(/−\s*2008\.53\s*·\s*𝑝\s*2/u);
    await ra.fill('');
    await ra.press('Tab');
    await expect.poll(() => message.innerText()).toBe('Resistance of R3 is empty (give a number); the graph keeps its value.');
    await page.getByTestId('bg-param-R3').fill('25');
    await page.getByTestId('bg-param-R3').press('Tab');
    await expect.poll(() => rows.innerText(), { timeout: 30_000 }).toMatch(/−\s*2500\s*·\s*𝑝\s*2/u);
    expect(await page.getByTestId('bg-param-R3').getAttribute('aria-invalid')).toBeNull();
    expect(errors).toEqual([]);
  });
});
