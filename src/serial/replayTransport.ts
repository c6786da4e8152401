/**
 * A recorded log played back as if a board were sending it: the board → page lines ('in'
 * records) arrive with their original spacing divided by the speed factor, or as fast as
 * possible (in slices, yielding between them, so the page stays responsive). A replay
 * cannot hear the page: write() accepts and discards the bytes, and says so once per
 * session through onNotice. At the end of the log the session ends as 'closed'
 * ("end of the recording"), which the connection takes as final.
 *
 * A pause in the recording longer than maxGap_ms (60 s) plays as bridge_ms (1 s, under the
 * link's 1.5 s watchdog): the page's log keeps every session since the storage was cleared, so
 * "Replay this log" after a reload would otherwise stand silent for the hours between two
 * visits, and a capture for however long its cable was out. Each such pause is counted
 * (bridgedGaps) and said once through onNotice.
 */
import { asciiBytes } from './codec.ts';
import { systemClock, type Clock, type TimerHandle } from './clock.ts';
import type { LogRecord } from './telemetryLog.ts';
import { TransportError, abortError, type SerialTransport, type TransportCloseReason } from './transport.ts';

/** A factor on the recorded pace (2 = twice as fast), or 'max' for no waiting. */
export type ReplaySpeed = number | 'max';

export interface ReplayOptions {
  speed?: ReplaySpeed;
  clock?: Clock;
  label?: string;
  /** With speed 'max', lines handed over per slice. */
  linesPerSlice?: number;
  /** A longer pause between two lines plays as bridge_ms. */
  maxGap_ms?: number;
  bridge_ms?: number;
}

export const MAX_REPLAY_GAP_MS = 60_000;
export const REPLAY_BRIDGE_MS = 1_000;

export class ReplayTransport implements SerialTransport {
  readonly kind = 'replay' as const;
  readonly label: string;
  onData?: (bytes: Uint8Array) => void;
  onClose?: (reason: TransportCloseReason, detail?: string) => void;
  onNotice?: (text: string) => void;

  private readonly lines: readonly LogRecord[];
  /** Each line's time on the replay's clock: its log time with the long pauses before it shortened. */
  private readonly at_ms: Float64Array;
  /** Pauses over maxGap_ms that play as bridge_ms. */
  readonly bridgedGaps: number;
  private readonly clock: Clock;
  private readonly linesPerSlice: number;
  private speedValue: ReplaySpeed;
  private open_ = false;
  private next = 0;
  private timer: TimerHandle | undefined;
  /** Log time reached, and the clock time it was reached at (for changing speed midway). */
  private logTime_ms = 0;
  private wallAt_ms = 0;
  private ignoredBytes = 0;

  constructor(records: readonly LogRecord[], options: ReplayOptions = {}) {
    // No copy of a million-line log that holds board lines only (a file read for replay).
    this.lines = records.every((r) => r.direction === 'in') ? records : records.filter((r) => r.direction === 'in');
    this.clock = options.clock ?? systemClock;
    this.linesPerSlice = options.linesPerSlice ?? 200;
    this.speedValue = checkSpeed(options.speed ?? 1);
    this.label = options.label ?? `replay of ${this.lines.length} lines`;
    const maxGap_ms = options.maxGap_ms ?? MAX_REPLAY_GAP_MS;
    const bridge_ms = options.bridge_ms ?? REPLAY_BRIDGE_MS;
    this.at_ms = new Float64Array(this.lines.length);
    let cut_ms = 0;
    let bridged = 0;
    for (let i = 0; i < this.lines.length; ++i) {
      const gap_ms = i === 0 ? 0 : this.lines[i].time_ms - this.lines[i - 1].time_ms;
      if (gap_ms > maxGap_ms) {
        cut_ms += gap_ms - bridge_ms;
        ++bridged;
      }
      this.at_ms[i] = this.lines[i].time_ms - cut_ms;
    }
    this.bridgedGaps = bridged;
  }

  get isOpen(): boolean {
    return this.open_;
  }

