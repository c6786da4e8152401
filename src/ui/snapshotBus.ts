/**
 * What one page's views share of the ride: the shell makes one bus (src/ui/shell/app.ts), the
 * SimClient's events are published on it once, and every view observes it through its context
 * (src/ui/shell/context.ts), so no view knows what another draws. Also the status line's text
 * (any view may say something there) and the readout bar's commands (Play, Pause), which the
 * ride view carries out because only it knows whether its fields allow a start.
 *
 * An instance, not module state: a second mount (a test, a second page in one document) has
 * its own observers, and listenerCount() shows that a disposed view left nothing behind.
 */
import type { SnapshotEvent, StatusEvent } from '../sim/schedulerProtocol.ts';

export type SnapshotObserver = (snap: SnapshotEvent) => void;
export type StatusObserver = (status: StatusEvent) => void;
export interface StatusLine {
  text: string;
  error: boolean;
}
export type RideCommand = 'play' | 'pause';
/** A refusal from the ride Worker, with the setting it names (SimClient's onError). */
export interface RideError {
  field?: string;
  message: string;
}
/** The view names of the shell (src/ui/shell/views.ts). */
export type ViewShown = string;

type Observer<T> = (value: T) => void;

class Channel<T> {
  private readonly observers = new Set<Observer<T>>();
  /** Returns the function that stops observing. */
  observe(fn: Observer<T>): () => void {
    // A wrapper per call: one function observing twice is two subscriptions, each removed by its own stop.
    const entry: Observer<T> = (v) => fn(v);
    this.observers.add(entry);
    return () => void this.observers.delete(entry);
  }
  publish(value: T): void {
    for (const fn of this.observers) fn(value);
  }
  get size(): number {
    return this.observers.size;
  }
}

export class SnapshotBus {
  private readonly snapshots = new Channel<SnapshotEvent>();
  private readonly statuses = new Channel<StatusEvent>();
  private readonly lines = new Channel<StatusLine>();
  private readonly commands = new Channel<RideCommand>();
  private readonly shown = new Channel<ViewShown>();
  private readonly errors = new Channel<RideError>();
  /** The last status line, for an observer that comes after it was said. */
  lastLine: StatusLine = { text: 'Loading the plant…', error: false };

  observeSnapshots(fn: SnapshotObserver): () => void {
    return this.snapshots.observe(fn);
  }
  observeStatus(fn: StatusObserver): () => void {
    return this.statuses.observe(fn);
  }
  observeStatusLine(fn: (line: StatusLine) => void): () => void {
    return this.lines.observe(fn);
  }
  observeCommands(fn: (command: RideCommand) => void): () => void {
    return this.commands.observe(fn);
  }
  /** A view made visible (the shell hides the others): Leaflet and Plotly measure their boxes again then. */
  observeShown(fn: (view: ViewShown) => void): () => void {
    return this.shown.observe(fn);
  }

  /** The ride view shows these at their fields. */
  observeErrors(fn: (error: RideError) => void): () => void {
    return this.errors.observe(fn);
  }

  publishSnapshot(snap: SnapshotEvent): void {
    this.snapshots.publish(snap);
  }
  publishStatus(status: StatusEvent): void {
    this.statuses.publish(status);
  }
  say(text: string, error = false): void {
    this.lastLine = { text, error };
    this.lines.publish(this.lastLine);
  }
  command(command: RideCommand): void {
    this.commands.publish(command);
  }
  publishShown(view: ViewShown): void {
    this.shown.publish(view);
  }
  publishError(error: RideError): void {
    this.errors.publish(error);
  }

  /** Observers of every kind still subscribed (0 after every view is disposed). */
  listenerCount(): number {
    return this.snapshots.size + this.statuses.size + this.lines.size + this.commands.size + this.shown.size + this.errors.size;
  }
}

/** What a view that only observes the ride needs of the bus. */
export type RideObservers = Pick<SnapshotBus, 'observeSnapshots' | 'observeStatus'>;
