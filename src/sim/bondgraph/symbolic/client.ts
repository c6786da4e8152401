/**
 * The page's side of the symbolic worker (worker.ts): one worker, started on first use; a newer
 * request supersedes an older one (its promise resolves with `superseded`). The answer's trees are
 * rebuilt with protocol.ts's `revive`.
 */
import type { SymbolicReply, SymbolicRequest } from './protocol.ts';

let worker: Worker | undefined;
let next = 1;
const waiting = new Map<number, (r: SymbolicReply) => void>();

function spawn(): Worker {
  const w = new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' });
  w.onmessage = (ev: MessageEvent<SymbolicReply>) => {
    const done = waiting.get(ev.data.id);
    waiting.delete(ev.data.id);
    done?.(ev.data);
  };
  w.onerror = (ev) => {
    for (const [id, done] of waiting) done({ id, ok: false, error: `the symbolic worker failed: ${ev.message}` });
    waiting.clear();
    worker = undefined;
  };
  return w;
}

export function deriveSymbolicInWorker(json: string, fileName: string, transfers: [number, number][]): Promise<SymbolicReply> {
  worker ??= spawn();
  const id = next++;
  for (const [old, done] of waiting) done({ id: old, ok: false, error: 'superseded' });
  waiting.clear();
  const req: SymbolicRequest = { id, json, fileName, transfers };
  return new Promise((resolve) => {
    waiting.set(id, resolve);
    worker!.postMessage(req);
  });
}
