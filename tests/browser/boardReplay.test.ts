/**
 * Replaying real captures in the board panel (Chromium, offline). The captures are the host
 * board's own output (native/build/vboard --stdio, an EB2 board: V before its EB1 hello), cut
 * and dirtied the way a terminal capture is: `cat` started mid-line, a line of noise at the wrong
 * baud rate, the capture stopped mid-frame, the board power-cycled halfway. Each replays, with
 * the skipped lines named beside the file; none is refused whole, none waits for ever.
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, root, showView, startBrowserHarness, type BrowserHarness } from './harness.ts';

const text = (page: Page, id: string) => page.getByTestId(id).innerText();
const badge = async (page: Page) => (await page.getByTestId('conn-badge').textContent()) ?? '';
const lcdRows = (page: Page) => page.getByTestId('lcd').evaluate((el) => Array.from(el.children, (r) => r.textContent ?? ''));
/** Every state the badge shows from now on, in order (window.__states). */
const WATCH_BADGE = `(() => {
  const b = document.querySelector('[data-testid=conn-badge]');
  window.__states = [];
  new MutationObserver(() => { if (window.__states.at(-1) !== b.textContent) window.__states.push(b.textContent); }).observe(b, { childList: true, characterData: true, subtree: true });
})()`;

describe.runIf(browserTestsEnabled)('replaying real captures', () => {
  let harness: BrowserHarness;
  let dir: string;
  /** 6 s of the board at 10×, CRLF lines, as `cat` saves them: V, H, L, L, M, G, then T every 100 ms. */
  let session: string[];

  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), 'ebike-replay-'));
    execFileSync('make', ['-s', '-C', `${root}native`, 'build/vboard'], { stdio: 'inherit' });
    const out = execFileSync(`${root}native/build/vboard`, ['--stdio', '--seconds', '6', '--speed', '10'], { input: '', encoding: 'latin1', stdio: ['pipe', 'pipe', 'ignore'] });
    session = out.split('\r\n').filter((l) => l !== '');
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  async function replay(page: Page, name: string, content: string | Buffer, speed: '1' | '10' | 'max') {
    const file = join(dir, name);
    writeFileSync(file, content);
    await page.getByTestId('replay-file').setInputFiles(file);
    await page.getByTestId('replay-speed').selectOption(speed);
    await page.evaluate(WATCH_BADGE);
    await page.getByTestId('board-connect').click();
  }

  it('a dirty capture replays: a partial first line, noise and a line cut mid-frame are skipped and named', async () => {
    expect(session.slice(0, 2)).toEqual(['$EBV,2*4F', '$EBH,1,PIC16F877A ebike,8,50*61']);
    expect(session.length).toBeGreaterThan(60);
    const { page, errors } = await harness.openPage();
    await showView(page, 'board');
    const noise = Buffer.from([0xf8, 0x80, 0xfe, 0x7e, 0x1c, 0xe0, 0x80, 0x80]);
    const half = 30;
    const content = Buffer.concat([
      Buffer.from(session[0].slice(4) + '\r\n' + session.slice(1, half).join('\r\n') + '\r\n', 'latin1'),
      noise,
      Buffer.from('\r\n' + session.slice(half).join('\r\n') + '\r\n' + session[half].slice(0, 12), 'latin1'),
    ]);
    await replay(page, 'dirty.txt', content, '10');
    await expect.poll(() => text(page, 'replay-note'), { timeout: 20_000 }).toMatch(/^dirty\.txt: 3 lines are not valid EB1\/EB2 and skipped, as the receiver drops them \(line 1: ",2\*4F" .*; line 31: .*; line \d+: "\$EBT,/);
    expect(await text(page, 'replay-error')).toBe('');
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('disconnected');
    expect(await text(page, 'conn-reason')).toContain('end of the recording');
    // The keypad and "Send gains" are off during a replay, and say why.
    expect(await page.getByTestId('key-1').isDisabled()).toBe(true);
    expect(await text(page, 'keys-hint')).toBe('A replay cannot hear the page: the keypad lights the keys pressed in the recording.');
    expect(await page.getByTestId('pid-send').isDisabled()).toBe(true);
    expect(await text(page, 'pid-send-note')).toBe('A replay cannot hear the page: connect a board to send it these gains (a P line).');
    // The recording's hello connected it (a replay cannot answer the EB2 query it offers).
    expect(await page.evaluate(() => (window as unknown as { __states: string[] }).__states)).toContain('connected');
    expect(await lcdRows(page)).toEqual(['1Gear 2Pwr 3Reg ', expect.stringMatching(/^OFF {3}G3 y \d{3} {2}$/)]);
    // Every T line reaches the chart. The chart draws in batches (8 a second, src/ui/board/telemetryChart.ts),
    // so the last batch can land after the badge says disconnected: a wait for the count, not a read.
    const telemetryLines = session.filter((l) => l.startsWith('$EBT')).length;
    await expect.poll(() => page.getByTestId('board-telemetry-plot').getAttribute('data-samples'), { timeout: 10_000 }).toBe(String(telemetryLines));
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a capture across a board restart plays straight on, not 49.7 days later', async () => {
    const { page, errors } = await harness.openPage();
    await showView(page, 'board');
    // Two power-ups of the board in one file: its clock starts at 0 again halfway.
    const twice = [...session, ...session].join('\r\n') + '\r\n';
    await replay(page, 'restart.txt', twice, '10');
    await expect.poll(() => text(page, 'replay-note'), { timeout: 20_000 }).toBe(`restart.txt: the board's clock went back at line ${session.length + 7} (the board restarted): the replay goes straight on there.`);
    // 2 × 6 s of board time at 10× is 1.2 s.
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('disconnected');
    expect(await text(page, 'conn-reason')).toContain('end of the recording');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('the speed chosen mid-replay applies to the replay playing', async () => {
    const { page, errors } = await harness.openPage();
    await showView(page, 'board');
    // 20 sessions of 6 s: two minutes as recorded.
    await replay(page, 'long.txt', Array.from({ length: 20 }, () => session.join('\r\n')).join('\r\n') + '\r\n', '1');
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('connected');
    await page.getByTestId('replay-speed').selectOption('max');
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('disconnected');
    expect(await text(page, 'conn-reason')).toContain('end of the recording');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('a file with no board line is refused, quoting its first line', async () => {
    const { page } = await harness.openPage();
    await showView(page, 'board');
    // Before any board: the keypad is off and says how to turn it on.
    expect(await page.getByTestId('key-1').isDisabled()).toBe(true);
    expect(await text(page, 'keys-hint')).toBe('The keypad works once a board is connected (Connect, above): then click, or type 0–9 * #.');
    await replay(page, 'notes.txt', 'my ride on Sunday\nbattery felt weak\n', '1');
    await expect.poll(() => text(page, 'replay-error')).toMatch(/^notes\.txt holds no lines from a board \(line 1: "my ride on Sunday" is not valid EB1\/EB2/);
    expect(await badge(page)).toBe('not connected');
    await page.close();
  });
});
