/**
 * The page's handle on the simulation Worker: typed commands that return promises
 * (settled by the worker's reply) and callbacks for snapshots, status and errors. The
 * messaging only: the frame clock that sends `tick` while the ride plays is frameClock.ts,
 * given this client's tick sender and told when each tick is answered.
 */
import type { Settings } from '../plant.ts';
import type { GradeTable } from '../routes.ts';
import type { FirmwareOptions, RideSpec, SchedulerOptions } from '../scheduler.ts';
import type { ErrorEvent, SimCommand, SimEvent, SnapshotEvent, StatusEvent } from '../schedulerProtocol.ts';
import { FrameClock, type FrameSource } from './frameClock.ts';

export interface SimClientHandlers {
  onSnapshot?(snapshot: SnapshotEvent): void;
  onStatus?(status: StatusEvent): void;
  /** Errors no promise waits for: the wasm failed to load, the plant hit a numeric error. */
  onError?(error: ErrorEvent): void;
}

/** A command the worker refused; field names the setting or argument. */
export class SimCommandError extends Error {
  override name = 'SimCommandError';
  readonly command: ErrorEvent['command'];
  readonly field?: string;
  constructor(event: ErrorEvent) {
    super(event.message);
    this.command = event.command;
    this.field = event.field;
  }
}

/** Distributes Omit over the union, so each command keeps its own fields. */
type Body<C> = C extends unknown ? Omit<C, 'id'> : never;

export class SimClient {
  private readonly worker: Worker;
  private nextId = 1;
  private readonly waiting = new Map<number, { resolve(s: StatusEvent): void; reject(e: Error): void }>();
  private tickInFlight: number | undefined;
  private readonly clock: FrameClock;

  constructor(
    private readonly handlers: SimClientHandlers = {},
    worker: Worker = new Worker(new URL('./simWorker.ts', import.meta.url), { type: 'module' }),
    frames?: FrameSource,
  ) {
    this.worker = worker;
    this.clock = new FrameClock((wallDt_s) => this.sendTick(wallDt_s), frames);
    this.worker.onmessage = (e: MessageEvent<SimEvent>) => this.receive(e.data);
    this.worker.onerror = (e) => {
      e.preventDefault();
      this.fail({ type: 'error', command: 'init', message: `simulation worker failed: ${e.message || 'could not start'}` });
    };
  }

  load(settings: Settings, grade: GradeTable, options?: SchedulerOptions): Promise<StatusEvent> {
    return this.loadRide({ settings, grade }, options);
  }
  /** A ride of a model (models.ts) on a road (rideRoad.ts), with its preset and route recorded in the summary. */
  loadRide(ride: RideSpec, options?: SchedulerOptions): Promise<StatusEvent> {
    return this.command({ type: 'load', ...ride, ...(options ? { options } : {}) });
  }
  play = (): Promise<StatusEvent> => this.command({ type: 'play' });
  pause = (): Promise<StatusEvent> => this.command({ type: 'pause' });
  step = (): Promise<StatusEvent> => this.command({ type: 'step' });
  reset = (): Promise<StatusEvent> => this.command({ type: 'reset' });
  runToEnd = (): Promise<StatusEvent> => this.command({ type: 'runToEnd' });
  setWarp = (warp: number): Promise<StatusEvent> => this.command({ type: 'setWarp', warp });
  /** With preset, the inputs are that preset's settings, marked on the charts as one change. */
  setInputs = (inputs: Settings, preset?: string): Promise<StatusEvent> =>
    this.command({ type: 'setInputs', inputs, ...(preset !== undefined ? { preset } : {}) });
  /**
   * Attaches the prototype board to the ride (a power-on reset with these options), or detaches it.
   * While attached its relays and CVT actuator set drive_mode and gear_ratio, and every snapshot
   * carries `board` with the bytes it sent; it stays attached across load().
   */
  setFirmware = (opts: FirmwareOptions): Promise<StatusEvent> => this.command({ type: 'setFirmware', ...opts });
  /** Bytes for the board's UART (at most 64 KiB per call); copied, so the caller may reuse its buffer. */
  boardWrite = (bytes: Uint8Array): Promise<StatusEvent> => this.command({ type: 'boardRx', bytes });

  terminate(): void {
    this.clock.stop();
    this.worker.terminate();
    for (const w of this.waiting.values()) w.reject(new Error('simulation worker terminated'));
    this.waiting.clear();
  }

  private command(body: Body<SimCommand>): Promise<StatusEvent> {
    const id = this.nextId++;
    return new Promise<StatusEvent>((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      this.worker.postMessage({ ...body, id });
    });
  }

  private receive(event: SimEvent): void {
    if (event.replyTo !== undefined && event.replyTo === this.tickInFlight && event.type !== 'status') {
      this.tickInFlight = undefined;
      this.clock.tickAnswered();
    }
    if (event.type === 'snapshot') {
      this.handlers.onSnapshot?.(event);
      return;
    }
    const waiter = event.replyTo === undefined ? undefined : this.waiting.get(event.replyTo);
    if (event.replyTo !== undefined) this.waiting.delete(event.replyTo);
    if (event.type === 'status') {
      this.clock.follow(event.playing);
      this.handlers.onStatus?.(event);
      waiter?.resolve(event);
    } else if (waiter) {
      waiter.reject(new SimCommandError(event));
    } else {
      this.handlers.onError?.(event);
    }
  }

  private fail(event: ErrorEvent): void {
    this.clock.stop();
    for (const w of this.waiting.values()) w.reject(new SimCommandError(event));
    this.waiting.clear();
    this.handlers.onError?.(event);
  }

  private sendTick(wallDt_s: number): void {
    const id = this.nextId++;
    this.tickInFlight = id;
    this.worker.postMessage({ type: 'tick', wallDt_s, id } satisfies SimCommand);
  }
}
