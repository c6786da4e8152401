/**
 * The link to a board over any SerialTransport: the handshake and protocol negotiation, the
 * watchdog, reconnection, and the decoded stream, as typed events. No DOM: a view subscribes
 * and shows the state's reason text (as text).
 *
 *   idle ──connect()──▶ connecting ──valid H──▶ connected ──unplug / 1.5 s silence──▶ lost
 *                           │                      ▲                                  │ 500 ms
 *                           │                      └────────valid H──── reconnecting ◀┘
 *                           └── no H in 10 s ──▶ disconnected ◀── 10 s after the loss ─┘
 *   disconnected ──any valid line, or a poll that finds the device──▶ reconnecting ──▶ …
 *   disconnected ──reconnect()──▶ reconnecting (another 10 s of 500 ms attempts)
 *   an H of an unknown version ──▶ unsupported      open() failed ──▶ error
 *   close() from any state ──▶ idle
 *
 * On open the page sends Q; the board answers H, both L rows, M and G. While connecting,
 * lost or reconnecting, every 500 ms: a closed transport is reopened (reopen(), the same
 * port) and Q is sent again; the first valid H of a known version makes it connected.
 * "Lost" has two causes: the transport closed ('unplugged'/'error'), or no valid line came
 * for 1.5 s although the port is open (the board died behind a port that stays, e.g. a PTY
 * whose board process was killed; telemetry alone comes every 100 ms). A transport that
 * ends itself as 'closed' (a replay at its end) is final: disconnected, no retries.
 * 'disconnected' is not the end either (docs/serial-protocol.md, "Recovery"): the page keeps
 * listening — any valid line starts the attempts again at once — and every 2 s
 * (pollInterval_ms) it reopens a closed port, or sends Q on an open one, until close().
 *
 * Negotiation (docs/serial-protocol.md, "Versions and negotiation"): every Q after a loss
 * goes out in EB1 framing, which every board answers. An EB2 board's answer starts with
 * V,2; the page then sends Q again in EB2 framing (and everything after it), holds the EB1
 * hello that follows, and is connected when the EB2 hello comes — or, 2 s (UPGRADE_WAIT_MS)
 * after the last V without it, on the EB1 hello it holds. Connected at protocol 2 the receiver takes
 * EB2 lines only; an intact EB1 V or H then (a board that restarted) starts the negotiation
 * over without a loss. An EB1 board never sends V: the page stays at protocol 1.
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
import { PROTOCOL_VERSION, PROTOCOL_VERSION_EB2, type BoardKey, type BoardMessage, type Framing, type HelloMessage } from './messages.ts';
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
  /** While disconnected: how often a closed port is reopened (or Q sent on an open one). */
  pollInterval_ms?: number;
  /** The highest protocol version to negotiate: 2 (EB2, the default) or 1 (EB1 only, as an EB1 page). */
  maxProtocol?: Framing;
}

/** The defaults (docs/serial-protocol.md, "Recovery"). */
export const CONNECTION_DEFAULTS = { lineTimeout_ms: 1500, retryInterval_ms: 500, giveUpAfter_ms: 10_000, pollInterval_ms: 2000 } as const;

/** How long an offer (V) waits for the EB2 hello before the page settles for protocol 1. */
export const UPGRADE_WAIT_MS = 2000;

