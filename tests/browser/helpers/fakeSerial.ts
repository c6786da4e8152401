/**
 * A stand-in for navigator.serial in Chromium, for tests/browser/board.test.ts: one fake
 * USB port (2341:0043) whose "board" sends lines the test built with the real codec
 * (src/serial/codec.ts) in the test process, records every byte the page writes, answers
 * Q with its state lines and K with the echo, and streams telemetry while open. The test
 * drives it through window.__fakeSerial: send(line), unplug(), replug().
 *
 * fakeSerialScript() returns the init script's text: it runs in the page before any of the
 * app's code, so it can only carry data (the lines), not imports.
 */
export interface FakeBoardLines {
  /** Sent on open and in answer to Q, in order: H, L row 0, L row 1, M, G. */
  state: string[];
  /** Sent one every 100 ms while open, cycling. */
  telemetry: string[];
  /** key → the board's echo line (K,<key>,R) sent when the page's K line arrives. */
  echo: Record<string, string>;
}

export function fakeSerialScript(lines: FakeBoardLines): string {
  return `(() => {
  const LINES = ${JSON.stringify(lines)};
  const enc = new TextEncoder();
  const INFO = { usbVendorId: 0x2341, usbProductId: 0x0043 };
  const state = { written: [], writtenText: '', opens: 0, plugged: true, requestCount: 0 };
  class FakePort extends EventTarget {
    constructor() { super(); this.readable = null; this.writable = null; this.controller = null; this.timer = 0; this.rx = ''; this.tick = 0; }
    get connected() { return state.plugged; }
    getInfo() { return { ...INFO }; }
    async open(options) {
      if (!state.plugged) throw new DOMException('The device has been lost.', 'NetworkError');
      if (this.readable) throw new DOMException('The port is already open.', 'InvalidStateError');
      state.openOptions = options;
      state.opens++;
      this.readable = new ReadableStream({ start: (c) => { this.controller = c; }, cancel: () => { this.controller = null; } });
      this.writable = new WritableStream({ write: (chunk) => this.receive(chunk) });
      for (const l of LINES.state) this.push(l);
      this.timer = setInterval(() => { this.push(LINES.telemetry[this.tick++ % LINES.telemetry.length]); }, 100);
    }
    async close() {
      clearInterval(this.timer);
      try { this.controller && this.controller.close(); } catch {}
      this.controller = null; this.readable = null; this.writable = null;
    }
    push(line) {
      try { this.controller && this.controller.enqueue(enc.encode(line)); } catch {}
    }
    receive(chunk) {
      const bytes = Array.from(chunk);
      state.written.push(bytes);
      for (const b of bytes) {
        const ch = String.fromCharCode(b);
        state.writtenText += ch;
        this.rx += ch;
        if (ch !== '\\n') continue;
        const line = this.rx; this.rx = '';
        if (line.startsWith('$EBQ*')) for (const l of LINES.state) this.push(l);
        const k = /^\\$EBK,([^,*]+)\\*/.exec(line);
        if (k) { const key = k[1] === '%2A' ? '*' : k[1]; if (LINES.echo[key]) this.push(LINES.echo[key]); }
      }
    }
    unplug() {
      state.plugged = false;
      clearInterval(this.timer);
      this.dispatchEvent(new Event('disconnect'));
      try { this.controller && this.controller.error(new DOMException('The device has been lost.', 'NetworkError')); } catch {}
      this.controller = null; this.readable = null; this.writable = null;
    }
  }
  const port = new FakePort();
  class FakeSerial extends EventTarget {
    async getPorts() { return state.plugged && state.requestCount > 0 ? [port] : []; }
    async requestPort() { state.requestCount++; return port; }
  }
  const serial = new FakeSerial();
  Object.defineProperty(Navigator.prototype, 'serial', { configurable: true, get: () => serial });
  window.__fakeSerial = {
    state,
    send: (line) => port.push(line),
    unplug: () => port.unplug(),
    replug: () => { state.plugged = true; },
  };
})();`;
}

/** An init script that takes Web Serial away, as in Firefox or Safari. */
export const NO_WEB_SERIAL_SCRIPT = `delete Navigator.prototype.serial;`;
