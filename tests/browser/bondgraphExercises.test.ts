/**
 * The bond-graph exercises in real Chromium, offline: one exercise answered wrongly and then
 * rightly (a causal stroke and an equation), the hint carrying the CLI's own SCAP log line for
 * that bond, the stroke drawn once it is right, the progress kept across a reload, and a corrupt
 * progress store named in a notice and backed up, not lost. Skipped where Chromium is missing,
 * except under CI.
 */
import { execFile } from 'node:child_process';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, root, startBrowserHarness, type BrowserHarness } from './harness.ts';

interface CliDerive {
  log: { step: string; bond: number; element: string; explanation: string }[];
  causalStrokes: { bond: number; strokeAt: string }[];
}

function cliDerive(file: string): Promise<CliDerive> {
  return new Promise((resolve, reject) => {
    execFile('npx', ['tsx', 'src/cli/bondgraph.ts', 'derive', file, '--json'], { cwd: root, encoding: 'utf8' }, (error, out) => (error ? reject(error) : resolve(JSON.parse(out))));
  });
}

const KEY = 'ebike-bondgraph-exercises';
const BACKUP = 'ebike-bondgraph-exercises.unreadable';

async function openExercises(page: Page): Promise<void> {
  const ex = page.getByTestId('bg-exercises');
  await ex.waitFor({ timeout: 60_000 });
  await ex.scrollIntoViewIfNeeded();
  if (!(await ex.evaluate((d) => (d as HTMLDetailsElement).open))) await ex.locator('> summary').click();
  await page.getByTestId('bg-ex-answer-causality-1').waitFor({ timeout: 20_000 });
  await page.locator('[data-testid=bg-ex-svg] g[data-bond]').first().waitFor({ timeout: 20_000 });
}

