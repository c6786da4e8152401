/**
 * The board panel: a connected board (the virtual one in the ride, a USB board through Web
 * Serial, or a replayed log) with its LCD and keypad mirrored, its relays, mode and gear,
 * its telemetry charted and logged; firmware in the loop; the digital twin; and the CVT
 * PID step response. This file wires the views (one concept each, beside it) to the serial
 * link (src/serial/connection.ts) and to the ride (SimClient, the snapshot bus). It owns
 * no physics: the board, the firmware and the loop are C, in wasm.
 */
import { Plotly } from '../plotly.ts';
import { parseLine, telemetryToSample } from '../../serial/codec.ts';
import { Connection, type ConnectionOptions, type ConnectionState } from '../../serial/connection.ts';
import type { BoardKey, TelemetrySample } from '../../serial/messages.ts';
import { MAX_REPLAY_GAP_MS, REPLAY_BRIDGE_MS, ReplayTransport, type ReplaySpeed } from '../../serial/replayTransport.ts';
import type { LogRecord } from '../../serial/telemetryLog.ts';
import { errorText, type SerialTransport } from '../../serial/transport.ts';
import { VirtualTransport } from '../../serial/virtualTransport.ts';
import { requestWebSerialPort, WebSerialTransport, webSerialSupport, type SupportedBaud } from '../../serial/webSerialTransport.ts';
import { kiMilli } from '../../sim/actuatorLoop.ts';
import { outputId } from '../../sim/plant.ts';
import { boardMapping, type BoardMapping } from '../../sim/board.ts';
import { loadEbikeBrowser } from '../../sim/wasm/loadBrowser.ts';
import type { SimClient } from '../../sim/worker/simClient.ts';
import type { LiveCharts, MeasuredSample } from '../liveCharts.ts';
import type { RideObservers } from '../snapshotBus.ts';
import { BoardLog } from './boardLog.ts';
import { applyMessage, emptyBoardState, type BoardState } from './boardState.ts';
import { BoardStatusView } from './boardStatusView.ts';
import { ConnectionPanel, type TransportChoice } from './connectionPanel.ts';
import { h } from './dom.ts';
import { downloadText } from '../dom.ts';
import { FirmwareToggle } from './firmwareToggle.ts';
import { Keypad } from './keypad.ts';
import { LcdView } from './lcdView.ts';
import { LogFileReader } from './logFileClient.ts';
import { lcdLegend } from './lcdLegend.ts';
import { LOG_ROWS, LogView } from './logView.ts';
import { describeMessage } from './messageText.ts';
import { PidPanel } from './pidPanel.ts';
import { TelemetryChart } from './telemetryChart.ts';
import { twinInputs, type TwinInputs } from './twinInputs.ts';
import { TwinToggle } from './twinToggle.ts';
import { virtualBoardLink } from './virtualBoardLink.ts';
import { keyWaitText } from './keyWait.ts';
import { isTerminalStatus } from '../rideStatusText.ts';
import type { Units } from '../unitSystem.ts';
import type { MountView } from '../shell/context.ts';

export interface BoardPanelDeps {
  client: SimClient;
  /** The page's bus (the view context's): snapshots and status of the ride. */
  bus: RideObservers;
  /** The dashboard's live charts, for the digital twin's measured overlay. */
  charts?: LiveCharts;
  /** The page's units, for the board's wheel speed. */
  units?: () => Units;
  /** Settles when the PID step responses (the actuator loop's runs and their chart) may run: the ride
   * ready or the Board view shown (mountBoardPanel; default: at once). */
  firstShown?: Promise<void>;
}

/**
 * The virtual board's clock is the ride's: while the ride is paused or over it is silent,
 * and that is not a loss. Its link has no cable to pull, so the watchdog waits a day.
 */
const VIRTUAL_LINE_TIMEOUT_MS = 24 * 3600 * 1000;
/** The twin sends the plant new inputs at most this often. */
const TWIN_INPUT_INTERVAL_MS = 100;
const TWIN_OVERLAY_INTERVAL_MS = 250;

