/**
 * The part of the Web Serial API (https://wicg.github.io/serial/) the page uses. TypeScript's
 * DOM lib has no Web Serial types; these are module types (not globals) so they cannot clash
 * with a future lib that adds them, and navigator.serial stays optional: Firefox, Safari and
 * insecure origins do not have it.
 */
export interface WebSerialPortInfo {
  usbVendorId?: number;
  usbProductId?: number;
  bluetoothServiceClassId?: number | string;
}

export interface WebSerialOptions {
  baudRate: number;
  dataBits?: 7 | 8;
  stopBits?: 1 | 2;
  parity?: 'none' | 'even' | 'odd';
  bufferSize?: number;
  flowControl?: 'none' | 'hardware';
}

export interface WebSerialPortFilter {
  usbVendorId?: number;
  usbProductId?: number;
}

export interface WebSerialPortRequestOptions {
  filters?: WebSerialPortFilter[];
}

export interface WebSerialPort extends EventTarget {
  /** Null until open, and after a fatal read error (the device is gone). */
  readonly readable: ReadableStream<Uint8Array> | null;
  readonly writable: WritableStream<Uint8Array> | null;
  /** Chrome 124+: whether the device is physically present. */
  readonly connected?: boolean;
  open(options: WebSerialOptions): Promise<void>;
  close(): Promise<void>;
  getInfo(): WebSerialPortInfo;
  forget?(): Promise<void>;
}

/** navigator.serial. 'connect'/'disconnect' events have the port as their target. */
export interface WebSerial extends EventTarget {
  getPorts(): Promise<WebSerialPort[]>;
  requestPort(options?: WebSerialPortRequestOptions): Promise<WebSerialPort>;
}
