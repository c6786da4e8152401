/** A clock the test moves by hand, and a transport the test drives: no real time anywhere. */
import type { Clock, TimerHandle } from '../../src/serial/clock.ts';
import type { Board } from '../../src/sim/board.ts';
import { TransportError, type SerialTransport, type TransportCloseReason } from '../../src/serial/transport.ts';
import { ascii } from './helpers.ts';

/** Lets every pending promise callback run (and anything they chain). */
export const settle = (): Promise<void> => new Promise((resolve) => setImmediate(resolve));

export class ManualClock implements Clock {
  private t = 0;
  private nextId = 1;
  private readonly timers = new Map<number, { at: number; fn: () => void }>();

  now(): number {
    return this.t;
  }

  setTimeout(fn: () => void, delay_ms: number): TimerHandle {
    const id = this.nextId++;
    this.timers.set(id, { at: this.t + Math.max(0, delay_ms), fn });
    return id;
  }

  clearTimeout(handle: TimerHandle): void {
    this.timers.delete(handle as number);
  }

  get pending(): number {
    return this.timers.size;
  }

  /** Moves time forward, running each timer at its time (in order) and settling promises after each. */
  async advance(ms: number): Promise<void> {
    const end = this.t + ms;
    await settle();
    for (;;) {
      let first: [number, { at: number; fn: () => void }] | undefined;
      for (const entry of this.timers) if (entry[1].at <= end && (!first || entry[1].at < first[1].at || (entry[1].at === first[1].at && entry[0] < first[0]))) first = entry;
      if (!first) break;
      this.timers.delete(first[0]);
      this.t = first[1].at;
      first[1].fn();
      await settle();
    }
    this.t = end;
    await settle();
  }
}

/**
 * A port the test controls: it records writes, delivers what the test "receives", can be
 * unplugged and plugged back, and can have a fake board behind it answering Q.
 */
export class FakeTransport implements SerialTransport {
  readonly kind = 'virtual' as const;
  readonly label = 'fake port';
  onData?: (bytes: Uint8Array) => void;
  onClose?: (reason: TransportCloseReason, detail?: string) => void;
  onNotice?: (text: string) => void;
  isOpen = false;
  /** Whether the device is there (open/reopen succeed). */
  present = true;
  /** open() rejects with this. */
  openError: Error | undefined;
  /** write() rejects while set. */
  writeError: Error | undefined;
  /** Answers each page line (without "\r\n"); undefined = no board. */
  board: ((line: string) => string | undefined) | undefined;
  /** Gets every written chunk as bytes (a board model behind the port). */
  sink: ((bytes: Uint8Array) => void) | undefined;
  /** Resolves a pending open/reopen by hand when set (to test overlaps). */
  holdOpen = false;
  private held: (() => void)[] = [];
  readonly writes: string[] = [];
  openCalls = 0;
  reopenCalls = 0;
  closeCalls = 0;

  async open(): Promise<void> {
    ++this.openCalls;
    if (this.holdOpen) await new Promise<void>((r) => this.held.push(r));
    if (this.openError) throw this.openError;
    if (!this.present) throw new TransportError('fake port is not there');
    this.isOpen = true;
  }

  releaseHeld(): void {
    for (const r of this.held.splice(0)) r();
  }

  async reopen(): Promise<boolean> {
    ++this.reopenCalls;
    if (this.holdOpen) await new Promise<void>((r) => this.held.push(r));
    if (!this.present) return false;
    this.isOpen = true;
    return true;
  }

  async write(bytes: Uint8Array): Promise<void> {
    if (!this.isOpen) throw new TransportError('fake port is not open');
    if (this.writeError) throw this.writeError;
    this.sink?.(bytes.slice());
    const text = new TextDecoder('latin1').decode(bytes);
    for (const line of text.split('\r\n').filter(Boolean)) {
      this.writes.push(line);
      const answer = this.board?.(line);
      if (answer !== undefined) queueMicrotask(() => this.receive(answer));
    }
  }

  async close(): Promise<void> {
    ++this.closeCalls;
    if (!this.isOpen) return;
    this.isOpen = false;
    this.onClose?.('closed');
  }

  /** Bytes from the board. */
  receive(text: string): void {
    if (this.isOpen) this.onData?.(ascii(text));
  }

  unplug(detail = 'cable pulled'): void {
    this.present = false;
    this.end('unplugged', detail);
  }

  end(reason: TransportCloseReason, detail?: string): void {
    if (!this.isOpen) return;
    this.isOpen = false;
    this.onClose?.(reason, detail);
  }

  queries(): number {
    return this.writes.filter((w) => w === '$EBQ*56').length;
  }
}

/**
 * The board's C core (native/board.c in the wasm build) behind a FakeTransport: what the page
 * writes goes to board_rx, and every 50 ms of the clock one board pass runs and what it
 * queued is delivered. `cut` is a blackout (the cable's wires cut, the port still there):
 * bytes are lost both ways. `powered` false: no passes, nothing heard.
 */
export class BoardBehindPort {
  cut = false;
  powered = true;
  private timer: TimerHandle | undefined;

  constructor(
    readonly board: Board,
    readonly port: FakeTransport,
    private readonly clock: ManualClock,
  ) {
    port.sink = (bytes) => {
      if (this.cut || !this.powered) return;
      board.rx(bytes);
      queueMicrotask(() => this.deliver());
    };
    const tick = () => {
      this.timer = clock.setTimeout(tick, 50);
      if (!this.powered) return;
      board.step({ battery_v: 50, battery_a: 0, wheel_speed_mps: 0 });
      this.deliver();
    };
    this.timer = clock.setTimeout(tick, 50);
  }

  private deliver(): void {
    const tx = this.board.takeTx(); // taken even when unheard: a cut line loses bytes
    if (tx.length && !this.cut && this.port.isOpen) this.port.onData?.(tx);
  }

  stop(): void {
    if (this.timer !== undefined) this.clock.clearTimeout(this.timer);
    this.port.sink = undefined;
  }
}