  get speed(): ReplaySpeed {
    return this.speedValue;
  }

  /** Lines handed over so far in this session. */
  get position(): number {
    return this.next;
  }

  get length(): number {
    return this.lines.length;
  }

  /** Starts from the first line. */
  async open(signal?: AbortSignal): Promise<void> {
    if (this.open_) return;
    if (signal?.aborted) throw abortError(signal, `opening the ${this.label}`);
    this.open_ = true;
    this.next = 0;
    this.ignoredBytes = 0;
    this.logTime_ms = this.at_ms[0] ?? 0;
    this.wallAt_ms = this.clock.now();
    if (this.bridgedGaps > 0) {
      this.onNotice?.(`${this.label}: ${this.bridgedGaps} pause${this.bridgedGaps === 1 ? '' : 's'} of over ${MAX_REPLAY_GAP_MS / 1000} s in the recording (between sessions, or the line down) play${this.bridgedGaps === 1 ? 's' : ''} as ${REPLAY_BRIDGE_MS / 1000} s`);
    }
    this.schedule();
  }

  async write(bytes: Uint8Array): Promise<void> {
    if (!this.open_) throw new TransportError(`the ${this.label} is not open`);
    if (this.ignoredBytes === 0) this.onNotice?.(`${this.label}: bytes written to a replay are ignored (the recording cannot answer)`);
    this.ignoredBytes += bytes.length;
  }

  async close(): Promise<void> {
    this.end('closed');
  }

  /** Changes the pace from now on; the line due next keeps its place in log time. */
  setSpeed(speed: ReplaySpeed): void {
    checkSpeed(speed);
    if (this.open_) {
      this.logTime_ms = this.logNow();
      this.wallAt_ms = this.clock.now();
    }
    this.speedValue = speed;
    if (this.open_) {
      this.clearTimer();
      this.schedule();
    }
  }

  private logNow(): number {
    if (this.speedValue === 'max') return this.logTime_ms;
    return this.logTime_ms + (this.clock.now() - this.wallAt_ms) * this.speedValue;
  }

  private schedule(): void {
    if (!this.open_) return;
    if (this.next >= this.lines.length) {
      this.end('closed', 'end of the recording');
      return;
    }
    const delay_ms = this.speedValue === 'max' ? 0 : Math.max(0, (this.at_ms[this.next] - this.logNow()) / this.speedValue);
    this.timer = this.clock.setTimeout(() => {
      this.timer = undefined;
      this.deliver();
    }, delay_ms);
  }

  /** Hands over every line due now (or one slice at full speed) as one chunk. */
  private deliver(): void {
    if (!this.open_) return;
    const now = this.logNow();
    let text = '';
    const slice = this.speedValue === 'max' ? this.linesPerSlice : Infinity;
    let n = 0;
    while (this.next < this.lines.length && n < slice && (this.speedValue === 'max' || this.at_ms[this.next] <= now + 1e-9 || n === 0)) {
      text += this.lines[this.next].raw + '\r\n';
      ++this.next;
      ++n;
    }
    if (this.speedValue === 'max') this.logTime_ms = this.at_ms[this.next - 1];
    this.onData?.(asciiBytes(text));
    this.schedule();
  }

  private clearTimer(): void {
    if (this.timer !== undefined) this.clock.clearTimeout(this.timer);
    this.timer = undefined;
  }

  private end(reason: TransportCloseReason, detail?: string): void {
    if (!this.open_) return;
    this.open_ = false;
    this.clearTimer();
    if (this.ignoredBytes > 0) this.onNotice?.(`${this.label}: ${this.ignoredBytes} bytes written during the replay were ignored`);
    this.onClose?.(reason, detail);
  }
}

function checkSpeed(speed: ReplaySpeed): ReplaySpeed {
  if (speed !== 'max' && !(Number.isFinite(speed) && speed > 0)) throw new RangeError(`replay speed must be a positive factor or 'max', got ${speed}`);
  return speed;
}
