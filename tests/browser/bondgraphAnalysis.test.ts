/**
 * The bond-graph panel's linear analysis and symbolic equations in real Chromium under the
 * project's Content-Security-Policy: for figure 4.11's DC motor the Bode, step and pole-zero plots
 * are drawn (Plotly), the Bode magnitude the page plots equals the closed form α/Δ(jω) to 1e-6,
 * the modes table names the electrical and mechanical time constants, the symbolic worker answers
 * with the transfer function and state equations in the graph's symbols, and no CSP violation is
 * reported by the page or the workers (the listener of csp.test.ts). On figure 4.15 the step plot
 * carries the C plant's own response (plant-step worker) on the linear model's curve to 1e-9, for
 * the pedal torque and for −Fh; on figure 4.11 there is no such trace and the page says why.
 */
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, showView, startBrowserHarness, type BrowserHarness } from './harness.ts';
import { cspViolations, RECORD_CSP_VIOLATIONS, watchCspConsole } from './helpers/csp.ts';

describe.runIf(browserTestsEnabled)('bond-graph linear analysis in Chromium', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  }, 120_000);
  afterAll(async () => {
    await harness?.close();
  });

  it("draws figure 4.11's Bode, step and pole-zero plots and its symbolic equations without a CSP violation", async () => {
    const { page, errors } = await harness.openPage({ initScript: RECORD_CSP_VIOLATIONS });
    await showView(page, 'bondgraph');
    const reports = watchCspConsole(page);
    await page.getByTestId('bg-graph-select').selectOption('fig4-11', { timeout: 60_000 });
    await expect.poll(() => page.getByTestId('bg-notes').innerText(), { timeout: 30_000 }).toContain('Armature loop');
    await page.getByTestId('bg-analysis').locator('summary').click();
    const bode = page.getByTestId('bg-bode');
    await expect.poll(() => bode.getAttribute('data-drawn'), { timeout: 60_000 }).not.toBeNull();
    for (const id of ['bg-bode', 'bg-step', 'bg-pz']) {
      expect(await page.getByTestId(id).locator('.main-svg').count()).toBeGreaterThan(0);
      expect(await page.getByTestId(id).locator('.scatterlayer .trace').count()).toBeGreaterThan(0);
    }
    const modes = await page.getByTestId('bg-modes').innerText();
    expect(modes).toContain('electrical time constant, mostly p2');
    expect(modes).toContain('mechanical time constant, mostly p6');

    // Choose ω = f6 from Vin and read back what Plotly was given.
    const outputs = await page.getByTestId('bg-analysis-output').locator('option').allInnerTexts();
    await page.getByTestId('bg-analysis-output').selectOption(String(outputs.indexOf('f6')));
    await expect.poll(() => bode.getAttribute('data-drawn')).toBe(`0:${outputs.indexOf('f6')}`);
    const trace = await bode.evaluate((el) => {
      const d = (el as unknown as { data: { x: number[]; y: number[] }[] }).data[0];
      return { x: d.x, y: d.y };
    });
    const [LA, RA, alpha, J, Rb] = [0.01, 20.0853, 4.971, 0.1012, 0.01];
    let worst = 0;
    trace.x.forEach((w, k) => {
      const re = RA * Rb - LA * J * w * w + alpha * alpha;
      const im = w * (LA * Rb + RA * J);
      const db = 20 * Math.log10(alpha / Math.hypot(re, im));
      worst = Math.max(worst, Math.abs(trace.y[k] - db) / Math.abs(db || 1));
    });
    expect(trace.x.length).toBeGreaterThan(50);
    expect(worst).toBeLessThan(1e-6);

    // The symbolic worker's transfer function, in the graph's own symbols.
    const sym = page.getByTestId('bg-tf-symbolic');
    await expect.poll(() => sym.getAttribute('data-ready'), { timeout: 60_000 }).toBe(`0:${outputs.indexOf('f6')}`);
    const symText = (await sym.textContent()) ?? '';
    for (const s of ['α', 'LA', 'RA']) expect(symText).toContain(s);

    // The state equations in symbols beside the numbers.
    await page.getByTestId('bg-symbolic').locator('summary').click();
    await expect.poll(() => page.getByTestId('bg-symbolic').getAttribute('data-ready'), { timeout: 60_000 }).toBe('true');
    expect(await page.getByTestId('bg-symbolic-rows').locator('tr').count()).toBe(2);

    expect(await cspViolations(page)).toEqual([]);
    expect(reports).toEqual([]);
    expect(errors).toEqual([]);
    await page.close();
  }, 240_000);

  it("overlays the C plant's own step response on figure 4.15, and on figure 4.11 says why there is none", async () => {
    const { page, errors } = await harness.openPage({ initScript: RECORD_CSP_VIOLATIONS });
    await showView(page, 'bondgraph');
    const reports = watchCspConsole(page);
    await page.getByTestId('bg-graph-select').selectOption('fig4-15', { timeout: 60_000 });
    await expect.poll(() => page.getByTestId('bg-notes').innerText(), { timeout: 30_000 }).toContain('I7');
    await page.getByTestId('bg-analysis').locator('summary').click();
    const step = page.getByTestId('bg-step');
    const traces = () =>
      step.evaluate((el) => ((el as unknown as { data?: { name: string; x: number[]; y: number[] }[] }).data ?? []).map((d) => ({ name: d.name, x: [...d.x], y: [...d.y] })));
    // The plant's curve against the linear model's, sample by sample, relative to the peak.
    const agreement = async () => {
      const [linear, plant] = await traces();
      expect(plant.name).toContain('C plant');
      expect(plant.x).toEqual(linear.x);
      const peak = Math.max(...linear.y.map(Math.abs));
      expect(peak).toBeGreaterThan(0);
      return Math.max(...plant.y.map((v, k) => Math.abs(v - linear.y[k]))) / peak;
    };
    await expect.poll(() => step.getAttribute('data-plant'), { timeout: 60_000 }).toBe('drawn');
    expect((await traces()).length).toBe(2);
    expect(await agreement()).toBeLessThan(1e-9);
    const line = await page.getByTestId('bg-plant-step').innerText();
    expect(line).toContain('thesis-s1-battery-70');
    expect(line).toContain('pedal torque 0 → 1 N·m');
    // The 99 s mechanical time constant sets the horizon, not the free mode's 10 s fallback.
    expect(await page.getByTestId('bg-analysis-status').innerText()).toContain('free mode');
    expect((await traces())[0].x.at(-1)).toBeGreaterThan(400);
    // The free mode's row: λ = 0 (eigs gives 1.7e-18), no time constant, ωn 0, no damping ratio (not ζ = −1).
    const freeRow = page.getByTestId('bg-modes').locator('tbody tr', { hasText: 'free mode' });
    expect((await freeRow.locator('td').allInnerTexts()).slice(0, 4)).toEqual(['0', '—', '0', '—']);

    // −Fh (Se8, posed as a road angle) to the battery current f16.
    const inputs = await page.getByTestId('bg-analysis-input').locator('option').allInnerTexts();
    const outputs = await page.getByTestId('bg-analysis-output').locator('option').allInnerTexts();
    const se8 = inputs.findIndex((t) => t.includes('Se8'));
    await page.getByTestId('bg-analysis-input').selectOption(String(se8));
    await page.getByTestId('bg-analysis-output').selectOption(String(outputs.indexOf('f16')));
    await expect.poll(() => step.getAttribute('data-drawn'), { timeout: 60_000 }).toBe(`${se8}:${outputs.indexOf('f16')}`);
    await expect.poll(() => step.getAttribute('data-plant'), { timeout: 60_000 }).toBe('drawn');
    expect(await page.getByTestId('bg-plant-step').innerText()).toContain('road angle');
    expect(await agreement()).toBeLessThan(1e-9);

    // Figure 4.11 is a DC motor, not the plant: one trace, and the line says why.
    await page.getByTestId('bg-graph-select').selectOption('fig4-11');
    await expect.poll(() => step.getAttribute('data-plant'), { timeout: 60_000 }).toBe('none');
    expect(await page.getByTestId('bg-plant-step').innerText()).toMatch(/No C-plant overlay: the graph is not the thesis plant's/);
    expect((await traces()).length).toBe(1);

    expect(await page.evaluate(() => (window as unknown as { __csp: string[] }).__csp)).toEqual([]);
    expect(reports).toEqual([]);
    expect(errors).toEqual([]);
    await page.close();
  }, 240_000);

  it('offers the textbook graphs in the selector, labelled; the quarter-car derives, and the choice survives a reload', async () => {
    const { page, errors } = await harness.openPage({ initScript: RECORD_CSP_VIOLATIONS });
    await showView(page, 'bondgraph');
    const select = page.getByTestId('bg-graph-select');
    await expect.poll(() => select.locator('optgroup[label="Textbook graphs"] option').count(), { timeout: 60_000 }).toBe(4);
    const labels = await select.locator('optgroup[label="Textbook graphs"] option').allInnerTexts();
    expect(labels).toEqual(['Textbook: Quarter-car suspension', 'Textbook: DC motor with a gear train', 'Textbook: Hydraulic line with an orifice', 'Textbook: Mass with Coulomb friction']);
    for (const [id, phrase] of [['dc-motor-gear', 'TF_gear'], ['hydraulic-line', 'orifice'], ['coulomb-mass', 'Coulomb friction'], ['quarter-car', 'wheel hop']]) {
      await select.selectOption(id);
      await expect.poll(() => page.getByTestId('bg-notes').innerText(), { timeout: 30_000 }).toContain(phrase);
    }
    // The quarter-car's four eigenvalues: two damped pairs whose ωn² multiply to ks·kt/(ms·mu)
    // (Vieta on ms·mu·s⁴ + … + ks·kt), to the table's four digits.
    await page.getByTestId('bg-analysis').locator('summary').click();
    const rows = page.getByTestId('bg-modes').locator('tbody tr');
    await expect.poll(() => rows.count(), { timeout: 60_000 }).toBe(4);
    const wn = (await rows.evaluateAll((trs) => trs.map((tr) => tr.children[2].textContent ?? ''))).map(Number);
    expect((await rows.allInnerTexts()).every((t) => t.includes('oscillation'))).toBe(true);
    const [ms, mu, ks, kt] = [250, 35, 16e3, 160e3];
    // Each pair's ωn appears twice, so the product of the four is ωa²·ωb², the product of the roots.
    const product = wn.reduce((p, w) => p * w, 1);
    expect(Math.abs(product - (ks * kt) / (ms * mu)) / ((ks * kt) / (ms * mu))).toBeLessThan(1e-3);

    await page.reload();
    await showView(page, 'bondgraph');
    await expect.poll(() => page.getByTestId('bg-graph-select').inputValue(), { timeout: 60_000 }).toBe('quarter-car');
    expect(await page.getByTestId('bg-notes').innerText()).toContain('wheel hop');
    expect(errors).toEqual([]);
    await page.close();
  }, 180_000);

  it('linearises the hydraulic line about its steady state (orifice law) and re-linearises where the user says', async () => {
    const { page, errors } = await harness.openPage({ initScript: RECORD_CSP_VIOLATIONS });
    await showView(page, 'bondgraph');
    await page.getByTestId('bg-graph-select').selectOption('fig4-11', { timeout: 60_000 });
    const editor = page.locator('[data-testid=bg-editor]');
    if ((await editor.getAttribute('open')) === null) await page.locator('[data-testid=bg-editor] > summary').click();
    await page.getByTestId('bg-import').setInputFiles(fileURLToPath(new URL('../../src/sim/bondgraph/textbook/hydraulic-line.json', import.meta.url)));
    await page.getByTestId('bg-analysis').locator('summary').click();
    const about = page.getByTestId('bg-linearised-about');
    await expect.poll(() => about.count(), { timeout: 60_000 }).toBe(1);
    const aboutText = await about.innerText();
    expect(aboutText).toContain('linearisation about x0 = (p3 = ');
    expect(aboutText).toContain("the steady state for the file's sources at t = 0.5 s (Se1 = ");
    // Steady state: Ps = (R2 + R7)·Q + Δp with the orifice's Q(Δp), by bisection here; q10 = C10·Δp.
    const [K, pt, Rtot, C10, Ps] = [5e14, 1e3, 2 * 611154981.4728781, 2.617993878e-13, 1e7];
    const Q = (dp: number) => dp / Math.sqrt(K * Math.sqrt(dp * dp + pt * pt));
    let [lo, hi] = [0, Ps];
    for (let k = 0; k < 200; k++) {
      const mid = (lo + hi) / 2;
      if (Rtot * Q(mid) + mid > Ps) hi = mid;
      else lo = mid;
    }
    const x0 = (await page.getByTestId('bg-x0').inputValue()).split(',').map(Number);
    expect(x0).toHaveLength(4);
    expect(Math.abs(x0[3] - C10 * lo) / (C10 * lo)).toBeLessThan(1e-9);
    expect(await page.getByTestId('bg-modes').locator('tbody tr').count()).toBe(4);
    await expect.poll(() => page.getByTestId('bg-bode').getAttribute('data-drawn'), { timeout: 60_000 }).not.toBeNull();
    expect(await page.getByTestId('bg-tf-symbolic').innerText()).toContain('nonlinear laws');

    // A wrong x0 is named and changes nothing; a right one re-linearises there.
    await page.getByTestId('bg-x0').fill('1, 2');
    await page.getByRole('button', { name: 'Linearise here' }).click();
    expect(await page.getByTestId('bg-x0-error').innerText()).toContain('Give 4 numbers');
    await page.getByTestId('bg-x0').fill(`0, 0, 0, ${C10 * 1e5}`);
    await page.getByRole('button', { name: 'Linearise here' }).click();
    await expect.poll(() => about.innerText()).toContain('the state you gave');
    expect(errors).toEqual([]);
    await page.close();
  }, 180_000);
});