const KEYS_HINT = 'Keys: click, or type 0–9 * # while the pointer is over this panel or it has the focus.';
const IDLE_KEYS_HINT = 'The keypad works once a board is connected (Connect, above): then click, or type 0–9 * #.';
const REPLAY_KEYS_HINT = 'A replay cannot hear the page: the keypad lights the keys pressed in the recording.';

const SOURCE_TEXT: Record<TransportChoice, string> = { virtual: 'virtual board (in this page)', usb: 'USB board (Web Serial)', replay: 'replay' };

/** The view contract (src/ui/shell/context.ts): mount, and the function that takes it all down again. */
export const mountBoardPanel: MountView = (el, ctx) => {
  // The PID step responses (the actuator loop's runs and their chart, ~0.15 s of the main thread) wait
  // for the ride to be ready or for this view to be shown, whichever comes first: not the page's load.
  const stops: (() => void)[] = [];
  const stopAll = () => stops.splice(0).forEach((stop) => stop());
  const firstShown = new Promise<void>((resolve) => {
    const go = () => {
      resolve();
      queueMicrotask(stopAll);
    };
    stops.push(ctx.bus.observeShown((view) => view === 'board' && go()));
    stops.push(ctx.bus.observeStatusLine((line) => line.text.startsWith('Ready') && go()));
  });
  const panel = new BoardPanel(el, { client: ctx.client, bus: ctx.bus, charts: ctx.ride.charts, units: ctx.units, firstShown });
  return () => {
    stopAll();
    panel.dispose();
  };
};

export class BoardPanel {
  private readonly client: SimClient;
  private readonly charts: LiveCharts | undefined;
  private readonly lcd = new LcdView();
  private readonly keypad: Keypad;
  private readonly status: BoardStatusView;
  private readonly conn: ConnectionPanel;
  private readonly firmware: FirmwareToggle;
  private readonly twin: TwinToggle;
  private readonly chart: TelemetryChart;
  private readonly logView = new LogView();
  private readonly fileReader = new LogFileReader();
  private readonly boardLog: BoardLog;
  private readonly pid: PidPanel;
  private readonly source: HTMLElement;
  private readonly logNote: HTMLElement;
  private mapping: BoardMapping | undefined;
  private readonly clockNote: HTMLElement;
  /** At the keypad: what became of a key pressed while the virtual board's clock stands. */
  private readonly keyNote: HTMLElement;
  /** Under the keypad: how to use it, or why it is off. */
  private readonly keysHint: HTMLElement;
  private playing = false;
  private rideOver = false;
  /** Keys sent to the virtual board while the ride is paused, waiting for its next pass. */
  private waitingKeys: BoardKey[] = [];

  private link: Connection | undefined;
  /** Counts Connect and Disconnect presses: what an earlier press still awaits (a port, a file) is dropped. */
  private attempt = 0;
  private linkKind: TransportChoice | undefined;
  private replayName = '';
  /** The replay playing now, so the speed chosen mid-way applies to it. */
  private replay: ReplayTransport | undefined;
  private board: BoardState = emptyBoardState();
  private firmwareAttached = false;
  private cvtRatio: number | undefined;
  private ride = { time_s: 0, distance_m: 0 };
  private twinOn = false;
  private twinSent: TwinInputs = {};
  private twinTimer = 0;
  private overlay: MeasuredSample[] = [];
  private overlayTimer = 0;
  private renderFrame = 0;
  private readonly bus: RideObservers;
  private readonly unsubscribe: (() => void)[] = [];

