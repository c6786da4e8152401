/**
 * A serial device in Node (a USB adapter, or one end of a PTY pair in the end-to-end test)
 * through the `serialport` package. Node only: page code never imports this file.
 * Reopening means opening the same path again, which works once the device (or the PTY
 * link) is back.
 *
 * serialport 13 notices a vanished device only when a read or a poll fails at that moment.
 * A tty that is hung up while a read is under way (the PTY's other end closed) then reads
 * 0 bytes forever, which serialport retries in a loop without ever reporting it. So while
 * open, the transport probes the descriptor every PROBE_INTERVAL_MS with a zero-length
 * write, which a live tty accepts and a hung-up one answers with EIO; that, and any failed
 * write, ends the session as 'unplugged'.
 *
 * One SerialPort object serves every session (serialport's stream may be opened again after
 * it closed), so a long-running host that reconnects many times keeps one stream and one set
 * of listeners. @serialport/bindings-cpp 13.0.0 still leaks its native Poller (~2.4 KB) on
 * every successful open — its destroy() drops the C++ object without deleting it — which no
 * caller can avoid; a device that is not there is never handed to serialport (one stat). So the leak grows with
 * the times the device actually came back, not with polls: docs/serial-protocol.md, "Node
 * host", gives the measurement (bench/serialReopen.ts).
 */
import { write as fsWrite } from 'node:fs';
import { access } from 'node:fs/promises';
import { SerialPort } from 'serialport';
import { TransportError, abortError, errorText, type SerialTransport, type TransportCloseReason } from './transport.ts';

const PROBE_INTERVAL_MS = 250;
/** Errors of a device that is gone (hung-up tty, unplugged USB adapter). */
const GONE = new Set(['EIO', 'ENXIO', 'ENODEV', 'EBADF']);

export interface NodeSerialTransportOptions {
  path: string;
  baudRate?: number;
}

export class NodeSerialTransport implements SerialTransport {
  readonly kind = 'node-serial' as const;
  readonly path: string;
  readonly baudRate: number;
  onData?: (bytes: Uint8Array) => void;
  onClose?: (reason: TransportCloseReason, detail?: string) => void;
  onNotice?: (text: string) => void;
  /** The one stream, made on the first open and reused. */
  private serial: SerialPort | undefined;
  /** Set while a session is open: the stream, for the session's own checks. */
  private port: SerialPort | undefined;
  private probe: ReturnType<typeof setInterval> | undefined;
  private opens = 0;

  constructor(options: NodeSerialTransportOptions) {
    this.path = options.path;
    this.baudRate = options.baudRate ?? 115200;
  }

  get label(): string {
    return `${this.path} at ${this.baudRate} baud`;
  }

  get isOpen(): boolean {
    return this.port !== undefined;
  }

  /** Successful opens so far (each costs bindings-cpp one leaked Poller). */
  get openCount(): number {
    return this.opens;
  }

  private stream(): SerialPort {
    if (this.serial) return this.serial;
    const port = new SerialPort({ path: this.path, baudRate: this.baudRate, dataBits: 8, stopBits: 1, parity: 'none', rtscts: false, autoOpen: false });
    port.on('data', (chunk: Buffer) => {
      if (this.port === port) this.onData?.(new Uint8Array(chunk.buffer, chunk.byteOffset, chunk.length));
    });
    // An error on an open port is followed by 'close'; the listener keeps it from being thrown.
    port.on('error', (err: Error) => {
      if (this.port === port) this.onNotice?.(`${this.label}: ${errorText(err)}`);
    });
    port.on('close', (err: (Error & { disconnected?: boolean }) | null) => {
      // A late 'close' of an earlier session while the stream is open again: not this session's.
      if (port.isOpen) return;
      // A read that failed on a vanished device: serialport calls that 'disconnected'.
      this.end(port, err?.disconnected ? 'unplugged' : 'error', err ? errorText(err) : 'the port closed');
    });
    this.serial = port;
    return port;
  }

  async open(signal?: AbortSignal): Promise<void> {
    if (this.port) return;
    if (signal?.aborted) throw abortError(signal, `opening ${this.label}`);
    // A device that is not there is not handed to serialport at all: the 2 s poll of a removed
    // device then costs one stat, nothing native.
    try {
      await access(this.path);
    } catch (e) {
      throw new TransportError(`could not open ${this.label}: ${errorText(e)}`, e);
    }
    const port = this.stream();
    await new Promise<void>((resolve, reject) => {
      port.open((err) => (err ? reject(new TransportError(`could not open ${this.label}: ${errorText(err)}`, err)) : resolve()));
    });
    ++this.opens;
    if (signal?.aborted) {
      await closePort(port);
      throw abortError(signal, `opening ${this.label}`);
    }
    this.port = port;
    this.probe = setInterval(() => this.probeDevice(port), PROBE_INTERVAL_MS);
    this.probe.unref?.();
  }

  private probeDevice(port: SerialPort): void {
    const fd = (port.port as { fd?: number | null } | undefined)?.fd;
    if (this.port !== port || typeof fd !== 'number') return; // no descriptor to probe (Windows)
    fsWrite(fd, new Uint8Array(0), (err) => {
      if (err?.code && GONE.has(err.code)) this.end(port, 'unplugged', `${err.code}: the device hung up`);
    });
  }

  /** Ends the session once: stops the probe, closes the port, reports why. */
  private end(port: SerialPort, reason: TransportCloseReason, detail: string): void {
    if (this.port !== port) return; // not in a session: already ended (close() reports 'closed' itself)
    this.port = undefined;
    clearInterval(this.probe);
    this.probe = undefined;
    // Closing the descriptor also stops serialport's read loop on a hung-up tty.
    void closePort(port).then(() => this.onClose?.(reason, detail));
  }

  write(bytes: Uint8Array): Promise<void> {
    const port = this.port;
    if (!port) return Promise.reject(new TransportError(`${this.label} is not open`));
    return new Promise<void>((resolve, reject) => {
      port.write(Buffer.from(bytes.buffer, bytes.byteOffset, bytes.length), (err) => {
        if (!err) return resolve();
        reject(new TransportError(`write to ${this.label} failed: ${errorText(err)}`, err));
        // A failed write ends the session (the contract of SerialTransport).
        const code = (err as { code?: string }).code;
        this.end(port, code && GONE.has(code) ? 'unplugged' : 'error', `write failed: ${errorText(err)}`);
      });
    });
  }

  async close(): Promise<void> {
    const port = this.port;
    if (!port) return;
    this.port = undefined;
    clearInterval(this.probe);
    this.probe = undefined;
    await closePort(port);
    this.onClose?.('closed');
  }

  async reopen(signal?: AbortSignal): Promise<boolean> {
    if (this.port) return true;
    try {
      await this.open(signal);
      return true;
    } catch {
      // Not there yet (ENOENT while the link is missing): the caller tries again later.
      return false;
    }
  }
}

function closePort(port: SerialPort): Promise<void> {
  return new Promise((resolve) => {
    if (!port.isOpen) return resolve();
    port.close(() => resolve());
  });
}