describe.runIf(browserTestsEnabled)('bond-graph exercises in Chromium, offline', () => {
  let harness: BrowserHarness;
  let derive: CliDerive;

  beforeAll(async () => {
    harness = await startBrowserHarness();
    derive = await cliDerive(join(root, 'public/bondgraphs/fig4-11.json'));
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('an exercise answered wrongly then rightly, with the SCAP hint, and its progress kept after a reload', async () => {
    const { page, errors } = await harness.openPage({ waitForReady: false, path: '/?view=bondgraph' });
    await openExercises(page);
    expect(await page.getByTestId('bg-ex-select').inputValue()).toBe('dc-motor');
    const total = Number(await page.getByTestId('bg-ex-progress').getAttribute('data-total'));
    expect(total).toBe(8 + 1 + 2 + 2);
    expect(await page.getByTestId('bg-ex-progress').getAttribute('data-done')).toBe('0');
    expect(await page.locator('[data-testid=bg-ex-svg] .bg-causal-stroke').count()).toBe(0);

    // Bond 3 joins J_i and R3; the CLI says where its stroke is. First the wrong end.
    const right = derive.causalStrokes.find((s) => s.bond === 3)!.strokeAt;
    expect(right).toBe('J_i');
    await page.getByTestId('bg-ex-answer-causality-3').selectOption('R3');
    await page.getByTestId('bg-ex-check-causality-3').click();
    const feedback = page.getByTestId('bg-ex-feedback-causality-3');
    expect(await feedback.getAttribute('data-correct')).toBe('false');
    expect(await feedback.innerText()).toContain('Not this way');
    expect(await page.locator('[data-task=causality-3]').getAttribute('data-done')).toBe('false');

    // The hint is the SCAP log's line for bond 3, as the CLI prints it.
    await page.getByTestId('bg-ex-hint-causality-3').click();
    const hint = page.getByTestId('bg-ex-hinttext-causality-3');
    expect(await hint.isVisible()).toBe(true);
    const entry = derive.log.find((e) => e.bond === 3)!;
    expect(await hint.innerText()).toContain(entry.explanation);
    expect(await hint.innerText()).toMatch(/^Step \d+ of \d+ of the procedure fixes bond 3/);

    // Then the right end: accepted, and drawn on the exercise's graph at that end.
    await page.getByTestId('bg-ex-answer-causality-3').selectOption(right);
    await page.getByTestId('bg-ex-check-causality-3').click();
    expect(await feedback.getAttribute('data-correct')).toBe('true');
    expect(await page.locator('[data-task=causality-3]').getAttribute('data-done')).toBe('true');
    const stroke = page.locator('[data-testid=bg-ex-svg] g[data-bond="3"] .bg-causal-stroke');
    expect(await stroke.count()).toBe(1);
    expect(await stroke.getAttribute('data-at')).toBe(right);
    // The panel's own drawing is untouched by the exercise.
    expect(await page.locator('[data-testid=bg-svg]').count()).toBe(1);

    // An equation: a sign error refused with the numbers, then the law from the junction accepted.
    const eq = page.getByTestId('bg-ex-answer-equation-p6');
    await eq.fill('alpha*p2/LA - Rb*p6/J + e8');
    await page.getByTestId('bg-ex-check-equation-p6').click();
    const eqFeedback = page.getByTestId('bg-ex-feedback-equation-p6');
    expect(await eqFeedback.getAttribute('data-correct')).toBe('false');
    expect(await eqFeedback.innerText()).toMatch(/the expression gives .* but the derived dp6\/dt is/);
    await eq.fill('alpha·p2/LA − Rb·p6/J − e8');
    await page.getByTestId('bg-ex-check-equation-p6').click();
    expect(await eqFeedback.getAttribute('data-correct')).toBe('true');
    expect(await page.getByTestId('bg-ex-progress').innerText()).toBe(`2 of ${total} tasks done.`);
    expect(await page.getByTestId('bg-ex-counts-causality-3').innerText()).toBe('✓ done · 2 attempts · 1 hint');

    // A reload: the same exercise opens with both tasks done, their answers and counts kept.
    await page.reload();
    await openExercises(page);
    expect(await page.getByTestId('bg-ex-select').inputValue()).toBe('dc-motor');
    expect(await page.getByTestId('bg-ex-progress').innerText()).toBe(`2 of ${total} tasks done.`);
    expect(await page.locator('[data-task=causality-3]').getAttribute('data-done')).toBe('true');
    expect(await page.locator('[data-task=equation-p6]').getAttribute('data-done')).toBe('true');
    expect(await page.locator('[data-task=causality-1]').getAttribute('data-done')).toBe('false');
    expect(await page.getByTestId('bg-ex-answer-causality-3').inputValue()).toBe(right);
    expect(await page.getByTestId('bg-ex-answer-equation-p6').inputValue()).toBe('alpha·p2/LA − Rb·p6/J − e8');
    expect(await page.getByTestId('bg-ex-counts-causality-3').innerText()).toBe('✓ done · 2 attempts · 1 hint');
    expect(await page.locator('[data-testid=bg-ex-svg] g[data-bond="3"] .bg-causal-stroke').count()).toBe(1);
    expect(await page.getByTestId('bg-ex-notice').isVisible()).toBe(false);
    const stored = JSON.parse((await page.evaluate((k) => localStorage.getItem(k), KEY))!);
    expect(stored.version).toBe(1);
    expect(stored.exercises['dc-motor']['causality-3']).toEqual({ done: true, attempts: 2, hints: 1, answer: right });

    // Another exercise keeps its own progress; the textbook quarter-car opens with its graph drawn.
    await page.getByTestId('bg-ex-select').selectOption('quarter-car');
    await expect.poll(() => page.getByTestId('bg-ex-progress').getAttribute('data-total')).toBe(String(10 + 1 + 1 + 1));
    await expect.poll(() => page.locator('[data-testid=bg-ex-svg] g[data-bond]').count()).toBe(10);
    expect(await page.getByTestId('bg-ex-progress').getAttribute('data-done')).toBe('0');

    // Back on the DC motor, its two tasks are still done; starting it again takes two clicks.
    await page.getByTestId('bg-ex-select').selectOption('dc-motor');
    await expect.poll(() => page.getByTestId('bg-ex-progress').getAttribute('data-done')).toBe('2');
    await page.getByTestId('bg-ex-reset').click();
    expect(await page.getByTestId('bg-ex-progress').getAttribute('data-done')).toBe('2');
    expect(await page.getByTestId('bg-ex-reset').innerText()).toContain('Click again');
    await page.getByTestId('bg-ex-reset').click();
    await expect.poll(() => page.getByTestId('bg-ex-progress').getAttribute('data-done')).toBe('0');
    expect(JSON.parse((await page.evaluate((k) => localStorage.getItem(k), KEY))!).exercises['dc-motor']).toBeUndefined();
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a corrupt progress store is named in a notice and kept under a backup key, not lost', async () => {
    const { page, errors } = await harness.openPage({ waitForReady: false, path: '/?view=bondgraph', initScript: `if (!sessionStorage.getItem('seeded')) { sessionStorage.setItem('seeded', '1'); localStorage.setItem('${KEY}', '{"version":1,"exercises":{"dc-motor":'); }` });
    // Said before the exercises are even opened.
    const notice = page.getByTestId('bg-ex-notice');
    await page.getByTestId('bg-exercises').waitFor({ timeout: 60_000 });
    await notice.scrollIntoViewIfNeeded();
    expect(await notice.isVisible()).toBe(true);
    await openExercises(page);
    expect(await notice.innerText()).toMatch(/The saved exercise progress could not be read: it is not valid JSON .*kept unchanged under "ebike-bondgraph-exercises.unreadable"/);
    expect(await page.evaluate((k) => localStorage.getItem(k), BACKUP)).toBe('{"version":1,"exercises":{"dc-motor":');
    expect(await page.getByTestId('bg-ex-progress').getAttribute('data-done')).toBe('0');
    // Progress made now is saved afresh, and the backup stays as it was.
    await page.getByTestId('bg-ex-answer-causality-1').selectOption(derive.causalStrokes.find((s) => s.bond === 1)!.strokeAt);
    await page.getByTestId('bg-ex-check-causality-1').click();
    expect(await page.getByTestId('bg-ex-feedback-causality-1').getAttribute('data-correct')).toBe('true');
    await page.reload();
    await openExercises(page);
    expect(await page.getByTestId('bg-ex-notice').isVisible()).toBe(false);
    expect(await page.locator('[data-task=causality-1]').getAttribute('data-done')).toBe('true');
    expect(await page.evaluate((k) => localStorage.getItem(k), BACKUP)).toBe('{"version":1,"exercises":{"dc-motor":');
    expect(errors).toEqual([]);
    await page.close();
  });
});