  constructor(private readonly el: HTMLElement, deps: BoardPanelDeps) {
    this.status = new BoardStatusView(deps.units);
    this.client = deps.client;
    this.bus = deps.bus;
    this.charts = deps.charts;
    // Focusable, so the keyboard reaches the keypad after a click anywhere on the panel.
    el.tabIndex = -1;
    this.keypad = new Keypad(el, (key) => this.pressKey(key));
    const support = webSerialSupport();
    this.conn = new ConnectionPanel(support.ok ? { ok: true } : support, {
      onConnect: (choice) => this.connect(choice),
      onReconnect: () => this.link?.reconnect(),
      onDisconnect: () => void this.disconnect(),
    });
    this.firmware = new FirmwareToggle((on) => void this.setFirmware(on));
    this.twin = new TwinToggle((on) => this.setTwin(on));
    const plot = h('div', { class: 'board-telemetry-plot', 'data-testid': 'board-telemetry-plot' });
    const chartNote = h('p', { class: 'hint', 'data-testid': 'telemetry-chart-note', 'aria-live': 'polite' });
    this.chart = new TelemetryChart(plot, (text) => (chartNote.textContent = text));
    this.logNote = h('p', { class: 'hint', 'data-testid': 'log-note', 'aria-live': 'polite' });
    this.clockNote = h('p', { class: 'hint', 'data-testid': 'board-clock-note', 'aria-live': 'polite' });
    this.keysHint = h('p', { class: 'hint', 'data-testid': 'keys-hint', text: IDLE_KEYS_HINT });
    this.keyNote = h('p', { class: 'keypad-note', 'data-testid': 'keypad-note', role: 'status', 'aria-live': 'polite' });
    this.boardLog = new BoardLog((text) => (this.logNote.textContent = text));
    // The speed is the replay's, not only its start's: a long log played as recorded can be hurried along.
    this.conn.replaySpeed.addEventListener('change', () => {
      const v = this.conn.replaySpeed.value;
      if (this.replay?.isOpen) this.replay.setSpeed(v === 'max' ? 'max' : Number(v));
    });
    void this.boardLog.ready.then(() => this.showRestoredLog());
    const core = loadEbikeBrowser();
    this.pid = new PidPanel(core, deps.firstShown);
    // The twin maps what a board reports with board.h's own C, from the page's wasm.
    void core.then((c) => (this.mapping = boardMapping(c)), () => undefined);
    this.pid.setSendGains(undefined);
    this.source = h('span', { class: 'board-source', 'data-testid': 'board-source', 'data-source': 'none', text: 'no board connected' });

    const button = (testid: string, text: string, onClick: () => void) => {
      const b = h('button', { type: 'button', class: 'secondary', 'data-testid': testid, text });
      b.addEventListener('click', onClick);
      return b;
    };
    el.replaceChildren(
      h('div', { class: 'board-head' }, h('h2', { text: 'Board: the PIC16F877A prototype' }), this.source),
      h('div', { class: 'board-grid' },
        this.conn.el,
        h('div', { class: 'board-face', 'aria-label': 'Board LCD, keypad and relays' },
          this.lcd.el, lcdLegend(), this.keypad.el, this.keyNote,
          this.keysHint,
          this.clockNote,
          this.status.el),
        h('div', { class: 'board-monitor' },
          h('h3', { text: 'Telemetry (board clock)' }), plot, chartNote,
          this.twin.el,
          h('h3', { text: 'Serial log (last 200 lines)' }), this.logView.el,
          h('div', { class: 'log-buttons' },
            button('log-download', 'Download log as CSV', () => this.downloadLog()),
            button('log-replay', 'Replay this log', () => void this.replayLog()),
            button('log-clear', 'Clear log', () => void this.clearLog())),
          this.logNote)),
      this.firmware.el,
      this.pid.el,
    );

    this.unsubscribe.push(deps.bus.observeSnapshots((snap) => {
      this.ride = { time_s: snap.outputs[outputId('time_s')], distance_m: snap.outputs[outputId('distance_m')] };
      if (snap.board) {
        this.cvtRatio = snap.board.cvt_ratio;
        this.scheduleRender();
      }
    }));
    this.unsubscribe.push(deps.bus.observeStatus((s) => {
      this.playing = s.playing;
      this.rideOver = isTerminalStatus(s.plantStatus);
      // Playing, the board reads the waiting keys at its next pass: the note has done its job.
      if (s.playing) this.showWaitingKeys([]);
      this.showClockNote();
      const attached = s.firmware !== undefined;
      if (attached !== this.firmwareAttached) this.onFirmwareChanged(attached);
    }));
    this.showSource();
    this.onLinkState('idle', 'not connected');
  }

