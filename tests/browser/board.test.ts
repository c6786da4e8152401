/**
 * The board panel in Chromium, offline: (a) the virtual board answers clicks and keys as
 * native/firmware.c does (expectations from the C firmware itself, built here by gcc);
 * (b) a USB board through a fake navigator.serial carrying lines made by the real codec:
 * connect, LCD, the exact bytes of a key press, telemetry, unplug and replug; (c) serial
 * text with markup stays text; (d) without Web Serial the panel says why and the ride still
 * runs; (e) the PID panel and the replay file errors (a binary file refused as such); (f) the persisted log across a reload; (g) a stall
 * the board can end reads "Standing", and a key pressed before Play says it waits for the ride's clock. Every wait polls for a condition.
 */
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { asciiBytes, encodeMessage, telemetryToSample } from '../../src/serial/codec.ts';
import type { BoardKey, BoardMessage, TelemetryMessage } from '../../src/serial/messages.ts';
import { fromCsv } from '../../src/serial/telemetryLog.ts';
import { webSerialSupport } from '../../src/serial/webSerialTransport.ts';
import { ActuatorLoop } from '../../src/sim/actuatorLoop.ts';
import { core } from '../helpers.ts';
import { wheelSpeedText } from '../../src/ui/board/boardStatusView.ts';
import { UNITS } from '../../src/ui/unitSystem.ts';
import { browserTestsEnabled, root, startBrowserHarness, type BrowserHarness, showView } from './harness.ts';
import { fakeSerialScript, NO_WEB_SERIAL_SCRIPT, type FakeBoardLines } from './helpers/fakeSerial.ts';

/** One line of fw_script's output (tests/browser/helpers/fwScript.c). */
interface FwLine {
  key: string;
  phase: 'on' | 'pass' | 'settled';
  lcd: [string, string];
  portb: number;
  mode: string;
  screen: string;
  gear: number;
  setpoint: number;
  dead: boolean;
}

const KEYS: BoardKey[] = ['1', '2', '3', '4', '5', '6', '7', '8', '9', '*', '0', '#'];
const testId = (key: BoardKey) => `key-${key === '*' ? 'star' : key === '#' ? 'hash' : key}`;
const line = (m: BoardMessage) => encodeMessage(m);
/** The virtual board (the C core in the worker) and the page negotiate EB2: its lines carry the CRC. */
const line2 = (m: BoardMessage) => encodeMessage(m, 2);

const lcdRows = (page: Page) => page.getByTestId('lcd').evaluate((el) => Array.from(el.children, (r) => r.textContent ?? ''));
const text = (page: Page, id: string) => page.getByTestId(id).innerText();
/** textContent: the badge is upper-cased by CSS, which innerText would apply. */
const badge = async (page: Page) => (await page.getByTestId('conn-badge').textContent()) ?? '';
const lamps = (page: Page) =>
  page.evaluate(() => [2, 3, 4, 5, 6, 7].map((b) => document.querySelector(`[data-testid=relay-rb${b}]`)!.getAttribute('data-on') === 'true'));
/** Relay RBn is on while PORTB bit n is 0 (native/firmware.h). */
const lampsOf = (portb: number) => [2, 3, 4, 5, 6, 7].map((b) => ((portb >> b) & 1) === 0);
const logText = (page: Page) => page.getByTestId('board-log').evaluate((el) => el.textContent ?? '');

