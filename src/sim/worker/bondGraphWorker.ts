/**
 * The bond-graph worker: a module Worker that answers bondGraphProtocol.ts requests one at a time
 * (bondGraphService.ts does the work). Cancelling is terminating it, so nothing here listens for a
 * cancel message: a derivation in progress cannot read one anyway.
 */
import type { BondGraphEvent, BondGraphRequest } from './bondGraphProtocol.ts';
import { handleBondGraphRequest } from './bondGraphService.ts';

const scope = self as unknown as { onmessage: ((e: MessageEvent<BondGraphRequest>) => void) | null; postMessage(e: BondGraphEvent, transfer: Transferable[]): void };
scope.onmessage = (e) => handleBondGraphRequest(e.data, (event, transfer) => scope.postMessage(event, transfer ?? []));