  /** Closes the link and stops every observer, timer and document listener the panel started. */
  dispose(): void {
    for (const stop of this.unsubscribe.splice(0)) stop();
    const link = this.link;
    this.link = undefined;
    if (link && link.state !== 'idle') void link.close();
    clearTimeout(this.twinTimer);
    clearTimeout(this.overlayTimer);
    cancelAnimationFrame(this.renderFrame);
    this.keypad.dispose();
    this.fileReader.stop();
    this.boardLog.dispose();
    // Plotly's responsive charts (telemetry, PID step) each listen to the window's resize.
    for (const plot of this.el.querySelectorAll<HTMLElement>('.js-plotly-plot')) Plotly.purge(plot);
    this.el.replaceChildren();
  }

  // ---- connecting ---------------------------------------------------------------------

  private connect(choice: TransportChoice): void {
    if (this.link && this.link.state !== 'idle' && this.link.state !== 'error' && !this.link.final) return;
    // A file still being read, or a port still being chosen, must not start over the link chosen now.
    this.fileReader.stop();
    const attempt = ++this.attempt;
    this.dropLink();
    if (choice === 'usb') {
      // Web Serial opens its port chooser only inside the click, before any await.
      const baudRate = Number(this.conn.baud.value) as SupportedBaud;
      const picked = requestWebSerialPort();
      this.conn.showState('connecting', 'choose the port in the browser’s dialog');
      picked.then(
        (port) => attempt === this.attempt && this.start(new WebSerialTransport(port, { baudRate }), 'usb'),
        (e: Error) => attempt === this.attempt && this.conn.showState('error', e.message),
      );
    } else if (choice === 'virtual') {
      void this.startVirtual(attempt);
    } else {
      void this.startReplayFile();
    }
  }

  private async startVirtual(attempt: number): Promise<void> {
    if (!this.firmwareAttached) {
      this.conn.showState('connecting', 'powering up the virtual board in the ride');
      try {
        await this.client.setFirmware({ enabled: true });
      } catch (e) {
        if (attempt === this.attempt) this.conn.showState('error', `the virtual board could not start: ${errorText(e)}`);
        return;
      }
      if (attempt !== this.attempt) return; // Disconnect pressed while it powered up
    }
    const transport = new VirtualTransport(virtualBoardLink(this.client, this.bus, (text) => this.logView.add('note', text)));
    this.start(transport, 'virtual', { lineTimeout_ms: VIRTUAL_LINE_TIMEOUT_MS });
  }

  private async startReplayFile(): Promise<void> {
    const file = this.conn.replayFile.files?.[0];
    if (!file) return this.conn.showReplayError('Choose a log file first (a CSV from “Download log as CSV”, or a raw capture).');
    this.conn.showReplayError('');
    this.conn.showReplayNote('');
    // Connecting, so that Disconnect cancels a long read.
    this.conn.showState('connecting', `reading ${file.name} (${(file.size / 1024 / 1024).toFixed(1)} MiB)`);
    // In a worker: a 50 MB capture takes seconds to read, and the page (and its links) must not stall meanwhile.
    const read = await this.fileReader.read(file);
    if (!read) return; // cancelled, or superseded by a newer choice
    if (!read.ok) {
      this.onLinkState('idle', 'not connected');
      return this.conn.showReplayError(read.message);
    }
    this.startReplay(read.records, file.name, read.note);
  }