describe.runIf(browserTestsEnabled)('the board panel in Chromium, offline', () => {
  let harness: BrowserHarness;
  let dir: string;
  let fwScript: string;

  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), 'ebike-board-'));
    fwScript = join(dir, 'fw_script');
    execFileSync('gcc', ['-O2', '-std=c11', '-Wall', '-Wextra', '-Werror', `-I${root}native`, '-o', fwScript, `${root}tests/browser/helpers/fwScript.c`, `${root}native/firmware.c`]);
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  /** What the C firmware shows for these keys (ADC bits, start gear, pot reading). */
  function firmware(adcBits: number, startGear: number, y: number, keys: string): FwLine[] {
    const out = execFileSync(fwScript, [String(adcBits), String(startGear), String(y), keys], { encoding: 'utf8' });
    return out.trimEnd().split('\n').map((l) => {
      const [key, phase, lcd0, lcd1, portb, mode, screen, gear, setpoint, dead] = l.split('|');
      return { key, phase: phase as FwLine['phase'], lcd: [lcd0, lcd1], portb: parseInt(portb, 16), mode, screen, gear: Number(gear), setpoint: Number(setpoint), dead: dead === '1' };
    });
  }

  it('(a) the virtual board answers clicks and keys as the C firmware does', async () => {
    const { page, errors } = await harness.openPage();
    await page.getByTestId('warp').selectOption('10');
    await showView(page, 'board');
    await page.getByTestId('transport-virtual').check();
    await page.getByTestId('board-connect').click();
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('connected');
    expect(await text(page, 'conn-reason')).toContain('protocol 2, CRC-16');
    expect(await page.getByTestId('firmware-in-loop').isChecked()).toBe(true);
    expect(await text(page, 'board-source')).toContain('virtual board');

    // The virtual board: 8-bit ADC, gear 3, the actuator resting on gear 3's set point.
    const keys = '152301*';
    const fw = firmware(8, 3, 100, keys);
    const settled = (k: number) => fw.filter((l) => l.phase === 'settled')[k];
    const passOf = (k: number) => fw.filter((l) => l.phase === 'pass')[k];
    const powerOn = fw[0];
    expect(await lcdRows(page)).toEqual(powerOn.lcd);
    expect(powerOn.lcd).toEqual(['1Gear 2Pwr 3Reg ', 'OFF   G3 y 100  ']);
    expect(await lamps(page)).toEqual(lampsOf(powerOn.portb));

    // The board acts at its 50 ms passes, on the ride's clock.
    await page.getByTestId('run').click();

    // On the main screen row 1 holds the live pot reading in columns 11–14; the rest is fixed.
    const expectScreen = async (want: FwLine) => {
      await expect.poll(() => lcdRows(page), { timeout: 20_000 }).toSatisfy((rows: string[]) => {
        if (rows[0] !== want.lcd[0]) return false;
        return want.screen === 'MAIN' ? rows[1].slice(0, 10) === want.lcd[1].slice(0, 10) && rows[1].slice(14) === want.lcd[1].slice(14) : rows[1] === want.lcd[1];
      });
      await expect.poll(() => text(page, 'board-mode')).toBe(want.dead ? 'WAIT' : want.mode);
      await expect.poll(() => lamps(page)).toEqual(lampsOf(want.portb));
      expect(await text(page, 'board-gear')).toBe(String(want.gear));
      expect(await text(page, 'board-screen')).toBe(want.screen);
      await expect.poll(() => text(page, 'board-setpoint')).toBe(String(want.setpoint));
    };

    // 1 (click): the gear screen.
    await page.getByTestId(testId('1')).click();
    await expectScreen(settled(0));
    expect(settled(0).lcd[0]).toBe('Gear 1-9 *:back ');
    // 5 (keyboard, focus on the panel's keypad): gear 5 and back to main; the pot moves to 150.
    await page.keyboard.press('5');
    await expectScreen(settled(1));
    const target = settled(1).setpoint;
    const yOf = (rows: string[]) => Number(rows[1].slice(10, 14));
    await expect.poll(async () => Math.abs(yOf(await lcdRows(page)) - target), { timeout: 20_000 }).toBeLessThanOrEqual(0.02 * Math.abs(target - 100));
    await expect.poll(() => text(page, 'board-position').then(Number)).toBeGreaterThan(100);
    // 2 (click): POWER; RB2–RB4 on.
    await page.getByTestId(testId('2')).click();
    await expectScreen(settled(2));
    expect(settled(2).mode).toBe('POWER');
    // 3 (numpad): REGEN after the relay dead time (every relay open meanwhile); RB5–RB7 on.
    await page.keyboard.press('Numpad3');
    await expectScreen(settled(3));
    expect(settled(3).mode).toBe('REGEN');
    const wait = passOf(3);
    expect(wait.dead && wait.lcd[1].startsWith('WAIT')).toBe(true);
    // The board reports the dead time (M with wait 1) as the firmware's pass right after the key has it.
    const waitLine = line2({ type: 'mode', mode: wait.mode as 'REGEN', portb: wait.portb, screen: wait.screen as 'MAIN', wait: true }).trimEnd();
    // 0: OFF, every relay open.
    await page.getByTestId(testId('0')).click();
    await expectScreen(settled(4));
    expect(lampsOf(settled(4).portb).some(Boolean)).toBe(false);
    // 1 then * (keyboard): the gear screen and back.
    await page.getByTestId(testId('1')).click();
    await expectScreen(settled(5));
    await page.keyboard.press('*');
    await expectScreen(settled(6));

    // Keys typed into a field are the field's, even inside the board panel.
    await page.getByTestId('pid-kd').focus();
    await page.keyboard.press('7');
    await page.getByTestId(testId('#')).click();
    const echo = (k: BoardKey) => line2({ type: 'key', key: k, source: 'R' }).trimEnd();
    await expect.poll(() => logText(page)).toContain(echo('#'));
    expect(await page.getByTestId('pid-kd').inputValue()).toContain('7');

    // The whole session is in the persisted log: every key went out as a K line and came back
    // as the board's echo, in order; the 7 typed into the field never went out.
    const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('log-download').click()]);
    const csv = readFileSync(await download.path(), 'utf8');
    expect(csv.split('\r\n')[0]).toBe('time_ms,direction,type,raw,battery_v,battery_a,wheel_speed_mps,pot_adc,lcd_row,lcd_text');
    const records = fromCsv(csv);
    const raw = (direction: 'in' | 'out') => records.filter((r) => r.direction === direction).map((r) => r.raw);
    let at = 0;
    for (const k of [...keys, '#'] as BoardKey[]) {
      const sent = records.findIndex((r, i) => i >= at && r.direction === 'out' && r.raw === line2({ type: 'key', key: k }).trimEnd());
      const back = records.findIndex((r, i) => i > sent && r.direction === 'in' && r.raw === echo(k));
      expect(sent, `K ${k} sent`).toBeGreaterThanOrEqual(at);
      expect(back, `K ${k} echoed`).toBeGreaterThan(sent);
      at = back;
    }
    expect(raw('out')).not.toContain(line2({ type: 'key', key: '7' }).trimEnd());
    expect(raw('in')).toContain(waitLine);
    expect(errors).toEqual([]);
    await page.close();
  });

  /** The fake USB board's lines, made by the real codec in this process. */
  function fakeBoard(hello: string, lcd: [string, string]): { lines: FakeBoardLines; telemetry: TelemetryMessage } {
    const telemetry: TelemetryMessage = { type: 'telemetry', seq: 0, t_ms: 1000, vbat_adc: 853, ibat_adc: 600, hall_period_us: 500_000, pot_adc: 412, rx_bad: 0 };
    const state: BoardMessage[] = [
      { type: 'hello', version: 1, board: hello, adc_bits: 10, period_ms: 50 },
      { type: 'lcd', row: 0, text: lcd[0] },
      { type: 'lcd', row: 1, text: lcd[1] },
      { type: 'mode', mode: 'POWER', portb: 0xe3, screen: 'MAIN', wait: false },
      { type: 'gear', gear: 4, setpoint_adc: 500, position_adc: 412 },
    ];
    return {
      telemetry,
      lines: {
        state: state.map(line),
        telemetry: Array.from({ length: 20 }, (_, k) => line({ ...telemetry, seq: k, t_ms: 1000 + 100 * k })),
        echo: Object.fromEntries(KEYS.map((k) => [k, line({ type: 'key', key: k, source: 'R' })])),
      },
    };
  }

  it('(b) a USB board through Web Serial: connect, LCD, key bytes, telemetry, unplug and replug', async () => {
    const { lines, telemetry } = fakeBoard('Fake USB board', ['Fake LCD row 0', 'USB  G4 y 412']);
    const { page, errors } = await harness.openPage({ initScript: fakeSerialScript(lines) });
    await showView(page, 'board');
    expect(await page.getByTestId('transport-usb').isDisabled()).toBe(false);
    await page.getByTestId('transport-usb').check();
    await page.getByTestId('board-connect').click();
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('connected');
    expect(await page.evaluate(() => (window as unknown as { __fakeSerial: { state: { openOptions: { baudRate: number } } } }).__fakeSerial.state.openOptions.baudRate)).toBe(115200);
    await expect.poll(() => lcdRows(page)).toEqual(['Fake LCD row 0  ', 'USB  G4 y 412   ']);
    expect(await text(page, 'board-source')).toContain('USB board');
    expect(await text(page, 'board-source')).toContain('Fake USB board');
    await expect.poll(() => text(page, 'board-mode')).toBe('POWER');
    expect(await lamps(page)).toEqual(lampsOf(0xe3));
    expect(await text(page, 'board-gear')).toBe('4');

    // A key click sends exactly the codec's K line.
    await page.getByTestId(testId('7')).click();
    const want = Array.from(asciiBytes(encodeMessage({ type: 'key', key: '7' })));
    const written = () => page.evaluate(() => (window as unknown as { __fakeSerial: { state: { written: number[][] } } }).__fakeSerial.state.written);
    await expect.poll(written).toContainEqual(want);
    // ... and the page sent Q on connect.
    expect(await written()).toContainEqual(Array.from(asciiBytes(encodeMessage({ type: 'query' }))));
    await expect.poll(() => logText(page)).toContain('key 7 (from the page)');

    // Telemetry in the readouts (scaled as the codec scales it) and on the chart.
    const s = telemetryToSample(telemetry);
    await expect.poll(() => text(page, 'board-battery-v')).toBe(s.battery_v.toFixed(2));
    expect(await text(page, 'board-battery-a')).toBe(s.battery_a.toFixed(2));
    // In the page's units (imperial by default), to a tenth.
    expect(await text(page, 'board-wheel-speed')).toBe(wheelSpeedText(s.wheel_speed_mps, UNITS.imperial));
    expect(await text(page, 'board-wheel-speed')).toMatch(/^\d+\.\d mph$/);
    await expect
      .poll(() => page.getByTestId('board-telemetry-plot').evaluate((el) => ((el as unknown as { data?: { y: number[] }[] }).data?.[0]?.y.length ?? 0)))
      .toBeGreaterThan(2);

    // Digital twin: the ride takes the board's gear (pot 412 of 1023, board.h's ratio map) and mode,
    // and the live charts overlay the measured battery voltage and current.
    await page.getByTestId('digital-twin').check();
    const ratio = 1.2 + ((412 / 4 - 50) / (250 - 50)) * (4.6 - 1.2);
    await expect.poll(() => text(page, 'board-cvt-ratio')).toBe(ratio.toFixed(2));
    await page.getByTestId('run').click();
    await showView(page, 'ride');
    const measured = () =>
      page.getByTestId('plot-live').evaluate((el) => {
        // By name: the road model charts more channels than the thesis plant, so the indices move.
        const data = (el as unknown as { data: { name: string; y: number[] }[] }).data;
        const named = data.filter((t) => t.name.endsWith(', measured'));
        return { traces: named.length, v: data.find((t) => t.name === 'battery (V), measured')?.y ?? [], a: data.find((t) => t.name === 'current (A), measured')?.y ?? [] };
      });
    await expect.poll(async () => (await measured()).v.length, { timeout: 20_000 }).toBeGreaterThan(0);
    const m = await measured();
    expect(m.traces).toBe(2);
    expect(m.v.every((v) => v === s.battery_v) && m.a.every((a) => a === s.battery_a)).toBe(true);
    await page.getByTestId('pause').click();

    // Unplug: the disconnect event and a failing read; the badge says lost, then reconnecting.
    await page.evaluate(() => (window as unknown as { __fakeSerial: { unplug(): void } }).__fakeSerial.unplug());
    await expect.poll(() => badge(page), { timeout: 10_000 }).toMatch(/^(lost|reconnecting)$/);
    await expect.poll(() => badge(page), { timeout: 10_000 }).toBe('reconnecting');
    expect(await text(page, 'conn-reason')).toMatch(/unplugged|disconnected/);
    // Replug: getPorts() lists the port again and the connection finds it within 10 s.
    const opens = await page.evaluate(() => (window as unknown as { __fakeSerial: { state: { opens: number } } }).__fakeSerial.state.opens);
    await page.evaluate(() => (window as unknown as { __fakeSerial: { replug(): void } }).__fakeSerial.replug());
    await expect.poll(() => badge(page), { timeout: 10_000 }).toBe('connected');
    expect(await page.evaluate(() => (window as unknown as { __fakeSerial: { state: { opens: number } } }).__fakeSerial.state.opens)).toBe(opens + 1);

    // Disconnect: back to no board.
    await showView(page, 'board');
    await page.getByTestId('board-disconnect').click();
    await expect.poll(() => badge(page)).toBe('not connected');
    expect(await text(page, 'board-source')).toBe('no board connected');
    expect(await lcdRows(page)).toEqual([' '.repeat(16), ' '.repeat(16)]);

    // "Replay this log" plays the session back (as fast as possible): the fake board's LCD again.
    await page.getByTestId('replay-speed').selectOption('max');
    await page.getByTestId('log-replay').click();
    await expect.poll(() => lcdRows(page)).toEqual(['Fake LCD row 0  ', 'USB  G4 y 412   ']);
    expect(await text(page, 'board-source')).toContain('replay of this log');
    await expect.poll(() => badge(page)).toBe('disconnected');
    expect(await page.getByTestId(testId('1')).isDisabled()).toBe(true);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('(c) markup in serial text stays text: LCD, board name and log', async () => {
    const payload = '<img src=x onerror=alert(1)>';
    // The golden fixture says whether a 28-character L row is valid EB1; the codec is tested against it.
    const golden = readFileSync(`${root}tests/fixtures/serial/golden.txt`, 'utf8').split('\n').find((l) => l.includes('%3Cimg src=x onerror=alert(1)%3E'))!;
    const longLine = golden.slice(golden.indexOf('$EBL')).split(' | ')[0];
    expect(longLine).toMatch(/^\$EBL,1,%3Cimg src=x onerror=alert\(1\)%3E\*[0-9A-F]{2}$/);
    const { lines } = fakeBoard(payload, [payload.slice(0, 16), 'waiting']);
    const { page, errors } = await harness.openPage({ initScript: fakeSerialScript(lines) });
    const dialogs: string[] = [];
    page.on('dialog', (d) => {
      dialogs.push(d.message());
      void d.dismiss();
    });
    const images = () => page.evaluate(() => document.querySelectorAll('img').length);
    const before = await images();
    await showView(page, 'board');
    await page.getByTestId('transport-usb').check();
    await page.getByTestId('board-connect').click();
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('connected');
    await expect.poll(() => lcdRows(page)).toEqual([payload.slice(0, 16), 'waiting'.padEnd(16)]);
    expect(await text(page, 'board-source')).toContain(payload);
    // The whole payload as one row: the LCD shows the 16 characters it has cells for (the row's
    // title the rest), the log all of it; or, if EB1 refused it, the log says it was dropped.
    await page.evaluate((l) => (window as unknown as { __fakeSerial: { send(l: string): void } }).__fakeSerial.send(l + '\r\n'), longLine);
    if (golden.startsWith('ok ')) {
      await expect.poll(() => lcdRows(page)).toEqual([payload.slice(0, 16), payload.slice(0, 16)]);
      expect(await page.getByTestId('lcd-row-1').getAttribute('title')).toBe(payload);
      await expect.poll(() => logText(page)).toContain(`LCD row 1: '${payload}'`);
    } else {
      await expect.poll(() => logText(page)).toContain('dropped (range)');
    }
    const log = await logText(page);
    expect(log).toContain(`board '${payload}'`);
    expect(log).toContain(`LCD row 0: '${payload.slice(0, 16)}'`);
    expect(await page.getByTestId('board-panel').locator('img').count()).toBe(0);
    expect(await images()).toBeLessThanOrEqual(before);
    expect(dialogs).toEqual([]);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('(d) without Web Serial the panel says why, and the ride and the virtual board still run', async () => {
    const { page, errors } = await harness.openPage({ initScript: NO_WEB_SERIAL_SCRIPT });
    const expected = webSerialSupport({ navigator: {}, isSecureContext: true });
    expect(expected.ok).toBe(false);
    await showView(page, 'board');
    expect(await page.getByTestId('transport-usb').isDisabled()).toBe(true);
    expect(await text(page, 'usb-support')).toBe(expected.ok ? '' : expected.message);
    expect(await page.getByTestId('transport-virtual').isDisabled()).toBe(false);
    expect(await page.getByTestId('transport-replay').isDisabled()).toBe(false);
    // Before any board, the telemetry chart says what fills it instead of standing as a blank box.
    const placeholder = () => page.getByTestId('board-telemetry-plot').evaluate((el) => getComputedStyle(el, '::before').content);
    expect(await placeholder()).toMatch(/^"No telemetry yet: connect a board \(USB\), start the virtual board, or replay a log\."$/);
    await showView(page, 'ride');
    await page.getByTestId('to-end').click();
    await page.getByText('Ride ended').waitFor({ timeout: 60_000 });
    expect(Number((await text(page, 'readout-distance')).split(' ')[0])).toBeGreaterThan(0);
    await showView(page, 'board');
    await page.getByTestId('transport-virtual').check();
    await page.getByTestId('board-connect').click();
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('connected');
    await expect.poll(() => lcdRows(page)).toEqual(firmware(8, 3, 100, '')[0].lcd);
    // Once the board streams, the chart is drawn and the note is gone.
    await expect.poll(placeholder, { timeout: 20_000 }).toBe('none');
    expect(errors).toEqual([]);
    await page.close();
  });

  it('(f) the log survives a reload: the restored lines come first and the whole log stays in time order', async () => {
    const { page, errors } = await harness.openPage();
    const csvNow = async () => {
      await showView(page, 'board');
      const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('log-download').click()]);
      return fromCsv(readFileSync(await download.path(), 'utf8'));
    };
    const session = async () => {
      await showView(page, 'board');
      await page.getByTestId('transport-virtual').check();
      await page.getByTestId('board-connect').click();
      await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('connected');
      await page.getByTestId('run').click();
      await expect.poll(async () => (await logText(page)).includes('$EBT,'), { timeout: 20_000 }).toBe(true);
      await page.getByTestId('pause').click();
    };
    await session();
    const first = await csvNow();
    expect(first.length).toBeGreaterThan(5);
    // The log writes to IndexedDB in batches a quarter second apart; a reload before the last
    // batch lands may lose it (the page also flushes on pagehide, best effort), so wait for it.
    const stored = () =>
      page.evaluate(`new Promise((resolve) => {
        const req = indexedDB.open('ebike-serial-log');
        req.onsuccess = () => {
          const all = req.result.transaction('batches', 'readonly').objectStore('batches').getAll();
          all.onsuccess = () => { resolve(all.result.reduce((n, row) => n + row.r.length, 0)); req.result.close(); };
        };
      })`);
    await expect.poll(stored, { timeout: 10_000 }).toBe(first.length);
    await page.reload();
    await page.getByText('Ready').first().waitFor({ timeout: 60_000 });
    await expect.poll(() => text(page, 'log-note'), { timeout: 20_000 }).toContain('restored from browser storage');
    // The log view shows the stored log's last lines again, with a note saying where they came from.
    await expect.poll(() => logText(page)).toContain(first.at(-1)!.raw);
    expect(await logText(page)).toContain(`above: the last ${Math.min(200, first.length)} of ${first.length} lines restored from browser storage`);
    await session();
    // fromCsv refuses a log whose times go back: this one parses, so it is in order.
    const both = await csvNow();
    expect(both.length).toBeGreaterThan(first.length);
    expect(both.slice(0, first.length)).toEqual(first);
    expect(both[first.length].time_ms).toBeGreaterThan(first.at(-1)!.time_ms);
    // Unix milliseconds: the CSV says when each line came.
    expect(Math.abs(both.at(-1)!.time_ms - Date.now())).toBeLessThan(60_000);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('(g) a stall the board can end is "Standing", never "Ride ended"; keys before Play say they wait for the ride\'s clock', async () => {
    const { page, errors } = await harness.openPage();
    const status = () => page.locator('#status').innerText();
    const rideTime_s = async () => {
      const [min, sec] = (await text(page, 'readout-time')).split(':').map(Number);
      return 60 * min + sec;
    };
    await page.getByTestId('warp').selectOption('100');
    await showView(page, 'board');
    await page.getByTestId('transport-virtual').check();
    await page.getByTestId('board-connect').click();
    await expect.poll(() => badge(page), { timeout: 20_000 }).toBe('connected');
    // Power-on: the relays are open, so the bike stands; the ride has not ended.
    await expect.poll(status, { timeout: 20_000 }).toMatch(/^Standing at 0:00\.00: the board's relays have the drive off \(press 2, Pwr/);
    expect(await text(page, 'keypad-note')).toBe('');
    // A key before Play: sent, and the keypad says at once that it waits for the ride's clock.
    await page.getByTestId('key-2').click();
    await expect.poll(() => text(page, 'keypad-note')).toBe("Key 2 sent and waiting: the board runs on the ride's clock and reads it at its next 50 ms pass once the ride plays. Press Play.");
    await expect.poll(() => logText(page)).toContain('$EBK,2');
    expect(await text(page, 'board-mode')).toBe('OFF'); // not acted on yet
    await page.getByTestId('run').click();
    // Playing, the waiting key acts: power, riding, the note gone.
    await expect.poll(() => text(page, 'board-mode'), { timeout: 20_000 }).toBe('POWER');
    await expect.poll(status, { timeout: 20_000 }).toBe('Riding at 100× …');
    expect(await text(page, 'keypad-note')).toBe('');
    await expect.poll(() => page.getByTestId('readout-speed').innerText(), { timeout: 20_000 }).not.toMatch(/^0\.00 /);
    // Key 0 opens the relays while playing: the bike coasts down and stands, and the clock runs on.
    await page.getByTestId('key-0').click();
    expect(await text(page, 'keypad-note')).toBe(''); // playing: the key acts at once
    await expect.poll(status, { timeout: 60_000 }).toBe("Standing: the board's relays have the drive off (press 2, Pwr, on the board's keypad for power); the ride's clock runs on at 100×.");
    const standing_s = await rideTime_s();
    await expect.poll(rideTime_s, { timeout: 20_000 }).toBeGreaterThan(standing_s + 5);
    expect(await status()).toMatch(/^Standing: /);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('(e) the PID panel: thesis presets from the wasm loop, bad gains named; replay errors name the line', async () => {
    const { page, errors } = await harness.openPage();
    const loop = new ActuatorLoop(core);
    const thesis = { adcBits: 8, from_adc: 100, to_adc: 150 } as const;
    const sets = [
      { id: 'open', kp: 1, ki: 0, kd: 0 },
      { id: 'p10', kp: 10, ki: 0, kd: 0 },
      { id: 'p20i10', kp: 20, ki: 0.01, kd: 0 },
      { id: 'p20i1d10', kp: 20, ki: 0.001, kd: 10 },
      { id: 'p32i2d4', kp: 32, ki: 0.002, kd: 4 },
    ];
    await showView(page, 'board');
    await expect.poll(() => page.getByTestId('pid-table').locator('tbody tr').count(), { timeout: 20_000 }).toBe(6);
    for (const g of sets) {
      const r = loop.run({ ...g, ...thesis }, false).result;
      const row = await page.getByTestId(`pid-row-${g.id}`).innerText();
      expect(row).toContain(r.settling_time_s >= 30 ? '> 30 s' : `${r.settling_time_s.toFixed(2)} s`);
      expect(row).toContain(`${r.overshoot_pct.toFixed(1)} %`);
    }
    expect(await page.getByTestId('pid-row-p32i2d4').innerText()).toContain('1.21 s');
    // A preset fills the gains and plots its step.
    await page.getByTestId('pid-preset-p32i2d4').click();
    const mine = loop.run({ kp: 32, ki: 0.002, kd: 4, ...thesis }, true);
    await expect.poll(() => page.getByTestId('pid-panel').getAttribute('data-settling-s')).toBe(String(mine.result.settling_time_s));
    const plotted = await page.getByTestId('pid-plot').evaluate((el) => (el as unknown as { data: { y: number[] }[] }).data.at(-1)!.y);
    expect(plotted).toEqual(Array.from({ length: mine.series.rows }, (_, r) => mine.series.data[r * mine.series.columns.length + 2]));
    loop.destroy();
    // Bad gains: a message naming the field, and nothing breaks.
    for (const [id, value, field] of [['pid-kp', '1.5', 'Kp'], ['pid-ki', '0.0005', 'Ki'], ['pid-kd', '40000', 'Kd'], ['pid-to_adc', '300', 'To'], ['pid-kp', '', 'Kp']] as const) {
      await page.getByTestId('pid-preset-p10').click();
      await page.getByTestId('pid-to_adc').fill('150');
      await page.getByTestId('pid-to_adc').dispatchEvent('change');
      await expect.poll(() => text(page, 'pid-error')).toBe('');
      await page.getByTestId(id).fill(value);
      await page.getByTestId(id).dispatchEvent('change');
      await expect.poll(() => text(page, 'pid-error')).toMatch(new RegExp(`^${field}`));
    }
    // A capture with a broken line replays without it, as the receiver drops it; the note names the file and the line.
    const good = line({ type: 'hello', version: 1, board: 'b', adc_bits: 8, period_ms: 50 }).trimEnd();
    const file = join(dir, 'broken.txt');
    writeFileSync(file, `${good}\n$EBG,3,100*42\n`);
    await page.getByTestId('replay-file').setInputFiles(file);
    await page.getByTestId('board-connect').click();
    await expect.poll(() => text(page, 'replay-note')).toMatch(/^broken\.txt: 1 line is not valid EB1\/EB2 and skipped, as the receiver drops them \(line 2: /);
    await expect.poll(() => badge(page)).toBe('disconnected');
    // The replay is over: another file (or the same again) may be played without a Disconnect first.
    expect(await page.getByTestId('board-connect').isEnabled()).toBe(true);
    expect(await page.getByTestId('replay-file').isEnabled()).toBe(true);
    expect(await page.getByTestId('transport-virtual').isEnabled()).toBe(true);
    expect(await page.getByTestId('board-reconnect').isEnabled()).toBe(false);
    // A CSV, the page's own file, is still refused at its first bad row.
    const csv = join(dir, 'broken.csv');
    writeFileSync(csv, `time_ms,direction,raw\r\n1,in,"${good}"\r\n2,in,"$EBG,3,100*42"\r\n`);
    await page.getByTestId('replay-file').setInputFiles(csv);
    await page.getByTestId('board-connect').click();
    await expect.poll(() => text(page, 'replay-error')).toMatch(/^broken\.csv, line 3: /);
    // A binary file is refused as such, at its first binary byte, not quoted as mojibake.
    const noise = Uint8Array.from({ length: 4096 }, (_, i) => (i * 7919 + 13) % 251);
    const binary = join(dir, 'image.bin');
    writeFileSync(binary, noise);
    await page.getByTestId('replay-file').setInputFiles(binary);
    await page.getByTestId('board-connect').click();
    // Byte 0 is 13 (a carriage return, text); byte 1 is 0x97, a UTF-8 continuation byte with no lead.
    expect([noise[0], noise[1]]).toEqual([13, 0x97]);
    await expect.poll(() => text(page, 'replay-error')).toBe('image.bin, this is not a text log (binary data at byte 1)');
    // A good capture replays: the LCD shows its rows, and at its end the link is disconnected for good.
    const capture = join(dir, 'capture.txt');
    writeFileSync(capture, [good, line({ type: 'lcd', row: 0, text: 'replayed row' }).trimEnd()].join('\n') + '\n');
    await page.getByTestId('replay-file').setInputFiles(capture);
    await page.getByTestId('board-connect').click();
    await expect.poll(() => lcdRows(page)).toEqual(['replayed row    ', ' '.repeat(16)]);
    await expect.poll(() => badge(page)).toBe('disconnected');
    expect(await text(page, 'conn-reason')).toContain('replay of capture.txt');
    expect(errors).toEqual([]);
    await page.close();
  });
});
