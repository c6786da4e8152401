/**
 * A large capture (12 MB, 400,000 lines: the host board's own output, many power-ups end to
 * end) replays without holding the page's main thread: it is read in a worker (about 5 µs a
 * line, seconds in all) and handed back a chunk per task, so no task from the click until the
 * replay runs is over 200 ms. While it is read the panel says so, and Disconnect cancels it.
 * Timed: runs alone (vitest.config.ts).
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, root, showView, startBrowserHarness, type BrowserHarness } from './harness.ts';
import { longest, longTasksSince, OBSERVE_LONG_TASKS, pageNow } from './helpers/longTasks.ts';

const MAX_TASK_MS = 200;
const text = (page: Page, id: string) => page.getByTestId(id).innerText();
const badge = async (page: Page) => (await page.getByTestId('conn-badge').textContent()) ?? '';

describe.runIf(browserTestsEnabled)('a 12 MB capture', () => {
  let harness: BrowserHarness;
  let dir: string;
  let file: string;
  let lines = 0;
  /** How long the first test's read took until its replay connected (ms), for the second test's wait. */
  let read_ms: number | undefined;

  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), 'ebike-replay-large-'));
    execFileSync('make', ['-s', '-C', `${root}native`, 'build/vboard'], { stdio: 'inherit' });
    const session = execFileSync(`${root}native/build/vboard`, ['--stdio', '--seconds', '6', '--speed', '10'], { input: '', encoding: 'latin1', stdio: ['pipe', 'pipe', 'ignore'] });
    const copies = Math.ceil(12e6 / session.length);
    lines = copies * session.split('\r\n').filter((l) => l !== '').length;
    file = join(dir, 'big.txt');
    writeFileSync(file, session.repeat(copies), 'latin1');
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  it('is read off the main thread: no task over 200 ms until it plays', async () => {
    expect(lines).toBeGreaterThan(350_000);
    const { page, errors } = await harness.openPage({ initScript: OBSERVE_LONG_TASKS });
    await showView(page, 'board');
    await page.getByTestId('replay-file').setInputFiles(file);
    await page.getByTestId('replay-speed').selectOption('1');
    const t0 = await pageNow(page);
    await page.getByTestId('board-connect').click();
    expect(await text(page, 'conn-reason')).toMatch(/^reading big\.txt \(1\d\.\d MiB\)$/);
    await expect.poll(() => badge(page), { timeout: 90_000 }).toBe('connected');
    read_ms = (await pageNow(page)) - t0;
    const tasks = await longTasksSince(page, t0);
    expect(longest(tasks)).toBeLessThan(MAX_TASK_MS);
    expect(await text(page, 'replay-note')).toMatch(/^big\.txt: the board's clock went back at lines 7\d, 1\d\d, .* …/);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('Disconnect while it is read cancels it: no replay starts afterwards', async () => {
    const { page, errors } = await harness.openPage();
    await showView(page, 'board');
    await page.getByTestId('replay-file').setInputFiles(file);
    await page.getByTestId('board-connect').click();
    expect(await badge(page)).toBe('connecting');
    await page.getByTestId('board-disconnect').click();
    expect(await badge(page)).toBe('not connected');
    // Three times what the read took in the test above (15 s without it): had it gone on, its replay would have connected by now.
    await page.waitForTimeout(read_ms === undefined ? 15_000 : Math.max(3_000, 3 * read_ms));
    expect(await badge(page)).toBe('not connected');
    expect(await text(page, 'board-source')).toBe('no board connected');
    expect(await page.getByTestId('board-connect').isEnabled()).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  });
});
