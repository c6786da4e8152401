/**
 * The Web Serial transport against a stand-in for navigator.serial that behaves as Chrome's
 * does where it matters: port.close() refuses while a stream is locked, a pulled cable
 * errors the read with NetworkError, nulls `readable` and fires 'disconnect'.
 */
import { describe, expect, it } from 'vitest';
import type { WebSerial, WebSerialOptions, WebSerialPort, WebSerialPortInfo } from '../../src/serial/webSerial.d.ts';
import { WebSerialTransport, requestWebSerialPort, webSerialSupport } from '../../src/serial/webSerialTransport.ts';
import { settle } from './fakes.ts';
import { ascii } from './helpers.ts';

class FakePort extends EventTarget implements WebSerialPort {
  readable: ReadableStream<Uint8Array> | null = null;
  writable: WritableStream<Uint8Array> | null = null;
  connected = true;
  opened: WebSerialOptions | undefined;
  written: string[] = [];
  closeCalls = 0;
  private rx: ReadableStreamDefaultController<Uint8Array> | undefined;

  constructor(
    private readonly info: WebSerialPortInfo,
    private readonly serial?: FakeSerial,
  ) {
    super();
  }

  getInfo(): WebSerialPortInfo {
    return this.info;
  }

  async open(options: WebSerialOptions): Promise<void> {
    if (this.opened) throw new DOMException('The port is already open.', 'InvalidStateError');
    if (!this.connected) throw new DOMException('Failed to open serial port.', 'NetworkError');
    this.opened = options;
    this.readable = new ReadableStream<Uint8Array>({ start: (c) => void (this.rx = c) });
    this.writable = new WritableStream<Uint8Array>({ write: (chunk) => void this.written.push(new TextDecoder().decode(chunk)) });
  }

  async close(): Promise<void> {
    ++this.closeCalls;
    if (this.readable?.locked || this.writable?.locked) throw new TypeError('Cannot close a locked stream');
    this.opened = undefined;
    this.readable = this.writable = null;
  }

  send(text: string): void {
    this.rx?.enqueue(ascii(text));
  }

  /** A non-fatal error: this stream errors, a fresh one replaces it. */
  framingError(): void {
    const old = this.rx;
    this.readable = new ReadableStream<Uint8Array>({ start: (c) => void (this.rx = c) });
    old?.error(new DOMException('Framing error', 'FramingError'));
  }

  unplug(): void {
    this.connected = false;
    this.rx?.error(new DOMException('The device has been lost.', 'NetworkError'));
    this.readable = null;
    const e = new Event('disconnect', { bubbles: true });
    this.dispatchEvent(e);
    this.serial?.dispatchEvent(Object.defineProperty(new Event('disconnect'), 'target', { value: this }));
  }
}

class FakeSerial extends EventTarget implements WebSerial {
  ports: WebSerialPort[] = [];
  chosen: WebSerialPort | Error | undefined;
  async getPorts(): Promise<WebSerialPort[]> {
    return this.ports.slice();
  }
  async requestPort(): Promise<WebSerialPort> {
    if (this.chosen instanceof Error) throw this.chosen;
    if (!this.chosen) throw new DOMException('No port selected by the user.', 'NotFoundError');
    return this.chosen;
  }
}

function setup(info: WebSerialPortInfo = { usbVendorId: 0x2341, usbProductId: 0x0043 }) {
  const serial = new FakeSerial();
  const port = new FakePort(info, serial);
  serial.ports.push(port);
  const t = new WebSerialTransport(port, { serial });
  const data: string[] = [];
  const closes: string[] = [];
  t.onData = (b) => data.push(new TextDecoder().decode(b));
  t.onClose = (r, d) => closes.push(`${r}${d ? `: ${d}` : ''}`);
  return { serial, port, t, data, closes };
}

describe('web serial support', () => {
  it('explains what is missing', () => {
    expect(webSerialSupport({ navigator: {} })).toEqual({
      ok: false,
      message: expect.stringMatching(/^This browser has no Web Serial \(navigator.serial\): use Chrome, Edge or Opera.*Firefox and Safari/),
    });
    expect(webSerialSupport({ navigator: {}, isSecureContext: false, location: { origin: 'http://192.168.1.5:5173' } })).toEqual({
      ok: false,
      message: expect.stringMatching(/^Web Serial needs a secure context \(https:\/\/ or http:\/\/localhost\); this page is served from http:\/\/192.168.1.5:5173/),
    });
    const serial = new FakeSerial();
    expect(webSerialSupport({ navigator: { serial } })).toEqual({ ok: true, serial });
    expect(webSerialSupport().ok).toBe(false); // Node has no navigator.serial
  });

  it('turns a dismissed chooser into "no port chosen"', async () => {
    const serial = new FakeSerial();
    await expect(requestWebSerialPort({ serial })).rejects.toThrow(/^no port chosen$/);
    serial.chosen = new DOMException('Must be handling a user gesture to show a permission request.', 'SecurityError');
    await expect(requestWebSerialPort({ serial })).rejects.toThrow(/must be opened by a click/);
    const port = new FakePort({});
    serial.chosen = port;
    await expect(requestWebSerialPort({ serial })).resolves.toBe(port);
    await expect(requestWebSerialPort()).rejects.toThrow(/no Web Serial/);
  });
});