  /** note: what reading the file left out, said beside it with the pauses the replay shortens. */
  private startReplay(records: readonly LogRecord[], name: string, note = ''): void {
    const v = this.conn.replaySpeed.value;
    const speed: ReplaySpeed = v === 'max' ? 'max' : Number(v);
    this.replayName = name;
    const transport = new ReplayTransport(records, { speed, label: `replay of ${name}` });
    this.replay = transport;
    const n = transport.bridgedGaps;
    const gaps = n === 0 ? '' : `${n} pause${n === 1 ? '' : 's'} of over ${MAX_REPLAY_GAP_MS / 1000} s in ${name} (between sessions, or the line down) play${n === 1 ? 's' : ''} as ${REPLAY_BRIDGE_MS / 1000} s.`;
    this.conn.showReplayNote([note, gaps].filter(Boolean).join(' '));
    this.start(transport, 'replay');
  }

  private start(transport: SerialTransport, kind: TransportChoice, options: ConnectionOptions = {}): void {
    const link = new Connection(transport, options);
    this.link = link;
    this.linkKind = kind;
    this.board = emptyBoardState();
    this.lcd.clear();
    void this.chart.clear();
    this.showSource();
    link.on('state', (e) => {
      if (this.link === link) this.onLinkState(e.state, e.reason);
    });
    link.on('message', (e) => {
      if (this.link !== link) return;
      const m = e.message;
      const sample = m.type === 'telemetry' ? telemetryToSample(m) : undefined;
      this.board = applyMessage(this.board, m, sample);
      if (m.type === 'lcd') this.lcd.setRow(m.row, m.text);
      else if (m.type === 'key') this.keypad.flash(m.key);
      else if (m.type === 'hello') this.showSource();
      if (sample) this.onTelemetry(sample);
      if (this.twinOn && (m.type === 'mode' || m.type === 'gear' || m.type === 'telemetry')) this.scheduleTwinInputs();
      this.logView.add('rx', e.raw, describeMessage(m));
      if (kind !== 'replay') this.boardLog.record('in', e.at_ms, e.raw);
      this.scheduleRender();
    });
    link.on('sent', (e) => {
      if (this.link !== link) return;
      this.logView.add('tx', e.raw, describeMessage(e.message));
      if (kind !== 'replay') this.boardLog.record('out', e.at_ms, e.raw);
    });
    link.on('drop', (e) => {
      if (this.link === link) this.logView.add('drop', e.drop.raw, `dropped (${e.drop.reason}): ${e.drop.detail}`);
    });
    link.on('notice', (e) => {
      if (this.link === link) this.logView.add('note', e.text);
    });
    void link.connect();
  }

  private async disconnect(): Promise<void> {
    ++this.attempt;
    const link = this.link;
    if (!link) {
      // Nothing open yet (a file being read, a port being chosen, the board powering up): stop waiting for it.
      this.fileReader.stop();
      this.onLinkState('idle', 'not connected');
      return;
    }
    await link.close();
    // close() from 'idle' or 'error' emits nothing: forget the link here too.
    if (this.link === link) this.dropLink();
  }

  /** Forgets the link (closing it if it still runs) and shows no board. */
  private dropLink(): void {
    const link = this.link;
    this.link = undefined;
    this.linkKind = undefined;
    if (link && link.state !== 'idle') void link.close();
    this.board = emptyBoardState();
    this.lcd.clear();
    this.showSource();
    this.onLinkState('idle', 'not connected');
  }

