/**
 * A USB serial port through the browser's Web Serial API (Chrome, Edge, Opera on desktop).
 *
 * Unplugging is seen two ways, whichever comes first: the 'disconnect' event (on the port,
 * bubbling to navigator.serial) and a fatal read error. Either way the reader's and the
 * writer's locks are released and the port is closed, so the same port can be opened again,
 * then onClose('unplugged') fires. reopen() looks for the same device among the ports this
 * origin may use (navigator.serial.getPorts(): no user gesture needed) — the same object,
 * or one with the same USB vendor and product id, since a replugged adapter can come back
 * as a new object — and opens it.
 */
import type { WebSerial, WebSerialPort, WebSerialPortInfo, WebSerialPortRequestOptions } from './webSerial.d.ts';
import { TransportError, abortError, errorText, type SerialTransport, type TransportCloseReason } from './transport.ts';

export const DEFAULT_BAUD = 115200;
/** The rates the protocol allows (docs/serial-protocol.md). */
export const SUPPORTED_BAUDS = [115200, 9600] as const;
export type SupportedBaud = (typeof SUPPORTED_BAUDS)[number];

export type WebSerialSupport = { ok: true; serial: WebSerial } | { ok: false; message: string };

interface WebSerialEnvironment {
  navigator?: { serial?: WebSerial };
  isSecureContext?: boolean;
  location?: { origin?: string };
}

/** Whether this page can use Web Serial, and if not a message saying why and what to do. */
export function webSerialSupport(env: WebSerialEnvironment = globalThis as unknown as WebSerialEnvironment): WebSerialSupport {
  const serial = env.navigator?.serial;
  if (serial) return { ok: true, serial };
  if (env.isSecureContext === false) {
    const origin = env.location?.origin ?? 'this origin';
    return {
      ok: false,
      message: `Web Serial needs a secure context (https:// or http://localhost); this page is served from ${origin}. Open it over https or on localhost to reach a USB board. The virtual board works here.`,
    };
  }
  return {
    ok: false,
    message: 'This browser has no Web Serial (navigator.serial): use Chrome, Edge or Opera on a desktop to reach a USB board. Firefox and Safari do not support it. The virtual board works here.',
  };
}

/**
 * Asks the person to pick a port. Browsers allow this only inside a user gesture (a click
 * handler), before any await. Rejects with a TransportError; "no port chosen" when the
 * chooser was dismissed.
 */
export async function requestWebSerialPort(options: WebSerialPortRequestOptions & { serial?: WebSerial } = {}): Promise<WebSerialPort> {
  const { serial: given, ...request } = options;
  const support = given ? ({ ok: true, serial: given } as const) : webSerialSupport();
  if (!support.ok) throw new TransportError(support.message);
  try {
    return await support.serial.requestPort(request);
  } catch (e) {
    const name = (e as { name?: string }).name;
    if (name === 'NotFoundError') throw new TransportError('no port chosen', e);
    if (name === 'SecurityError') throw new TransportError('the browser refused the port chooser: it must be opened by a click (and is blocked in iframes without the "serial" permission)', e);
    throw new TransportError(`could not ask for a serial port: ${errorText(e)}`, e);
  }
}

export function describeWebSerialPort(info: WebSerialPortInfo): string {
  const hex4 = (n: number) => n.toString(16).padStart(4, '0');
  if (info.usbVendorId !== undefined && info.usbProductId !== undefined) return `USB serial ${hex4(info.usbVendorId)}:${hex4(info.usbProductId)}`;
  if (info.bluetoothServiceClassId !== undefined) return 'Bluetooth serial port';
  return 'serial port';
}

export interface WebSerialTransportOptions {
  baudRate?: SupportedBaud;
  /** navigator.serial, or a stand-in in tests. */
  serial?: WebSerial;
}

export class WebSerialTransport implements SerialTransport {
  readonly kind = 'web-serial' as const;
  readonly baudRate: SupportedBaud;
  onData?: (bytes: Uint8Array) => void;
  onClose?: (reason: TransportCloseReason, detail?: string) => void;
  onNotice?: (text: string) => void;

  private port: WebSerialPort;
  private readonly info: WebSerialPortInfo;
  private readonly serial: WebSerial | undefined;
  private session: Session | undefined;

  constructor(port: WebSerialPort, options: WebSerialTransportOptions = {}) {
    this.port = port;
    this.info = port.getInfo();
    this.baudRate = options.baudRate ?? DEFAULT_BAUD;
    this.serial = options.serial ?? webSerialSupportOrUndefined();
  }

  get label(): string {
    return `${describeWebSerialPort(this.info)} at ${this.baudRate} baud`;
  }

  get isOpen(): boolean {
    return this.session !== undefined && !this.session.ended;
  }

  async open(signal?: AbortSignal): Promise<void> {
    if (this.isOpen) return;
    if (signal?.aborted) throw abortError(signal, `opening ${this.label}`);
    try {
      await this.port.open({ baudRate: this.baudRate, dataBits: 8, stopBits: 1, parity: 'none', flowControl: 'none' });
    } catch (e) {
      throw new TransportError(openFailure(e, this.label), e);
    }
    if (signal?.aborted) {
      await this.port.close().catch(() => {});
      throw abortError(signal, `opening ${this.label}`);
    }
    if (!this.port.writable || !this.port.readable) {
      await this.port.close().catch(() => {});
      throw new TransportError(`${this.label} opened without streams: it was unplugged while opening`);
    }
    this.session = new Session(this.port, this.serial, this.port.writable.getWriter(), {
      data: (bytes) => this.onData?.(bytes),
      ended: (reason, detail) => this.onClose?.(reason, detail),
    });
  }

