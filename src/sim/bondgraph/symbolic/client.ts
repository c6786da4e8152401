/**
 * The page's side of the symbolic worker (worker.ts). Each caller has a channel of its own (the
 * symbols section asks for ẋ = A(θ)x + B(θ)u, the analysis for a transfer function): a request
 * supersedes only the older one of its own channel, so opening one section does not leave the
 * other "deriving in the background" for ever. A superseded request's worker is terminated, not
 * left to finish work nobody waits for: mathjs cannot be interrupted, and figure 4.15's symbolic
 * transfer function takes over a minute of CPU, so the newer request would otherwise queue behind
 * it. A request that takes over SYMBOLIC_TIME_LIMIT_MS is stopped the same way and answered with
 * that reason (the numeric form on the page is exact without it). The answer's trees are rebuilt
 * with protocol.ts's `revive`.
 */
import type { SymbolicReply, SymbolicRequest } from './protocol.ts';

/** Wall-clock budget of one symbolic request; over it, the worker is terminated. */
export const SYMBOLIC_TIME_LIMIT_MS = 20_000;

/** What the client needs of a Worker (a fake one in the tests). */
export interface SymbolicWorkerLike {
  onmessage: ((ev: MessageEvent<SymbolicReply>) => void) | null;
  onerror: ((ev: ErrorEvent) => void) | null;
  postMessage(req: SymbolicRequest): void;
  terminate(): void;
}

export type SymbolicChannel = 'space' | 'transfer';

interface Channel {
  worker?: SymbolicWorkerLike;
  pending?: { id: number; done: (r: SymbolicReply) => void; timer: ReturnType<typeof setTimeout> };
}

export function symbolicClient(spawn: () => SymbolicWorkerLike, limit_ms = SYMBOLIC_TIME_LIMIT_MS) {
  let next = 1;
  const channels = new Map<SymbolicChannel, Channel>();

  /** Ends the channel's pending request with `reply`; a busy worker is terminated with it. */
  function end(ch: Channel, reply: (id: number) => SymbolicReply, terminate: boolean): void {
    const p = ch.pending;
    if (!p) return;
    ch.pending = undefined;
    clearTimeout(p.timer);
    if (terminate) {
      ch.worker?.terminate();
      ch.worker = undefined;
    }
    p.done(reply(p.id));
  }

  return function derive(json: string, fileName: string, transfers: [number, number][], channel: SymbolicChannel = transfers.length ? 'transfer' : 'space'): Promise<SymbolicReply> {
    let ch = channels.get(channel);
    if (!ch) channels.set(channel, (ch = {}));
    const c = ch;
    end(c, (id) => ({ id, ok: false, error: 'superseded' }), true);
    if (!c.worker) {
      const w = spawn();
      w.onmessage = (ev) => {
        if (c.pending?.id === ev.data.id) end(c, () => ev.data, false);
      };
      w.onerror = (ev) => end(c, (id) => ({ id, ok: false, error: `the symbolic worker failed: ${ev.message}` }), true);
      c.worker = w;
    }
    const id = next++;
    return new Promise((resolve) => {
      const timer = setTimeout(
        () =>
          end(
            c,
            (old) => ({
              id: old,
              ok: false,
              error: `mathjs did not finish simplifying within ${limit_ms / 1000} s, so it was stopped (the numeric form is exact without it)`,
            }),
            true,
          ),
        limit_ms,
      );
      c.pending = { id, done: resolve, timer };
      c.worker!.postMessage({ id, json, fileName, transfers });
    });
  };
}

/** The page's client: module workers of worker.ts, one per channel, started on first use. */
export const deriveSymbolicInWorker = symbolicClient(() => new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' }) as unknown as SymbolicWorkerLike);
