/**
 * The simulation's module Worker: loads the wasm plant, hands every message to a
 * SchedulerSession and posts its events back with their buffers transferred, so
 * a snapshot costs the page no copy. All logic is in ../schedulerProtocol.ts;
 * this file is only the Worker's plumbing.
 *
 * No clock of its own: the page ticks it once per animation frame (why: see
 * simClient.ts), so time stops with the page's frames and snapshots arrive when
 * the page can draw them.
 *
 * Transferred, not copied: each snapshot's rows, outputs and (board attached) board.tx.
 */
import { errorEvent, SchedulerSession, type Outgoing } from '../schedulerProtocol.ts';
import { loadEbikeBrowser } from '../wasm/loadBrowser.ts';

const scope = self as unknown as DedicatedWorkerGlobalScope;

const post = ({ events, transfer }: Outgoing): void => {
  for (const event of events) {
    const own =
      event.type === 'snapshot'
        ? [event.data.buffer, event.outputs.buffer, ...(event.board ? [event.board.tx.buffer] : [])].map((b) => b as ArrayBuffer)
        : [];
    scope.postMessage(event, own.filter((b) => transfer.includes(b)));
  }
};

// Messages that arrive while the wasm compiles wait on this promise, in order.
const session = loadEbikeBrowser().then((core) => new SchedulerSession(core));

session.catch((e: unknown) => post({ events: [errorEvent('init', e)], transfer: [] }));

scope.onmessage = (event: MessageEvent<unknown>) => {
  session.then(
    (s) => post(s.handle(event.data)),
    (e: unknown) => {
      const id = (event.data as { id?: unknown } | null)?.id;
      post({ events: [errorEvent('init', e, typeof id === 'number' ? id : undefined)], transfer: [] });
    },
  );
};