const protocolText = (v: Framing) => (v === 2 ? 'protocol 2, CRC-16' : 'protocol 1, XOR checksum');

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
  private readonly pollInterval_ms: number;
  private readonly maxProtocol: Framing;
  private readonly decoder: LineDecoder;
  private readonly listeners: Listeners = { state: new Set(), message: new Set(), sent: new Set(), drop: new Set(), notice: new Set() };

  private stateValue: ConnectionState = 'idle';
  private reasonValue = 'not connected';
  private boardValue: HelloMessage | undefined;
  private watchdog: TimerHandle | undefined;
  private attemptTimer: TimerHandle | undefined;
  private giveUpTimer: TimerHandle | undefined;
  private pollTimer: TimerHandle | undefined;
  private upgradeTimer: TimerHandle | undefined;
  /** Negotiation: the framing of what the page sends, the protocol of the connected board, an EB1 hello held while an EB2 one is awaited. */
  private txFraming: Framing = 1;
  private protocolValue: Framing | undefined;
  private upgradeQueriedAt = -Infinity;
  private heldHello: HelloMessage | undefined;
  private upgradePending = false;
  /** The transport ended itself ('closed': a replay at its end): no listening, no polls. */
  private finalValue = false;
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
    this.lineTimeout_ms = options.lineTimeout_ms ?? CONNECTION_DEFAULTS.lineTimeout_ms;
    this.retryInterval_ms = options.retryInterval_ms ?? CONNECTION_DEFAULTS.retryInterval_ms;
    this.giveUpAfter_ms = options.giveUpAfter_ms ?? CONNECTION_DEFAULTS.giveUpAfter_ms;
    this.pollInterval_ms = options.pollInterval_ms ?? CONNECTION_DEFAULTS.pollInterval_ms;
    this.maxProtocol = options.maxProtocol ?? 2;
    this.decoder = new LineDecoder({ onLine: (l) => this.onLine(l), onDrop: (d) => this.onDrop(d) });
  }

  get state(): ConnectionState {
    return this.stateValue;
  }

  /** The text of the last state change. */
  get reason(): string {
    return this.reasonValue;
  }

  /** Disconnected for good: the transport ended itself (a replay at its end); nothing more will come. */
  get final(): boolean {
    return this.finalValue;
  }

  /** The last hello of a known version: board name, ADC resolution, control period. */
  get board(): HelloMessage | undefined {
    return this.boardValue;
  }

  /** The protocol the connected board speaks: 1 (EB1, XOR) or 2 (EB2, CRC-16); undefined unless connected. */
  get protocol(): Framing | undefined {
    return this.stateValue === 'connected' ? this.protocolValue : undefined;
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
    this.finalValue = false;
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

  /** Back to what every board understands: EB1 out, either framing in. */
  private resetNegotiation(): void {
    this.txFraming = 1;
    this.protocolValue = undefined;
    this.decoder.accept = 'any';
    this.heldHello = undefined;
    this.upgradePending = false;
    this.upgradeQueriedAt = -Infinity;
    if (this.upgradeTimer !== undefined) this.clock.clearTimeout(this.upgradeTimer);
    this.upgradeTimer = undefined;
  }

  /** Starts another 10 s of 500 ms attempts at once (the page's Reconnect button). */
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
      this.finalValue = true;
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
        // disconnected: the next poll reopens; unsupported: reconnect() will.
        this.emit('notice', { text: what, at_ms: this.clock.now() });
    }
  }

  private onLine(line: DecodedLine): void {
    const at_ms = this.clock.now();
    const m = line.message;
    // What came in is told before what the page does about it (a Q it sends), so a log stays in time order.
    this.emit('message', { message: m, raw: line.raw, at_ms });
    if (this.stateValue === 'disconnected' && !this.finalValue && m.type !== 'hello') {
      // Still listening: the board is talking again; ask for its hello now (a hello itself connects).
      this.lossReason = 'the board is talking again';
      this.startAttempts('reconnecting', `a valid line arrived on ${this.transport.label}: asking for the board's hello`, true);
    }
    if (m.type === 'versions') this.onOffer(m.max_version);
    else if (m.type === 'hello') this.onHello(m, line.framing);
    if (this.stateValue === 'connected') this.armWatchdog();
  }

  /** V from the board: it speaks up to `max`. With EB2 on both sides, ask again in EB2 framing. */
  private onOffer(max: number): void {
    if (this.maxProtocol < 2 || max < 2 || this.protocolValue === 2 || this.stateValue === 'unsupported') return;
    // A recording cannot answer the EB2 Q: holding its EB1 hello for an H,2 that never comes
    // left a replay "connecting" for 2 s after each V, for ever when V recurs faster (a long
    // capture at full speed). Its hello connects as recorded; a recorded H,2 then moves it to 2.
    if (this.transport.kind === 'replay') return;
    this.txFraming = 2;
    this.upgradePending = true;
    const gen = this.generation;
    // Each further V (answers to earlier EB1 Qs, still in the pipe on a slow link) waits again:
    // give up on EB2 only after UPGRADE_WAIT_MS with neither a V nor the EB2 hello.
    if (this.upgradeTimer !== undefined) this.clock.clearTimeout(this.upgradeTimer);
    this.upgradeTimer = this.clock.setTimeout(() => {
      this.upgradeTimer = undefined;
      if (gen !== this.generation || !this.upgradePending) return;
      // No EB2 hello: the board offered more than it does. Go on in EB1.
      this.upgradePending = false;
      this.txFraming = 1;
      this.emit('notice', { text: 'the board offered protocol 2 but did not answer in it; staying at protocol 1', at_ms: this.clock.now() });
      const held = this.heldHello;
      this.heldHello = undefined;
      if (held) this.onHello(held, 1);
    }, UPGRADE_WAIT_MS);
    const now = this.clock.now();
    // An offer comes with every EB1 answer to Q: one EB2 Q per retry interval is enough.
    if (now - this.upgradeQueriedAt < this.retryInterval_ms) return;
    this.upgradeQueriedAt = now;
    void this.write({ type: 'query' }).catch((e) => {
      if (gen === this.generation) this.emit('notice', { text: `could not send Q: ${errorText(e)}`, at_ms: this.clock.now() });
    });
  }

  private onHello(m: HelloMessage, framing: Framing): void {
    if (m.version !== PROTOCOL_VERSION && m.version !== PROTOCOL_VERSION_EB2) {
      this.enterUnsupported(m.version);
      return;
    }
    if (m.version !== framing) {
      this.emit('notice', { text: `ignored a hello of protocol ${m.version} that came in protocol ${framing}'s framing`, at_ms: this.clock.now() });
      return;
    }
    if (m.version === 1 && this.upgradePending) {
      // The EB1 answer to our EB1 Q; the EB2 one should follow.
      this.heldHello = m;
      return;
    }
    const version: Framing = m.version === 2 ? 2 : 1;
    if (version === 2) {
      this.upgradePending = false;
      this.heldHello = undefined;
      if (this.upgradeTimer !== undefined) this.clock.clearTimeout(this.upgradeTimer);
      this.upgradeTimer = undefined;
      this.txFraming = 2;
    }
    // Connected at 2, only EB2 lines count; at 1 either (an EB2 board may still be switching).
    this.decoder.accept = version === 2 ? 2 : 'any';
    this.boardValue = m;
    const changed = this.protocolValue !== version;
    this.protocolValue = version;
    if (this.stateValue !== 'connected' || changed) {
      this.clearTimers();
      this.setState('connected', `${m.board || 'board'} (${protocolText(version)}, ${m.adc_bits}-bit ADC, ${m.period_ms} ms pass) on ${this.transport.label}`);
    }
  }

  private onDrop(drop: DroppedLine): void {
    if (drop.helloVersion !== undefined) this.enterUnsupported(drop.helloVersion);
    this.emit('drop', { drop, counts: this.decoder.drops, at_ms: this.clock.now() });
    const eb1 = drop.refusedEb1;
    if (eb1 && (eb1.type === 'versions' || eb1.type === 'hello')) {
      // Connected at 2 and the board speaks EB1 again (it restarted): negotiate anew, no loss.
      this.emit('notice', { text: 'the board restarted in protocol 1; negotiating again', at_ms: this.clock.now() });
      this.resetNegotiation();
      this.onLine({ message: eb1, framing: 1, raw: drop.raw });
    }
  }

  private enterUnsupported(version: number): void {
    if (this.stateValue === 'unsupported' && this.reasonValue.endsWith(` ${version}`)) return;
    this.clearTimers();
    this.setState('unsupported', `unsupported protocol version ${version}`);
  }

  // ---- attempts, watchdog, give-up ------------------------------------------------------

  private startAttempts(state: 'connecting' | 'lost' | 'reconnecting', reason: string, now: boolean): void {
    this.clearTimers();
    this.resetNegotiation();
    this.attemptCount = 0;
    this.setState(state, reason);
    const gen = this.generation;
    this.giveUpTimer = this.clock.setTimeout(() => {
      if (gen !== this.generation) return;
      this.giveUpTimer = undefined;
      const s = this.giveUpAfter_ms / 1000;
      this.enterDisconnected(
        state === 'connecting' ? `no hello from the board on ${this.transport.label} in ${s} s` : `no answer for ${s} s (${this.lossReason})`,
      );
    }, this.giveUpAfter_ms);
    if (now) this.attempt();
    else this.attemptTimer = this.clock.setTimeout(() => this.attempt(), this.retryInterval_ms);
  }

  /** The slow phase: listen, and poll every pollInterval_ms, until close() or a board answers. */
  private enterDisconnected(why: string): void {
    this.clearTimers();
    const every = this.pollInterval_ms / 1000;
    this.setState('disconnected', `${why}; still listening, and trying every ${every} s — press Reconnect to retry now, Disconnect to stop`);
    const gen = this.generation;
    const poll = () => {
      this.pollTimer = this.clock.setTimeout(() => {
        if (gen !== this.generation || this.stateValue !== 'disconnected') return;
        poll();
        this.launch(gen);
      }, this.pollInterval_ms);
    };
    poll();
  }

  private attempt(): void {
    const gen = this.generation;
    this.attemptTimer = this.clock.setTimeout(() => {
      if (gen === this.generation) this.attempt();
    }, this.retryInterval_ms);
    if (this.stateValue === 'lost') this.setState('reconnecting', `trying again every ${this.retryInterval_ms} ms (${this.lossReason})`);
    this.launch(gen);
  }

  private launch(gen: number): void {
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
    return this.stateValue === 'connecting' || this.stateValue === 'lost' || this.stateValue === 'reconnecting' || this.stateValue === 'disconnected';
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
    for (const t of [this.watchdog, this.attemptTimer, this.giveUpTimer, this.pollTimer, this.upgradeTimer]) if (t !== undefined) this.clock.clearTimeout(t);
    this.watchdog = this.attemptTimer = this.giveUpTimer = this.pollTimer = this.upgradeTimer = undefined;
  }

  // ---- output -------------------------------------------------------------------

  private async write(message: BoardMessage): Promise<void> {
    const line = encodeMessage(message, this.txFraming);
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
