/**
 * The connection panel's view: the transport chooser (virtual board, USB board through
 * Web Serial, a replayed log file), Connect / Reconnect / Disconnect, and the state badge
 * with its reason. It only reports what the person chose; boardPanel.ts owns the link.
 * Without Web Serial the USB option alone is disabled, with the browser's reason.
 */
import type { ConnectionState } from '../../serial/connection.ts';
import { h } from './dom.ts';

export type TransportChoice = 'virtual' | 'usb' | 'replay';
export type ReplaySpeedChoice = '1' | '10' | 'max';

export interface ConnectionPanelHandlers {
  /** Runs inside the click: Web Serial's port chooser needs the user gesture. */
  onConnect(choice: TransportChoice): void;
  onReconnect(): void;
  onDisconnect(): void;
}

const BADGE_TEXT: Record<ConnectionState, string> = {
  idle: 'not connected',
  connecting: 'connecting',
  connected: 'connected',
  lost: 'lost',
  reconnecting: 'reconnecting',
  disconnected: 'disconnected',
  unsupported: 'unsupported',
  error: 'error',
};

export class ConnectionPanel {
  readonly el: HTMLElement;
  readonly replayFile: HTMLInputElement;
  readonly replaySpeed: HTMLSelectElement;
  readonly baud: HTMLSelectElement;
  private readonly radios: Record<TransportChoice, HTMLInputElement>;
  private readonly connectButton: HTMLButtonElement;
  private readonly reconnectButton: HTMLButtonElement;
  private readonly disconnectButton: HTMLButtonElement;
  private readonly badge: HTMLElement;
  private readonly reason: HTMLElement;
  private readonly replayError: HTMLElement;
  private readonly replayNote: HTMLElement;
  private readonly usbNote: HTMLElement;
  private state: ConnectionState = 'idle';
  private ended = false;
  private readonly usbSupported: boolean;

  constructor(webSerial: { ok: true } | { ok: false; message: string }, private readonly handlers: ConnectionPanelHandlers) {
    const radio = (value: TransportChoice, checked = false) =>
      h('input', { type: 'radio', name: 'board-transport', value, checked, 'data-testid': `transport-${value}` });
    this.radios = { virtual: radio('virtual', true), usb: radio('usb'), replay: radio('replay') };
    this.baud = h('select', { 'data-testid': 'usb-baud', 'aria-label': 'Baud rate' }, h('option', { value: '115200', text: '115200 baud' }), h('option', { value: '9600', text: '9600 baud' }));
    this.usbNote = h('p', { class: 'hint', 'data-testid': 'usb-support' });
    this.replayFile = h('input', { type: 'file', accept: '.csv,.txt,.log,text/csv,text/plain', 'data-testid': 'replay-file', 'aria-label': 'Log file to replay' });
    this.replaySpeed = h('select', { 'data-testid': 'replay-speed', 'aria-label': 'Replay speed' },
      h('option', { value: '1', text: 'as recorded' }), h('option', { value: '10', text: '10× faster' }), h('option', { value: 'max', text: 'as fast as possible' }));
    this.replayError = h('p', { class: 'error', role: 'alert', 'data-testid': 'replay-error' });
    this.replayNote = h('p', { class: 'hint', 'data-testid': 'replay-note', 'aria-live': 'polite' });
    this.connectButton = h('button', { type: 'button', 'data-testid': 'board-connect', text: 'Connect' });
    this.reconnectButton = h('button', { type: 'button', class: 'secondary', 'data-testid': 'board-reconnect', text: 'Reconnect' });
    this.disconnectButton = h('button', { type: 'button', class: 'secondary', 'data-testid': 'board-disconnect', text: 'Disconnect' });
    this.badge = h('span', { class: 'conn-badge', 'data-testid': 'conn-badge', 'data-state': 'idle', role: 'status', text: BADGE_TEXT.idle });
    this.reason = h('p', { class: 'conn-reason', 'data-testid': 'conn-reason', 'aria-live': 'polite' });

    this.usbSupported = webSerial.ok;
    if (!webSerial.ok) {
      this.radios.usb.disabled = true;
      this.baud.disabled = true;
      this.usbNote.textContent = webSerial.message;
    } else {
      this.usbNote.textContent = 'Chromium or Edge: Connect opens the browser’s port chooser.';
    }

    this.el = h('fieldset', { class: 'board-connection', 'data-testid': 'board-connection' },
      h('legend', { text: 'Connection' }),
      h('div', { class: 'transport-choice', role: 'radiogroup', 'aria-label': 'Where the board is' },
        h('label', { class: 'inline' }, this.radios.virtual, 'Virtual board (in this page)'),
        h('label', { class: 'inline' }, this.radios.usb, 'USB board (Web Serial)'),
        h('div', { class: 'transport-detail' }, this.baud, this.usbNote),
        h('label', { class: 'inline' }, this.radios.replay, 'Replay a log file'),
        h('div', { class: 'transport-detail' }, this.replayFile, this.replaySpeed, this.replayError, this.replayNote)),
      h('div', { class: 'conn-buttons' }, this.connectButton, this.reconnectButton, this.disconnectButton),
      h('div', { class: 'conn-state' }, this.badge),
      this.reason);

    for (const r of Object.values(this.radios)) r.addEventListener('change', () => this.refresh());
    this.connectButton.addEventListener('click', () => this.handlers.onConnect(this.choice));
    this.reconnectButton.addEventListener('click', () => this.handlers.onReconnect());
    this.disconnectButton.addEventListener('click', () => this.handlers.onDisconnect());
    this.replayFile.addEventListener('change', () => {
      this.replayError.textContent = '';
      this.replayNote.textContent = '';
      this.radios.replay.checked = true;
      this.refresh();
    });
    this.refresh();
  }

  get choice(): TransportChoice {
    return (Object.keys(this.radios) as TransportChoice[]).find((k) => this.radios[k].checked) ?? 'virtual';
  }

  select(choice: TransportChoice): void {
    if (this.radios[choice].disabled) return;
    this.radios[choice].checked = true;
    this.refresh();
  }

  /** final: the link ended for good (a replay at its end): a new source, or the same log again, may be chosen. */
  showState(state: ConnectionState, reason: string, final = false): void {
    this.state = state;
    this.ended = final;
    this.badge.dataset.state = state;
    this.badge.textContent = BADGE_TEXT[state];
    this.reason.textContent = reason;
    this.refresh();
  }

  showReplayError(text: string): void {
    this.replayError.textContent = text;
  }

  /** What a replay leaves out or bridges (skipped lines, a board restart), beside the file. */
  showReplayNote(text: string): void {
    this.replayNote.textContent = text;
  }

  private refresh(): void {
    const active = this.state !== 'idle' && this.state !== 'error' && !this.ended;
    const c = this.choice;
    this.connectButton.textContent = c === 'usb' ? 'Choose the USB port…' : c === 'replay' ? 'Play the log' : 'Connect the virtual board';
    this.connectButton.disabled = active || (c === 'replay' && !this.replayFile.files?.length);
    this.reconnectButton.disabled = !active || this.state === 'connecting' || this.state === 'connected';
    this.disconnectButton.disabled = !active;
    // The source is chosen before connecting; Disconnect first to change it.
    for (const [k, r] of Object.entries(this.radios)) r.disabled = active || (k === 'usb' && !this.usbSupported);
    this.replayFile.disabled = active;
  }
}
