/**
 * The simulation's module Worker: loads the wasm plant, hands every message to a
 * SchedulerSession and posts its events back, each with the transfer list the session
 * gave it (Outgoing), so a snapshot costs the page no copy. All logic is in
 * ../schedulerProtocol.ts; this file is only the Worker's plumbing.
 *
 * No clock of its own: the page ticks it once per animation frame (frameClock.ts), so time
 * stops with the page's frames and snapshots arrive when the page can draw them.
 */
import { errorEvent, Outgoing, SchedulerSession } from '../schedulerProtocol.ts';
import { loadEbikeBrowser } from '../wasm/loadBrowser.ts';

const scope = self as unknown as DedicatedWorkerGlobalScope;

const post = (out: Outgoing): void => {
  for (const { event, transfer } of out.posts) scope.postMessage(event, transfer);
};
const postError = (event: ReturnType<typeof errorEvent>): void => {
  const out = new Outgoing();
  out.push(event);
  post(out);
};

// Messages that arrive while the wasm compiles wait on this promise, in order.
const session = loadEbikeBrowser().then((core) => new SchedulerSession(core));

session.catch((e: unknown) => postError(errorEvent('init', e)));

scope.onmessage = (event: MessageEvent<unknown>) => {
  session.then(
    (s) => post(s.handle(event.data)),
    (e: unknown) => {
      const id = (event.data as { id?: unknown } | null)?.id;
      postError(errorEvent('init', e, typeof id === 'number' ? id : undefined));
    },
  );
};