  private onLinkState(state: ConnectionState, reason: string): void {
    // A replay at its end is over: the chooser, the file and Connect come back without a Disconnect first.
    this.conn.showState(state, reason, this.link?.final ?? false);
    const connected = state === 'connected';
    // A replay cannot hear the page; its keypad only mirrors the recorded presses.
    const talks = connected && this.linkKind !== 'replay';
    this.keypad.setEnabled(talks);
    // Disabled controls say why: nothing to talk to, or a recording that cannot hear.
    const replaying = this.linkKind === 'replay' && state !== 'idle';
    this.keysHint.textContent = talks ? KEYS_HINT : replaying ? REPLAY_KEYS_HINT : IDLE_KEYS_HINT;
    this.pid.setSendGains(
      talks ? (g) => this.link!.sendPid(g.kp, kiMilli(g.ki), g.kd) : undefined,
      replaying ? 'A replay cannot hear the page: connect a board to send it these gains (a P line).' : undefined,
    );
    this.el.dataset.linkState = state;
    if (state === 'idle' && this.link) {
      // Closed (Disconnect, or before a replay of the log): no board any more.
      this.link = undefined;
      this.linkKind = undefined;
      this.board = emptyBoardState();
      this.lcd.clear();
      this.showSource();
      this.scheduleRender();
    }
  }

  /** The virtual board runs on the ride's clock, so while the ride is paused it does not act. */
  private showClockNote(): void {
    this.clockNote.textContent =
      this.linkKind === 'virtual' && !this.playing ? "The virtual board runs on the ride's clock: press Play for it to act on keys and send telemetry." : '';
  }

  private showSource(): void {
    if (this.linkKind !== 'virtual') this.showWaitingKeys([]);
    this.showClockNote();
    const kind = this.linkKind;
    this.source.dataset.source = kind ?? 'none';
    if (!kind) {
      this.source.textContent = 'no board connected';
      return;
    }
    const name = this.board.hello?.board;
    const what = kind === 'replay' ? `${SOURCE_TEXT.replay} of ${this.replayName}` : SOURCE_TEXT[kind];
    this.source.textContent = `source: ${what}${name ? ` · ${name}` : ''}`;
  }

  private pressKey(key: BoardKey): void {
    const link = this.link;
    if (!link) return;
    link.sendKey(key).catch((e: Error) => this.logView.add('note', `key ${key} not sent: ${e.message}`));
    // The virtual board only acts on the ride's clock (docs/serial-protocol.md, "The virtual board's clock").
    if (this.linkKind === 'virtual' && (!this.playing || this.rideOver)) this.showWaitingKeys([...this.waitingKeys, key]);
  }

  private showWaitingKeys(keys: BoardKey[]): void {
    this.waitingKeys = keys;
    this.keyNote.textContent = keys.length === 0 ? '' : keyWaitText(keys, this.rideOver);
  }

  // ---- firmware in the loop -------------------------------------------------------------

  private async setFirmware(on: boolean): Promise<void> {
    try {
      await this.client.setFirmware({ enabled: on });
    } catch (e) {
      this.firmware.show(this.firmwareAttached);
      this.firmware.showError(`The board could not be ${on ? 'attached' : 'detached'}: ${errorText(e)}`);
    }
  }

  private onFirmwareChanged(attached: boolean): void {
    this.firmwareAttached = attached;
    this.firmware.show(attached);
    if (!attached) {
      this.cvtRatio = undefined;
      // The virtual board is the one in the ride: detached, it is gone, and the badge says why (not just "closed").
      if (this.linkKind === 'virtual') {
        void this.disconnect().then(() => {
          if (!this.link) this.conn.showState('idle', "the virtual board was taken out of the ride (“Drive the bike from the board's firmware” is off)");
        });
      }
    } else if (this.twinOn) {
      // The board in the loop now owns mode and gear; the twin would fight it.
      this.setTwin(false);
      this.twin.say('The digital twin is off: with the firmware in the loop the board already sets the mode and gear.');
    }
    this.scheduleRender();
  }

  // ---- telemetry and the digital twin --------------------------------------------------

  private onTelemetry(s: TelemetrySample): void {
    this.chart.push(s);
    if (!this.twinOn || !this.charts) return;
    this.overlay.push({ time_s: this.ride.time_s, distance_m: this.ride.distance_m, voltage_v: s.battery_v, current_a: s.battery_a });
    if (!this.overlayTimer) {
      this.overlayTimer = window.setTimeout(() => {
        this.overlayTimer = 0;
        const batch = this.overlay;
        this.overlay = [];
        void this.charts?.appendMeasured(batch);
      }, TWIN_OVERLAY_INTERVAL_MS);
    }
  }