describe('web serial transport', () => {
  it('opens 8N1 at 115200 (or 9600), reads and writes', async () => {
    const { port, t, data } = setup();
    expect(t.label).toBe('USB serial 2341:0043 at 115200 baud');
    await t.open();
    expect(port.opened).toEqual({ baudRate: 115200, dataBits: 8, stopBits: 1, parity: 'none', flowControl: 'none' });
    port.send('$EBQ');
    port.send('*56\r\n');
    await settle();
    expect(data.join('')).toBe('$EBQ*56\r\n');
    await t.write(ascii('$EBK,1*51\r\n'));
    await t.write(ascii('$EBK,2*52\r\n'));
    expect(port.written).toEqual(['$EBK,1*51\r\n', '$EBK,2*52\r\n']);
    const slow = new WebSerialTransport(new FakePort({}), { baudRate: 9600, serial: new FakeSerial() });
    expect(slow.label).toBe('serial port at 9600 baud');
  });

  it('close() releases the locks, closes the port once, reports closed', async () => {
    const { port, t, closes } = setup();
    await t.open();
    await Promise.all([t.close(), t.close()]);
    expect(port.closeCalls).toBe(1);
    expect(port.opened).toBeUndefined(); // close() succeeded: no stream was locked
    expect(closes).toEqual(['closed']);
    await expect(t.write(ascii('x'))).rejects.toThrow(/is not open/);
  });

  it('unplugging releases the locks, closes the port, reports unplugged once', async () => {
    const { port, t, closes } = setup();
    await t.open();
    port.unplug();
    await settle();
    expect(closes).toEqual(['unplugged: the device was disconnected']);
    expect(port.closeCalls).toBe(1);
    expect(port.opened).toBeUndefined(); // closed for real: both locks were released first
    expect(t.isOpen).toBe(false);
    expect(await t.reopen()).toBe(false); // still unplugged
  });

  it('a fatal read error without the event is also an unplug; a framing error is not', async () => {
    const { port, t, data, closes } = setup();
    await t.open();
    port.framingError();
    await settle();
    port.send('after');
    await settle();
    expect(data).toEqual(['after']);
    expect(closes).toEqual([]);
    // Only the stream fails: no 'disconnect' event.
    port.connected = false;
    (port as unknown as { rx: ReadableStreamDefaultController<Uint8Array> }).rx.error(new DOMException('The device has been lost.', 'NetworkError'));
    port.readable = null;
    await settle();
    expect(closes).toEqual(['unplugged: NetworkError: The device has been lost.']);
    expect(port.opened).toBeUndefined();
  });

  it('reopen() finds the same port object, or the same USB device as a new object', async () => {
    const { serial, port, t, closes } = setup();
    await t.open();
    port.unplug();
    await settle();
    port.connected = true;
    expect(await t.reopen()).toBe(true);
    expect(port.opened).toBeDefined();
    port.unplug();
    await settle();
    // Replugged: the browser lists a new object for the same adapter, and another device.
    const other = new FakePort({ usbVendorId: 0x0403, usbProductId: 0x6001 }, serial);
    const again = new FakePort({ usbVendorId: 0x2341, usbProductId: 0x0043 }, serial);
    serial.ports = [other, again];
    expect(await t.reopen()).toBe(true);
    expect(other.opened).toBeUndefined();
    expect(again.opened).toBeDefined();
    expect(closes).toEqual(['unplugged: the device was disconnected', 'unplugged: the device was disconnected']);
    await t.close();
    expect(again.opened).toBeUndefined();
  });

  it('a port without USB ids comes back only as the same object', async () => {
    const { serial, port, t } = setup({});
    await t.open();
    port.unplug();
    await settle();
    serial.ports = [new FakePort({}, serial)];
    expect(await t.reopen()).toBe(false);
  });

  it('says why an open failed', async () => {
    const { port, t } = setup();
    await port.open({ baudRate: 9600 });
    await expect(t.open()).rejects.toThrow('USB serial 2341:0043 at 115200 baud is already open (another tab or program may be using it)');
    const ac = new AbortController();
    ac.abort(new Error('closed by the page'));
    await expect(t.open(ac.signal)).rejects.toThrow(/was cancelled: closed by the page/);
  });
});
