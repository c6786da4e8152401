/**
 * The link to a board over any SerialTransport: the handshake, the watchdog, reconnection,
 * and the decoded stream, as typed events. No DOM: a view subscribes and shows the state's
 * reason text (as text).
 *
 *   idle ──connect()──▶ connecting ──valid H──▶ connected ──unplug / 1.5 s silence──▶ lost
 *                           │                      ▲                                  │ 500 ms
 *                           │                      └────────valid H──── reconnecting ◀┘
 *                           └── no H in 10 s ──▶ disconnected ◀── 10 s after the loss ─┘
 *   disconnected ──reconnect()──▶ reconnecting (another 10 s)
 *   an H of an unknown version ──▶ unsupported      open() failed ──▶ error
 *   close() from any state ──▶ idle
 *
 * On open the page sends Q; the board answers H, both L rows, M and G. While connecting,
 * lost or reconnecting, every 500 ms: a closed transport is reopened (reopen(), the same
 * port) and Q is sent again; the first valid H (protocol version 1) makes it connected.
 * "Lost" has two causes: the transport closed ('unplugged'/'error'), or no valid line came
 * for 1.5 s although the port is open (the board died behind a port that stays, e.g. a PTY
 * whose board process was killed; telemetry alone comes every 100 ms). A transport that
 * ends itself as 'closed' (a replay at its end) is final: disconnected, no retries.
 * In 'disconnected' the port is kept if it is open, and a board that announces itself
 * (power-on H) is taken back; only the timed attempts stop.
 * With an unknown protocol version the page sends nothing but Q (docs/serial-protocol.md).
 */
import {
  LineDecoder,
  asciiBytes,
  encodeMessage,
  type DecodedLine,
  type DropCounts,
  type DroppedLine,
} from './codec.ts';
import { systemClock, type Clock, type TimerHandle } from './clock.ts';
import { PROTOCOL_VERSION, type BoardKey, type BoardMessage, type HelloMessage } from './messages.ts';
import { errorText, type SerialTransport, type TransportCloseReason } from './transport.ts';

export type ConnectionState = 'idle' | 'connecting' | 'connected' | 'lost' | 'reconnecting' | 'disconnected' | 'unsupported' | 'error';

/** Emitted when the state or its reason changes (e.g. connecting: "opening …", then "waiting for the board's hello …"). */
export interface StateEvent {
  state: ConnectionState;
  previous: ConnectionState;
  /** Why, in words for the page: "no valid line for 1.5 s", "gave up after 10 s; press Reconnect". */
  reason: string;
  at_ms: number;
}

export interface ReceivedEvent {
  message: BoardMessage;
  /** The line as received, '$' to the checksum: what the log keeps. */
  raw: string;
  at_ms: number;
}

export interface SentEvent {
  message: BoardMessage;
  raw: string;
  at_ms: number;
}

export interface DropEvent {
  drop: DroppedLine;
  /** All drops so far this connection, by reason. */
  counts: Readonly<DropCounts>;
  at_ms: number;
}

export interface NoticeEvent {
  text: string;
  at_ms: number;
}

export interface ConnectionEvents {
  state: StateEvent;
  message: ReceivedEvent;
  sent: SentEvent;
  drop: DropEvent;
  notice: NoticeEvent;
}

export interface ConnectionOptions {
  clock?: Clock;
  /** Silence after which a connected board counts as lost. */
  lineTimeout_ms?: number;
  retryInterval_ms?: number;
  giveUpAfter_ms?: number;
}

/** A send the connection refused (not connected, unsupported protocol, no port). */
export class ConnectionError extends Error {
  override name = 'ConnectionError';
}

type Listeners = { [K in keyof ConnectionEvents]: Set<(e: ConnectionEvents[K]) => void> };

export class Connection {
  readonly transport: SerialTransport;
  private readonly clock: Clock;
  private readonly lineTimeout_ms: number;
  private readonly retryInterval_ms: number;
  private readonly giveUpAfter_ms: number;
  private readonly decoder: LineDecoder;
  private readonly listeners: Listeners = { state: new Set(), message: new Set(), sent: new Set(), drop: new Set(), notice: new Set() };

