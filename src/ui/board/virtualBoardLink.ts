/**
 * The in-worker board as a VirtualBoardLink (src/serial/virtualTransport.ts): bytes to it
 * go through SimClient.boardWrite, bytes from it are the `board.tx` of each snapshot the
 * page's bus carries (snapshotBus.ts). src/serial stays free of src/sim this way.
 */
import type { VirtualBoardLink } from '../../serial/virtualTransport.ts';
import type { SimClient } from '../../sim/worker/simClient.ts';
import type { RideObservers } from '../snapshotBus.ts';

export function virtualBoardLink(client: SimClient, bus: RideObservers, onError: (message: string) => void): VirtualBoardLink {
  return {
    write(bytes) {
      // A copy: the transport may reuse its buffer, and the message is posted to the worker.
      void Promise.resolve(client.boardWrite(bytes.slice())).catch((e: Error) => onError(e.message));
    },
    subscribe(onBytes) {
      return bus.observeSnapshots((snap) => {
        const tx = snap.board?.tx;
        if (tx && tx.length > 0) onBytes(tx);
      });
    },
  };
}
