/**
 * One interface for every way bytes reach the page: a USB serial port through Web Serial,
 * the in-page virtual board, a replayed log, and (in Node, for tests and tools) a serial
 * device through the `serialport` package. The codec and the connection (connection.ts)
 * see only this, so the same state machine runs against the real board, the simulator and
 * a recording.
 *
 * The contract every transport keeps:
 * - The owner assigns onData/onClose/onNotice before open(); they may be reassigned any time.
 * - open(signal?) resolves once bytes can flow both ways, or rejects with a TransportError
 *   whose message a person can act on ("port is already open in another tab", …). Aborting
 *   the signal rejects the pending open and leaves the transport closed. open() on an open
 *   transport resolves at once.
 * - onData gets the received bytes in order, in chunks of any size, and is never called
 *   after close() was called or onClose fired. A chunk is the transport's to reuse only after
 *   onData returns: a receiver that keeps bytes copies them.
 * - write(bytes) resolves when the bytes were handed to the driver (not when they reached
 *   the far end). Writes go out in call order. It rejects with a TransportError when the
 *   transport is not open or the device failed; a failure also ends the session (onClose).
 * - close() ends the session and releases everything (stream locks, the port, timers,
 *   subscriptions). It is idempotent, resolves when done and never rejects: there is
 *   nothing a caller could do about a failed close.
 * - onClose(reason, detail) fires exactly once per open session, however it ends:
 *     'unplugged'  the device went away (USB cable pulled, the PTY's other end vanished);
 *                  it may come back, so reopen() is worth trying;
 *     'error'      an I/O failure on a device that is still there; retrying may help;
 *     'closed'     the session ended on purpose (close(), or a replay reached its end);
 *                  do not retry.
 * - reopen(signal?) is present when the transport can find the same device again: after an
 *   'unplugged' or 'error' close it resolves true once the same port is open again, and
 *   false while it is not there (call again later). It never rejects; what went wrong is
 *   reported through onNotice.
 * - onNotice(text) carries human-readable remarks for the log ("replay ignores writes").
 */
export type TransportKind = 'web-serial' | 'virtual' | 'replay' | 'node-serial';
export type TransportCloseReason = 'unplugged' | 'closed' | 'error';

export interface SerialTransport {
  readonly kind: TransportKind;
  /** Names the device for a person: "USB serial 2341:0043", "/tmp/page", "virtual board", "replay ×2". */
  readonly label: string;
  readonly isOpen: boolean;
  open(signal?: AbortSignal): Promise<void>;
  write(bytes: Uint8Array): Promise<void>;
  close(): Promise<void>;
  onData?: (bytes: Uint8Array) => void;
  onClose?: (reason: TransportCloseReason, detail?: string) => void;
  onNotice?: (text: string) => void;
  reopen?(signal?: AbortSignal): Promise<boolean>;
}

/** A transport failure with a message meant for the person at the page. */
export class TransportError extends Error {
  override name = 'TransportError';
  constructor(
    message: string,
    /** The underlying error, for the console. */
    override readonly cause?: unknown,
  ) {
    super(message);
  }
}

/** The rejection of an open() whose signal was aborted. */
export function abortError(signal: AbortSignal | undefined, what: string): TransportError {
  const why = signal?.reason instanceof Error ? `: ${signal.reason.message}` : '';
  return new TransportError(`${what} was cancelled${why}`);
}

/** One-line text of any thrown value. */
export function errorText(e: unknown): string {
  if (e instanceof Error) return e.name && e.name !== 'Error' && !e.message.startsWith(e.name) ? `${e.name}: ${e.message}` : e.message;
  return String(e);
}