  private stateValue: ConnectionState = 'idle';
  private reasonValue = 'not connected';
  private boardValue: HelloMessage | undefined;
  private watchdog: TimerHandle | undefined;
  private attemptTimer: TimerHandle | undefined;
  private giveUpTimer: TimerHandle | undefined;
  /** The generation whose attempt is running, if one is. */
  private attemptInFlight: number | undefined;
  private attemptCount = 0;
  private lossReason = '';
  /** Bumped by close(): work begun before it must not touch the transport or emit afterwards. */
  private generation = 0;
  private opening: AbortController | undefined;
  private closing: Promise<void> | undefined;

  constructor(transport: SerialTransport, options: ConnectionOptions = {}) {
    this.transport = transport;
    this.clock = options.clock ?? systemClock;
    this.lineTimeout_ms = options.lineTimeout_ms ?? 1500;
    this.retryInterval_ms = options.retryInterval_ms ?? 500;
    this.giveUpAfter_ms = options.giveUpAfter_ms ?? 10_000;
    this.decoder = new LineDecoder({ onLine: (l) => this.onLine(l), onDrop: (d) => this.onDrop(d) });
  }

  get state(): ConnectionState {
    return this.stateValue;
  }

  /** The text of the last state change. */
  get reason(): string {
    return this.reasonValue;
  }

  /** The last hello of protocol version 1: board name, ADC resolution, control period. */
  get board(): HelloMessage | undefined {
    return this.boardValue;
  }

  get drops(): Readonly<DropCounts> {
    return this.decoder.drops;
  }

  get linesOk(): number {
    return this.decoder.linesOk;
  }

  /** Attempts made since the last loss (or connect). */
  get attempts(): number {
    return this.attemptCount;
  }

  on<K extends keyof ConnectionEvents>(type: K, listener: (event: ConnectionEvents[K]) => void): () => void {
    const set = this.listeners[type] as Set<(e: ConnectionEvents[K]) => void>;
    set.add(listener);
    return () => set.delete(listener);
  }

  /** Opens the transport and starts the handshake. Resolves once the open is done; never rejects (failures become state 'error'). */
  async connect(): Promise<void> {
    if (this.stateValue !== 'idle' && this.stateValue !== 'error') return;
    const gen = this.generation;
    this.wireTransport();
    this.setState('connecting', `opening ${this.transport.label}`);
    const abort = new AbortController();
    this.opening = abort;
    try {
      await this.transport.open(abort.signal);
    } catch (e) {
      if (gen !== this.generation) return;
      this.opening = undefined;
      this.setState('error', errorText(e));
      return;
    }
    this.opening = undefined;
    if (gen !== this.generation) {
      await this.transport.close();
      return;
    }
    this.decoder.reset();
    this.startAttempts('connecting', `waiting for the board's hello on ${this.transport.label}`, true);
  }

  /** Starts another 10 s of attempts (the page's Reconnect button). */
  reconnect(): void {
    switch (this.stateValue) {
      case 'idle':
      case 'error':
        void this.connect();
        return;
      case 'connecting':
        return;
      default:
        this.lossReason = 'reconnect requested';
        this.startAttempts('reconnecting', 'reconnecting on request', true);
    }
  }

  /** Sends one message. Only Q goes out unless connected; rejects with ConnectionError, or RangeError for a bad value. */
  async send(message: BoardMessage): Promise<void> {
    if (message.type !== 'query' && this.stateValue !== 'connected') {
      const why = this.stateValue === 'unsupported' ? this.reasonValue : `the board is ${this.stateValue}`;
      throw new ConnectionError(`cannot send ${message.type}: ${why}`);
    }
    if (!this.transport.isOpen) throw new ConnectionError(`cannot send ${message.type}: ${this.transport.label} is not open`);
    await this.write(message);
  }