  private setTwin(on: boolean): void {
    if (on && this.firmwareAttached) {
      this.twin.set(false);
      this.twin.say("Turn off “Drive the bike from the board's firmware” first: the twin follows a board outside the ride (USB or a replay).");
      return;
    }
    this.twinOn = on;
    this.twin.set(on);
    this.twinSent = {};
    this.overlay = [];
    void this.charts?.showMeasured(on);
    this.twin.say(on ? 'On: the ride takes the board’s relays as its drive mode and the pot position as its gear ratio.' : '');
    if (on) this.scheduleTwinInputs();
    this.scheduleRender();
  }

  private scheduleTwinInputs(): void {
    if (this.twinTimer) return;
    this.twinTimer = window.setTimeout(() => {
      this.twinTimer = 0;
      if (!this.twinOn || !this.link) return;
      if (!this.mapping) return;
      const want = twinInputs(this.board, this.mapping);
      const changed: TwinInputs = {};
      if (want.drive_mode !== undefined && want.drive_mode !== this.twinSent.drive_mode) changed.drive_mode = want.drive_mode;
      if (want.gear_ratio !== undefined && want.gear_ratio !== this.twinSent.gear_ratio) changed.gear_ratio = want.gear_ratio;
      if (Object.keys(changed).length === 0) return;
      this.twinSent = { ...this.twinSent, ...changed };
      this.client.setInputs(changed).catch((e: Error) => this.twin.say(`The ride refused the board's inputs: ${e.message}`));
    }, TWIN_INPUT_INTERVAL_MS);
  }

  // ---- the log ---------------------------------------------------------------------------

  private downloadLog(): void {
    if (this.boardLog.size === 0) {
      this.logNote.textContent = 'The log is empty: connect a board first.';
      return;
    }
    const stamp = new Date().toISOString().replace(/[:.]/g, '-').slice(0, 19);
    downloadText(`ebike-serial-log-${stamp}.csv`, 'text/csv', this.boardLog.toCsv());
  }

  private async replayLog(): Promise<void> {
    const records = this.boardLog.records.slice();
    if (!records.some((r) => r.direction === 'in')) {
      this.logNote.textContent = 'Nothing to replay yet: the log has no lines from a board.';
      return;
    }
    await this.disconnect();
    this.conn.select('replay');
    this.startReplay(records, 'this log');
  }

  /** After a reload the log view shows the stored log's last lines, as it did before, not an empty box beside "N lines restored". */
  private showRestoredLog(): void {
    const records = this.boardLog.records;
    if (records.length === 0 || this.logView.rows > 0) return;
    const tail = records.slice(-LOG_ROWS);
    for (const r of tail) {
      const parsed = parseLine(r.raw);
      this.logView.add(r.direction === 'in' ? 'rx' : 'tx', r.raw, parsed.ok ? describeMessage(parsed.message) : '', new Date(r.time_ms));
    }
    this.logView.add('note', `above: the last ${tail.length} of ${records.length} lines restored from browser storage`);
  }

  private async clearLog(): Promise<void> {
    await this.boardLog.clear();
    this.logView.clear();
    this.logNote.textContent = 'Log cleared (and its copy in browser storage).';
  }

  // ---- drawing ---------------------------------------------------------------------------

  private scheduleRender(): void {
    if (this.renderFrame) return;
    this.renderFrame = requestAnimationFrame(() => {
      this.renderFrame = 0;
      const ratio = this.linkKind === 'virtual' ? this.cvtRatio : this.twinOn && this.mapping ? twinInputs(this.board, this.mapping).gear_ratio : undefined;
      this.status.show(this.board, ratio);
    });
  }
}
