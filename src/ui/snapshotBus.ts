/**
 * Lets panels that main.ts mounts (the board, the bond-graph view) observe the ride
 * without main.ts knowing what they draw: main.ts publishes each snapshot once.
 */
import type { SnapshotEvent, StatusEvent } from '../sim/schedulerProtocol.ts';

export type SnapshotObserver = (snap: SnapshotEvent) => void;
export type StatusObserver = (status: StatusEvent) => void;

const snapshotObservers = new Set<SnapshotObserver>();
const statusObservers = new Set<StatusObserver>();

/** Returns the function that stops observing. */
export function observeSnapshots(fn: SnapshotObserver): () => void {
  snapshotObservers.add(fn);
  return () => snapshotObservers.delete(fn);
}

export function observeStatus(fn: StatusObserver): () => void {
  statusObservers.add(fn);
  return () => statusObservers.delete(fn);
}

export function publishSnapshot(snap: SnapshotEvent): void {
  for (const fn of snapshotObservers) fn(snap);
}

export function publishStatus(status: StatusEvent): void {
  for (const fn of statusObservers) fn(status);
}
