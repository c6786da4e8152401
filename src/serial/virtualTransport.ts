/**
 * The in-page virtual board as a transport. The board's firmware core runs elsewhere (the
 * simulation worker); this file knows it only through VirtualBoardLink, so src/serial never
 * imports src/sim. The UI adapts its SimClient, e.g.
 *   { write: (b) => simClient.boardWrite(b),
 *     subscribe: (on) => { listeners.add(on); return () => listeners.delete(on); } }
 * with every snapshot's board.tx bytes passed to the listeners.
 */
import { TransportError, abortError, type SerialTransport, type TransportCloseReason } from './transport.ts';

export interface VirtualBoardLink {
  /** Bytes from the page to the board's UART. */
  write(bytes: Uint8Array): void;
  /** Bytes from the board's UART to the page; returns the unsubscribe function. */
  subscribe(onBytes: (bytes: Uint8Array) => void): () => void;
}

export class VirtualTransport implements SerialTransport {
  readonly kind = 'virtual' as const;
  onData?: (bytes: Uint8Array) => void;
  onClose?: (reason: TransportCloseReason, detail?: string) => void;
  onNotice?: (text: string) => void;
  private unsubscribe: (() => void) | undefined;
  private plugged = true;

  constructor(
    private readonly link: VirtualBoardLink,
    readonly label = 'virtual board',
  ) {}

  get isOpen(): boolean {
    return this.unsubscribe !== undefined;
  }

  async open(signal?: AbortSignal): Promise<void> {
    if (this.isOpen) return;
    if (signal?.aborted) throw abortError(signal, `opening the ${this.label}`);
    if (!this.plugged) throw new TransportError(`the ${this.label} is unplugged`);
    this.unsubscribe = this.link.subscribe((bytes) => {
      if (this.isOpen) this.onData?.(bytes);
    });
  }

  async write(bytes: Uint8Array): Promise<void> {
    if (!this.isOpen) throw new TransportError(`the ${this.label} is not open`);
    this.link.write(bytes);
  }

  async close(): Promise<void> {
    this.end('closed');
  }

  async reopen(signal?: AbortSignal): Promise<boolean> {
    if (!this.plugged) return false;
    await this.open(signal);
    return true;
  }

  /** Pulls the virtual cable: the session ends as 'unplugged' and reopen() fails until plugIn(). */
  unplug(): void {
    this.plugged = false;
    this.end('unplugged', 'the virtual cable was pulled');
  }

  plugIn(): void {
    this.plugged = true;
  }

  private end(reason: TransportCloseReason, detail?: string): void {
    const unsubscribe = this.unsubscribe;
    if (!unsubscribe) return;
    this.unsubscribe = undefined;
    unsubscribe();
    this.onClose?.(reason, detail);
  }
}