  /** A key press from the page; the board echoes it as K,<key>,R. */
  sendKey(key: BoardKey): Promise<void> {
    return this.send({ type: 'key', key });
  }

  /** New PID gains (ki as thousandths); the board answers with G. */
  sendPid(kp: number, ki_milli: number, kd: number): Promise<void> {
    return this.send({ type: 'pid', kp, ki_milli, kd });
  }

  /** Stops everything and closes the transport; back to idle. Idempotent. */
  close(): Promise<void> {
    if (this.closing) return this.closing;
    ++this.generation;
    this.clearTimers();
    this.opening?.abort(new Error('the connection was closed'));
    this.opening = undefined;
    const wasIdle = this.stateValue === 'idle';
    this.closing = (async () => {
      if (this.transport.isOpen) await this.transport.close();
      this.unwireTransport();
      if (!wasIdle) this.setState('idle', 'closed');
      this.closing = undefined;
    })();
    return this.closing;
  }

  // ---- the transport's callbacks ----------------------------------------------------

  private wireTransport(): void {
    const gen = this.generation;
    this.transport.onData = (bytes) => {
      if (gen === this.generation) this.decoder.push(bytes);
    };
    this.transport.onClose = (reason, detail) => {
      if (gen === this.generation) this.onTransportClose(reason, detail);
    };
    this.transport.onNotice = (text) => {
      if (gen === this.generation) this.emit('notice', { text, at_ms: this.clock.now() });
    };
  }

  private unwireTransport(): void {
    this.transport.onData = undefined;
    this.transport.onClose = undefined;
    this.transport.onNotice = undefined;
  }

  private onTransportClose(reason: TransportCloseReason, detail?: string): void {
    const what = `${this.transport.label} ${reason === 'unplugged' ? 'was unplugged' : reason === 'error' ? 'failed' : 'closed'}${detail ? ` (${detail})` : ''}`;
    if (reason === 'closed') {
      this.clearTimers();
      this.setState('disconnected', what);
      return;
    }
    switch (this.stateValue) {
      case 'connected':
        this.lossReason = what;
        this.startAttempts('lost', what, false);
        return;
      case 'connecting':
      case 'lost':
      case 'reconnecting':
        // Already trying: the next attempt reopens the port.
        this.emit('notice', { text: what, at_ms: this.clock.now() });
        return;
      default:
        // disconnected / unsupported: nothing runs; reconnect() will reopen.
        this.emit('notice', { text: what, at_ms: this.clock.now() });
    }
  }

  private onLine(line: DecodedLine): void {
    const at_ms = this.clock.now();
    const m = line.message;
    if (m.type === 'hello') {
      if (m.version !== PROTOCOL_VERSION) {
        this.enterUnsupported(m.version);
      } else {
        this.boardValue = m;
        if (this.stateValue !== 'connected') {
          this.clearTimers();
          this.setState('connected', `${m.board || 'board'} (protocol ${m.version}, ${m.adc_bits}-bit ADC, ${m.period_ms} ms pass) on ${this.transport.label}`);
        }
      }
    }
    if (this.stateValue === 'connected') this.armWatchdog();
    this.emit('message', { message: m, raw: line.raw, at_ms });
  }

  private onDrop(drop: DroppedLine): void {
    if (drop.helloVersion !== undefined) this.enterUnsupported(drop.helloVersion);
    this.emit('drop', { drop, counts: this.decoder.drops, at_ms: this.clock.now() });
  }

  private enterUnsupported(version: number): void {
    if (this.stateValue === 'unsupported' && this.reasonValue.endsWith(` ${version}`)) return;
    this.clearTimers();
    this.setState('unsupported', `unsupported protocol version ${version}`);
  }

  // ---- attempts, watchdog, give-up ------------------------------------------------------