  async write(bytes: Uint8Array): Promise<void> {
    const s = this.session;
    if (!s || s.ended) throw new TransportError(`${this.label} is not open`);
    await s.write(bytes);
  }

  async close(): Promise<void> {
    const s = this.session;
    if (s) await s.end('closed');
  }

  async reopen(signal?: AbortSignal): Promise<boolean> {
    if (this.isOpen) return true;
    if (!this.serial) return false;
    let ports: WebSerialPort[];
    try {
      ports = await this.serial.getPorts();
    } catch (e) {
      this.onNotice?.(`could not list serial ports: ${errorText(e)}`);
      return false;
    }
    const same = ports.find((p) => p === this.port) ?? ports.find((p) => sameDevice(p.getInfo(), this.info));
    // A port object that stays listed while unplugged reports connected === false (Chrome 124+).
    if (!same || same.connected === false) return false;
    this.port = same;
    try {
      await this.open(signal);
      return true;
    } catch (e) {
      this.onNotice?.(`reopening ${this.label}: ${errorText(e)}`);
      return false;
    }
  }
}

function webSerialSupportOrUndefined(): WebSerial | undefined {
  const s = webSerialSupport();
  return s.ok ? s.serial : undefined;
}

function sameDevice(a: WebSerialPortInfo, b: WebSerialPortInfo): boolean {
  // Without USB ids (Bluetooth, built-in ports) only the same object is the same port.
  return a.usbVendorId !== undefined && a.usbVendorId === b.usbVendorId && a.usbProductId === b.usbProductId;
}

function openFailure(e: unknown, label: string): string {
  const name = (e as { name?: string }).name;
  if (name === 'InvalidStateError') return `${label} is already open (another tab or program may be using it)`;
  if (name === 'NetworkError') return `could not open ${label}: it may be in use by another program, or was unplugged`;
  return `could not open ${label}: ${errorText(e)}`;
}

/**
 * One open period of the port: the read loop, the held writer, the disconnect listeners,
 * and a teardown that runs once, whatever ends it.
 */
class Session {
  ended = false;
  private reader: ReadableStreamDefaultReader<Uint8Array> | undefined;
  private readonly loop: Promise<void>;
  private writeChain: Promise<void> = Promise.resolve();
  private teardown: Promise<void> | undefined;

  constructor(
    private readonly port: WebSerialPort,
    private readonly serial: WebSerial | undefined,
    private readonly writer: WritableStreamDefaultWriter<Uint8Array>,
    private readonly notify: { data(bytes: Uint8Array): void; ended(reason: TransportCloseReason, detail?: string): void },
  ) {
    port.addEventListener('disconnect', this.onDisconnect);
    serial?.addEventListener('disconnect', this.onDisconnect);
    this.loop = this.readLoop();
  }

  private readonly onDisconnect = (event: Event): void => {
    if (event.target !== this.port) return;
    void this.end('unplugged', 'the device was disconnected');
  };

  private async readLoop(): Promise<void> {
    let failure: unknown;
    // After a non-fatal error (framing, parity, break, buffer overrun) the port offers a new
    // readable stream; after a fatal one (the device is gone) readable is null.
    while (!this.ended && this.port.readable) {
      const reader = this.port.readable.getReader();
      this.reader = reader;
      try {
        for (;;) {
          const { value, done } = await reader.read();
          if (done) break;
          if (value && !this.ended) this.notify.data(value);
        }
      } catch (e) {
        failure = e;
      } finally {
        reader.releaseLock();
        this.reader = undefined;
      }
      if (this.ended) return;
      if (failure && !isRecoverable(failure)) break;
      failure = undefined;
    }
    if (!this.ended) {
      const name = (failure as { name?: string } | undefined)?.name;
      // NetworkError is what a pulled cable gives; anything else is an I/O error on a port that may still be there.
      void this.end(name === 'NetworkError' || !failure ? 'unplugged' : 'error', failure ? errorText(failure) : 'the port stopped delivering data');
    }
  }

  write(bytes: Uint8Array): Promise<void> {
    const next = this.writeChain.then(async () => {
      if (this.ended) throw new TransportError('the port closed before the write');
      try {
        await this.writer.write(bytes);
      } catch (e) {
        void this.end('error', `write failed: ${errorText(e)}`);
        throw new TransportError(`write failed: ${errorText(e)}`, e);
      }
    });
    this.writeChain = next.catch(() => {});
    return next;
  }

  /** Releases the locks, closes the port, then reports how the session ended. Runs once. */
  end(reason: TransportCloseReason, detail?: string): Promise<void> {
    if (this.teardown) return this.teardown;
    this.ended = true;
    this.port.removeEventListener('disconnect', this.onDisconnect);
    this.serial?.removeEventListener('disconnect', this.onDisconnect);
    this.teardown = (async () => {
      // Cancelling makes the pending read() return; the loop then releases the reader's lock.
      await this.reader?.cancel().catch(() => {});
      await this.loop;
      if (reason === 'closed') await this.writeChain;
      try {
        this.writer.releaseLock();
      } catch {
        // Already released.
      }
      await this.port.close().catch(() => {});
      this.notify.ended(reason, detail);
    })();
    return this.teardown;
  }
}

function isRecoverable(e: unknown): boolean {
  const name = (e as { name?: string }).name;
  return name === 'BufferOverrunError' || name === 'BreakError' || name === 'FramingError' || name === 'ParityError';
}