  private startAttempts(state: 'connecting' | 'lost' | 'reconnecting', reason: string, now: boolean): void {
    this.clearTimers();
    this.attemptCount = 0;
    this.setState(state, reason);
    const gen = this.generation;
    this.giveUpTimer = this.clock.setTimeout(() => {
      if (gen !== this.generation) return;
      this.giveUpTimer = undefined;
      this.clearTimers();
      const s = this.giveUpAfter_ms / 1000;
      this.setState(
        'disconnected',
        state === 'connecting' ? `no hello from the board on ${this.transport.label}; gave up after ${s} s; press Reconnect` : `gave up after ${s} s; press Reconnect (${this.lossReason})`,
      );
    }, this.giveUpAfter_ms);
    if (now) this.attempt();
    else this.attemptTimer = this.clock.setTimeout(() => this.attempt(), this.retryInterval_ms);
  }

  private attempt(): void {
    const gen = this.generation;
    this.attemptTimer = this.clock.setTimeout(() => {
      if (gen === this.generation) this.attempt();
    }, this.retryInterval_ms);
    if (this.stateValue === 'lost') this.setState('reconnecting', `trying again every ${this.retryInterval_ms} ms (${this.lossReason})`);
    // A reopen can take longer than the interval: never two at once.
    if (this.attemptInFlight === gen) return;
    ++this.attemptCount;
    this.attemptInFlight = gen;
    void this.tryOnce(gen).finally(() => {
      if (this.attemptInFlight === gen) this.attemptInFlight = undefined;
    });
  }

  private async tryOnce(gen: number): Promise<void> {
    if (!this.transport.isOpen) {
      let ok: boolean;
      try {
        ok = this.transport.reopen ? await this.transport.reopen() : (await this.transport.open(), true);
      } catch {
        ok = false;
      }
      if (gen !== this.generation) {
        // close() ran meanwhile: release what the reopen took.
        if (ok) await this.transport.close();
        return;
      }
      if (!ok || !this.attempting()) return;
      this.decoder.reset();
      this.emit('notice', { text: `${this.transport.label} reopened`, at_ms: this.clock.now() });
    }
    try {
      await this.write({ type: 'query' });
    } catch (e) {
      if (gen === this.generation) this.emit('notice', { text: `could not send Q: ${errorText(e)}`, at_ms: this.clock.now() });
    }
  }

  private attempting(): boolean {
    return this.stateValue === 'connecting' || this.stateValue === 'lost' || this.stateValue === 'reconnecting';
  }

  private armWatchdog(): void {
    if (this.watchdog !== undefined) this.clock.clearTimeout(this.watchdog);
    const gen = this.generation;
    this.watchdog = this.clock.setTimeout(() => {
      this.watchdog = undefined;
      if (gen !== this.generation || this.stateValue !== 'connected') return;
      this.lossReason = `no valid line for ${this.lineTimeout_ms / 1000} s`;
      this.startAttempts('lost', `${this.lossReason}: the board stopped answering`, false);
    }, this.lineTimeout_ms);
  }

  private clearTimers(): void {
    for (const t of [this.watchdog, this.attemptTimer, this.giveUpTimer]) if (t !== undefined) this.clock.clearTimeout(t);
    this.watchdog = this.attemptTimer = this.giveUpTimer = undefined;
  }

  // ---- output -------------------------------------------------------------------

  private async write(message: BoardMessage): Promise<void> {
    const line = encodeMessage(message);
    this.emit('sent', { message, raw: line.slice(0, -2), at_ms: this.clock.now() });
    await this.transport.write(asciiBytes(line));
  }

  private setState(state: ConnectionState, reason: string): void {
    const previous = this.stateValue;
    this.stateValue = state;
    this.reasonValue = reason;
    this.emit('state', { state, previous, reason, at_ms: this.clock.now() });
  }

  private emit<K extends keyof ConnectionEvents>(type: K, event: ConnectionEvents[K]): void {
    for (const listener of this.listeners[type] as Set<(e: ConnectionEvents[K]) => void>) {
      try {
        listener(event);
      } catch (e) {
        // One broken view must not stop the link or the other listeners.
        console.error(`serial connection: a '${type}' listener threw`, e);
      }
    }
  }
}
